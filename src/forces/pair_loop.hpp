#pragma once
// The grain-grain pair loop, for the force kernels (forces.cpp) and for the full-list reference
// the tests and benchmarks keep (tests/support/full_list.cpp). Internal linkage on purpose: each
// file that includes it carries its own copy, compiled with its own flags (without FMA
// contraction, CMakeLists.txt), which the linker never swaps for another file's.
//
// The loop runs over a thread's listed pairs flat (NeighbourList::owner gives each pair's row),
// in blocks, in three passes, because only a fraction of the listed pairs are in contact (6% / 8%
// / 22% of the Verlet list at phi = 0.10 / 0.30 / 0.465 with skin 0.3; 48% / 42% / 44% of the
// pruned list, PrunedList, which the time loop hands in), and rows are short (1-6 pairs): a loop
// per row mispredicts its exit about once a row, and a contact test inside the force arithmetic
// is a branch the predictor cannot learn, which also keeps the arithmetic scalar.
//   1. separations: each listed pair's separation and both grains' indices are written at the
//      block's next free contact slot, which only a pair inside the shell advances (compaction
//      without a branch), so the contacts end up packed in list order;
//   2. contact arithmetic: the contacts' relative velocities and spin sums packed by scalar
//      loads, then one loop over the packed contacts, no data-dependent branch, vectorised, all
//      its inputs contiguous. It also finds core overlaps (r <= R1, which end the run): one
//      compare a contact here, where pass 1 paid two compares and an or for every listed pair
//      (forces benchmark 1.01-1.13x);
//   3. accumulate: +F on i, -F on j, contact by contact in list order.
// The additions happen in list order whatever the block size, so results depend on the thread
// count (which pairs a thread computes for its grains alone, NeighbourList::import_owner) but not
// on anything else.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "intrudermd/base/contact_law.hpp"
#include "intrudermd/forces/forces.hpp"
#include "intrudermd/base/parallel.hpp"
#include "intruder_pairs.hpp"

