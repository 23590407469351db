#pragma once
// The intruder's pairs, after the grain forces (one particle: serial is cheapest). Compiled
// without FMA contraction, as the grain loop is (CMakeLists.txt): the intruder's frictional force
// is summed only with Books, and contraction, which depends on every use of a product, would
// otherwise make the forces depend on the books.
#include <cmath>
#include <cstdint>

#include "intrudermd/forces/forces.hpp"

namespace imd {

inline void note_overlap(Overlap& o, std::uint32_t i, std::uint32_t j, double r2, double core) {
  const double r = std::sqrt(r2);
  if (!o.found || r < o.r) o = Overlap{true, i, j, r, core};
}

// The intruder's pairs for kernel k (compute_forces' meaning of each feature): the intruder's force
// (the external force included), torque and frictional force overwritten, each grain's added to,
// the contacts, dissipation and guard's rates added to `tally`.
void intruder_pairs(Kernel k, System& sys, const NeighbourList& nl, ForceBuffers& buf, ForceTally& tally);

}  // namespace imd
