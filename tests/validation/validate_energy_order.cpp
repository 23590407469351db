// Validation: velocity Verlet's energy drift on a dense elastic fluid (mu = xi = F = 0, no guard)
// is second order in dt over a long run, t = 10, at dt = 0.001, 0.0005, 0.00025.
//
// Measure: D(dt) = max over t in [0, 10] of |E(t) - E(0)| (sampled every 0.01); slope of log D
// against log dt by least squares over the three steps, averaged over three seeds.
// Threshold and false-alarm rate: the unit test (test_conservation, t = 5) found the per-seed order
// of this maximum over a factor 4 in dt to scatter with sd 0.3 about 2.0 (shell-edge crossings
// leave O(dt^2) errors of random sign that random-walk). The mean of three seeds has sd ~0.17;
// the band [1.5, 2.5] is 2.9 sd wide each side: a false alarm about 0.4% of the time for a new
// set of seeds (the run itself is deterministic for a fixed build). A first-order scheme gives ~1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

using namespace imd;

namespace {

StepParams elastic_params(double dt) {
  StepParams p;
  p.dt = dt;
  p.xi = 0.0;
  p.guard = Guard::None;
  p.threads = 1;
  return p;
}

double max_drift(const System& start, double dt, double t1) {
  Simulation sim(start, elastic_params(dt));
  const double e0 = sim.total_energy();
  const std::int64_t every = std::llround(0.01 / dt), steps = std::llround(t1 / dt);
  double worst = 0.0;
  for (std::int64_t s = every; s <= steps; s += every) {
    sim.advance(every);
    worst = std::max(worst, std::abs(sim.total_energy() - e0));
  }
  return worst;
}

double slope(const double* x, const double* y, int n) {
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) mx += x[i] / n, my += y[i] / n;
  double sxy = 0, sxx = 0;
  for (int i = 0; i < n; ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxy / sxx;
}

}  // namespace

TEST(Validation, ElasticEnergyDriftIsSecondOrderToTimeTen) {
  const double dts[3] = {0.001, 0.0005, 0.00025};
  double mean = 0.0;
  for (std::uint32_t seed : {9u, 10u, 11u}) {
    const System start = test::elastic_fluid(0.3, {11.0, 11.0, 11.0}, 3.0, seed);
    double lx[3], ly[3];
    for (int k = 0; k < 3; ++k) {
      const double d = max_drift(start, dts[k], 10.0);
      lx[k] = std::log(dts[k]), ly[k] = std::log(d);
      std::printf("  seed %u dt %.5f: max |E(t) - E(0)| %.3e (N = %zu)\n", seed, dts[k], d,
                  start.grains.size());
    }
    const double s = slope(lx, ly, 3);
    std::printf("  seed %u: slope %.3f\n", seed, s);
    mean += s / 3.0;
  }
  std::printf("  mean slope %.3f\n", mean);
  EXPECT_GE(mean, 1.5);
  EXPECT_LE(mean, 2.5);
}
