// Two-body collisions through the whole engine (imd::Simulation: lists, force loop, velocity
// Verlet, guard), xi = 0, in a 20^3 periodic box, against what a single impact must do exactly:
// the closest approach from energy conservation, the restitution sqrt((1-mu)/(1+mu)), the
// conservation laws and the energy books.
//
// Why the restitution is exact for a head-on impact: without spin, v_ij = (v_i - v_j) is along n,
// so F_f = -mu |F_n| sign(v_ij . n) n. Closing (v_ij . n < 0) the pair feels (1 + mu) F_n(r),
// opening (1 - mu) F_n(r): on each leg a conservative force of r alone. Hence
// m u^2 / 2 = (1 + mu) V(r_t) in and m u'^2 / 2 = (1 - mu) V(r_t) out, with the same turning
// point r_t, so u'/u = sqrt((1 - mu)/(1 + mu)) whatever the shape of V. And the torque
// -r_ij x F_f / 2 vanishes (F_f parallel to r_ij): no spin.
//
// Error bounds used below (reduced mass m, incoming relative speed u, outgoing e u):
//  * Kink at R2: the force is continuous there but its slope jumps from 0 to
//    K = 2 V0 / (R2 - R1)^2. Velocity Verlet crossing such a kink at speed u changes the energy by
//    -(K u^2 dt^2 / 2) phi (1 - phi), phi the step fraction at which it is crossed (a linearised
//    model, worked out for this test); entry and exit terms have opposite signs and are each at
//    most K u^2 dt^2 / 8, so the whole impact changes it by at most that:
//    relative speed error <= K dt^2 / (8 m). The true force stiffens as 1 + 3 s/(R2 - R1) over
//    the first step's penetration s <= u dt, hence the factor (1 + 4 u dt/(R2 - R1)).
//  * Friction turn: the friction's sign follows v_ij, which flips once, at the turning point;
//    the half-step velocities can hold the old sign for up to one step, a force error 2 mu F over
//    <= dt while |v| <= (1 + mu) F dt / m: energy error <= 2 mu (1 + mu) F^2 dt^2 / m.
//  * Away from those two events the force is (1 +- mu) F_n(r), a function of r alone, so Verlet
//    conserves its shadow energy; the shadow term -dt^2 |V'|^2/(24 m) at the turning point shifts
//    the closest approach, as does sampling the minimum only at steps (<= a dt^2 / 8).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <regex>
#include <string>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

