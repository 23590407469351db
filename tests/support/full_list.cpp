#include "support/full_list.hpp"

#include <omp.h>

#include <cstring>

#include "forces/intruder_pairs.hpp"
#include "forces/pair_loop.hpp"
#include "intrudermd/base/parallel.hpp"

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

namespace {

template <bool Friction, bool Books, bool Guarded>
ForceTally full_list_forces(System& sys, const NeighbourList& half, const FullList& full, ForceBuffers& buf,
                            int threads) {
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  buf.resize(threads, n);
  constexpr int ncomp = Friction ? (Books ? ForceBuffers::components : 6) : 3;
  double* own[ForceBuffers::components] = {g.fx.data(),    g.fy.data(),    g.fz.data(),
                                           g.tx.data(),    g.ty.data(),    g.tz.data(),
                                           buf.ffx.data(), buf.ffy.data(), buf.ffz.data()};
  const Sinks sinks{own[0], own[1], own[2], own[3], own[4], own[5], own[6], own[7], own[8]};
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const Range mine = static_chunk(n, t, omp_get_num_threads());
    for (int c = 0; c < ncomp; ++c)
      std::memset(own[c] + mine.begin, 0, (mine.end - mine.begin) * sizeof(double));
    ForceTally& tally = buf.tally[t];
    tally = ForceTally{};
    // Newton off: each pair adds to its row's grain only (the other row has the pair too).
    grain_rows<Friction, Books, Guarded, true, false>(
        sys, Pairs{full.owner.data(), full.list.data(), full.offset[mine.begin], full.offset[mine.end]}, mine,
        sinks, tally);
  }
  ForceTally total = combined(buf.tally, threads);
  total.dissipation *= 0.5;  // a full list meets every pair twice
  total.contacts /= 2;
  if (sys.intruder.present)
    intruder_pairs(KernelFlags<Friction, Books, Guarded>::runtime(), sys, half, buf, total);
  return total;
}

}  // namespace

ForceTally compute_forces_full(System& sys, const NeighbourList& half, const FullList& full,
                               ForceBuffers& buf, int threads, Kernel kernel) {
  return with_kernel(kernel,
                     [&]<bool Friction, bool Books, bool Guarded>(KernelFlags<Friction, Books, Guarded>) {
                       return full_list_forces<Friction, Books, Guarded>(sys, half, full, buf, threads);
                     });
}

}  // namespace imd
