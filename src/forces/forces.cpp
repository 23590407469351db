#include "intrudermd/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "intrudermd/parallel.hpp"

namespace imd {

void ForceBuffers::resize(int nthreads, std::size_t n) {
  threads = nthreads;
  stride = padded(n);
  const std::size_t want = static_cast<std::size_t>(std::max(0, nthreads - 1)) * components * stride;
  if (f.size() != want) f.assign(want, 0.0);
  if (ffx.size() != n) {
    ffx.assign(n, 0.0);
    ffy.assign(n, 0.0);
    ffz.assign(n, 0.0);
  }
  tally.resize(nthreads);
}

namespace {

inline void note_overlap(Overlap& o, std::uint32_t i, std::uint32_t j, double r2, double core) {
  const double r = std::sqrt(r2);
  if (!o.found || r < o.r) o = Overlap{true, i, j, r, core};
}

// Pairs of one thread's rows of the half list, written into that thread's arrays.
template <bool Friction, bool Guard>
void grain_rows(const System& sys, const NeighbourList& nl, Range rows, double* __restrict fx,
                double* __restrict fy, double* __restrict fz, double* __restrict tx,
                double* __restrict ty, double* __restrict tz, double* __restrict ffx,
                double* __restrict ffy, double* __restrict ffz, ForceTally& tally) {
  const Grains& g = sys.grains;
  const Box::Image box = sys.box.image();
  const ContactLaw law = sys.grain_law;
  const double shell2 = law.shell2(), core2 = law.core2();
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict z = g.z.data();
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double* __restrict vz = g.vz.data();
  const double* __restrict wx = g.wx.data();
  const double* __restrict wy = g.wy.data();
  const double* __restrict wz = g.wz.data();
  const std::uint32_t* __restrict list = nl.list.data();
  double dissipation = 0.0;
  double closing = 0.0, stiffness = 0.0;
  std::uint64_t contacts = 0;
  for (std::size_t i = rows.begin; i < rows.end; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i];
    double vxi = 0, vyi = 0, vzi = 0, wxi = 0, wyi = 0, wzi = 0;
    if constexpr (Friction || Guard) vxi = vx[i], vyi = vy[i], vzi = vz[i];
    if constexpr (Friction) wxi = wx[i], wyi = wy[i], wzi = wz[i];
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0, ffxi = 0, ffyi = 0, ffzi = 0;
    for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const std::uint32_t j = list[k];
      const double dx = box(xi - x[j], 0);
      const double dy = box(yi - y[j], 1);
      const double dz = box(zi - z[j], 2);
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= shell2) continue;
      if (r2 <= core2) [[unlikely]] {
        note_overlap(tally.overlap, static_cast<std::uint32_t>(i), j, r2, law.core);
        continue;
      }
      ++contacts;
      if constexpr (Guard) {
        const ContactRates q = contact_rates(law, dx, dy, dz, std::sqrt(r2), vxi - vx[j],
                                             vyi - vy[j], vzi - vz[j]);
        closing = q.closing > closing ? q.closing : closing;
        stiffness = q.stiffness > stiffness ? q.stiffness : stiffness;
      }
      PairContribution p;
      if constexpr (Friction)
        p = pair_contribution<true>(law, dx, dy, dz, r2, vxi - vx[j], vyi - vy[j], vzi - vz[j],
                                    wxi + wx[j], wyi + wy[j], wzi + wz[j]);
      else
        p = pair_contribution<false>(law, dx, dy, dz, r2, 0, 0, 0, 0, 0, 0);
      fxi += p.fx;
      fyi += p.fy;
      fzi += p.fz;
      fx[j] -= p.fx;
      fy[j] -= p.fy;
      fz[j] -= p.fz;
      if constexpr (Friction) {
        txi += p.tx;
        tyi += p.ty;
        tzi += p.tz;
        tx[j] += p.tx;
        ty[j] += p.ty;
        tz[j] += p.tz;
        ffxi += p.ffx;
        ffyi += p.ffy;
        ffzi += p.ffz;
        ffx[j] -= p.ffx;
        ffy[j] -= p.ffy;
        ffz[j] -= p.ffz;
        dissipation -= p.power;
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
    fz[i] += fzi;
    if constexpr (Friction) {
      tx[i] += txi;
      ty[i] += tyi;
      tz[i] += tzi;
      ffx[i] += ffxi;
      ffy[i] += ffyi;
      ffz[i] += ffzi;
    }
  }
  tally.dissipation += dissipation;
  tally.contacts += contacts;
  if constexpr (Guard) {
    const double m_red = 0.5 * g.mass;
    tally.closing = std::max(tally.closing, closing);
    tally.omega2 = std::max(tally.omega2, stiffness / m_red);
  }
}

// The intruder's pairs, after the grain forces are reduced (one particle: serial is cheapest).
template <bool Friction, bool Guard>
void intruder_pairs(System& sys, const NeighbourList& nl, ForceBuffers& buf, ForceTally& tally) {
  Grains& g = sys.grains;
  Intruder& in = sys.intruder;
  const Box& box = sys.box;
  const ContactLaw law = sys.intruder_law;
  const double shell2 = law.shell2(), core2 = law.core2();
  Vec3 f{}, t{}, ff{};
  for (const std::uint32_t j : nl.intruder) {
    const double dx = box.min_image(in.x[0] - g.x[j], 0);
    const double dy = box.min_image(in.x[1] - g.y[j], 1);
    const double dz = box.min_image(in.x[2] - g.z[j], 2);
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 >= shell2) continue;
    if (r2 <= core2) {
      note_overlap(tally.overlap, j, std::numeric_limits<std::uint32_t>::max(), r2, law.core);
      continue;
    }
    ++tally.contacts;
    if constexpr (Guard) {
      const ContactRates q = contact_rates(law, dx, dy, dz, std::sqrt(r2), in.v[0] - g.vx[j],
                                           in.v[1] - g.vy[j], in.v[2] - g.vz[j]);
      const double m_red = in.mass * g.mass / (in.mass + g.mass);
      tally.closing = std::max(tally.closing, q.closing);
      tally.omega2 = std::max(tally.omega2, q.stiffness / m_red);
    }
    const PairContribution p = pair_contribution<Friction>(
        law, dx, dy, dz, r2, in.v[0] - g.vx[j], in.v[1] - g.vy[j], in.v[2] - g.vz[j],
        in.w[0] + g.wx[j], in.w[1] + g.wy[j], in.w[2] + g.wz[j]);
    f[0] += p.fx;
    f[1] += p.fy;
    f[2] += p.fz;
    g.fx[j] -= p.fx;
    g.fy[j] -= p.fy;
    g.fz[j] -= p.fz;
    if constexpr (Friction) {
      t[0] += p.tx;
      t[1] += p.ty;
      t[2] += p.tz;
      g.tx[j] += p.tx;
      g.ty[j] += p.ty;
      g.tz[j] += p.tz;
      ff[0] += p.ffx;
      ff[1] += p.ffy;
      ff[2] += p.ffz;
      buf.ffx[j] -= p.ffx;
      buf.ffy[j] -= p.ffy;
      buf.ffz[j] -= p.ffz;
      tally.dissipation -= p.power;
    }
  }
  in.f = {f[0] + sys.external_force, f[1], f[2]};
  in.t = t;
  if constexpr (Friction) buf.intruder_ff = ff;
}

}  // namespace

