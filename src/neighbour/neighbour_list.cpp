#include "intrudermd/neighbour/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/base/parallel.hpp"

namespace imd {

namespace {

// Joins the threads' rows into one list, plain rows first, then crossing rows (NeighbourList):
// offset[i + 1] and cross_offset[i + 1] hold the row ends counted from the thread's own start
// (set by the caller); called inside the parallel region by every thread. base[u + 1] and
// cbase[u + 1] first receive thread u's counts, then the running sums.
// Then collects each thread's imports (NeighbourList::import_owner): the pairs of earlier
// threads' rows, plain or crossing, whose partner lies in its chunk.
void join_rows(NeighbourList& nl, const std::vector<std::uint32_t>& plain, std::size_t count,
               const std::vector<std::uint32_t>& cross, std::size_t ccount, std::vector<std::size_t>& base,
               std::vector<std::size_t>& cbase, Range r, int t, int nt) {
  base[t + 1] = count;
  cbase[t + 1] = ccount;
#pragma omp barrier
#pragma omp single
  {
    for (int u = 0; u < nt; ++u) base[u + 1] += base[u], cbase[u + 1] += cbase[u];
    nl.list.resize(base[nt] + cbase[nt]);
    nl.owner.resize(base[nt] + cbase[nt]);
    nl.cross_offset[0] = static_cast<std::uint32_t>(base[nt]);
  }
  const std::size_t cross_begin = base[nt] + cbase[t];
  for (std::size_t i = r.begin; i < r.end; ++i) {
    nl.offset[i + 1] += static_cast<std::uint32_t>(base[t]);
    nl.cross_offset[i + 1] += static_cast<std::uint32_t>(cross_begin);
  }
  std::copy(plain.begin(), plain.begin() + static_cast<std::ptrdiff_t>(count),
            nl.list.begin() + static_cast<std::ptrdiff_t>(base[t]));
  std::copy(cross.begin(), cross.begin() + static_cast<std::ptrdiff_t>(ccount),
            nl.list.begin() + static_cast<std::ptrdiff_t>(cross_begin));
  // A thread's first rows start at offset[r.begin] and cross_offset[r.begin], which the previous
  // thread fixes above: wait for it (without this, 3 or more threads raced here and gave rows
  // wrong owners).
#pragma omp barrier
  nl.fill_owner(r);
#pragma omp barrier
  // Imports: every thread scans the earlier threads' pairs for partners in its own chunk (a
  // seam partner can come from any row, so all of them; at most one pass over the list).
#pragma omp single
  nl.import_scratch.resize(static_cast<std::size_t>(nt));
  std::vector<std::uint32_t>& mine = nl.import_scratch[t];
  mine.clear();
  const auto scan = [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k) {
      const std::uint32_t j = nl.list[k];
      if (j >= r.begin && j < r.end) {
        mine.push_back(j);
        mine.push_back(nl.owner[k]);
      }
    }
  };
  scan(0, base[t]);
  scan(base[nt], cross_begin);
#pragma omp barrier
#pragma omp single
  {
    nl.import_threads = nt;
    nl.import_offset.assign(static_cast<std::size_t>(nt) + 1, 0);
    for (int u = 0; u < nt; ++u)
      nl.import_offset[u + 1] =
          nl.import_offset[u] + static_cast<std::uint32_t>(nl.import_scratch[u].size() / 2);
    nl.import_owner.resize(nl.import_offset[nt]);
    nl.import_list.resize(nl.import_offset[nt]);
  }
  for (std::size_t q = 0; q < mine.size() / 2; ++q) {
    nl.import_owner[nl.import_offset[t] + q] = mine[2 * q];
    nl.import_list[nl.import_offset[t] + q] = mine[2 * q + 1];
  }
}

// Grain-grain half list on storage sorted by cell: for each i, its own cell after i and the
// runs of higher cells around it (CellGrid::upper), each a contiguous range of j > i.
// Branch-free selection into a buffer sized for every candidate of the row.
void build_half_list_sorted(const System& sys, NeighbourList& nl, double range, int threads) {
  const Grains& g = sys.grains;
  const Box::Image box = sys.box.image();
  const CellGrid& cg = nl.cells;
  const std::size_t n = g.size();
  const double rc2 = range * range;
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict z = g.z.data();
  const std::uint32_t* __restrict start = cg.start.data();
  const std::uint32_t* __restrict upper = cg.upper.data();
  const std::uint8_t* __restrict image = cg.upper_image.data();
  const double Lx = box.L[0], Ly = box.L[1], Lz = box.L[2];
  const double hx = box.h[0], hy = box.h[1], hz = box.h[2];
  nl.offset.assign(n + 1, 0);
  nl.cross_offset.assign(n + 1, 0);
  auto& local = nl.scratch;
  auto& local_cross = nl.cross_scratch;
  if (local.size() < static_cast<std::size_t>(threads)) local.resize(threads);
  if (local_cross.size() < static_cast<std::size_t>(threads)) local_cross.resize(threads);
  std::vector<std::size_t> base(threads + 1, 0), cbase(threads + 1, 0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const Range r = static_chunk(n, t, nt);
    auto& out = local[t];
    auto& cross = local_cross[t];
    if (out.size() < (r.end - r.begin) * 8 + 1024) out.resize((r.end - r.begin) * 8 + 1024);
    if (cross.size() < 1024) cross.resize(1024);
    std::size_t count = 0, ccount = 0;
    for (std::size_t i = r.begin; i < r.end; ++i) {
      const double xi = x[i], yi = y[i], zi = z[i];
      const std::uint32_t c = cg.cell_of[i];
      const std::uint32_t s0 = cg.upper_start[c], s1 = cg.upper_start[c + 1];
      std::size_t candidates = 0;
      for (std::uint32_t s = s0; s < s1; ++s)
        candidates += start[upper[2 * std::size_t{s} + 1]] - start[upper[2 * std::size_t{s}]];
      if (out.size() < count + candidates) out.resize(2 * (count + candidates));
      if (cross.size() < ccount + candidates) cross.resize(2 * (ccount + candidates));
      std::uint32_t* __restrict dst = out.data();
      std::uint32_t* __restrict cdst = cross.data();
      for (std::uint32_t s = s0; s < s1; ++s) {
        const std::uint32_t b = std::max(start[upper[2 * std::size_t{s}]], static_cast<std::uint32_t>(i + 1));
        const std::uint32_t e = start[upper[2 * std::size_t{s} + 1]];
        const std::uint8_t code = image[s];
        if (((code & (code >> 1)) & 0x15) == 0) {
          // The run's image is known (CellGrid::upper_image): its pairs are all plain or all
          // crossing, and the separation needs no minimum image (half the instructions).
          const double ix = (code & 3) == 1 ? xi - Lx : ((code & 3) == 2 ? xi + Lx : xi);
          const double iy = (code >> 2 & 3) == 1 ? yi - Ly : ((code >> 2 & 3) == 2 ? yi + Ly : yi);
          const double iz = (code >> 4 & 3) == 1 ? zi - Lz : ((code >> 4 & 3) == 2 ? zi + Lz : zi);
          std::uint32_t* __restrict to = code == 0 ? dst : cdst;
          std::size_t k = code == 0 ? count : ccount;
          for (std::uint32_t j = b; j < e; ++j) {
            const double dx = ix - x[j], dy = iy - y[j], dz = iz - z[j];
            to[k] = j;
            k += dx * dx + dy * dy + dz * dz < rc2;
          }
          (code == 0 ? count : ccount) = k;
          continue;
        }
        for (std::uint32_t j = b; j < e; ++j) {  // an axis of 1 or 2 cells: pair by pair
          double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
          const bool crossing = (dx > hx) | (dx < -hx) | (dy > hy) | (dy < -hy) | (dz > hz) | (dz < -hz);
          dx = dx > hx ? dx - Lx : (dx < -hx ? dx + Lx : dx);
          dy = dy > hy ? dy - Ly : (dy < -hy ? dy + Ly : dy);
          dz = dz > hz ? dz - Lz : (dz < -hz ? dz + Lz : dz);
          const bool in_range = dx * dx + dy * dy + dz * dz < rc2;
          dst[count] = j;
          cdst[ccount] = j;
          count += in_range & !crossing;
          ccount += in_range & crossing;
        }
      }
      nl.offset[i + 1] = static_cast<std::uint32_t>(count);  // local counts, fixed below
      nl.cross_offset[i + 1] = static_cast<std::uint32_t>(ccount);
    }
    join_rows(nl, out, count, cross, ccount, base, cbase, r, t, nt);
  }
}

// Grain-grain half list through the cells' order (storage not sorted by cell): for each i, the
// j > i within range, from the full stencil around i's cell.
void build_half_list(const System& sys, NeighbourList& nl, double range, int threads) {
  const Grains& g = sys.grains;
  const Box::Image box = sys.box.image();
  const CellGrid& cg = nl.cells;
  const std::size_t n = g.size();
  const double rc2 = range * range;
  const double hx = box.h[0], hy = box.h[1], hz = box.h[2];
  nl.offset.assign(n + 1, 0);
  nl.cross_offset.assign(n + 1, 0);
  std::vector<std::vector<std::uint32_t>> local(threads), local_cross(threads);
  std::vector<std::size_t> base(threads + 1, 0), cbase(threads + 1, 0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const Range r = static_chunk(n, t, nt);
    auto& out = local[t];
    auto& cross = local_cross[t];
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
          const double rx = xi - g.x[j], ry = yi - g.y[j], rz = zi - g.z[j];
          const double dx = box(rx, 0), dy = box(ry, 1), dz = box(rz, 2);
          if (dx * dx + dy * dy + dz * dz >= rc2) continue;
          const bool crossing = std::abs(rx) > hx || std::abs(ry) > hy || std::abs(rz) > hz;
          (crossing ? cross : out).push_back(j);
        }
      }
      nl.offset[i + 1] = static_cast<std::uint32_t>(out.size());  // local counts, fixed below
      nl.cross_offset[i + 1] = static_cast<std::uint32_t>(cross.size());
    }
    join_rows(nl, out, out.size(), cross, cross.size(), base, cbase, r, t, nt);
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

