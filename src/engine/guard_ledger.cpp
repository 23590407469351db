#include "intrudermd/engine/guard_ledger.hpp"

#include <algorithm>
#include <cmath>

#include "intrudermd/base/parallel.hpp"

namespace imd {

void size_snapshot(const System& sys, KineticSnapshot& snap) {
  const std::size_t n = sys.grains.size();
  if (snap.sized_for(sys.grains)) return;
  for (Array* a : {&snap.x, &snap.y, &snap.z, &snap.fx, &snap.fy, &snap.fz}) a->assign(n, 0.0);
}

void snapshot_intruder(const System& sys, KineticSnapshot& snap) {
  if (!sys.intruder.present) return;
  for (int c = 0; c < 3; ++c) snap.intruder[c] = sys.intruder.x[c], snap.intruder[3 + c] = sys.intruder.f[c];
}

void take_snapshot(const System& sys, KineticSnapshot& snap, int threads) {
  size_snapshot(sys, snap);
  const std::size_t n = sys.grains.size();
  on_threads(threads, [&](const int t, const int nt) {
    const Range r = static_chunk(n, t, nt);
    snapshot_grains(sys, snap, r.begin, r.end);
  });
  snapshot_intruder(sys, snap);
}

namespace {

// Box::min_image's arithmetic as two selects, which the vectoriser takes (this file is compiled
// without trapping math, CMakeLists.txt): d - L above h = L/2, d + L below -h, else d (h > 0, so
// at most one of the two applies): the same value as Box::min_image.
inline double nearest_image(double d, double L, double h) {
  const double above = d > h ? d - L : d;
  return d < -h ? d + L : above;
}

// One pass over grains [begin, end): with Work, the largest |work| of a grain since the snapshot
// (the mean of the two forces dotted with the minimum-image displacement); then the snapshot
// taken anew. One kernel for both, so that the copy the ledger's next step reads is the same code.
template <bool Work>
double grains_pass(const System& sys, KineticSnapshot& snap, std::size_t begin, std::size_t end) {
  const Grains& g = sys.grains;
  const double Lx = sys.box.L[0], Ly = sys.box.L[1], Lz = sys.box.L[2];
  const double hx = 0.5 * Lx, hy = 0.5 * Ly, hz = 0.5 * Lz;  // as Box::min_image computes them
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict z = g.z.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict fz = g.fz.data();
  double* __restrict qx = snap.x.data();
  double* __restrict qy = snap.y.data();
  double* __restrict qz = snap.z.data();
  double* __restrict qfx = snap.fx.data();
  double* __restrict qfy = snap.fy.data();
  double* __restrict qfz = snap.fz.data();
  double most = 0.0;
#pragma omp simd reduction(max : most)
  for (std::size_t i = begin; i < end; ++i) {
    if constexpr (Work) {
      // The components in order x, y, z, each product rounded before its addition (this layer
      // is compiled without contraction): the bits of the ledger's definition.
      double w = 0.5 * (qfx[i] + fx[i]) * nearest_image(x[i] - qx[i], Lx, hx);
      w += 0.5 * (qfy[i] + fy[i]) * nearest_image(y[i] - qy[i], Ly, hy);
      w += 0.5 * (qfz[i] + fz[i]) * nearest_image(z[i] - qz[i], Lz, hz);
      const double a = std::abs(w);
      most = a > most ? a : most;
    }
    qx[i] = x[i], qy[i] = y[i], qz[i] = z[i];
    qfx[i] = fx[i], qfy[i] = fy[i], qfz[i] = fz[i];
  }
  return most;
}

}  // namespace

void snapshot_grains(const System& sys, KineticSnapshot& snap, std::size_t begin, std::size_t end) {
  grains_pass<false>(sys, snap, begin, end);
}

double grains_work_since(const System& sys, KineticSnapshot& snap, std::size_t begin, std::size_t end) {
  return grains_pass<true>(sys, snap, begin, end);
}

double turnover_of(const std::vector<double>& grains_most, int threads, const System& sys,
                   KineticSnapshot& snap) {
  double most = 0.0;
  for (int t = 0; t < threads; ++t) most = std::max(most, grains_most[t]);
  const Intruder& in = sys.intruder;
  if (in.present) {
    double w = 0.0;
    for (int c = 0; c < 3; ++c) {
      w += 0.5 * (snap.intruder[3 + c] + in.f[c]) * sys.box.min_image(in.x[c] - snap.intruder[c], c);
      snap.intruder[c] = in.x[c], snap.intruder[3 + c] = in.f[c];
    }
    most = std::max(most, std::abs(w));
  }
  return 2.0 * most;
}

double turnover_since(const System& sys, KineticSnapshot& snap, int threads) {
  const std::size_t n = sys.grains.size();
  std::vector<double> most(static_cast<std::size_t>(std::max(threads, 1)) * kThreadSlot, 0.0);
  int team = 1;
  on_threads(threads, [&](const int t, const int nt) {
    const Range r = static_chunk(n, t, nt);
    most[t * kThreadSlot] = grains_work_since(sys, snap, r.begin, r.end);
    if (t == 0) team = nt;
  });
  std::vector<double> parts(static_cast<std::size_t>(team));
  for (int t = 0; t < team; ++t) parts[t] = most[t * kThreadSlot];
  return turnover_of(parts, team, sys, snap);
}

void hold_order(const System& sys, KineticSnapshot& snap) { snap.held_id = sys.grains.id; }

void follow_order(const System& sys, KineticSnapshot& snap) {
  const Grains& g = sys.grains;
  const std::size_t n = g.size();
  if (snap.held_id == g.id) return;
  // where[id] = the grain's index in the held order; entry i moves from where[g.id[i]].
  std::uint32_t slots = 0;
  for (std::size_t k = 0; k < n; ++k) slots = std::max(slots, snap.held_id[k] + 1);
  snap.where.assign(slots, 0);
  for (std::size_t k = 0; k < n; ++k) snap.where[snap.held_id[k]] = static_cast<std::uint32_t>(k);
  snap.scratch.resize(n);
  for (Array* a : {&snap.x, &snap.y, &snap.z, &snap.fx, &snap.fy, &snap.fz}) {
    for (std::size_t i = 0; i < n; ++i) snap.scratch[i] = (*a)[snap.where[g.id[i]]];
    a->swap(snap.scratch);
  }
}

}  // namespace imd