template <bool Friction, bool Guard>
ForceTally compute_forces(System& sys, const NeighbourList& nl, ForceBuffers& buf, int threads) {
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  buf.resize(threads, n);
  constexpr int ncomp = Friction ? ForceBuffers::components : 3;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    double* a[ForceBuffers::components];
    double* own[ForceBuffers::components] = {g.fx.data(),  g.fy.data(),  g.fz.data(),
                                              g.tx.data(),  g.ty.data(),  g.tz.data(),
                                              buf.ffx.data(), buf.ffy.data(), buf.ffz.data()};
    if (t == 0) {
      std::copy(own, own + ForceBuffers::components, a);
    } else {
      for (int c = 0; c < ForceBuffers::components; ++c) a[c] = buf.slice(t, c);
    }
    // Thread t's pairs touch [its first row, reach[t]) only (j > i), so each thread clears just
    // that range: thread 0 of the particle arrays, the others of their slices. What thread 0
    // never touched is not cleared but overwritten by the reduction.
    const Range mine = static_chunk(n, t, nt);
    const bool known = nl.reach.size() == static_cast<std::size_t>(nt);
    auto touched = [&](int u) -> Range {
      const Range c = static_chunk(n, u, nt);
      return {c.begin, known ? std::min<std::size_t>(n, nl.reach[u]) : n};
    };
    const Range own_range = touched(t);
    const std::size_t clear_from = t == 0 ? 0 : own_range.begin;
    for (int c = 0; c < ncomp; ++c)
      std::memset(a[c] + clear_from, 0, (own_range.end - clear_from) * sizeof(double));
    ForceTally& tally = buf.tally[t];
    tally = ForceTally{};
    grain_rows<Friction, Guard>(sys, nl, mine, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], tally);
