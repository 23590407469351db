#pragma once
// A reference for the tests and benchmarks, not part of the engine: a full neighbour list (every
// pair in both grains' rows) and a force loop in which each thread writes only the rows it owns.
// Each pair's force is computed twice and nothing is reduced, so the forces are the same bit for
// bit at any thread count. Measured against the half list by the "forces_full" benchmarks
// (bench/bench_pair.cpp); the time loop uses the half list
// (docs/design/threads-own-their-grains.md says why).
#include <cstdint>
#include <vector>

#include "intrudermd/forces/forces.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

struct FullList {
  std::vector<std::uint32_t> offset;  // row i: list[offset[i] .. offset[i+1])
  std::vector<std::uint32_t> list;
  std::vector<std::uint32_t> owner;  // the row of each entry, as NeighbourList::owner
};

// Both directions of the half list's pairs: row i holds its partners j < i in increasing j, then
// its own half row in the half list's order (deterministic, the same at any thread count).
FullList mirror(const NeighbourList& half, std::size_t grains);

// compute_forces over a full list: the same forces, torques, frictional forces and tally
// (dissipation counted once per pair), every pair computed from both sides (the half list
// computes only the pairs across the threads' chunks twice). The intruder's pairs come from the
// half list's intruder list, as in compute_forces.
ForceTally compute_forces_full(System& sys, const NeighbourList& half, const FullList& full,
                               ForceBuffers& buf, int threads, Kernel kernel);

}  // namespace imd