void NeighbourList::fill_owner(Range rows) {
  for (std::size_t i = rows.begin; i < rows.end; ++i) {
    std::fill(owner.begin() + offset[i], owner.begin() + offset[i + 1], static_cast<std::uint32_t>(i));
    std::fill(owner.begin() + cross_offset[i], owner.begin() + cross_offset[i + 1],
              static_cast<std::uint32_t>(i));
  }
}

void NeighbourList::build(System& sys, int threads, Array* along) {
  Grains& g = sys.grains;
  const double range = sys.grain_law.shell + skin;
  cells.resize(sys.box, range);

  // A particle that moved more than the whole skin since the last build may have had pairs
  // unlisted for a step: count it, the run's summary reports it. The largest displacement is the
  // one the last rebuild check found for these positions; without one it is computed here.
  if (builds > 0 && !x0.empty() && x0.size() == g.size()) {
    double m2 = checked_max2_;
    if (!(m2 >= 0.0)) m2 = displacement(sys, threads).max2;
    if (m2 > skin * skin) ++dangerous;
  }
  checked_max2_ = -1.0;

  // The only place grains are wrapped: between builds the plain rows take raw separations.
  const Box& box = sys.box;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.ix[i] += box.wrap(g.x[i], 0);
    g.iy[i] += box.wrap(g.y[i], 1);
    g.iz[i] += box.wrap(g.z[i], 2);
  }
  cells.bin(g);
  if (sort_every > 0 && builds % sort_every == 0) {
    g.permute(cells.order, along);
    cells.relabel_sorted();
    ++sorts;
  }
  if (cells.sorted)
    build_half_list_sorted(sys, *this, range, threads);
  else
    build_half_list(sys, *this, range, threads);
  if (sys.intruder.present) build_intruder_list(sys, *this, sys.intruder_law.shell + skin);

  x0 = g.x;
  y0 = g.y;
  z0 = g.z;
  intruder_x0 = sys.intruder.x;
  ++builds;
}

