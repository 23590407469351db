// Conservation laws and the energy books, through imd::Simulation:
//  - elastic (mu = 0, no noise, no force): total energy conserved to the integrator's second
//    order (dt^2), measured by halving dt;
//  - friction in an isolated cluster: total linear and angular (orbital + spin) momentum exact
//    to round-off, and energy + dissipated constant to the integrator's (first) order;
//  - external force: total momentum grows as F t exactly, books with the external work close;
//  - noise + friction + force: all books close to the integrator's order.
// Set IMD_TEST_VERBOSE=1 to print the measured numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

namespace {

using imd::Simulation;
using imd::StepParams;
using imd::System;
using imd::Vec3;

constexpr double kU = 0.5 * std::numeric_limits<double>::epsilon();  // unit round-off

bool verbose() { return std::getenv("IMD_TEST_VERBOSE") != nullptr; }

// A fixed thread count makes every run bit-reproducible (forces are summed in thread order).
// One thread for the long convergence runs: thread counts are compared in
// test_pair_forces, and on a shared, oversubscribed machine every OpenMP barrier of a
// 2-thread step can cost a time slice (measured: 3.5 min instead of 6 s for this file).
StepParams params(double dt, double xi = 0.0, int n_kick = 200, int threads = 1) {
  StepParams p;
  p.dt = dt;
  p.xi = xi;
  p.n_kick = n_kick;
  p.threads = threads;
  p.seed = 31;
  return p;
}

double order(double coarse, double fine, double factor = 2.0) {
  return std::log(coarse / fine) / std::log(factor);
}

// A dense elastic fluid with the intruder (test::elastic_fluid: no pair inside the shell, so the
// speeds stay near 1, then t = 1 of elastic evolution).
System elastic_fluid(double phi, Vec3 L, double k, std::uint32_t seed) {
  return imd::test::elastic_fluid(phi, L, k, seed);
}

double sum_abs_momentum(const System& s) {
  const imd::Grains& g = s.grains;
  double p = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    p += g.mass * (std::abs(g.vx[i]) + std::abs(g.vy[i]) + std::abs(g.vz[i]));
  for (int a = 0; a < 3; ++a) p += s.intruder.mass * std::abs(s.intruder.v[a]);
  return p;
}

// sum of m |r| |v| + I |w| (unwrapped r): the size of the terms of the angular momentum.
double sum_abs_angular(const System& s) {
  const imd::Grains& g = s.grains;
  const auto& L = s.box.L;
  auto len = [](double a, double b, double c) { return std::sqrt(a * a + b * b + c * c); };
  double l = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = len(g.x[i] + g.ix[i] * L[0], g.y[i] + g.iy[i] * L[1], g.z[i] + g.iz[i] * L[2]);
    l += g.mass * r * len(g.vx[i], g.vy[i], g.vz[i]) + g.inertia * len(g.wx[i], g.wy[i], g.wz[i]);
  }
  const imd::Intruder& in = s.intruder;
  const Vec3 r = in.unwrapped(L);
  l += in.mass * len(r[0], r[1], r[2]) * len(in.v[0], in.v[1], in.v[2]) +
       in.inertia * len(in.w[0], in.w[1], in.w[2]);
  return l;
}

// ---------------------------------------------------------------------------------------------
// Elastic: energy to second order.

struct EnergyTrace {
  double rms_increment = 0.0;  // rms of E(t + 0.01) - E(t) over the window: fluctuation
  double max_drift = 0.0;      // max |E(t) - E(0)| over the window
};

// E sampled every 0.01 from 0 to t1; statistics over [t0, t1].
EnergyTrace elastic_trace(const System& start, double dt, double t0, double t1) {
  Simulation sim(start, params(dt));
  const double e0 = sim.total_energy();
  const std::int64_t every = std::llround(0.01 / dt), steps = std::llround(t1 / dt);
  EnergyTrace tr;
  double prev = 0.0, sum2 = 0.0;
  int n = 0;
  for (std::int64_t s = every; s <= steps; s += every) {
    sim.advance(every);
    const double de = sim.total_energy() - e0;
    if (s * dt > t0 + 1e-9) {  // the increment ending here lies in the window
      sum2 += (de - prev) * (de - prev);
      ++n;
    }
    if (s * dt > t0 - 1e-9) tr.max_drift = std::max(tr.max_drift, std::abs(de));
    prev = de;
  }
  tr.rms_increment = std::sqrt(sum2 / n);
  return tr;
}

