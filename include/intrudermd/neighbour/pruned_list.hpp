#pragma once
// The inner pair list (dynamic pruning, as GROMACS's nbnxm does it): the pairs of the Verlet list
// that are within the shell plus a small inner skin, re-picked from the Verlet list every few
// steps. The force loop walks it instead of the Verlet list, so its separation pass meets
// 50-60% fewer pairs at phi = 0.465 and about 70% fewer at 0.30 (the Verlet list's skin 0.3 holds
// every pair that might come within range before the next build; most of them are not near).
//
// It is valid while no pair outside it can have come within the shell: each grain has moved at
// most `moved` since the pruning (the sum of each drift's largest step |v| h), so a pair's
// separation has shrunk by at most 2 moved, which must stay below the inner skin. The forces are
// then the same bits as from the Verlet list: the pairs it drops contribute nothing, and it keeps
// the pairs in list order, which is the order the force loop adds them in.
#include <cstdint>
#include <vector>

#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

struct PrunedList {
  double skin = 0.0;  // inner skin (0: no pruning)

  // Thread t's pairs (of the force loop's team, split as it splits them, NeighbourList::import_owner),
  // flat, in the order of the Verlet list: its plain rows' pairs [0, plain), its crossing rows'
  // [plain, crossing), its imports [crossing, list.size()).
  struct Part {
    std::vector<std::uint32_t> owner, list;
    std::size_t plain = 0, crossing = 0;
  };
  std::vector<Part> parts;  // one a thread of the force loop's team
  std::int64_t build = -1;  // the Verlet list's build this was pruned from (NeighbourList::builds)
  double moved = 0.0;       // bound on any grain's displacement since the pruning
  std::int64_t prunes = 0;

  // Picks the pairs within the shell plus `skin` from the Verlet list, split for `threads` (the
  // Verlet list must be split for as many, or be for one thread).
  void prune(const System& sys, const NeighbourList& nl, int threads);

  // A drift moved each grain by at most `step`.
  void moved_by(double step) { moved += step; }

  // True when the force loop may walk these pairs instead of the Verlet list's (with `threads`).
  bool usable(const NeighbourList& nl, int threads) const;

  // Forget the pairs (the grains or the list changed outside the time loop).
  void invalidate() { build = -1; }

  std::size_t pair_count() const;
  std::size_t heap_bytes() const;
};

}  // namespace imd
