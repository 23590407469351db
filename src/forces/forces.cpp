#include "intrudermd/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "intrudermd/full_list.hpp"
#include "intrudermd/parallel.hpp"
#include "intruder_pairs.hpp"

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


// The grain-grain loop runs over a thread's listed pairs flat (NeighbourList::owner gives each
// pair's row), in blocks, in three passes, because only a fraction of the listed pairs are in
// contact (4% / 10% / 32% at phi = 0.10 / 0.30 / 0.465 with skin 0.3), and rows are short (1-6
// pairs): a loop per row mispredicts its exit about once a row, and a contact test inside the
// force arithmetic is a branch the predictor cannot learn, which also keeps the arithmetic scalar.
//   1. separations: each listed pair's separation and both grains' indices are written at the
//      block's next free contact slot, which only a contact advances (compaction without a
//      branch), so the contacts end up packed in list order;
//   2. contact arithmetic: one loop over the packed contacts, no data-dependent branch, vectorised
//      (gathers for both grains' velocities and spins only: separations and indices are
//      contiguous);
//   3. accumulate: +F on i, -F on j, contact by contact in list order.
// The additions happen in list order whatever the block size, so results depend on the thread
// count (each thread sums into its own slice) but not on anything else.
struct ContactBlock {
  static constexpr std::size_t capacity = 512;  // listed pairs per block: 56 kB, L1/L2-resident
  alignas(64) double dx[capacity], dy[capacity], dz[capacity], r2[capacity];
  alignas(64) std::uint32_t i[capacity], j[capacity];  // the contacts' grains
  alignas(64) double out[ForceBuffers::components][capacity];  // per contact: F, tau, F_f on i
};

struct Sinks {
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict fz;
  double* __restrict tx;
  double* __restrict ty;
  double* __restrict tz;
  double* __restrict ffx;
  double* __restrict ffy;
  double* __restrict ffz;
};

// Pass 2: the contact law over the picked contacts. The reductions are in an order of the
// compiler's (vector lanes): the dissipation is a diagnostic (the energy books use the
// per-particle frictional forces), and max is exact in any order. The frictional forces are
// stored whether or not the books want them (block-local, in L1): one instantiation for both, so
// that the compiler's contraction of products into FMAs, which depends on every use of a
// product, cannot make the forces depend on the books.
template <bool Friction, bool Guard>
std::size_t contact_arithmetic(const Grains& g, const ContactLaw& law, ContactBlock& b,
                               std::size_t n, double& dissipation, double& closing,
                               double& stiffness) {
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double* __restrict vz = g.vz.data();
  const double* __restrict wx = g.wx.data();
  const double* __restrict wy = g.wy.data();
  const double* __restrict wz = g.wz.data();
  const std::uint32_t* __restrict is = b.i;
  const std::uint32_t* __restrict js = b.j;
  const double* __restrict dxs = b.dx;
  const double* __restrict dys = b.dy;
  const double* __restrict dzs = b.dz;
  const double* __restrict r2s = b.r2;
  double* __restrict o0 = b.out[0];
  double* __restrict o1 = b.out[1];
  double* __restrict o2 = b.out[2];
  double* __restrict o3 = b.out[3];
  double* __restrict o4 = b.out[4];
  double* __restrict o5 = b.out[5];
  double* __restrict o6 = b.out[6];
  double* __restrict o7 = b.out[7];
  double* __restrict o8 = b.out[8];
  double lost = 0.0, cl = closing, st = stiffness;
#pragma omp simd reduction(+ : lost) reduction(max : cl, st)
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t i = is[c], j = js[c];
    const double dx = dxs[c], dy = dys[c], dz = dzs[c];
    double dvx = 0, dvy = 0, dvz = 0, Wx = 0, Wy = 0, Wz = 0;
    if constexpr (Friction || Guard) dvx = vx[i] - vx[j], dvy = vy[i] - vy[j], dvz = vz[i] - vz[j];
    if constexpr (Friction) Wx = wx[i] + wx[j], Wy = wy[i] + wy[j], Wz = wz[i] + wz[j];
    const PairContribution p =
        pair_contribution<Friction, Guard>(law, dx, dy, dz, r2s[c], dvx, dvy, dvz, Wx, Wy, Wz);
    o0[c] = p.fx;
    o1[c] = p.fy;
    o2[c] = p.fz;
    if constexpr (Friction) {
      o3[c] = p.tx;
      o4[c] = p.ty;
      o5[c] = p.tz;
      o6[c] = p.ffx;
      o7[c] = p.ffy;
      o8[c] = p.ffz;
      lost -= p.power;
    }
    if constexpr (Guard) {
      cl = p.closing > cl ? p.closing : cl;
      st = p.stiffness > st ? p.stiffness : st;
    }
  }
  dissipation += lost;
  closing = cl;
  stiffness = st;
  return n;
}

