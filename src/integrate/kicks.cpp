#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "intrudermd/integrate/integrator.hpp"
#include "intrudermd/base/parallel.hpp"

namespace imd {

namespace {

constexpr std::size_t kLanes = 8;
constexpr std::size_t kBlock = 512;  // grains per block of the kicks' power buffers (a multiple of kLanes)

// acc[k mod kLanes] += p[k] for k < len, in k order: a sum whose association does not depend
// on how a loop was vectorised. Blocks of a multiple of kLanes keep the lanes running on.
inline void add_in_lanes(const double* __restrict p, std::size_t len, double (&acc)[kLanes]) {
  std::size_t k = 0;
  for (; k + kLanes <= len; k += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) acc[l] += p[k + l];
  for (std::size_t l = 0; k < len; ++k, ++l) acc[l] += p[k];
}

// One thread's part of grain_kicks: grains `r`; out[0], out[1], out[2] = its closing and opening
// powers and its largest speed squared. A function of its own, with its own restrict pointers to
// the arrays (on_threads says why). The spins are kicked with Friction, friction's power summed
// with Friction and Books (kernel_dispatch.hpp). lp is the guard's ledger (guard_ledger.hpp):
// with Look the first kick is a closing one, and out[3] = the largest |h_close/2 (lp[i] + f . u)|
// over the grains, u the velocity it starts from (the drift's); with Store the last kick is an
// opening one, and lp[i] = f . u with u the velocity it leaves (the next drift's).
template <bool Friction, bool Books, bool Join, bool Look, bool Store>
void kick_chunk(Grains& g, const ForceBuffers* buf, double h_close, double h_open, Range r,
                double* __restrict lp, double* out) {
  const double ac = 0.5 * h_close / g.mass, ao = 0.5 * h_open / g.mass;
  const double bc = 0.5 * h_close / g.inertia, bo = 0.5 * h_open / g.inertia;
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict vz = g.vz.data();
  double* __restrict wx = g.wx.data();
  double* __restrict wy = g.wy.data();
  double* __restrict wz = g.wz.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict fz = g.fz.data();
  const double* __restrict tx = g.tx.data();
  const double* __restrict ty = g.ty.data();
  const double* __restrict tz = g.tz.data();
  constexpr bool booked = Friction && Books;
  const double* __restrict ffx = booked ? buf->ffx.data() : nullptr;
  const double* __restrict ffy = booked ? buf->ffy.data() : nullptr;
  const double* __restrict ffz = booked ? buf->ffz.data() : nullptr;
  // The powers go to a block buffer, grain by grain, and are summed from it in kLanes running
  // sums (grain i of the chunk into lane i mod kLanes), then the lanes in order: an order of
  // our own. The vectoriser's own reduction split the joined and the separate kick's loops
  // differently, and D differed in its last bits between them.
  alignas(64) double pc_of[kBlock], po_of[kBlock];
  double pc[kLanes] = {}, po[kLanes] = {};
  double m = 0.0, most = 0.0;
  const std::size_t block = booked ? kBlock : r.end - r.begin + 1;  // unbooked: one loop
  for (std::size_t b0 = r.begin; b0 < r.end; b0 += block) {
    const std::size_t b1 = std::min(b0 + block, r.end);
#pragma omp simd reduction(max : m, most)
    for (std::size_t i = b0; i < b1; ++i) {
      // Each kick is the same statements (a change, then its addition), so that a joined pair
      // rounds as two separate kicks do (this file is compiled without FMA contraction, so
      // every product is rounded before its addition, booked or not).
      double ux = vx[i], uy = vy[i], uz = vz[i];
      if constexpr (Look) {
        const double a = std::abs(lp[i] + (fx[i] * ux + fy[i] * uy + fz[i] * uz));
        most = a > most ? a : most;
      }
      const double dvx = ac * fx[i], dvy = ac * fy[i], dvz = ac * fz[i];
      double sx = 0.0, sy = 0.0, sz = 0.0;
      if constexpr (Friction) {
        sx = wx[i], sy = wy[i], sz = wz[i];
        const double dwx = bc * tx[i], dwy = bc * ty[i], dwz = bc * tz[i];
        // Mid-point velocities of the kick: old + half the change.
        if constexpr (booked)
          pc_of[i - b0] = ffx[i] * (ux + 0.5 * dvx) + ffy[i] * (uy + 0.5 * dvy) + ffz[i] * (uz + 0.5 * dvz) +
                          tx[i] * (sx + 0.5 * dwx) + ty[i] * (sy + 0.5 * dwy) + tz[i] * (sz + 0.5 * dwz);
        sx += dwx, sy += dwy, sz += dwz;
      }
      ux += dvx, uy += dvy, uz += dvz;
      const double v2 = ux * ux + uy * uy + uz * uz;
      m = v2 > m ? v2 : m;
      if constexpr (Join) {
        const double ex = ao * fx[i], ey = ao * fy[i], ez = ao * fz[i];
        if constexpr (Friction) {
          const double dwx = bo * tx[i], dwy = bo * ty[i], dwz = bo * tz[i];
          if constexpr (booked)
            po_of[i - b0] = ffx[i] * (ux + 0.5 * ex) + ffy[i] * (uy + 0.5 * ey) + ffz[i] * (uz + 0.5 * ez) +
                            tx[i] * (sx + 0.5 * dwx) + ty[i] * (sy + 0.5 * dwy) + tz[i] * (sz + 0.5 * dwz);
          sx += dwx, sy += dwy, sz += dwz;
        }
        ux += ex, uy += ey, uz += ez;
      }
      vx[i] = ux, vy[i] = uy, vz[i] = uz;
      if constexpr (Friction) wx[i] = sx, wy[i] = sy, wz[i] = sz;
      if constexpr (Store) lp[i] = fx[i] * ux + fy[i] * uy + fz[i] * uz;
    }
    if constexpr (booked) {
      add_in_lanes(pc_of, b1 - b0, pc);
      if constexpr (Join) add_in_lanes(po_of, b1 - b0, po);
    }
  }
  double pc_sum = 0.0, po_sum = 0.0;
  for (std::size_t l = 0; l < kLanes; ++l) pc_sum += pc[l], po_sum += po[l];
  out[0] = pc_sum, out[1] = po_sum, out[2] = m;
  // Rounding is monotone, so the largest scaled value is the scaled largest: the bits of
  // h_close/2 (f0 . u + f . u) taken grain by grain.
  out[3] = Look ? 0.5 * h_close * most : 0.0;
}

// kick_chunk with the ledger's part chosen at run time (nothing without a ledger array).
template <bool Friction, bool Books, bool Join>
void kick_chunk(Grains& g, const ForceBuffers* buf, double h_close, double h_open, Range r, LedgerPart part,
                double* ledger, double* out) {
  if (ledger == nullptr) part = LedgerPart::None;
  switch (part) {
    case LedgerPart::None:
      return kick_chunk<Friction, Books, Join, false, false>(g, buf, h_close, h_open, r, ledger, out);
    case LedgerPart::Open:
      return kick_chunk<Friction, Books, Join, false, true>(g, buf, h_close, h_open, r, ledger, out);
    case LedgerPart::Close:
      return kick_chunk<Friction, Books, Join, true, false>(g, buf, h_close, h_open, r, ledger, out);
    case LedgerPart::CloseOpen:
      return kick_chunk<Friction, Books, Join, true, true>(g, buf, h_close, h_open, r, ledger, out);
  }
}

// The grains' half kicks, one pass: the closing kick v += F h_close/2m (with Friction the spins
// too, with Friction and Books also friction's power F_f . (u + F h/4m) + tau . (w + tau h/4I)
// summed), the largest speed squared after it, and with Join the opening kick of the next step on
// the same values. The
// sums are per thread over a static chunk and combined in thread order (an OpenMP reduction may
// combine in any order, and the books must be bit-identical on a rerun). Booking changes no
// velocity: the kick's additions are the same statements with or without it.
template <bool Friction, bool Books, bool Join>
JoinedKick grain_kicks(Grains& g, const ForceBuffers* buf, double h_close, double h_open, int threads,
                       LedgerPart ledger_part, double* ledger) {
  const std::size_t n = g.size();
  constexpr std::size_t pad = kThreadSlot;
  std::vector<double> part(static_cast<std::size_t>(threads) * pad, 0.0);
  on_threads(threads, [&](const int t, const int nt) {
    kick_chunk<Friction, Books, Join>(g, buf, h_close, h_open, static_chunk(n, t, nt), ledger_part, ledger,
                                      &part[t * pad]);
  });
  JoinedKick k;
  for (int t = 0; t < threads; ++t) {
    k.power_close += part[t * pad];
    k.power_open += part[t * pad + 1];
    k.vmax2 = part[t * pad + 2] > k.vmax2 ? part[t * pad + 2] : k.vmax2;
    k.work_most = part[t * pad + 3] > k.work_most ? part[t * pad + 3] : k.work_most;
  }
  return k;
}

// One thread's share of unkick_grains and kick_and_take_back_grains: grains `r`, with their own
// restrict pointers (on_threads says why). TakeBack: (u + e) - e; otherwise u - e.
template <bool TakeBack>
void take_back_chunk(Grains& g, bool spins, double h, Range r) {
  const double a = 0.5 * h / g.mass, b = 0.5 * h / g.inertia;
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict vz = g.vz.data();
  double* __restrict wx = g.wx.data();
  double* __restrict wy = g.wy.data();
  double* __restrict wz = g.wz.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict fz = g.fz.data();
  const double* __restrict tx = g.tx.data();
  const double* __restrict ty = g.ty.data();
  const double* __restrict tz = g.tz.data();
#pragma omp simd
  for (std::size_t i = r.begin; i < r.end; ++i) {
    const double ex = a * fx[i], ey = a * fy[i], ez = a * fz[i];
    if constexpr (TakeBack) {
      vx[i] = (vx[i] + ex) - ex, vy[i] = (vy[i] + ey) - ey, vz[i] = (vz[i] + ez) - ez;
    } else {
      vx[i] -= ex, vy[i] -= ey, vz[i] -= ez;
    }
  }
  if (!spins) return;
#pragma omp simd
  for (std::size_t i = r.begin; i < r.end; ++i) {
    const double sx = b * tx[i], sy = b * ty[i], sz = b * tz[i];
    if constexpr (TakeBack) {
      wx[i] = (wx[i] + sx) - sx, wy[i] = (wy[i] + sy) - sy, wz[i] = (wz[i] + sz) - sz;
    } else {
      wx[i] -= sx, wy[i] -= sy, wz[i] -= sz;
    }
  }
}

}  // namespace

JoinedKick joined_kicks_chunk(Grains& g, const ForceBuffers& buf, Kernel k, double h_close, double h_open,
                              Range r, LedgerPart part, double* ledger) {
  return with_kernel(k, [&]<bool Friction, bool Books, bool Guarded>(KernelFlags<Friction, Books, Guarded>) {
    double out[4];
    kick_chunk<Friction, Books, true>(g, &buf, h_close, h_open, r, part, ledger, out);
    return JoinedKick{out[2], out[0], out[1], out[3]};
  });
}

JoinedKick half_kick_chunk(Grains& g, const ForceBuffers& buf, Kernel k, double h, Range r, LedgerPart part,
                           double* ledger) {
  return with_kernel(k, [&]<bool Friction, bool Books, bool Guarded>(KernelFlags<Friction, Books, Guarded>) {
    double out[4];
    kick_chunk<Friction, Books, false>(g, &buf, h, 0.0, r, part, ledger, out);
    return JoinedKick{out[2], out[0], 0.0, out[3]};
  });
}

JoinedKick combined_kicks(const std::vector<PassPart>& parts, int threads) {
  JoinedKick k;
  for (int t = 0; t < threads; ++t) {
    k.power_close += parts[t].kick.power_close;
    k.power_open += parts[t].kick.power_open;
    k.vmax2 = parts[t].kick.vmax2 > k.vmax2 ? parts[t].kick.vmax2 : k.vmax2;
    k.work_most = parts[t].kick.work_most > k.work_most ? parts[t].kick.work_most : k.work_most;
  }
  return k;
}

void unkick_chunk(Grains& g, Kernel k, double h, Range r) { take_back_chunk<false>(g, k.friction, h, r); }

Vec3 intruder_velocity_after_half_kick(const Intruder& in, double dt) {
  Vec3 v = in.v;
  for (int c = 0; c < 3; ++c) v[c] += 0.5 * dt / in.mass * in.f[c];  // intruder_half_kick's dv
  return v;
}

BookedKick half_kick(System& sys, const ForceBuffers& buf, Kernel k, double dt, int threads, LedgerPart part,
                     double* ledger) {
  return with_kernel(k, [&]<bool Friction, bool Books, bool Guarded>(KernelFlags<Friction, Books, Guarded>) {
    const JoinedKick grains =
        grain_kicks<Friction, Books, false>(sys.grains, &buf, dt, 0.0, threads, part, ledger);
    double power = grains.power_close;
    intruder_half_kick(sys, buf, k, dt, power);
    return BookedKick{grains.vmax2, 0.5 * dt * power, grains.work_most};
  });
}

JoinedKick joined_kicks(System& sys, const ForceBuffers& buf, Kernel k, double h_close, double h_open,
                        int threads) {
  return with_kernel(k, [&]<bool Friction, bool Books, bool Guarded>(KernelFlags<Friction, Books, Guarded>) {
    return grain_kicks<Friction, Books, true>(sys.grains, &buf, h_close, h_open, threads, LedgerPart::None,
                                              nullptr);
  });
}

void intruder_half_kick(System& sys, const ForceBuffers& buf, Kernel k, double dt, double& power) {
  Intruder& in = sys.intruder;
  if (!in.present) return;
  const bool booked = k.friction && k.books;
  for (int c = 0; c < 3; ++c) {
    const double dv = 0.5 * dt / in.mass * in.f[c];
    if (k.friction) {
      const double dw = 0.5 * dt / in.inertia * in.t[c];
      if (booked) power += buf.intruder_ff[c] * (in.v[c] + 0.5 * dv) + in.t[c] * (in.w[c] + 0.5 * dw);
      in.w[c] += dw;
    }
    in.v[c] += dv;
  }
}

void kick_and_take_back_grains(System& sys, Kernel k, double h, int threads) {
  // The same products as kick_chunk's opening kick and unkick_grains (a = 0.5 h/m, e = a f), so
  // each grain ends with the bits of a joined kick taken back: (u + e) - e.
  Grains& g = sys.grains;
  on_threads(threads, [&](const int t, const int nt) {
    take_back_chunk<true>(g, k.friction, h, static_chunk(g.size(), t, nt));
  });
}

void unkick_grains(System& sys, Kernel k, double h, int threads) {
  Grains& g = sys.grains;
  on_threads(threads, [&](const int t, const int nt) {
    take_back_chunk<false>(g, k.friction, h, static_chunk(g.size(), t, nt));
  });
}

}  // namespace imd
