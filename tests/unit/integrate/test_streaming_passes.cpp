// The streaming passes' reductions against plain loops: the drift's largest displacement since the
// list's build (it decides the rebuilds) and the kicks' largest speed (the step guard reads it).
// Both are maxima, exact in any order, so they must equal a plain loop's at any thread count,
// wherever the extreme grain sits: the first, a chunk's first and last, the very last. (To
// round-off only: the kicks' file is compiled without FMA contraction, this one with it. A lost
// grain is far off: the extreme grain is ten times faster than the rest.)
// (clang 14's `omp parallel for simd` with these reductions lost grains from the drift's max:
// the rebuild it asked for came too late, and a pair met unlisted.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <random>

#include "intrudermd/forces/forces.hpp"
#include "intrudermd/integrate/integrator.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/base/parallel.hpp"
#include "support.hpp"

using namespace imd;

namespace {

System moving_fluid(std::uint32_t seed) {
  System s = test::random_fluid(0.3, {14.0, 10.0, 10.0}, 0.1, seed, 3.0, 1.2);
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  Grains& g = s.grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.vx[i] = nd(rng), g.vy[i] = nd(rng), g.vz[i] = nd(rng);
    g.fx[i] = nd(rng), g.fy[i] = nd(rng), g.fz[i] = nd(rng);
  }
  return s;
}

// The grains where a loop split into chunks and vector blocks could lose one.
std::vector<std::size_t> edge_grains(std::size_t n, int threads) {
  std::vector<std::size_t> out{0, n - 1, n - 2, n - 7};
  for (int t = 0; t < threads; ++t) {
    const Range r = static_chunk(n, t, threads);
    out.push_back(r.begin);
    if (r.end > r.begin) out.push_back(r.end - 1);
  }
  return out;
}

double speed2(const Grains& g, std::size_t i) {
  return g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i];
}

}  // namespace

TEST(Drift, MeasuresTheLargestDisplacement) {
  for (const int threads : {1, 2, 3}) {
    const std::size_t n = moving_fluid(4u).grains.size();
    for (const std::size_t fast : edge_grains(n, threads)) {
      SCOPED_TRACE(::testing::Message() << threads << " thread(s), fastest grain " << fast << " of " << n);
      System s = moving_fluid(4u);
      NeighbourList nl;
      nl.build(s, threads);
      s.grains.vx[fast] = 40.0;  // by far the fastest
      for (int k = 0; k < 3; ++k) {
        NeighbourList::Displacement moved;
        drift(s, 0.001, threads, nl, moved);
        double want = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const double dx = s.grains.x[i] - nl.x0[i], dy = s.grains.y[i] - nl.y0[i],
                       dz = s.grains.z[i] - nl.z0[i];
          want = std::max(want, dx * dx + dy * dy + dz * dz);
        }
        EXPECT_NEAR(moved.max2, want, 1e-14 * want) << "drift " << k;
        EXPECT_EQ(moved.first_bad, NeighbourList::Displacement::none);
      }
      // A non-finite velocity is found, and the first such grain named.
      s.grains.vy[fast] = std::numeric_limits<double>::quiet_NaN();
      NeighbourList::Displacement moved;
      drift(s, 0.001, threads, nl, moved);
      EXPECT_EQ(moved.first_bad, fast);
    }
  }
}

TEST(Kicks, ReturnTheLargestSpeed) {
  for (const int threads : {1, 2, 3}) {
    const std::size_t n = moving_fluid(5u).grains.size();
    for (const std::size_t fast : edge_grains(n, threads)) {
      SCOPED_TRACE(::testing::Message() << threads << " thread(s), fastest grain " << fast << " of " << n);
      System s = moving_fluid(5u);
      s.grains.vz[fast] = -35.0;
      ForceBuffers buf;
      buf.resize(threads, n);
      const auto largest = [&] {
        double m = 0.0;
        for (std::size_t i = 0; i < n; ++i) m = std::max(m, speed2(s.grains, i));
        return m;
      };
      const double plain = half_kick(s, buf, Kernel{false, true, false}, 0.0005, threads)
                               .vmax2;  // each before the loop that checks it
      EXPECT_NEAR(plain, largest(), 1e-14 * plain);
      const double spins = half_kick(s, buf, Kernel{true, false, false}, 0.0005, threads).vmax2;
      EXPECT_NEAR(spins, largest(), 1e-14 * spins);
      const double booked = half_kick(s, buf, Kernel{true, true, false}, 0.0005, threads).vmax2;
      EXPECT_NEAR(booked, largest(), 1e-14 * booked);
      // The joined kicks return the speed between their two halves: the closing kick's.
      System t = s;
      half_kick(t, buf, Kernel{true, false, false}, 0.0005, threads);
      double between = 0.0;
      for (std::size_t i = 0; i < n; ++i) between = std::max(between, speed2(t.grains, i));
      const double joined = joined_kicks(s, buf, Kernel{true, true, false}, 0.0005, 0.0005, threads).vmax2;
      EXPECT_NEAR(joined, between, 1e-14 * joined);
    }
  }
}

