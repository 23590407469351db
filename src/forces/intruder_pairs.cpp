#include "intruder_pairs.hpp"

#include <algorithm>
#include <limits>

namespace imd {

namespace {

template <bool Friction, bool Books, bool Guarded>
void pairs_of_intruder(System& sys, const NeighbourList& nl, ForceBuffers& buf, ForceTally& tally) {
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
    const PairContribution p = pair_contribution<Friction, Guarded>(
        law, dx, dy, dz, r2, in.v[0] - g.vx[j], in.v[1] - g.vy[j], in.v[2] - g.vz[j], in.w[0] + g.wx[j],
        in.w[1] + g.wy[j], in.w[2] + g.wz[j]);
    if constexpr (Guarded) {
      const double m_red = in.mass * g.mass / (in.mass + g.mass);
      tally.closing = std::max(tally.closing, p.closing);
      tally.omega2 = std::max(tally.omega2, p.stiffness / m_red);
    }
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
      if constexpr (Books) {
        ff[0] += p.ffx;
        ff[1] += p.ffy;
        ff[2] += p.ffz;
        buf.ffx[j] -= p.ffx;
        buf.ffy[j] -= p.ffy;
        buf.ffz[j] -= p.ffz;
      }
      tally.dissipation -= p.power;
    }
  }
  in.f = {f[0] + sys.external_force, f[1], f[2]};
  in.t = t;
  if constexpr (Friction && Books) buf.intruder_ff = ff;
}

}  // namespace

void intruder_pairs(Kernel k, System& sys, const NeighbourList& nl, ForceBuffers& buf, ForceTally& tally) {
  with_kernel(k, [&]<bool Friction, bool Books, bool Guarded>(KernelFlags<Friction, Books, Guarded>) {
    pairs_of_intruder<Friction, Books, Guarded>(sys, nl, buf, tally);
  });
}

}  // namespace imd
