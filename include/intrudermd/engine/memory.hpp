#pragma once
// Heap bytes held by the engine's storage (capacities, not sizes: what the process really holds),
// for the benchmarks' bytes per particle and for the check that threads add nothing per particle
// (only their imports, NeighbourList::import_owner).
#include <cstddef>

#include "intrudermd/engine/guard_ledger.hpp"
#include "intrudermd/forces/forces.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/base/particles.hpp"

namespace imd {

template <class V>
std::size_t capacity_bytes(const V& v) {
  return v.capacity() * sizeof(typename V::value_type);
}

std::size_t heap_bytes(const Grains& g);
std::size_t heap_bytes(const CellGrid& c);
std::size_t heap_bytes(const NeighbourList& nl);  // cells and build scratch included
std::size_t heap_bytes(const ForceBuffers& b);
std::size_t heap_bytes(const GuardLedger& l);

}  // namespace imd