// Values of the grains' and the intruder's state whose bits differ between a and b.
std::size_t differing_values(const System& a, const System& b) {
  const Grains &p = a.grains, &q = b.grains;
  std::size_t d = 0;
  const Array Grains::*arrays[] = {&Grains::x,  &Grains::y,  &Grains::z,  &Grains::vx, &Grains::vy,
                                   &Grains::vz, &Grains::wx, &Grains::wy, &Grains::wz};
  for (const auto array : arrays)
    for (std::size_t i = 0; i < p.size(); ++i)
      d += std::memcmp(&(p.*array)[i], &(q.*array)[i], sizeof(double)) != 0;
  for (int c = 0; c < 3; ++c)
    d += std::memcmp(&a.intruder.x[c], &b.intruder.x[c], sizeof(double)) != 0 ||
         std::memcmp(&a.intruder.v[c], &b.intruder.v[c], sizeof(double)) != 0;
  return d;
}

// The passes' per-thread shares (what Simulation::close_and_open runs in one region) give each
// grain, and the combined maxima and sums, the bits of the whole passes split by static_chunk:
// the joined kicks, the opening kick taken back, the measured drift; and the intruder's velocity
// after a half kick, computed ahead, is the one intruder_half_kick gives it.
TEST(PassChunks, GiveTheBitsOfTheWholePasses) {
  const double h = 0.0005;
  for (const Kernel kernel :
       {Kernel{true, true, true}, Kernel{true, false, false}, Kernel{false, true, true}})
    for (const int threads : {1, 2, 3}) {
      SCOPED_TRACE(::testing::Message()
                   << threads << " thread(s), friction " << kernel.friction << ", books " << kernel.books);
      System whole = moving_fluid(6u);
      NeighbourList nl;
      nl.build(whole, threads);  // wraps and sorts: both copies start from the built storage
      std::mt19937 rng(6u);
      std::normal_distribution<double> nd;
      Grains& g = whole.grains;
      const std::size_t n = g.size();
      ForceBuffers buf;
      buf.resize(threads, n);
      for (std::size_t i = 0; i < n; ++i) {
        g.wx[i] = nd(rng), g.wy[i] = nd(rng), g.wz[i] = nd(rng);
        g.tx[i] = nd(rng), g.ty[i] = nd(rng), g.tz[i] = nd(rng);
        buf.ffx[i] = nd(rng), buf.ffy[i] = nd(rng), buf.ffz[i] = nd(rng);
      }
      ASSERT_TRUE(whole.intruder.present);
      whole.intruder.v = {1.5, -0.25, 0.75};
      whole.intruder.f = {40.0, -3.0, 7.0};
      System parts = whole;
      std::vector<PassPart> part(static_cast<std::size_t>(threads));

      const JoinedKick k = joined_kicks(whole, buf, kernel, h, 0.7 * h, threads);
      for (int t = 0; t < threads; ++t)
        part[t].kick = joined_kicks_chunk(parts.grains, buf, kernel, h, 0.7 * h, static_chunk(n, t, threads));
      const JoinedKick c = combined_kicks(part, threads);
      EXPECT_EQ(c.vmax2, k.vmax2);
      EXPECT_EQ(c.power_close, k.power_close);
      EXPECT_EQ(c.power_open, k.power_open);
      EXPECT_EQ(differing_values(whole, parts), 0u) << "joined kicks";

      unkick_grains(whole, kernel, 0.7 * h, threads);
      for (int t = 0; t < threads; ++t)
        unkick_chunk(parts.grains, kernel, 0.7 * h, static_chunk(n, t, threads));
      EXPECT_EQ(differing_values(whole, parts), 0u) << "taken back";

      NeighbourList::Displacement moved;
      const double dx = drift(whole, h, threads, nl, moved);
      for (int t = 0; t < threads; ++t)
        part[t].moved = drift_chunk(parts.grains, h, nl, static_chunk(n, t, threads));
      const NeighbourList::Displacement m = combined_moves(part, threads);
      EXPECT_EQ(drift_intruder(parts, h), dx);
      EXPECT_EQ(m.max2, moved.max2);
      EXPECT_EQ(m.step2, moved.step2);
      EXPECT_EQ(m.first_bad, moved.first_bad);
      EXPECT_GT(m.step2, 0.0);
      EXPECT_EQ(differing_values(whole, parts), 0u) << "drift";

      const Vec3 ahead = intruder_velocity_after_half_kick(whole.intruder, h);
      double power = 0.0;
      intruder_half_kick(whole, buf, kernel, h, power);
      for (int a = 0; a < 3; ++a) EXPECT_EQ(ahead[a], whole.intruder.v[a]) << "axis " << a;
      EXPECT_NE(ahead[0], 1.5);
    }
}