namespace imd {
namespace {  // NOLINT(cert-dcl59-cpp,google-build-namespaces): see the file's opening comment

struct ContactBlock {
  static constexpr std::size_t capacity = 512;  // listed pairs per block: 56 kB, L1/L2-resident
  alignas(64) double dx[capacity], dy[capacity], dz[capacity], r2[capacity];
  alignas(64) std::uint32_t i[capacity], j[capacity];  // the contacts' grains
  // Per contact, what the contact law puts on grain i: the force, the torque and the frictional
  // force. The torque and frictional-force slots carry the law's inputs in first: the gather of
  // pass 2 writes the spin sums w_i + w_j and the relative velocities v_i - v_j there, and each
  // contact's arithmetic reads them and overwrites them with its outputs.
  alignas(64) double force[3][capacity];
  alignas(64) double torque[3][capacity];
  alignas(64) double friction[3][capacity];
};

// Where a thread's pair loop adds its contacts: the particle arrays of forces, torques and
// frictional forces.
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

// Pass 2: the contact law over the picked contacts; returns how many are core overlaps (each
// taken at the shell's edge, where the law gives zero force, and kept out of the guard's rates).
// The reductions are in an order of the compiler's (vector lanes): the dissipation is a
// diagnostic (the energy books use the per-particle frictional forces, stored only with Books),
// and max is exact in any order. The loop vectorises only because the build has
// -fno-math-errno: errno kept a scalar sqrt call in it. The kernels are compiled without FMA
// contraction, so Books changes no other bit.
template <bool Friction, bool Books, bool Guarded>
std::size_t contact_arithmetic(const Grains& g, const ContactLaw& law, ContactBlock& b, std::size_t n,
                               double& dissipation, double& closing, double& stiffness) {
  const double core2 = law.core2(), shell2 = law.shell2();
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
  double* __restrict force_x = b.force[0];
  double* __restrict force_y = b.force[1];
  double* __restrict force_z = b.force[2];
  // Each in/out slot under both its names: a reference names the same restrict pointer.
  double* __restrict spin_sum_x = b.torque[0];
  double* __restrict spin_sum_y = b.torque[1];
  double* __restrict spin_sum_z = b.torque[2];
  double* __restrict& torque_x = spin_sum_x;
  double* __restrict& torque_y = spin_sum_y;
  double* __restrict& torque_z = spin_sum_z;
  double* __restrict velocity_x = b.friction[0];  // v_i - v_j
  double* __restrict velocity_y = b.friction[1];
  double* __restrict velocity_z = b.friction[2];
  double* __restrict& friction_x = velocity_x;
  double* __restrict& friction_y = velocity_y;
  double* __restrict& friction_z = velocity_z;
  // The relative velocities and spin sums first, by scalar loads into the output slots that the
  // arithmetic then overwrites: cheaper than the loop's own gathers (1.02-1.09x per step,
  // bench/RESULTS.md).
  if constexpr (Friction || Guarded) {
    for (std::size_t c = 0; c < n; ++c) {
      const std::uint32_t i = is[c], j = js[c];
      velocity_x[c] = vx[i] - vx[j], velocity_y[c] = vy[i] - vy[j], velocity_z[c] = vz[i] - vz[j];
      if constexpr (Friction)
        spin_sum_x[c] = wx[i] + wx[j], spin_sum_y[c] = wy[i] + wy[j], spin_sum_z[c] = wz[i] + wz[j];
    }
  }
  double lost = 0.0, cl = closing, st = stiffness;
  double overlaps = 0.0;  // a count, as a double: an integer lane would halve the vector width
#pragma omp simd reduction(+ : lost, overlaps) reduction(max : cl, st)
  for (std::size_t c = 0; c < n; ++c) {
    const double dx = dxs[c], dy = dys[c], dz = dzs[c];
    // A core overlap is taken at the shell's edge, where the law gives no force (the run ends).
    const bool hit = r2s[c] > core2;
    double dvx = 0, dvy = 0, dvz = 0, Wx = 0, Wy = 0, Wz = 0;
    if constexpr (Friction || Guarded) dvx = velocity_x[c], dvy = velocity_y[c], dvz = velocity_z[c];
    if constexpr (Friction) Wx = spin_sum_x[c], Wy = spin_sum_y[c], Wz = spin_sum_z[c];
    const PairContribution p = pair_contribution<Friction, Guarded>(law, dx, dy, dz, hit ? r2s[c] : shell2,
                                                                    dvx, dvy, dvz, Wx, Wy, Wz);
    force_x[c] = p.fx;
    force_y[c] = p.fy;
    force_z[c] = p.fz;
    if constexpr (Friction) {
      torque_x[c] = p.tx;
      torque_y[c] = p.ty;
      torque_z[c] = p.tz;
      if constexpr (Books) {
        friction_x[c] = p.ffx;
        friction_y[c] = p.ffy;
        friction_z[c] = p.ffz;
      }
      lost -= p.power;
    }
    if constexpr (Guarded) {
      cl = hit && p.closing > cl ? p.closing : cl;
      st = hit && p.stiffness > st ? p.stiffness : st;
    }
    overlaps += hit ? 0.0 : 1.0;
  }
  dissipation += lost;
  closing = cl;
  stiffness = st;
  return static_cast<std::size_t>(overlaps);
}

// Pass 3: +F (and tau, with Books F_f) on i, and with Newton (a half list) -F (and +tau, -F_f)
// on j if j is the thread's own (in `own`: else j's thread computes the pair for j), in list
// order. The test on j is a branch the predictor learns: a thread's foreign partners come in
// runs, from the rows next to its chunk's ends.
template <bool Friction, bool Books, bool Newton, bool Split>
void accumulate(const ContactBlock& b, std::size_t n, const Sinks& s, Range own) {
  const std::size_t own_size = own.end - own.begin;
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t i = b.i[c], j = b.j[c];
    const bool j_own = Newton && (!Split || static_cast<std::size_t>(j) - own.begin < own_size);
    s.fx[i] += b.force[0][c];
    s.fy[i] += b.force[1][c];
    s.fz[i] += b.force[2][c];
    if (j_own) {
      s.fx[j] -= b.force[0][c];
      s.fy[j] -= b.force[1][c];
      s.fz[j] -= b.force[2][c];
    }
    if constexpr (Friction) {
      s.tx[i] += b.torque[0][c];
      s.ty[i] += b.torque[1][c];
      s.tz[i] += b.torque[2][c];
      if (j_own) {
        s.tx[j] += b.torque[0][c];
        s.ty[j] += b.torque[1][c];
        s.tz[j] += b.torque[2][c];
      }
      if constexpr (Books) {
        s.ffx[i] += b.friction[0][c];
        s.ffy[i] += b.friction[1][c];
        s.ffz[i] += b.friction[2][c];
        if (j_own) {
          s.ffx[j] -= b.friction[0][c];
          s.ffy[j] -= b.friction[1][c];
          s.ffz[j] -= b.friction[2][c];
        }
      }
    }
  }
}

// The pairs a force loop walks, flat: entries [begin, end) of a list's rows (half or full) or of
// a thread's imports. With Image their separations take the minimum image; without, the raw
// separation is the one (a half list's plain rows, NeighbourList).
struct Pairs {
  const std::uint32_t* owner;
  const std::uint32_t* list;
  std::size_t begin, end;
};

// One thread's pairs (Newton: a half list, both grains of a pair where the partner is in `own`;
// otherwise the row grains only: a full list, or a thread's imports; without Split every grain
// is the thread's own: one thread). Without `counted` (the imports, whose pairs the rows' threads
// count) the contacts and dissipation are not tallied.
template <bool Friction, bool Books, bool Guarded, bool Image, bool Newton = true, bool Split = false>
void grain_rows(const System& sys, const Pairs& nl, Range own, const Sinks& sinks, ForceTally& tally,
                bool counted = true) {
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
  const std::size_t k_end = nl.end;
  for (std::size_t k0 = nl.begin; k0 < k_end; k0 += ContactBlock::capacity) {
    const std::size_t m = std::min(ContactBlock::capacity, k_end - k0);
    const std::uint32_t* __restrict owner = nl.owner + k0;
    const std::uint32_t* __restrict list = nl.list + k0;
    double* __restrict bdx = b.dx;
    double* __restrict bdy = b.dy;
    double* __restrict bdz = b.dz;
    double* __restrict br2 = b.r2;
    std::uint32_t* __restrict bi = b.i;
    std::uint32_t* __restrict bj = b.j;
    // Every pair is written at slot n, only a pair inside the shell advances n: no branch on
    // r2. Scalar on purpose: the stores go to a data-dependent slot. The minimum image is a
    // third of this loop's instructions (1.09-1.18x in the forces benchmark without it): only
    // the crossing rows take it.
    std::size_t n = 0;
    for (std::size_t c = 0; c < m; ++c) {
      const std::uint32_t i = owner[c], j = list[c];
      double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
      if constexpr (Image) dx = box(dx, 0), dy = box(dy, 1), dz = box(dz, 2);
      const double r2 = dx * dx + dy * dy + dz * dz;
      bdx[n] = dx;
      bdy[n] = dy;
      bdz[n] = dz;
      br2[n] = r2;
      bi[n] = i;
      bj[n] = j;
      n += static_cast<std::size_t>(r2 < shell2);
    }
    const std::size_t overlaps =
        contact_arithmetic<Friction, Books, Guarded>(g, law, b, n, dissipation, closing, stiffness);
    contacts += n - overlaps;
    if (overlaps > 0) [[unlikely]] {  // a core overlap ends the run: find the closest pair
      for (std::size_t c = 0; c < n; ++c)
        if (b.r2[c] <= core2) note_overlap(tally.overlap, b.i[c], b.j[c], b.r2[c], law.core);
    }
    accumulate<Friction, Books, Newton, Split>(b, n, sinks, own);
  }
  if (counted) {
    tally.dissipation += dissipation;
    tally.contacts += contacts;
  }
  if constexpr (Guarded) {
    const double m_red = 0.5 * g.mass;
    tally.closing = std::max(tally.closing, closing);
    tally.omega2 = std::max(tally.omega2, stiffness / m_red);
  }
}

// The threads' tallies in thread order.
inline ForceTally combined(const std::vector<ForceTally>& tallies, int threads) {
  ForceTally total;
  for (int t = 0; t < threads; ++t) {
    const ForceTally& u = tallies[t];
    total.dissipation += u.dissipation;
    total.contacts += u.contacts;
    total.closing = std::max(total.closing, u.closing);
    total.omega2 = std::max(total.omega2, u.omega2);
    if (u.overlap.found && (!total.overlap.found || u.overlap.r < total.overlap.r)) total.overlap = u.overlap;
  }
  return total;
}

}  // namespace
}  // namespace imd