#pragma omp barrier
    // Parallel reduction: each thread sums its own chunk of particles across the slices that
    // reach into it, always in thread order. Equal to summing whole cleared slices: the skipped
    // terms are zeros.
    if (nt > 1) {
      const std::size_t own0 = touched(0).end;  // thread 0 wrote the particle arrays below this
      for (int c = 0; c < ncomp; ++c) {
        double* dst = own[c];
        for (std::size_t i = std::max(mine.begin, own0); i < mine.end; ++i) dst[i] = 0.0;
        for (int u = 1; u < nt; ++u) {
          const Range w = touched(u);
          const double* src = buf.slice(u, c);
          const std::size_t b = std::max(mine.begin, w.begin), e = std::min(mine.end, w.end);
          for (std::size_t i = b; i < e; ++i) dst[i] += src[i];
        }
      }
    } else if (own_range.end < n) {
      for (int c = 0; c < ncomp; ++c) std::memset(a[c] + own_range.end, 0, (n - own_range.end) * sizeof(double));
    }
  }
  ForceTally total;
  for (int t = 0; t < threads; ++t) {
    const ForceTally& u = buf.tally[t];
    total.dissipation += u.dissipation;
    total.contacts += u.contacts;
    total.closing = std::max(total.closing, u.closing);
    total.omega2 = std::max(total.omega2, u.omega2);
    if (u.overlap.found && (!total.overlap.found || u.overlap.r < total.overlap.r))
      total.overlap = u.overlap;
  }
  if (sys.intruder.present) intruder_pairs<Friction, Guard>(sys, nl, buf, total);
  return total;
}

template ForceTally compute_forces<true, false>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces<false, false>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces<true, true>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces<false, true>(System&, const NeighbourList&, ForceBuffers&, int);

ForceTally compute_forces(System& sys, const NeighbourList& nl, ForceBuffers& buf, int threads,
                          bool guard) {
  const bool friction = sys.grain_law.mu > 0.0 || (sys.intruder.present && sys.intruder_law.mu > 0.0);
  if (guard)
    return friction ? compute_forces<true, true>(sys, nl, buf, threads)
                    : compute_forces<false, true>(sys, nl, buf, threads);
  return friction ? compute_forces<true, false>(sys, nl, buf, threads)
                  : compute_forces<false, false>(sys, nl, buf, threads);
}

double potential_energy(const System& sys, const NeighbourList& nl, int threads) {
  const Grains& g = sys.grains;
  const Box& box = sys.box;
  const ContactLaw& law = sys.grain_law;
  double e = parallel_sum(g.size(), threads, [&](std::size_t i) {
    double s = 0.0;
    for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const std::uint32_t j = nl.list[k];
      const double dx = box.min_image(g.x[i] - g.x[j], 0);
      const double dy = box.min_image(g.y[i] - g.y[j], 1);
      const double dz = box.min_image(g.z[i] - g.z[j], 2);
      s += law.potential(std::sqrt(dx * dx + dy * dy + dz * dz));
    }
    return s;
  });
  if (sys.intruder.present) {
    for (const std::uint32_t j : nl.intruder) {
      const double dx = box.min_image(sys.intruder.x[0] - g.x[j], 0);
      const double dy = box.min_image(sys.intruder.x[1] - g.y[j], 1);
      const double dz = box.min_image(sys.intruder.x[2] - g.z[j], 2);
      e += sys.intruder_law.potential(std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  return e;
}

}  // namespace imd
