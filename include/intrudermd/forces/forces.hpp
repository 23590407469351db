#pragma once
// Force evaluation: the grain-grain half-list loop, each thread writing its own chunk of grains
// (pairs across chunks computed by both threads, each for its own grain: no atomics, no copies,
// no reduction), then the intruder's pairs. The loops are templates over the kernel's features
// (kernel_dispatch.hpp), so a frictionless scene carries no friction or torque code.
#include <cstdint>
#include <vector>

#include "intrudermd/base/aligned.hpp"
#include "intrudermd/forces/kernel_dispatch.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/neighbour/pruned_list.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

// The closest core overlap met in one evaluation (r < R1 of its pair).
struct Overlap {
  bool found = false;
  std::uint32_t i = 0, j = 0;  // storage indices (j = UINT32_MAX: the intruder)
  double r = 0.0, core = 0.0;
};

struct ForceTally {
  double dissipation = 0.0;  // sum over pairs of mu |F_n| |v_ij| (>= 0): power lost to friction
  std::uint64_t contacts = 0;
  // For the step guard (only when asked for): the largest closing rate over contacts and the
  // largest stiffness over reduced mass, grain-grain and intruder-grain pairs together.
  double closing = 0.0;  // max (closing speed / core gap), 1/time
  double omega2 = 0.0;   // max stiffness / reduced mass, 1/time^2
  Overlap overlap;
};

// The per-thread tallies, and the frictional part of the force per particle: the energy books
// charge friction with the exact work of its two half kicks (integrator.hpp, half_kick),
// which needs it apart from the total (the torque is friction only already). Every thread writes
// the particle arrays themselves, each its own chunk of grains (NeighbourList::import_owner):
// there are no per-thread copies of the forces.
struct ForceBuffers {
  std::vector<ForceTally> tally;  // one per thread
  Array ffx, ffy, ffz;            // frictional force on each grain (written only with friction and books)
  Vec3 intruder_ff{};             // and on the intruder
  static constexpr int components = 9;  // force, torque, frictional force
  void resize(int threads, std::size_t n);
};

// The kernel a system needs: friction where a contact law it uses has mu > 0 (the grains', or the
// intruder's when there is one), with the guard's rates and the books as asked.
Kernel kernel_for(const System& sys, bool guarded = false, bool books = true);

// Overwrites the forces of grains and intruder (external force included) for the current
// positions and velocities, and the torques with friction, and the frictional forces
// (buf.ffx...) with friction and books (otherwise they are left as they were: nothing reads them;
// only the energy books do, and without books the force loop skips their three accumulators).
// Overlapping pairs are skipped and reported in the tally. Guarded, the tally also carries the
// contacts' closing rates and stiffnesses. Books change no force, torque or tally bit.
// With `inner` (usable for nl and threads: PrunedList::usable) the grain pairs come from it
// instead of nl's rows: the same bits, fewer pairs.
ForceTally compute_forces(System& sys, const NeighbourList& nl, ForceBuffers& buf, int threads, Kernel kernel,
                          const PrunedList* inner = nullptr);

// Total pair potential energy from the lists (pure: touches no forces).
double potential_energy(const System& sys, const NeighbourList& nl, int threads);

}  // namespace imd
