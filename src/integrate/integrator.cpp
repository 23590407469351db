#include "intrudermd/integrate/integrator.hpp"

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "intrudermd/base/parallel.hpp"

namespace imd {

namespace {

// One thread's part of drift_grains: grains `r`; out[0] = the largest squared displacement,
// out[1] = the largest squared step, bad = the first grain whose displacement is not finite. A
// function of its own, with its own restrict pointers to the arrays (on_threads says why).
template <bool Measure>
void drift_chunk(Grains& g, double dt, const NeighbourList* nl, Range r, double* out, std::size_t& bad) {
  const double* __restrict x0 = Measure ? nl->x0.data() : nullptr;
  const double* __restrict y0 = Measure ? nl->y0.data() : nullptr;
  const double* __restrict z0 = Measure ? nl->z0.data() : nullptr;
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  double* __restrict z = g.z.data();
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double* __restrict vz = g.vz.data();
  double m2 = 0.0, s2 = 0.0;
  std::size_t first_bad = NeighbourList::Displacement::none;
#pragma omp simd reduction(max : m2, s2) reduction(min : first_bad)
  for (std::size_t i = r.begin; i < r.end; ++i) {
    const double sx = dt * vx[i], sy = dt * vy[i], sz = dt * vz[i];
    const double xi = x[i] + sx;
    const double yi = y[i] + sy;
    const double zi = z[i] + sz;
    x[i] = xi;
    y[i] = yi;
    z[i] = zi;
    if constexpr (Measure) {
      const double dx = xi - x0[i], dy = yi - y0[i], dz = zi - z0[i];
      const double d2 = dx * dx + dy * dy + dz * dz;
      const std::size_t b = d2 < 1e300 ? NeighbourList::Displacement::none : i;  // NaN or inf
      first_bad = b < first_bad ? b : first_bad;
      m2 = d2 > m2 ? d2 : m2;
      const double step2 = sx * sx + sy * sy + sz * sz;
      s2 = step2 > s2 ? step2 : s2;
    }
  }
  out[0] = m2;
  out[1] = s2;
  bad = first_bad;
}

// x += v dt over the grains; with Measure also each grain's displacement from (x0, y0, z0): the
// largest squared, and the first grain whose displacement is not finite; and the largest squared
// step v dt (PrunedList's budget).
template <bool Measure>
NeighbourList::Displacement drift_grains(Grains& g, double dt, int threads, const NeighbourList* nl) {
  const std::size_t n = g.size();
  // Per thread, then combined in thread order. Not `omp parallel for simd` with the reductions:
  // clang 14 lost grains from the max there (the largest displacement came out short, so a
  // rebuild due was missed; found by the tsan build, test Drift.MeasuresTheLargestDisplacement).
  constexpr std::size_t pad = kThreadSlot;
  std::vector<double> part(static_cast<std::size_t>(threads) * pad, 0.0);
  std::vector<std::size_t> bad(static_cast<std::size_t>(threads) * pad, NeighbourList::Displacement::none);
  on_threads(threads, [&](const int t, const int nt) {
    drift_chunk<Measure>(g, dt, nl, static_chunk(n, t, nt), &part[t * pad], bad[t * pad]);
  });
  NeighbourList::Displacement d;
  for (int t = 0; t < threads; ++t) {
    d.max2 = part[t * pad] > d.max2 ? part[t * pad] : d.max2;
    d.step2 = part[t * pad + 1] > d.step2 ? part[t * pad + 1] : d.step2;
    d.first_bad = bad[t * pad] < d.first_bad ? bad[t * pad] : d.first_bad;
  }
  return d;
}

}  // namespace

double drift_intruder(System& sys, double dt) {
  Intruder& in = sys.intruder;
  if (!in.present) return 0.0;
  const double dx = dt * in.v[0];
  for (int c = 0; c < 3; ++c) {
    in.x[c] += dt * in.v[c];
    in.image[c] += sys.box.wrap(in.x[c], c);
  }
  return dx;
}

NeighbourList::Displacement drift_chunk(Grains& g, double dt, const NeighbourList& nl, Range r) {
  double out[2] = {0.0, 0.0};
  NeighbourList::Displacement d;
  drift_chunk<true>(g, dt, &nl, r, out, d.first_bad);
  d.max2 = out[0];
  d.step2 = out[1];
  return d;
}

NeighbourList::Displacement combined_moves(const std::vector<PassPart>& parts, int threads) {
  NeighbourList::Displacement d;
  for (int t = 0; t < threads; ++t) {
    d.max2 = parts[t].moved.max2 > d.max2 ? parts[t].moved.max2 : d.max2;
    d.step2 = parts[t].moved.step2 > d.step2 ? parts[t].moved.step2 : d.step2;
    d.first_bad = parts[t].moved.first_bad < d.first_bad ? parts[t].moved.first_bad : d.first_bad;
  }
  return d;
}

double drift(System& sys, double dt, int threads) {
  drift_grains<false>(sys.grains, dt, threads, nullptr);
  return drift_intruder(sys, dt);
}

double drift(System& sys, double dt, int threads, const NeighbourList& nl,
             NeighbourList::Displacement& moved) {
  if (nl.x0.size() != sys.grains.size()) {  // no build yet for these grains: ask for one
    const double inf = std::numeric_limits<double>::infinity();
    moved = {inf, NeighbourList::Displacement::none, inf};
    return drift(sys, dt, threads);
  }
  moved = drift_grains<true>(sys.grains, dt, threads, &nl);
  return drift_intruder(sys, dt);
}

}  // namespace imd