namespace {

using imd::ContactLaw;
using imd::Simulation;
using imd::System;
using V = std::array<double, 3>;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kDt = 0.0005;
constexpr double kCentre = 10.0;  // middle of the 20^3 box: no image of the pair within range

double norm(const V& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
V sub(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

struct Body {
  V x{}, v{}, w{};
};

// Body a is always a grain; body b is a grain (k = 0) or the intruder of diameter k.
// The grains get distinctive ids (storage is re-sorted, so ids and indices must not be confused).
constexpr std::uint32_t kIdA = 5, kIdB = 2;

System two_body(double k, double mu, const Body& a, const Body& b) {
  System s = imd::test::make_system({20.0, 20.0, 20.0}, mu, k);
  s.grains.resize(k > 0.0 ? 1 : 2);
  auto put = [&](std::size_t i, const Body& body, std::uint32_t id) {
    imd::Grains& g = s.grains;
    g.x[i] = body.x[0], g.y[i] = body.x[1], g.z[i] = body.x[2];
    g.vx[i] = body.v[0], g.vy[i] = body.v[1], g.vz[i] = body.v[2];
    g.wx[i] = body.w[0], g.wy[i] = body.w[1], g.wz[i] = body.w[2];
    g.id[i] = id;
  };
  put(0, a, kIdA);
  if (k > 0.0) {
    s.intruder.id = 1;  // the grain count, by convention
    s.intruder.x = b.x, s.intruder.v = b.v, s.intruder.w = b.w;
  } else {
    put(1, b, kIdB);
  }
  return s;
}

// threads = 0 takes the OpenMP default. The many head-on runs use one thread: two bodies give the
// threads nothing to share, and on a loaded machine the per-step barriers would dominate; the
// oblique and guard runs keep the default, so the threaded loop and reduction are covered.
imd::StepParams quiet(double dt, int threads = 0) {
  imd::StepParams p;
  p.dt = dt;
  p.xi = 0.0;
  p.threads = threads;
  return p;
}

std::size_t index_of(const imd::Grains& g, std::uint32_t id) {
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.id[i] == id) return i;
  ADD_FAILURE() << "no grain with id " << id;
  return 0;
}

Body body(const System& s, bool intruder, std::uint32_t id) {
  if (intruder) return {s.intruder.x, s.intruder.v, s.intruder.w};
  const imd::Grains& g = s.grains;
  const std::size_t i = index_of(g, id);
  return {{g.x[i], g.y[i], g.z[i]}, {g.vx[i], g.vy[i], g.vz[i]}, {g.wx[i], g.wy[i], g.wz[i]}};
}

struct Pair {
  Body a, b;
  double mass_a, mass_b, inertia_a, inertia_b;
};

Pair state(const Simulation& sim) {
  const System& s = sim.system();
  const bool in = s.intruder.present;
  Pair p{body(s, false, kIdA), body(s, in, kIdB), s.grains.mass, 0, s.grains.inertia, 0};
  p.mass_b = in ? s.intruder.mass : s.grains.mass;
  p.inertia_b = in ? s.intruder.inertia : s.grains.inertia;
  return p;
}

double separation(const Simulation& sim) {
  const Pair p = state(sim);
  const imd::Box& box = sim.system().box;
  V d;
  for (int c = 0; c < 3; ++c) d[c] = box.min_image(p.a.x[c] - p.b.x[c], c);
  return norm(d);
}

// Steps until the pair has touched and let go (no contact at the last force evaluation, so the
// velocities are final). Records the smallest separation seen at a step.
struct Outcome {
  double r_min = std::numeric_limits<double>::infinity();
  std::int64_t steps = 0;
};

Outcome collide(Simulation& sim, const ContactLaw& law, std::int64_t max_steps = 200000) {
  Outcome o;
  bool touched = false;
  while (o.steps < max_steps) {
    sim.advance(1);
    ++o.steps;
    const double r = separation(sim);
    o.r_min = std::min(o.r_min, r);
    if (r < law.shell) touched = true;
    if (touched && sim.last_tally().contacts == 0) return o;
  }
  ADD_FAILURE() << "collision not over after " << max_steps << " steps";
  return o;
}

// Closest approach of a head-on impact: (1 + mu) V(r) = m u^2 / 2, V = V0 ((R2 - r)/(r - R1))^2.
double turning_point(const ContactLaw& law, double m, double u, double mu) {
  const double q = std::sqrt(0.5 * m * u * u / ((1.0 + mu) * law.v0));
  return (law.shell + q * law.core) / (1.0 + q);
}

struct Bounds {
  double speed;  // relative error of the outgoing relative speed
  double r_min;  // absolute error of the closest approach
};

Bounds bounds(const ContactLaw& law, double m, double u, double mu, double dt) {
  const double width = law.shell - law.core;
  const double K = 2.0 * law.v0 / (width * width);
  const double e = std::sqrt((1.0 - mu) / (1.0 + mu));
  const double rt = turning_point(law, m, u, mu);
  const double F = law.normal_force(rt);
  const double Fe = (1.0 + mu) * F;  // effective force on approach
  const double kink = K * u * u * dt * dt / 8.0 * (1.0 + 4.0 * u * dt / width);
  const double turn = 2.0 * mu * (1.0 + mu) * F * F * dt * dt / m;
  Bounds b;
  b.speed = (kink + turn) / (m * e * e * u * u);
  b.r_min = Fe / m * dt * dt / 8.0 + (kink + Fe * Fe * dt * dt / (24.0 * m)) / Fe;
  return b;
}

// ---------------------------------------------------------------- head-on impacts

struct HeadOn {
  double k;  // 0: two grains
  double mu;
  double u;       // relative speed
  double offset;  // shifts the step phase at which the shell is entered
};

// Head-on along x in the lab frame, with a non-zero total momentum (so that "exchange" and
// momentum conservation are not satisfied by symmetry alone).
void check_head_on(const HeadOn& c) {
  SCOPED_TRACE("k=" + std::to_string(c.k) + " mu=" + std::to_string(c.mu) + " u=" + std::to_string(c.u) +
               " offset=" + std::to_string(c.offset));
  const ContactLaw base{1.0, 1.1, 10.0, c.mu};
  const ContactLaw law = c.k > 0.0 ? base.scaled(c.k) : base;
  const double ma = 1.0, mb = c.k > 0.0 ? c.k * c.k * c.k : 1.0;
  const double m = ma * mb / (ma + mb);
  const double d0 = law.shell + 0.02 + c.offset;
  Body a, b;
  a.x = {kCentre - 0.5 * d0, kCentre, kCentre};
  b.x = {kCentre + 0.5 * d0, kCentre, kCentre};
  a.v = {0.7 * c.u, 0.0, 0.0};
  b.v = {-0.3 * c.u, 0.0, 0.0};
  Simulation sim(two_body(c.k, c.mu, a, b), quiet(kDt, 1));
  if (c.k > 0.0) {
    ASSERT_DOUBLE_EQ(sim.system().intruder.mass, mb);
    ASSERT_DOUBLE_EQ(sim.system().intruder_law.core, law.core);
    ASSERT_DOUBLE_EQ(sim.system().intruder_law.shell, law.shell);
  }
  const V P0 = imd::total_momentum(sim.system());
  const Outcome o = collide(sim, law);
  const Pair p = state(sim);
  const Bounds tol = bounds(law, m, c.u, c.mu, kDt);

  const double rt = turning_point(law, m, c.u, c.mu);
  EXPECT_NEAR(o.r_min, rt, tol.r_min);
  EXPECT_LT(tol.r_min, 1e-4 * rt);  // so the match is also within 1e-4 relative

  // Outgoing velocities of a 1D impact with restitution e: about the COM velocity, the relative
  // velocity reversed and scaled by e (mu = 0, equal masses: the velocities are exchanged).
  const double e = std::sqrt((1.0 - c.mu) / (1.0 + c.mu));
  const double vcm = (ma * a.v[0] + mb * b.v[0]) / (ma + mb);
  const double va = vcm - e * c.u * mb / (ma + mb), vb = vcm + e * c.u * ma / (ma + mb);
  const double u_out = p.b.v[0] - p.a.v[0];
  EXPECT_NEAR(u_out / c.u, e, e * tol.speed);
  EXPECT_NEAR(p.a.v[0], va, e * c.u * tol.speed * mb / (ma + mb) + 16.0 * kEps * c.u);
  EXPECT_NEAR(p.b.v[0], vb, e * c.u * tol.speed * ma / (ma + mb) + 16.0 * kEps * c.u);

  // Every force and friction vector lies on the x axis: nothing transverse, no spin, exactly.
  for (const Body* q : {&p.a, &p.b}) {
    EXPECT_EQ(q->v[1], 0.0);
    EXPECT_EQ(q->v[2], 0.0);
    EXPECT_EQ(q->w, (V{0.0, 0.0, 0.0}));
  }

  // Pair forces are equal and opposite: momentum changes only by round-off, a few ulps of the
  // momenta per step.
  const V P1 = imd::total_momentum(sim.system());
  const double scale = ma * std::fabs(a.v[0]) + mb * std::fabs(b.v[0]) + (ma + mb) * c.u;
  EXPECT_NEAR(P1[0], P0[0], 4.0 * kEps * scale * o.steps);
}

TEST(HeadOnCollision, GrainGrainElastic) {
  for (double u : {1.0, 3.0, 6.0})
    for (double offset : {0.0, 0.37, 0.71}) check_head_on({0.0, 0.0, u, offset * u * kDt});
}

TEST(HeadOnCollision, GrainGrainFrictionalRestitution) {
  for (double u : {1.0, 3.0, 6.0})
    for (double offset : {0.0, 0.37, 0.71}) check_head_on({0.0, 0.1, u, offset * u * kDt});
}

TEST(HeadOnCollision, GrainIntruder) {
  for (double k : {3.0, 5.0})
    for (double mu : {0.0, 0.1})
      for (double u : {1.0, 3.0, 6.0})
        for (double offset : {0.0, 0.53}) check_head_on({k, mu, u, offset * u * kDt});
}

// The bounds are tight enough to matter: friction acting only on the tangential part (elastic
// head-on) or on the normal part with the wrong strength would miss by far more than they allow.
TEST(HeadOnCollision, BoundsAreMuchSmallerThanTheRestitutionEffect) {
  const ContactLaw law{1.0, 1.1, 10.0, 0.1};
  for (double u : {1.0, 3.0, 6.0}) {
    const Bounds b = bounds(law, 0.5, u, 0.1, kDt);
    const double e = std::sqrt(0.9 / 1.1);
    EXPECT_LT(b.speed, 0.05 * (1.0 - e)) << "u=" << u;
  }
}

// ---------------------------------------------------------------- oblique frictional impact

struct Oblique {
  double residual, dissipated;
  double initial_energy;
};

// An off-centre impact with spins on both bodies and velocities in no symmetry plane; lengths
// scaled by the contact distance so the intruder case is equally off-centre.
Oblique run_oblique(double k, double dt, int threads) {
  SCOPED_TRACE("oblique k=" + std::to_string(k) + " dt=" + std::to_string(dt));
  const double c = k > 0.0 ? 0.5 * (1.0 + k) : 1.0;
  Body a, b;
  a.x = {kCentre - 0.6 * c, kCentre - 0.25 * c, kCentre + 0.1 * c};
  b.x = {kCentre + 0.6 * c, kCentre + 0.25 * c, kCentre - 0.1 * c};
  a.v = {1.5, 0.2, -0.1};
  b.v = {-1.5, 0.1, 0.3};
  a.w = {0.5, -1.0, 2.0};
  b.w = {-0.7, 0.3, 1.1};
  Simulation sim(two_body(k, 0.1, a, b), quiet(dt, threads));
  const ContactLaw law = k > 0.0 ? sim.system().intruder_law : sim.system().grain_law;
  const V P0 = imd::total_momentum(sim.system());
  const V L0 = imd::total_angular_momentum(sim.system());
  const Pair s0 = state(sim);
  Oblique out;
  out.initial_energy = sim.total_energy();
  const Outcome o = collide(sim, law);
  const Pair s1 = state(sim);
  EXPECT_LT(o.r_min, law.shell);

  // Round-off budget per step: a few ulps of the largest momentum and angular-momentum terms.
  const double p_scale = s0.mass_a * norm(s0.a.v) + s0.mass_b * norm(s0.b.v);
  const double l_scale = s0.mass_a * norm(s0.a.x) * norm(s0.a.v) + s0.mass_b * norm(s0.b.x) * norm(s0.b.v) +
                         s0.inertia_a * norm(s0.a.w) + s0.inertia_b * norm(s0.b.w);
  const V P1 = imd::total_momentum(sim.system());
  const V L1 = imd::total_angular_momentum(sim.system());
  for (int c3 = 0; c3 < 3; ++c3) {
    EXPECT_NEAR(P1[c3], P0[c3], 8.0 * kEps * p_scale * o.steps);
    // Verlet keeps sum r x p + I w exactly in exact arithmetic when every pair's r_i x F_i +
    // r_j x F_j + 2 tau vanishes: the kicks act at fixed positions, the drift keeps r x v.
    EXPECT_NEAR(L1[c3], L0[c3], 8.0 * kEps * l_scale * o.steps);
  }

  // Equal torques on both bodies: I dw is the same vector for both (exactly equal spins gained
  // for two equal grains), up to the round-off of adding it to different spins.
  const double spin_scale = norm(s0.a.w) + norm(s0.b.w) + norm(sub(s1.a.w, s0.a.w));
  for (int c3 = 0; c3 < 3; ++c3) {
    const double ga = s0.inertia_a * (s1.a.w[c3] - s0.a.w[c3]);
    const double gb = s0.inertia_b * (s1.b.w[c3] - s0.b.w[c3]);
    EXPECT_NEAR(ga, gb, 8.0 * kEps * (s0.inertia_a + s0.inertia_b) * spin_scale * o.steps);
  }
  // The impact really is frictional and off-centre: a sizeable spin is gained.
  EXPECT_GT(norm(sub(s1.a.w, s0.a.w)), 0.05);

  out.residual = sim.books().residual(sim.total_energy());
  out.dissipated = sim.books().dissipated;
  return out;
}

// E(t) - E(0) = -dissipated up to the conservative forces' Verlet error: friction is booked with
// the exact work of its half kicks. Measured (dt = 0.0005 / 2 / 4 / 8 / 16): residual over
// dissipated 4.0e-4, 3.9e-5, 1.4e-5, -1.1e-6, -3.7e-6 (k = 0) and 1.1e-5, -5e-7, -6.9e-6, -2.4e-6,
// -6.4e-7 (k = 3): second order down to a floor of a few 1e-6 (the force's kink at R2 and the
// slip's sign flips during the roll-off make the small-dt values irregular). Bounds: 1e-3 of the
// dissipation at dt, 3e-5 at dt/4. A book off by a missing pair type or a wrong factor is off by
// O(1) of the dissipation; a half-step power book is first order (2e-3 .. 1e-2 at dt).
TEST(ObliqueCollision, ConservesMomentaAndBalancesEnergy) {
  for (double k : {0.0, 3.0}) {
    // One thread (see quiet()); the threaded loop is run once below.
    const Oblique r1 = run_oblique(k, kDt, 1);
    const Oblique r2 = run_oblique(k, kDt / 2, 1);
    const Oblique r3 = run_oblique(k, kDt / 4, 1);
    SCOPED_TRACE("k=" + std::to_string(k));
    if (k == 0.0) {
      // Forces are reduced over the threads' slices in a fixed order, so the thread count may
      // not change a single bit (docs/model.md: results independent of the thread count).
      const Oblique threaded = run_oblique(k, kDt, 2);
      EXPECT_EQ(threaded.residual, r1.residual);
      EXPECT_EQ(threaded.dissipated, r1.dissipated);
    }
    EXPECT_GT(r1.dissipated, 0.01 * r1.initial_energy);  // friction did real work
    EXPECT_LT(std::fabs(r1.residual), 1e-3 * r1.dissipated) << r1.residual;
    EXPECT_LT(std::fabs(r2.residual), 2.5e-4 * r2.dissipated) << r2.residual;  // the dt bound / 2^2
    EXPECT_LT(std::fabs(r3.residual), 3e-5 * r3.dissipated) << r3.residual;
    // The dissipation itself (a property of the trajectory, first order in dt) converges.
    EXPECT_LT(std::fabs(r3.dissipated - r1.dissipated), 1e-3 * r1.dissipated);
  }
}

// ---------------------------------------------------------------- the overlap guard

struct Thrown {
  std::string message;
  bool threw = false;
  std::int64_t step = 0;
  double distance = 0.0, speed = 0.0;  // of the pair in the state left behind
};

Thrown throw_at(double k, double u, double d0, int threads = 0) {
  const ContactLaw base{1.0, 1.1, 10.0, 0.0};
  const ContactLaw law = k > 0.0 ? base.scaled(k) : base;
  Body a, b;
  a.x = {kCentre - 0.5 * d0, kCentre, kCentre};
  b.x = {kCentre + 0.5 * d0, kCentre, kCentre};
  a.v = {u, 0.0, 0.0};  // b at rest
  // The last line of defence alone: the adaptive guard would sub-step this impact instead.
  imd::StepParams params = quiet(kDt, threads);
  params.guard = imd::Guard::None;
  Simulation sim(two_body(k, 0.0, a, b), params);
  Thrown t;
  try {
    collide(sim, law, 2000);
  } catch (const imd::SimulationError& e) {
    t.threw = true;
    t.message = e.what();
  }
  t.step = sim.step();
  t.distance = separation(sim);
  const Pair p = state(sim);
  t.speed = norm(sub(p.a.v, p.b.v));
  return t;
}

double number_after(const std::string& msg, const std::string& label) {
  std::smatch m;
  const std::regex re(label + R"(\s+([-+0-9.eE]+))");
  if (!std::regex_search(msg, m, re)) {
    ADD_FAILURE() << "no '" << label << "' in: " << msg;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::stod(m[1].str());
}

// Core crossed at the first step whose free-flight separation d0 - n u dt is below R1 (the
// shell slows so fast a pair by under 10%).
std::int64_t crossing_step(double d0, double core, double u) {
  return static_cast<std::int64_t>(std::ceil((d0 - core) / (u * kDt)));
}

void check_guard(double k, double u, double d0) {
  SCOPED_TRACE("k=" + std::to_string(k) + " u=" + std::to_string(u) + " d0=" + std::to_string(d0));
  const ContactLaw law = k > 0.0 ? ContactLaw{}.scaled(k) : ContactLaw{};
  const Thrown t = throw_at(k, u, d0);
  ASSERT_TRUE(t.threw) << "no SimulationError for an impact at " << u;
  // The throw comes inside the failing step: sim.step() counts the steps completed before it,
  // the message names the failing step itself.
  EXPECT_EQ(t.step + 1, crossing_step(d0, law.core, u));
  EXPECT_LT(t.distance, law.core);
  // The message describes the failing step's state (left in place for diagnosis); numbers are
  // printed to 6 significant digits, so they match to 1e-5 relative.
  EXPECT_EQ(number_after(t.message, "step"), static_cast<double>(t.step + 1)) << t.message;
  EXPECT_NEAR(number_after(t.message, "distance"), t.distance, 1e-5 * t.distance) << t.message;
  EXPECT_NEAR(number_after(t.message, "relative speed"), t.speed, 1e-5 * t.speed) << t.message;
  std::smatch m;
  if (k > 0.0) {
    EXPECT_TRUE(std::regex_search(t.message, m, std::regex(R"(grain (\d+) and the intruder)"))) << t.message;
    if (!m.empty()) { EXPECT_EQ(std::stoul(m[1].str()), kIdA) << t.message; }
  } else {
    EXPECT_TRUE(std::regex_search(t.message, m, std::regex(R"(grain (\d+) and grain (\d+))"))) << t.message;
    if (!m.empty()) {
      const unsigned long i = std::stoul(m[1].str()), j = std::stoul(m[2].str());
      EXPECT_TRUE((i == kIdA && j == kIdB) || (i == kIdB && j == kIdA)) << t.message;
    }
  }
}

// Relative speed 400 moves the pair 0.2 per step, twice the shell: the core is crossed. One
// start lands a step in the shell first, the other jumps straight from outside to inside.
TEST(OverlapGuard, FastGrainGrainImpactThrows) {
  check_guard(0.0, 400.0, 1.25);
  check_guard(0.0, 400.0, 1.33);
}

TEST(OverlapGuard, FastGrainIntruderImpactThrows) {
  check_guard(3.0, 400.0, 2.25);
  check_guard(3.0, 400.0, 2.45);
  check_guard(5.0, 400.0, 3.35);
}

TEST(OverlapGuard, ModerateImpactsDoNotThrow) {
  for (double k : {0.0, 3.0, 5.0}) {
    const ContactLaw law = k > 0.0 ? ContactLaw{}.scaled(k) : ContactLaw{};
    const Thrown t = throw_at(k, 3.0, law.shell + 0.02, 1);
    EXPECT_FALSE(t.threw) << "k=" << k << ": " << t.message;
    EXPECT_GT(t.distance, law.shell);  // the collision completed
  }
}

}  // namespace