// Pass 3: +F (and tau, with Books F_f) on i, and with Newton (a half list) -F (and +tau, -F_f)
// on j, in list order.
template <bool Friction, bool Books, bool Newton>
void accumulate(const ContactBlock& b, std::size_t n, const Sinks& s) {
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t i = b.i[c], j = b.j[c];
    s.fx[i] += b.out[0][c];
    s.fy[i] += b.out[1][c];
    s.fz[i] += b.out[2][c];
    if constexpr (Newton) {
      s.fx[j] -= b.out[0][c];
      s.fy[j] -= b.out[1][c];
      s.fz[j] -= b.out[2][c];
    }
    if constexpr (Friction) {
      s.tx[i] += b.out[3][c];
      s.ty[i] += b.out[4][c];
      s.tz[i] += b.out[5][c];
      if constexpr (Newton) {
        s.tx[j] += b.out[3][c];
        s.ty[j] += b.out[4][c];
        s.tz[j] += b.out[5][c];
      }
      if constexpr (Books) {
        s.ffx[i] += b.out[6][c];
        s.ffy[i] += b.out[7][c];
        s.ffz[i] += b.out[8][c];
        if constexpr (Newton) {
          s.ffx[j] -= b.out[6][c];
          s.ffy[j] -= b.out[7][c];
          s.ffz[j] -= b.out[8][c];
        }
      }
    }
  }
}

// The rows a force loop walks: the half list's or a full list's.
struct Rows {
  const std::uint32_t* offset;
  const std::uint32_t* owner;
  const std::uint32_t* list;
};