// Velocity Verlet's energy error is O(dt^2). Two measures of it over t = 2..5, at dt = 0.001,
// 0.0005, 0.00025 (after a transient, so the error is the steady one of a fluid, not of the
// start):
//  - fluctuation: the rms of the energy increments over intervals of 0.01 (300 of them). This is
//    self-averaging: over 10 seeds the order per halving is 1.77..2.08 (first) and 1.89..2.26
//    (second), the order over the factor 4 1.89..2.13 (mean 2.03, sd 0.07).
//  - drift: max |E(t) - E(0)|. The potential's F' jumps at R2 (V'' = 2 V0 / (R2 - R1)^2 = 2000
//    just inside, 0 outside), so every crossing of a shell edge leaves an O(dt^2) energy error of
//    random sign that does not average out: E(0) - E(t) random-walks, and its maximum scatters.
//    Over 10 seeds its order over the factor 4 is 1.58..2.53 (mean 2.0, sd 0.3).
// Bounds: fluctuation, factor 4 in [1.7, 2.3] (> 4 sd, false-alarm rate < 1e-4 per new
// trajectory) and each halving in [1.6, 2.4] (~3.5 sd); drift, factor 4 in [1.2, 2.8] (~2.7 sd,
// ~1%). A first-order scheme (e.g. forces a half step stale) gives ~1 for both.
// One seed (N = 1545) costs ~1.5 s on one thread; the run is deterministic for a fixed build.
TEST(ElasticEnergy, ConservedToSecondOrderInDt) {
  const System start = elastic_fluid(0.3, {14, 14, 14}, 3.0, 9u);
  ASSERT_EQ(start.grains.size(), 1545u);
  const double e0 = Simulation(start, params(0.0005)).total_energy();
  const double dts[3] = {0.001, 0.0005, 0.00025};
  EnergyTrace tr[3];
  for (int k = 0; k < 3; ++k) tr[k] = elastic_trace(start, dts[k], 2.0, 5.0);
  const double f1 = order(tr[0].rms_increment, tr[1].rms_increment);
  const double f2 = order(tr[1].rms_increment, tr[2].rms_increment);
  const double f4 = order(tr[0].rms_increment, tr[2].rms_increment, 4.0);
  const double d4 = order(tr[0].max_drift, tr[2].max_drift, 4.0);
  if (verbose()) {
    std::printf("elastic, E = %.3f, T = %.3f\n", e0, imd::grain_temperature(start).translational);
    for (int k = 0; k < 3; ++k)
      std::printf("  dt %.5f: rms increment %.3e, max |E(t)-E(0)| %.3e (t = 2..5)\n", dts[k],
                  tr[k].rms_increment, tr[k].max_drift);
    std::printf("  orders: fluctuation %.3f %.3f (x4: %.3f), drift x4 %.3f (halvings %.3f %.3f)\n", f1, f2,
                f4, d4, order(tr[0].max_drift, tr[1].max_drift), order(tr[1].max_drift, tr[2].max_drift));
  }
  EXPECT_GE(f4, 1.7);
  EXPECT_LE(f4, 2.3);
  EXPECT_GE(f1, 1.6);
  EXPECT_LE(f1, 2.4);
  EXPECT_GE(f2, 1.6);
  EXPECT_LE(f2, 2.4);
  EXPECT_GE(d4, 1.2);
  EXPECT_LE(d4, 2.8);
  // At the paper's dt the drift over t = 5 is (1.0..2.2)e-5 of E over 10 seeds: 1e-4 is the
  // guard that the paper's step is adequate for an elastic fluid at T ~ 1/3.
  EXPECT_LT(tr[1].max_drift, 1e-4 * e0);
}

// ---------------------------------------------------------------------------------------------
// Friction in an isolated cluster: momenta exact, energy books to first order.

// Grains and the intruder placed in a 6^3 periodic box at phi = 0.3 (no pair inside the shell),
// then moved into the middle of a 30^3 box: an isolated clump, nowhere near a periodic face, so
// the unwrapped positions of every interacting pair differ exactly by their minimum image and the
// orbital angular momentum about the origin is well defined. Random velocities and spins.
System isolated_cluster(std::uint32_t seed) {
  const Vec3 small{6, 6, 6};
  System s = imd::test::make_system(small, 0.1, 3.0);
  imd::place_random(s, imd::test::grains_for(0.3, small, 3.0), seed, 1.1);
  System big = imd::test::make_system({30, 30, 30}, 0.1, 3.0);
  big.grains = s.grains;
  big.intruder = s.intruder;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> vel(-1.0, 1.0), spin(-3.0, 3.0), slow(-0.3, 0.3);
  imd::Grains& g = big.grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.x[i] += 12.0;
    g.y[i] += 12.0;
    g.z[i] += 12.0;
    g.vx[i] = vel(rng);
    g.vy[i] = vel(rng);
    g.vz[i] = vel(rng);
    g.wx[i] = spin(rng);
    g.wy[i] = spin(rng);
    g.wz[i] = spin(rng);
  }
  for (int a = 0; a < 3; ++a) {
    big.intruder.x[a] += 12.0;
    big.intruder.v[a] = slow(rng);
    big.intruder.w[a] = slow(rng);
  }
  return big;
}

