#include "intrudermd/engine/memory.hpp"

#include "intrudermd/engine/simulation.hpp"

namespace imd {

std::size_t heap_bytes(const Grains& g) {
  std::size_t b = 0;
  for (const Array* a :
       {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx, &g.fy, &g.fz, &g.tx, &g.ty, &g.tz})
    b += capacity_bytes(*a);
  return b + capacity_bytes(g.ix) + capacity_bytes(g.iy) + capacity_bytes(g.iz) + capacity_bytes(g.id);
}

std::size_t heap_bytes(const CellGrid& c) {
  return capacity_bytes(c.start) + capacity_bytes(c.order) + capacity_bytes(c.cell_of) +
         capacity_bytes(c.stencil_start) + capacity_bytes(c.stencil) + capacity_bytes(c.upper_start) +
         capacity_bytes(c.upper) + capacity_bytes(c.upper_image);
}

std::size_t heap_bytes(const NeighbourList& nl) {
  std::size_t b = capacity_bytes(nl.offset) + capacity_bytes(nl.cross_offset) + capacity_bytes(nl.list) +
                  capacity_bytes(nl.owner) + capacity_bytes(nl.intruder) + capacity_bytes(nl.import_offset) +
                  capacity_bytes(nl.import_owner) + capacity_bytes(nl.import_list) + capacity_bytes(nl.x0) +
                  capacity_bytes(nl.y0) + capacity_bytes(nl.z0) + heap_bytes(nl.cells) +
                  capacity_bytes(nl.scratch);
  for (const auto& rows : nl.scratch) b += capacity_bytes(rows);
  b += capacity_bytes(nl.cross_scratch);
  for (const auto& rows : nl.cross_scratch) b += capacity_bytes(rows);
  return b;
}

std::size_t heap_bytes(const ForceBuffers& f) {
  return capacity_bytes(f.tally) + capacity_bytes(f.ffx) + capacity_bytes(f.ffy) + capacity_bytes(f.ffz);
}

std::size_t heap_bytes(const GuardLedger& l) { return capacity_bytes(l.opening); }

std::size_t Simulation::heap_bytes() const {
  return imd::heap_bytes(sys_.grains) + imd::heap_bytes(nl_) + pruned_.heap_bytes() + imd::heap_bytes(buf_) +
         imd::heap_bytes(ledger_);
}

}  // namespace imd