// One thread's rows, written into that thread's arrays (Newton: a half list, both grains of a
// pair; otherwise a full list, row grains only).
template <bool Friction, bool Guard, bool Books, bool Newton = true>
void grain_rows(const System& sys, const Rows& nl, Range rows, const Sinks& sinks,
                ForceTally& tally) {
  const Grains& g = sys.grains;
  const Box::Image box = sys.box.image();
  const ContactLaw law = sys.grain_law;
  const double shell2 = law.shell2(), core2 = law.core2();
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict z = g.z.data();
  double dissipation = 0.0, closing = 0.0, stiffness = 0.0;
  std::uint64_t contacts = 0;
  ContactBlock b;  // on the thread's stack, reused block after block
  const std::size_t k_end = nl.offset[rows.end];
  for (std::size_t k0 = nl.offset[rows.begin]; k0 < k_end; k0 += ContactBlock::capacity) {
    const std::size_t m = std::min(ContactBlock::capacity, k_end - k0);
    const std::uint32_t* __restrict owner = nl.owner + k0;
    const std::uint32_t* __restrict list = nl.list + k0;
    double* __restrict bdx = b.dx;
    double* __restrict bdy = b.dy;
    double* __restrict bdz = b.dz;
    double* __restrict br2 = b.r2;
    std::uint32_t* __restrict bi = b.i;
    std::uint32_t* __restrict bj = b.j;
    // Every pair is written at slot n, only a contact advances n: no branch on r2. Scalar on
    // purpose: the stores go to a data-dependent slot.
    std::size_t n = 0;
    bool overlap = false;
    for (std::size_t c = 0; c < m; ++c) {
      const std::uint32_t i = owner[c], j = list[c];
      const double dx = box(x[i] - x[j], 0);
      const double dy = box(y[i] - y[j], 1);
      const double dz = box(z[i] - z[j], 2);
      const double r2 = dx * dx + dy * dy + dz * dz;
      bdx[n] = dx;
      bdy[n] = dy;
      bdz[n] = dz;
      br2[n] = r2;
      bi[n] = i;
      bj[n] = j;
      n += static_cast<std::size_t>((r2 < shell2) & (r2 > core2));
      overlap |= r2 <= core2;
    }
    if (overlap) [[unlikely]] {  // a core overlap ends the run: find the closest pair, slowly
      for (std::size_t c = 0; c < m; ++c) {
        const std::uint32_t i = owner[c], j = list[c];
        const double dx = box(x[i] - x[j], 0), dy = box(y[i] - y[j], 1), dz = box(z[i] - z[j], 2);
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 <= core2) note_overlap(tally.overlap, i, j, r2, law.core);
      }
    }
    contacts += contact_arithmetic<Friction, Guard>(g, law, b, n, dissipation, closing, stiffness);
    accumulate<Friction, Books, Newton>(b, n, sinks);
  }
  tally.dissipation += dissipation;
  tally.contacts += contacts;
  if constexpr (Guard) {
    const double m_red = 0.5 * g.mass;
    tally.closing = std::max(tally.closing, closing);
    tally.omega2 = std::max(tally.omega2, stiffness / m_red);
  }
}

// The grains one thread's pairs touch: [begin, near) and [wrap, n).
struct Touched {
  std::size_t begin, near, wrap;
};

// f(i) for every i in both ranges, in ascending order.
template <class F>
void for_overlap(Range a, Range b, F&& f) {
  const std::size_t lo = std::max(a.begin, b.begin), hi = std::min(a.end, b.end);
  for (std::size_t i = lo; i < hi; ++i) f(i);
}

// The threads' tallies in thread order.
ForceTally combined(const std::vector<ForceTally>& tallies, int threads) {
  ForceTally total;
  for (int t = 0; t < threads; ++t) {
    const ForceTally& u = tallies[t];
    total.dissipation += u.dissipation;
    total.contacts += u.contacts;
    total.closing = std::max(total.closing, u.closing);
    total.omega2 = std::max(total.omega2, u.omega2);
    if (u.overlap.found && (!total.overlap.found || u.overlap.r < total.overlap.r))
      total.overlap = u.overlap;
  }
  return total;
}

}  // namespace

template <bool Friction, bool Guard, bool Books>
ForceTally compute_forces(System& sys, const NeighbourList& nl, ForceBuffers& buf, int threads) {
  static_assert(Friction || Books, "a frictionless kernel has no books to skip: instantiate it with Books");
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  buf.resize(threads, n);
  constexpr int ncomp = Friction ? (Books ? ForceBuffers::components : 6) : 3;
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
    // Thread t's pairs touch [its first row, reach[t]) and [wrap[t], n) only (j > i; the second
    // range is the periodic seam's), so each thread clears just those: thread 0 of the particle
    // arrays, the others of their slices. What thread 0 never touched is not cleared but
    // overwritten by the reduction.
    const Range mine = static_chunk(n, t, nt);
    const bool known = nl.reach.size() == static_cast<std::size_t>(nt) &&
                       nl.wrap.size() == static_cast<std::size_t>(nt);
    auto touched = [&](int u) -> Touched {
      const Range c = static_chunk(n, u, nt);
      if (!known) return {c.begin, n, n};
      const std::size_t near = std::min<std::size_t>(n, nl.reach[u]);
      return {c.begin, near, std::clamp<std::size_t>(nl.wrap[u], near, n)};
    };
    const Touched own_range = touched(t);
    for (int c = 0; c < ncomp; ++c) {
      std::memset(a[c] + own_range.begin, 0, (own_range.near - own_range.begin) * sizeof(double));
      std::memset(a[c] + own_range.wrap, 0, (n - own_range.wrap) * sizeof(double));
    }
    ForceTally& tally = buf.tally[t];
    tally = ForceTally{};
    grain_rows<Friction, Guard, Books>(sys, Rows{nl.offset.data(), nl.owner.data(), nl.list.data()}, mine,
                                Sinks{a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]}, tally);