// Every pair conserves momentum (F on i, -F on j) and angular momentum (r_ij x F_n = 0, and
// r_ij x F_f + 2 tau = 0), so the only changes are round-off. Worst case, linear in the steps S:
//  - each half kick rounds every velocity component (<= u |v|) and adds a force that is a sum of
//    K terms cancelling to within K u sum|F| dt/2m against its partners; with K <~ 12, |F| <~ 100
//    and dt/2 = 2.5e-4 that is below u |v|: <= 4 u sum m|v| per step for P;
//  - for L the same for m r x v and I w, plus the drift rounding r (u |r|): <= 6 u sum(m|r||v| + I|w|);
//  - evaluating P or L sums N terms: N u times the same scale, at both ends.
// The real error is a random walk, ~sqrt(S) below this. A torque with the wrong sign or factor,
// or a force missing its reaction, changes P or L by ~mu |F_n| dt per contact per step: > 1e-6.
TEST(FrictionCluster, MomentaConservedToRoundOff) {
  // 1 thread to t = 2 (the cluster collides and spreads), and 2 threads to t = 0.5 (the busiest
  // part), where the per-thread force slices and their reduction must cancel pairwise too.
  for (const auto& [threads, steps] : {std::pair<int, std::int64_t>{1, 4000}, {2, 1000}}) {
    SCOPED_TRACE(::testing::Message() << threads << " threads");
    Simulation sim(isolated_cluster(17u), params(0.0005, 0.0, 200, threads));
    ASSERT_TRUE(sim.features().friction);
    ASSERT_FALSE(sim.features().noise);
    const System& s = sim.system();
    const std::size_t n = s.grains.size() + 1;
    const Vec3 p0 = imd::total_momentum(s), l0 = imd::total_angular_momentum(s);
    double scale_p = sum_abs_momentum(s), scale_l = sum_abs_angular(s);
    double worst_p = 0.0, worst_l = 0.0;  // in units of the bound
    const std::int64_t every = 100;
    for (std::int64_t step = every; step <= steps; step += every) {
      sim.advance(every);
      scale_p = std::max(scale_p, sum_abs_momentum(s));
      scale_l = std::max(scale_l, sum_abs_angular(s));
      const double bound_p = (4.0 * step + 2.0 * n) * kU * scale_p;
      const double bound_l = (6.0 * step + 2.0 * n) * kU * scale_l;
      const Vec3 p = imd::total_momentum(s), l = imd::total_angular_momentum(s);
      for (int a = 0; a < 3; ++a) {
        ASSERT_LE(std::abs(p[a] - p0[a]), bound_p) << "momentum " << a << " at step " << step;
        ASSERT_LE(std::abs(l[a] - l0[a]), bound_l) << "angular momentum " << a << " at step " << step;
        worst_p = std::max(worst_p, std::abs(p[a] - p0[a]) / bound_p);
        worst_l = std::max(worst_l, std::abs(l[a] - l0[a]) / bound_l);
      }
    }
    // The run must have exercised friction: a good share of the energy dissipated.
    EXPECT_GT(sim.books().dissipated, 0.05 * sim.books().initial);
    if (verbose())
      std::printf(
          "cluster N = %zu, %d threads, t = %.1f: |dP| <= %.2e of bound (scale %.3g), "
          "|dL| <= %.2e of bound (scale %.3g), dissipated %.4g of E0 = %.4g\n",
          n - 1, threads, steps * 0.0005, worst_p, scale_p, worst_l, scale_l, sim.books().dissipated,
          sim.books().initial);
  }
}

// max |E(t) + dissipated(t) - E(0)| over t in [0, t1].
double friction_residual(const System& start, double dt, double t1, double* dissipated = nullptr) {
  Simulation sim(start, params(dt));
  const std::int64_t every = std::llround(0.01 / dt), steps = std::llround(t1 / dt);
  double worst = 0.0;
  for (std::int64_t s = every; s <= steps; s += every) {
    sim.advance(every);
    worst = std::max(worst, std::abs(sim.books().residual(sim.total_energy())));
  }
  if (dissipated) *dissipated = sim.books().dissipated;
  return worst;
}

