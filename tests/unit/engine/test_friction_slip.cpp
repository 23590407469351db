// Friction at vanishing relative velocity: a grain pushed
// steadily by the intruder slides across it, Coulomb friction stops the slip in the time the
// equations of motion predict, and afterwards the half-step velocity lag makes the direction of
// v_ij chatter: the test bounds that chatter, checks that it injects no energy and that nothing
// sticks spuriously (the slip stays at the chatter scale instead of a finite stuck value).
#include <gtest/gtest.h>

#include <cmath>

#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

using namespace imd;

namespace {

// Distance at which the intruder-grain normal force equals f (bisection on the monotone law).
double distance_for_force(const ContactLaw& law, double f) {
  double lo = law.core + 1e-9, hi = law.shell;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (law.normal_force(mid) > f ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Slip {
  double tangential;  // |v_ij| component across the line of centres
  double normal;
};

Slip slip_of(const System& s) {
  const Intruder& in = s.intruder;
  const Grains& g = s.grains;
  const double d[3] = {in.x[0] - g.x[0], in.x[1] - g.y[0], in.x[2] - g.z[0]};
  const double W[3] = {in.w[0] + g.wx[0], in.w[1] + g.wy[0], in.w[2] + g.wz[0]};
  const double u[3] = {in.v[0] - g.vx[0] - 0.5 * (W[1] * d[2] - W[2] * d[1]),
                       in.v[1] - g.vy[0] - 0.5 * (W[2] * d[0] - W[0] * d[2]),
                       in.v[2] - g.vz[0] - 0.5 * (W[0] * d[1] - W[1] * d[0])};
  const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double un = (u[0] * d[0] + u[1] * d[1] + u[2] * d[2]) / r;
  const double ut2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] - un * un;
  return {std::sqrt(std::max(0.0, ut2)), un};
}

}  // namespace

TEST(FrictionSlip, StopsAsPredictedThenChattersWithoutInjectingEnergy) {
  // A small initial slip: the grain moves only ~s0^2/rate sideways before it stops, so the contact
  // normal turns by ~1e-3 rad and the tangential part of F_n (~1e-3 F_n) stays far below mu F_n.
  const double k = 3.0, mu = 0.1, F = 10.0, s0 = 0.05, dt = 0.0005;
  System s = test::make_system({60.0, 20.0, 20.0}, mu, k);
  s.grains.resize(1);
  // The pair accelerates as one body, a = F / (m_I + m_g); the grain ahead needs F_n = m_g a.
  const double mI = s.intruder.mass, mg = s.grains.mass;
  const double Fn = mg * F / (mI + mg);
  const double r0 = distance_for_force(s.intruder_law, Fn);
  s.intruder.x = {10.0, 10.0, 10.0};
  s.grains.x[0] = 10.0 + r0, s.grains.y[0] = 10.0, s.grains.z[0] = 10.0;
  s.grains.vy[0] = s0;  // slides across the intruder's face
  s.external_force = F;
  StepParams p;
  p.dt = dt;
  p.xi = 0.0;
  p.threads = 1;
  Simulation sim(std::move(s), p);

  // Coulomb friction at constant F_n: the slip speed falls linearly at
  // mu F_n [1/m_I + 1/m_g + (r/2)^2 (1/I_I + 1/I_g)], the lever arm to the midpoint being r/2.
  const double II = sim.system().intruder.inertia, Ig = sim.system().grains.inertia;
  const double rate = mu * Fn * (1.0 / mI + 1.0 / mg + 0.25 * r0 * r0 * (1.0 / II + 1.0 / Ig));
  const double t_stop = s0 / rate;
  // Sample the slip half way: s0 / 2 expected.
  sim.advance(std::llround(0.5 * t_stop / dt));
  const Slip mid = slip_of(sim.system());
  // F_n oscillates about m_g a by a few % (the start is not exactly at rest in the accelerating
  // frame), so the decay rate is known to that accuracy.
  EXPECT_NEAR(mid.tangential, 0.5 * s0, 0.05 * s0) << "rate " << rate << " t_stop " << t_stop;
  std::printf("  slip at t_stop/2: %.5f (Coulomb: %.5f); t_stop = %.3f; dissipated %.4g work %.4g\n",
              mid.tangential, 0.5 * s0, t_stop, sim.books().dissipated, sim.books().external_work);

  // Past the stop: the chatter scale is one step's friction impulse on the slip, rate * dt.
  sim.advance(std::llround(0.7 * t_stop / dt));
  double worst = 0.0, mean = 0.0;
  const int samples = 2000;
  const double res0 = sim.books().residual(sim.total_energy());
  const double diss0 = sim.books().dissipated, work0 = sim.books().external_work;
  for (int n = 0; n < samples; ++n) {
    sim.advance(1);
    const Slip sl = slip_of(sim.system());
    ASSERT_TRUE(std::isfinite(sl.tangential));
    worst = std::max(worst, sl.tangential);
    mean += sl.tangential / samples;
  }
  std::printf("  after the stop: slip mean %.3g, max %.3g; one step's friction impulse %.3g\n", mean, worst,
              rate * dt);
  // No spurious sticking at a finite slip and no runaway: the slip stays within a few impulses.
  EXPECT_LT(worst, 4.0 * rate * dt);
  // During chatter the true energy changes by the work of F and, to within 1e-6 of it, nothing
  // else: no energy injected. The books charge friction with the exact work of its half kicks,
  // which is tiny here (measured 1.4e-3 of mu F_n <slip> t); a book of the half-step power
  // -mu F_n |v_ij| counts about twice mu F_n <slip> t that the dynamics never took.
  const double res1 = sim.books().residual(sim.total_energy());
  const double chatter_diss = sim.books().dissipated - diss0;
  const double work = sim.books().external_work - work0;
  std::printf("  chatter window: dissipated %.3g (mu F_n <slip> t = %.3g), residual change %.3g, work %.3g\n",
              chatter_diss, mu * Fn * mean * samples * dt, res1 - res0, work);
  EXPECT_GE(chatter_diss, 0.0);
  EXPECT_LT(chatter_diss, 0.01 * mu * Fn * mean * samples * dt);
  const double true_change_minus_work = (res1 - res0) - chatter_diss;  // Delta E - W
  EXPECT_LT(std::abs(true_change_minus_work), 1e-6 * work);
  // The books follow the true energy: the residual moves by far less than what was dissipated.
  EXPECT_LT(std::abs(res1 - res0), 0.01 * chatter_diss);
}