#pragma omp barrier
    // Parallel reduction: each thread sums its own chunk of particles across the slices that
    // touch it, always in thread order. Equal to summing whole cleared slices: the skipped terms
    // are zeros (and 0 + x is x, so the bits too).
    if (nt > 1) {
      const Touched zero = touched(0);  // thread 0 wrote the particle arrays in these ranges
      for (int c = 0; c < ncomp; ++c) {
        double* dst = own[c];
        for_overlap(mine, {zero.near, zero.wrap}, [&](std::size_t i) { dst[i] = 0.0; });
        for (int u = 1; u < nt; ++u) {
          const Touched w = touched(u);
          const double* src = buf.slice(u, c);
          auto add = [&](std::size_t i) { dst[i] += src[i]; };
          for_overlap(mine, {w.begin, w.near}, add);
          for_overlap(mine, {w.wrap, n}, add);
        }
      }
    }
  }
  ForceTally total = combined(buf.tally, threads);
  if (sys.intruder.present) intruder_pairs<Friction, Guard, Books>(sys, nl, buf, total);
  return total;
}

template <bool Friction, bool Guard>
ForceTally compute_forces_full(System& sys, const NeighbourList& half, const FullList& full,
                               ForceBuffers& buf, int threads) {
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  buf.resize(threads, n);
  constexpr int ncomp = Friction ? ForceBuffers::components : 3;
  double* own[ForceBuffers::components] = {g.fx.data(),  g.fy.data(),  g.fz.data(),
                                            g.tx.data(),  g.ty.data(),  g.tz.data(),
                                            buf.ffx.data(), buf.ffy.data(), buf.ffz.data()};
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const Range mine = static_chunk(n, t, omp_get_num_threads());
    for (int c = 0; c < ncomp; ++c) std::memset(own[c] + mine.begin, 0, (mine.end - mine.begin) * sizeof(double));
    ForceTally& tally = buf.tally[t];
    tally = ForceTally{};
    grain_rows<Friction, Guard, true, false>(sys, Rows{full.offset.data(), full.owner.data(), full.list.data()},
                                       mine, Sinks{own[0], own[1], own[2], own[3], own[4], own[5],
                                                   own[6], own[7], own[8]}, tally);
  }
  ForceTally total = combined(buf.tally, threads);
  total.dissipation *= 0.5;  // a full list meets every pair twice
  total.contacts /= 2;
  if (sys.intruder.present) intruder_pairs<Friction, Guard, true>(sys, half, buf, total);
  return total;
}

template ForceTally compute_forces<true, false, true>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces<false, false, true>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces<true, true, true>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces<false, true, true>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces<true, false, false>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces<true, true, false>(System&, const NeighbourList&, ForceBuffers&, int);
template ForceTally compute_forces_full<true, false>(System&, const NeighbourList&, const FullList&, ForceBuffers&, int);
template ForceTally compute_forces_full<false, false>(System&, const NeighbourList&, const FullList&, ForceBuffers&, int);
template ForceTally compute_forces_full<true, true>(System&, const NeighbourList&, const FullList&, ForceBuffers&, int);
template ForceTally compute_forces_full<false, true>(System&, const NeighbourList&, const FullList&, ForceBuffers&, int);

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