// With friction the forces see the half-step velocities v + F dt/2m, so the trajectory is only
// first order in dt (docs/model.md), but the books charge friction with the exact work of the half
// kicks that apply it (half_kick): the residual E + dissipated - E(0) is then the
// conservative forces' Verlet error alone, second order. Over 5 seeds the orders (mean of the
// two factor-2 steps) were 1.74..2.58, each step 1.35..3.2 (the max of a small cluster's
// residual fluctuates, as in the elastic test); bounds: mean in [1.5, 3.0], each >= 1.2. The old
// book (the pairs' half-step power mu |F_n| |v_ij|) gave 1.02..1.11 here and fails them. At
// dt = 0.0005 the residual was (0.3..0.9)e-4 of the dissipated energy (old book: 2.5e-3), bound
// 5e-4.
TEST(FrictionCluster, EnergyBooksCloseToSecondOrder) {
  const System start = isolated_cluster(17u);
  const double dts[3] = {0.001, 0.0005, 0.00025};
  double res[3], diss[3];
  for (int k = 0; k < 3; ++k) res[k] = friction_residual(start, dts[k], 2.0, &diss[k]);
  const double o1 = order(res[0], res[1]), o2 = order(res[1], res[2]);
  if (verbose()) {
    for (int k = 0; k < 3; ++k)
      std::printf("cluster dt %.5f: max |residual| %.4e, dissipated %.4f (t = 0..2)\n", dts[k], res[k],
                  diss[k]);
    std::printf("  orders %.3f %.3f\n", o1, o2);
  }
  EXPECT_GE(0.5 * (o1 + o2), 1.5);
  EXPECT_LE(0.5 * (o1 + o2), 3.0);
  EXPECT_GE(o1, 1.2);
  EXPECT_GE(o2, 1.2);
  EXPECT_LT(res[1], 5e-4 * diss[1]);
}

// ---------------------------------------------------------------------------------------------
// External force on the intruder (mu = 0, no noise).

// Pair forces cancel, so the total momentum gains exactly F dt per step along x: checked to the
// round-off bound of the cluster test, with F t added to the momentum scale. The force is
// conservative (potential -F x), so E - W is conserved to O(dt^2), with the same two measures
// as the elastic test over t = 0..3 (N = 546). Over 8 seeds: fluctuation order over the factor
// 4 1.96..2.09 (mean 2.02, sd 0.04), bounds [1.7, 2.3] (> 7 sd); drift order over the factor 4
// 1.80..2.35, bounds [1.2, 2.8] as in the elastic test; max |residual| at dt = 0.0005 was
// <= 2.6e-4 of the work, bound 1e-3.
TEST(ExternalForce, MomentumGrowsAsFtAndBooksClose) {
  System start = elastic_fluid(0.3, {10, 10, 10}, 3.0, 5u);
  const double F = 20.0;
  start.external_force = F;
  const double dts[3] = {0.001, 0.0005, 0.00025};
  double res[3] = {0, 0, 0}, inc[3] = {0, 0, 0}, work[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    Simulation sim(start, params(dts[k]));
    ASSERT_TRUE(sim.features().intruder);
    ASSERT_FALSE(sim.features().friction);
    const System& s = sim.system();
    const std::size_t n = s.grains.size() + 1;
    const Vec3 p0 = imd::total_momentum(s);
    const Vec3 x0 = s.intruder.unwrapped(s.box.L);
    const std::int64_t every = std::llround(0.01 / dts[k]), steps = std::llround(3.0 / dts[k]);
    double scale = sum_abs_momentum(s), prev = 0.0, sum2 = 0.0;
    int count = 0;
    for (std::int64_t step = every; step <= steps; step += every) {
      sim.advance(every);
      const double ft = F * step * dts[k];
      scale = std::max(scale, sum_abs_momentum(s));
      const double bound = (4.0 * step + 2.0 * n) * kU * (scale + ft);
      const Vec3 p = imd::total_momentum(s);
      ASSERT_NEAR(p[0] - p0[0], ft, bound) << "step " << step;
      ASSERT_NEAR(p[1], p0[1], bound) << "step " << step;
      ASSERT_NEAR(p[2], p0[2], bound) << "step " << step;
      // The work is F times the intruder's unwrapped displacement: rounding of the step sums
      // (S u |W|) and of the stored position (S u L each step).
      const double dx = s.intruder.unwrapped(s.box.L)[0] - x0[0];
      ASSERT_NEAR(sim.books().external_work, F * dx,
                  step * kU * (std::abs(sim.books().external_work) + F * (s.box.L[0] + std::abs(dx))));
      const double r = sim.books().residual(sim.total_energy());
      res[k] = std::max(res[k], std::abs(r));
      sum2 += (r - prev) * (r - prev);
      prev = r;
      ++count;
    }
    inc[k] = std::sqrt(sum2 / count);
    work[k] = sim.books().external_work;
  }
  const double o = order(inc[0], inc[2], 4.0), d = order(res[0], res[2], 4.0);
  if (verbose()) {
    std::printf("external force F = %g on N = %zu, t = 0..3\n", F, start.grains.size());
    for (int k = 0; k < 3; ++k)
      std::printf("  dt %.5f: work %.3f, rms increment of residual %.3e, max |residual| %.3e\n", dts[k],
                  work[k], inc[k], res[k]);
    std::printf("  orders: fluctuation %.3f %.3f (x4: %.3f), drift x4 %.3f\n", order(inc[0], inc[1]),
                order(inc[1], inc[2]), o, d);
  }
  EXPECT_GT(work[1], 10.0);  // the force did real work
  EXPECT_GE(o, 1.7);
  EXPECT_LE(o, 2.3);
  EXPECT_GE(d, 1.2);
  EXPECT_LE(d, 2.8);
  EXPECT_LT(res[1], 1e-3 * work[1]);
}

