// Validation: the steady temperature of the heated frictional gas, T_s(xi), against its dilute
// (ideal-gas) limit. Far from close packing the pair correlation at contact is ~1 and the gas is
// ideal between collisions: the noise heats each translational component at the rate xi^2 (per
// unit mass, MODEL.md), and inelastic binary collisions cool at a rate n sigma^2 (1 - e^2) T^(3/2)
// up to constants. The balance gives T_s = (C xi^2)^(2/3): T_s ~ xi^(4/3), the paper's result 5.
// The soft shell shrinks the collision diameter by ~2% per factor 2 of T, which steepens the
// exponent by ~0.03; the measured exponent over xi = 0.5, 1, 2 at phi = 0.05 must lie in
// 4/3 +- 0.12.
//
// Statistics and false-alarm rate: T is averaged over t = 30..70 after the approach (the slowest
// relaxation time is ~T_s / xi^2 <~ 6), sampled every 0.5; its standard error is estimated from
// 8 blocks of 5 time units each. The exponent's standard error follows from those (about 0.01-0.02);
// the band is checked to exceed 5 standard errors plus the softness shift, so a correct engine
// fails with probability below 1e-6 per run (the run itself is deterministic for a fixed seed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "intrudermd/observables/observables.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

using namespace imd;

namespace {

struct Steady {
  double T = 0.0, se = 0.0;
};

Steady heated_temperature(double xi) {
  System s = test::random_fluid(0.05, {14.0, 14.0, 14.0}, 0.1, 5u, 0.0, 1.0);
  StepParams p;
  p.dt = 0.0005;
  p.xi = xi;
  p.n_kick = 200;
  p.threads = 1;
  p.seed = 5u;
  Simulation sim(std::move(s), p);
  sim.advance(std::llround(30.0 / p.dt));
  const int blocks = 8, per_block = 10;
  std::vector<double> mean(blocks, 0.0);
  for (int b = 0; b < blocks; ++b)
    for (int i = 0; i < per_block; ++i) {
      sim.advance(std::llround(0.5 / p.dt));
      mean[b] += grain_temperature(sim.system()).translational / per_block;
    }
  Steady r;
  for (double m : mean) r.T += m / blocks;
  double v = 0.0;
  for (double m : mean) v += (m - r.T) * (m - r.T) / (blocks - 1);
  r.se = std::sqrt(v / blocks);
  return r;
}

}  // namespace

TEST(Validation, HeatedTemperatureFollowsTheDiluteLimit) {
  const double xis[3] = {0.5, 1.0, 2.0};
  double lx[3], ly[3], var[3];
  for (int k = 0; k < 3; ++k) {
    const Steady s = heated_temperature(xis[k]);
    lx[k] = std::log(xis[k]), ly[k] = std::log(s.T), var[k] = (s.se / s.T) * (s.se / s.T);
    std::printf("  xi %.2f: T_s %.4f +- %.4f\n", xis[k], s.T, s.se);
  }
  // Least-squares slope over equally spaced log xi: (y2 - y0) / (x2 - x0).
  const double slope = (ly[2] - ly[0]) / (lx[2] - lx[0]);
  const double se = std::sqrt(var[0] + var[2]) / (lx[2] - lx[0]);
  std::printf("  exponent %.3f +- %.3f (dilute limit 4/3)\n", slope, se);
  EXPECT_LT(5.0 * se + 0.03, 0.12) << "too few samples for the stated false-alarm rate";
  EXPECT_NEAR(slope, 4.0 / 3.0, 0.12);
}
