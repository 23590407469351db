#include "intrudermd/full_list.hpp"

namespace imd {

FullList mirror(const NeighbourList& half, std::size_t grains) {
  FullList f;
  f.offset.assign(grains + 1, 0);
  for (std::size_t i = 0; i < grains; ++i)
    half.for_each_partner(i, [&](std::uint32_t j, std::uint32_t) { ++f.offset[i + 1], ++f.offset[j + 1]; });
  for (std::size_t i = 0; i < grains; ++i) f.offset[i + 1] += f.offset[i];
  f.list.resize(f.offset[grains]);
  f.owner.resize(f.offset[grains]);
  // Lower partners first (filled as i rises, so in increasing i), the own half row after them.
  std::vector<std::uint32_t> lower_end(f.offset.begin(), f.offset.end() - 1);
  std::vector<std::uint32_t> lower_count(grains, 0);
  for (std::size_t i = 0; i < grains; ++i)
    half.for_each_partner(i, [&](std::uint32_t j, std::uint32_t) { ++lower_count[j]; });
  for (std::size_t i = 0; i < grains; ++i) {
    std::uint32_t upper = f.offset[i] + lower_count[i];
    half.for_each_partner(i, [&](std::uint32_t j, std::uint32_t) {
      f.list[upper++] = j;
      f.list[lower_end[j]++] = static_cast<std::uint32_t>(i);
    });
  }
  for (std::size_t i = 0; i < grains; ++i)
    for (std::uint32_t k = f.offset[i]; k < f.offset[i + 1]; ++k) f.owner[k] = static_cast<std::uint32_t>(i);
  return f;
}

}  // namespace imd