// ---------------------------------------------------------------------------------------------
// Noise, friction and force together: every book.

// E(t) - E(0) = external work + noise input - dissipated, up to the conservative forces' Verlet
// error (second order: friction is booked exactly, including across a kick between its two half
// kicks); the kicks themselves are booked exactly (their energy change is computed from the kick).
// Kicks at dt_k = n_kick dt = 0.1 for every dt (n_kick = 100, 200, 400: the paper's 200 at its
// dt), so the three runs get the same kicks at the same times (the draw is keyed by kick index)
// and the residual's order is clean (t = 0..1, 10 kicks, N = 546). With a half-step power
// friction book the orders are 1.05..1.13 over 8 seeds and the residual 3.6e-3 of the input. A kick booked without its cross term v.dv or its
// dv^2/2 term, or a missing rotational part, is off by ~0.1..1 per grain per kick: > 50 here.
TEST(NoisyFriction, AllBooksClose) {
  System start = elastic_fluid(0.3, {10, 10, 10}, 3.0, 6u);
  imd::assign_maxwell_spins(start, imd::grain_temperature(start).translational, 6u);
  start.grain_law.mu = start.intruder_law.mu = 0.1;
  start.external_force = 5.0;
  const double dts[3] = {0.001, 0.0005, 0.00025};
  const int kicks[3] = {100, 200, 400};
  double res[3], noise[3], diss[3], work[3];
  for (int k = 0; k < 3; ++k) {
    Simulation sim(start, params(dts[k], 1.0, kicks[k]));
    ASSERT_TRUE(sim.features().noise && sim.features().friction && sim.features().intruder);
    const std::int64_t every = kicks[k] / 10, steps = std::llround(1.0 / dts[k]);
    res[k] = 0.0;
    for (std::int64_t step = every; step <= steps; step += every) {
      sim.advance(every);
      res[k] = std::max(res[k], std::abs(sim.books().residual(sim.total_energy())));
    }
    noise[k] = sim.books().noise_input;
    diss[k] = sim.books().dissipated;
    work[k] = sim.books().external_work;
  }
  const double o1 = order(res[0], res[1]), o2 = order(res[1], res[2]);
  if (verbose()) {
    for (int k = 0; k < 3; ++k)
      std::printf("noisy dt %.5f: max |residual| %.4e, noise %.3f, dissipated %.3f, work %.3f\n", dts[k],
                  res[k], noise[k], diss[k], work[k]);
    std::printf("  orders %.3f %.3f\n", o1, o2);
  }
  EXPECT_GT(noise[1], 0.0);
  EXPECT_GT(diss[1], 0.0);
  // Exact friction books: second order (5 seeds: 1.90..2.14); a half-step power book gives ~1.
  // At dt = 0.0005 the residual is (0.96..1.24)e-4 of the noise input (bound 5e-4).
  EXPECT_GE(o1, 1.6);
  EXPECT_LE(o1, 2.5);
  EXPECT_GE(o2, 1.6);
  EXPECT_LE(o2, 2.5);
  EXPECT_LT(res[1], 5e-4 * noise[1]);
}

}  // namespace
