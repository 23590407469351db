#include "intrudermd/neighbour/pruned_list.hpp"

#include <omp.h>

#include <algorithm>

#include "intrudermd/base/parallel.hpp"

namespace imd {

namespace {

// Appends to `p` the pairs (owner[k], list[k]), k in [k0, k1), closer than sqrt(reach2), in order.
// With Image the separation takes the minimum image (crossing rows, imports); without, the raw
// separation is the one (plain rows: grains are wrapped only at builds). As the force loop's
// separation pass: every pair written at the next free slot, only a kept pair advances it.
template <bool Image>
void keep_close(const System& sys, const std::uint32_t* __restrict owner,
                const std::uint32_t* __restrict list, std::size_t k0, std::size_t k1, double reach2,
                PrunedList::Part& p) {
  const Grains& g = sys.grains;
  const Box::Image box = sys.box.image();
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict z = g.z.data();
  std::size_t n = p.list.size();
  p.owner.resize(n + (k1 - k0));
  p.list.resize(n + (k1 - k0));
  std::uint32_t* __restrict po = p.owner.data();
  std::uint32_t* __restrict pl = p.list.data();
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = owner[k], j = list[k];
    double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    if constexpr (Image) dx = box(dx, 0), dy = box(dy, 1), dz = box(dz, 2);
    po[n] = i;
    pl[n] = j;
    n += static_cast<std::size_t>(dx * dx + dy * dy + dz * dz < reach2);
  }
  p.owner.resize(n);
  p.list.resize(n);
}

// The force loop's team for `threads` (compute_forces): a list split for another thread count
// runs on one thread.
int force_team(const NeighbourList& nl, int threads) {
  return threads == 1 || nl.import_threads == threads ? threads : 1;
}

}  // namespace

void PrunedList::prune(const System& sys, const NeighbourList& nl, int nthreads) {
  const std::size_t n = sys.grains.size();
  const int team = force_team(nl, nthreads);
  const double reach = sys.grain_law.shell + skin;
  const double reach2 = reach * reach;
  parts.resize(static_cast<std::size_t>(team));
  // Each thread prunes the pairs it will compute, into its own arrays (first touched by it); if
  // the runtime gives fewer threads, some take more than one part. The loops are keep_close's.
  on_threads(team, [&](const int first, const int nt) {
    for (int t = first; t < team; t += nt) {
      const Range mine = static_chunk(n, t, team);
      Part& p = parts[t];
      p.owner.clear();
      p.list.clear();
      keep_close<false>(sys, nl.owner.data(), nl.list.data(), nl.offset[mine.begin], nl.offset[mine.end],
                        reach2, p);
      p.plain = p.list.size();
      keep_close<true>(sys, nl.owner.data(), nl.list.data(), nl.cross_offset[mine.begin],
                       nl.cross_offset[mine.end], reach2, p);
      p.crossing = p.list.size();
      if (team > 1)
        keep_close<true>(sys, nl.import_owner.data(), nl.import_list.data(), nl.import_offset[t],
                         nl.import_offset[t + 1], reach2, p);
    }
  });
  build = nl.builds;
  moved = 0.0;
  ++prunes;
}

bool PrunedList::usable(const NeighbourList& nl, int nthreads) const {
  // Strictly inside the inner skin, with room for the round-off of positions that a drift step's
  // |v| h does not see (x + v h is rounded to the positions' ulp, about 1e-14 here).
  return skin > 0.0 && build == nl.builds &&
         parts.size() == static_cast<std::size_t>(force_team(nl, nthreads)) && 2.0 * moved < skin - 1e-9;
}

std::size_t PrunedList::pair_count() const {
  std::size_t c = 0;
  for (const Part& p : parts) c += p.list.size();
  return c;
}

std::size_t PrunedList::heap_bytes() const {
  std::size_t b = parts.capacity() * sizeof(Part);
  for (const Part& p : parts) b += (p.owner.capacity() + p.list.capacity()) * sizeof(std::uint32_t);
  return b;
}

}  // namespace imd
