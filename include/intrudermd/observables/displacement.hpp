#pragma once
// The grains' displacements since a reference time, in the grains' centre-of-mass frame, and the
// standard glass diagnostics of them: the mean-square displacement, the non-Gaussian parameter
// alpha2 and the self-intermediate scattering function F_s(k, t) (docs/design/structure.md).
#include <vector>

#include "intrudermd/base/system.hpp"

namespace imd {

// The grains' unwrapped positions (position plus image counts times the box) indexed by id, and
// their centre of mass (summed in id order): the reference a displacement is measured from.
struct GrainReference {
  std::vector<Vec3> position;  // position[id]
  Vec3 com{};
};
GrainReference grain_reference(const System& sys);

// Grain id's displacement since `ref` minus the centre of mass's, indexed by id. Every sum runs in
// id order, so the result does not depend on the storage order (re-sorted by cell in a run).
std::vector<Vec3> grain_displacements(const System& sys, const GrainReference& ref);

struct DisplacementMoments {
  double msd = 0.0;     // <|dr|^2>
  double msd_x = 0.0;   // <dx^2>, along the force
  double alpha2 = 0.0;  // 3 <|dr|^4> / (5 <|dr|^2>^2) - 1; NaN when every dr is 0
  double fs = 1.0;      // <sin(k |dr|) / (k |dr|)>, the orientational average of <cos(k . dr)>
};
// The moments of displacements `d` at wave number `k`.
DisplacementMoments displacement_moments(const std::vector<Vec3>& d, double k);

}  // namespace imd
