#include "intrudermd/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "intrudermd/errors.hpp"
#include "intrudermd/parallel.hpp"

namespace imd {

namespace {

// Grain-grain half list: for each i, the j > i within range, from the stencil around i's cell.
void build_half_list(const System& sys, NeighbourList& nl, double range, int threads) {
  const Grains& g = sys.grains;
  const Box::Image box = sys.box.image();
  const CellGrid& cg = nl.cells;
  const std::size_t n = g.size();
  const double rc2 = range * range;
  nl.offset.assign(n + 1, 0);
  std::vector<std::vector<std::uint32_t>> local(threads);
  std::vector<std::size_t> base(threads + 1, 0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const Range r = static_chunk(n, t, nt);
    auto& out = local[t];
    out.clear();
    out.reserve((r.end - r.begin) * 8);
    for (std::size_t i = r.begin; i < r.end; ++i) {
      const double xi = g.x[i], yi = g.y[i], zi = g.z[i];
      const std::uint32_t c = cg.cell_of[i];
      for (std::uint32_t s = cg.stencil_start[c]; s < cg.stencil_start[c + 1]; ++s) {
        const std::uint32_t cc = cg.stencil[s];
        for (std::uint32_t k = cg.start[cc]; k < cg.start[cc + 1]; ++k) {
          const std::uint32_t j = cg.order[k];
          if (j <= i) continue;
          const double dx = box(xi - g.x[j], 0);
          const double dy = box(yi - g.y[j], 1);
          const double dz = box(zi - g.z[j], 2);
          if (dx * dx + dy * dy + dz * dz < rc2) out.push_back(j);
        }
      }
      nl.offset[i + 1] = static_cast<std::uint32_t>(out.size());  // local count, fixed below
    }
#pragma omp barrier
#pragma omp single
    {
      for (int u = 0; u < nt; ++u) base[u + 1] = base[u] + local[u].size();
      nl.list.resize(base[nt]);
    }
    for (std::size_t i = r.begin; i < r.end; ++i) nl.offset[i + 1] += static_cast<std::uint32_t>(base[t]);
    std::copy(out.begin(), out.end(), nl.list.begin() + base[t]);
  }
}

// Grains within `range` of the intruder, through the cells its range covers.
void build_intruder_list(const System& sys, NeighbourList& nl, double range) {
  const Grains& g = sys.grains;
  const Box& box = sys.box;
  const CellGrid& cg = nl.cells;
  const Vec3& p = sys.intruder.x;
  nl.intruder.clear();
  std::array<std::vector<int>, 3> axis;
  for (int a = 0; a < 3; ++a) {
    const int reach = static_cast<int>(std::ceil(range * cg.inv_size[a]));
    axis[a] = cg.axis_cells(cg.coordinate(p[a], a), reach, a);
  }
  const double rc2 = range * range;
  for (int cz : axis[2])
    for (int cy : axis[1])
      for (int cx : axis[0]) {
        const int c = cg.index(cx, cy, cz);
        for (std::uint32_t k = cg.start[c]; k < cg.start[c + 1]; ++k) {
          const std::uint32_t j = cg.order[k];
          const double dx = box.min_image(p[0] - g.x[j], 0);
          const double dy = box.min_image(p[1] - g.y[j], 1);
          const double dz = box.min_image(p[2] - g.z[j], 2);
          if (dx * dx + dy * dy + dz * dz < rc2) nl.intruder.push_back(j);
        }
      }
  std::sort(nl.intruder.begin(), nl.intruder.end());  // storage order: deterministic and local
}

}  // namespace

void NeighbourList::build(System& sys, int threads) {
  Grains& g = sys.grains;
  const double range = sys.grain_law.shell + skin;
  cells.resize(sys.box, range);

  // A particle that moved more than the whole skin since the last build may have had pairs
  // unlisted for a step: count it, the run's summary reports it.
  if (builds > 0 && !x0.empty()) {
    double m2 = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double dx = sys.box.min_image(g.x[i] - x0[i], 0);
      const double dy = sys.box.min_image(g.y[i] - y0[i], 1);
      const double dz = sys.box.min_image(g.z[i] - z0[i], 2);
      m2 = std::max(m2, dx * dx + dy * dy + dz * dz);
    }
    if (m2 > skin * skin) ++dangerous;
  }

  cells.bin(g);
  if (sort_every > 0 && builds % sort_every == 0) {
    g.permute(cells.order);
    cells.bin(g);
    ++sorts;
  }
  build_half_list(sys, *this, range, threads);
  if (sys.intruder.present) build_intruder_list(sys, *this, sys.intruder_law.shell + skin);

  x0 = g.x;
  y0 = g.y;
  z0 = g.z;
  intruder_x0 = sys.intruder.x;
  ++builds;
}

bool NeighbourList::needs_rebuild(const System& sys, int threads) const {
  const Grains& g = sys.grains;
  const Box::Image box = sys.box.image();
  const std::size_t n = g.size();
  constexpr int pad = 8;
  std::vector<double> part(static_cast<std::size_t>(threads) * pad, 0.0);
  std::vector<std::size_t> bad(static_cast<std::size_t>(threads) * pad, n);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const Range r = static_chunk(n, t, omp_get_num_threads());
    double m2 = 0.0;
    std::size_t first_bad = n;
    for (std::size_t i = r.begin; i < r.end; ++i) {
      const double dx = box(g.x[i] - x0[i], 0);
      const double dy = box(g.y[i] - y0[i], 1);
      const double dz = box(g.z[i] - z0[i], 2);
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (!(d2 < 1e300) && first_bad == n) first_bad = i;  // NaN or inf
      m2 = d2 > m2 ? d2 : m2;
    }
    part[t * pad] = m2;
    bad[t * pad] = first_bad;
  }
  double m2 = 0.0;
  for (int t = 0; t < threads; ++t) {
    if (bad[t * pad] < n) {
      const std::size_t i = bad[t * pad];
      std::ostringstream msg;
      msg << "grain " << g.id[i] << " has a non-finite position (" << g.x[i] << ", " << g.y[i]
          << ", " << g.z[i] << ") or velocity (" << g.vx[i] << ", " << g.vy[i] << ", " << g.vz[i]
          << ")";
      throw SimulationError(msg.str());
    }
    m2 = std::max(m2, part[t * pad]);
  }
  const double grain = std::sqrt(m2);
  // The intruder is checked before any early return, so a rebuild asked for by a grain cannot
  // hide its non-finite position.
  double intruder = 0.0;
  if (sys.intruder.present) {
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double d = sys.box.min_image(sys.intruder.x[a] - intruder_x0[a], a);
      d2 += d * d;
    }
    if (!(d2 < 1e300)) throw SimulationError("the intruder has a non-finite position");
    intruder = std::sqrt(d2);
  }
  if (2.0 * grain > skin) return true;
  return sys.intruder.present && intruder + grain > skin;
}

}  // namespace imd