NeighbourList::Displacement NeighbourList::displacement(const System& sys, int threads) const {
  const Grains& g = sys.grains;
  const std::size_t n = g.size();
  constexpr std::size_t pad = kThreadSlot;
  std::vector<double> part(static_cast<std::size_t>(threads) * pad, 0.0);
  std::vector<std::size_t> bad(static_cast<std::size_t>(threads) * pad, n);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const Range r = static_chunk(n, t, omp_get_num_threads());
    double m2 = 0.0;
    std::size_t first_bad = n;
    for (std::size_t i = r.begin; i < r.end; ++i) {
      // Grains are not wrapped between builds: the plain difference is the displacement.
      const double dx = g.x[i] - x0[i], dy = g.y[i] - y0[i], dz = g.z[i] - z0[i];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (!(d2 < 1e300) && first_bad == n) first_bad = i;  // NaN or inf
      m2 = d2 > m2 ? d2 : m2;
    }
    part[t * pad] = m2;
    bad[t * pad] = first_bad;
  }
  Displacement d;
  for (int t = 0; t < threads; ++t) {
    d.first_bad = std::min(d.first_bad, bad[t * pad]);
    d.max2 = std::max(d.max2, part[t * pad]);
  }
  if (d.first_bad == n) d.first_bad = Displacement::none;
  return d;
}

bool NeighbourList::needs_rebuild(const System& sys, int threads) const {
  return needs_rebuild(sys, displacement(sys, threads));
}

bool NeighbourList::needs_rebuild(const System& sys, const Displacement& d) const {
  const Grains& g = sys.grains;
  if (d.first_bad != Displacement::none) {
    const std::size_t i = d.first_bad;
    std::ostringstream msg;
    msg << "grain " << g.id[i] << " has a non-finite position (" << g.x[i] << ", " << g.y[i] << ", " << g.z[i]
        << ") or velocity (" << g.vx[i] << ", " << g.vy[i] << ", " << g.vz[i] << ")";
    throw SimulationError(msg.str());
  }
  checked_max2_ = d.max2;
  const double grain = std::sqrt(d.max2);
  // The intruder is checked before any early return, so a rebuild asked for by a grain cannot
  // hide its non-finite position.
  double intruder = 0.0;
  if (sys.intruder.present) {
    double d2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double e = sys.box.min_image(sys.intruder.x[a] - intruder_x0[a], a);
      d2 += e * e;
    }
    if (!(d2 < 1e300)) throw SimulationError("the intruder has a non-finite position");
    intruder = std::sqrt(d2);
  }
  if (2.0 * grain > skin) return true;
  return sys.intruder.present && intruder + grain > skin;
}

}  // namespace imd
