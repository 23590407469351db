// The pruned pair list (PrunedList): it must hold exactly the Verlet list's pairs within the
// shell plus its inner skin, in list order and split as the force loop splits the pairs between
// threads; the forces from it must be the Verlet list's bits; and it must be given up once the
// grains may have moved half its skin. A whole run with it must be the same bits as without.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "intrudermd/forces/forces.hpp"
#include "intrudermd/integrate/integrator.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/base/parallel.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/neighbour/pruned_list.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

using namespace imd;

namespace {

// A fluid whose list is a few steps old: grains moved (not wrapped, as drift leaves them), with
// random velocities and spins so that every term of the frictional law is exercised.
System stale_fluid(std::uint32_t seed, NeighbourList& nl, int threads) {
  System s = test::random_fluid(0.40, {13.0, 9.0, 9.0}, 0.2, seed, 0.0, 1.0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  Grains& g = s.grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.vx[i] = nd(rng), g.vy[i] = nd(rng), g.vz[i] = nd(rng);
    g.wx[i] = nd(rng), g.wy[i] = nd(rng), g.wz[i] = nd(rng);
  }
  nl.skin = 0.3;
  nl.build(s, threads);
  for (std::size_t i = 0; i < g.size(); ++i) {  // at most 0.07 each: within the skin's half
    g.x[i] += 0.04 * nd(rng) / (1.0 + std::abs(nd(rng))), g.y[i] += 0.03 * std::tanh(nd(rng));
    g.z[i] += 0.03 * std::tanh(nd(rng));
  }
  return s;
}

double distance2(const System& s, std::uint32_t i, std::uint32_t j) {
  const Grains& g = s.grains;
  const double dx = s.box.min_image(g.x[i] - g.x[j], 0), dy = s.box.min_image(g.y[i] - g.y[j], 1);
  const double dz = s.box.min_image(g.z[i] - g.z[j], 2);
  return dx * dx + dy * dy + dz * dz;
}

// The pairs of entries [k0, k1) closer than reach, as (owner, partner).
std::vector<std::pair<std::uint32_t, std::uint32_t>> close_pairs(const System& s, const std::uint32_t* owner,
                                                                 const std::uint32_t* list, std::size_t k0,
                                                                 std::size_t k1, double reach) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t k = k0; k < k1; ++k)
    if (distance2(s, owner[k], list[k]) < reach * reach) out.emplace_back(owner[k], list[k]);
  return out;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> part_pairs(const PrunedList::Part& p, std::size_t a,
                                                                std::size_t b) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t k = a; k < b; ++k) out.emplace_back(p.owner[k], p.list[k]);
  return out;
}

}  // namespace

TEST(PrunedList, HoldsExactlyTheListedPairsWithinReachInListOrder) {
  for (const int threads : {1, 2, 3}) {
    SCOPED_TRACE(::testing::Message() << threads << " thread(s)");
    NeighbourList nl;
    const System s = stale_fluid(11u, nl, threads);
    PrunedList pl;
    pl.skin = 0.2;  // a longer pruning first: the next one reuses its arrays and must not keep any of it
    pl.prune(s, nl, threads);
    pl.skin = 0.05;
    pl.prune(s, nl, threads);
    const double reach = s.grain_law.shell + pl.skin;
    ASSERT_EQ(pl.parts.size(), static_cast<std::size_t>(threads));
    std::size_t kept = 0, crossing = 0;
    for (int t = 0; t < threads; ++t) {
      const Range mine = static_chunk(s.grains.size(), t, threads);
      const PrunedList::Part& p = pl.parts[t];
      EXPECT_EQ(part_pairs(p, 0, p.plain), close_pairs(s, nl.owner.data(), nl.list.data(),
                                                       nl.offset[mine.begin], nl.offset[mine.end], reach));
      EXPECT_EQ(part_pairs(p, p.plain, p.crossing),
                close_pairs(s, nl.owner.data(), nl.list.data(), nl.cross_offset[mine.begin],
                            nl.cross_offset[mine.end], reach));
      if (threads > 1)
        EXPECT_EQ(part_pairs(p, p.crossing, p.list.size()),
                  close_pairs(s, nl.import_owner.data(), nl.import_list.data(), nl.import_offset[t],
                              nl.import_offset[t + 1], reach));
      else
        EXPECT_EQ(p.crossing, p.list.size());
      kept += p.crossing;
      crossing += p.crossing - p.plain;
    }
    // Not a vacuous split: it drops pairs, and keeps crossing ones too.
    EXPECT_LT(kept, nl.list.size() * 3 / 4);
    EXPECT_GT(crossing, 0u);
    EXPECT_EQ(pl.build, nl.builds);
    EXPECT_EQ(pl.moved, 0.0);
  }
}

TEST(PrunedList, GivesTheVerletListsForcesBitForBit) {
  for (const int threads : {1, 2, 3}) {
    for (const auto& [guard, books] :
         {std::pair{false, true}, std::pair{true, true}, std::pair{true, false}}) {
      SCOPED_TRACE(::testing::Message() << threads << " thread(s), guard " << guard << ", books " << books);
      NeighbourList nl;
      System a = stale_fluid(12u, nl, threads);
      System b = a;
      PrunedList pl;
      pl.skin = 0.03;
      pl.prune(a, nl, threads);
      ASSERT_TRUE(pl.usable(nl, threads));
      ForceBuffers fa, fb;
      const Kernel kernel{true, books, guard};
      const ForceTally ta = compute_forces(a, nl, fa, threads, kernel);
      const ForceTally tb = compute_forces(b, nl, fb, threads, kernel, &pl);
      std::size_t loaded = 0;
      for (std::size_t i = 0; i < a.grains.size(); ++i) {
        // Bits, not tolerances: the same contacts added in the same order.
        ASSERT_EQ(a.grains.fx[i], b.grains.fx[i]) << i;
        ASSERT_EQ(a.grains.fy[i], b.grains.fy[i]) << i;
        ASSERT_EQ(a.grains.fz[i], b.grains.fz[i]) << i;
        ASSERT_EQ(a.grains.tx[i], b.grains.tx[i]) << i;
        ASSERT_EQ(a.grains.ty[i], b.grains.ty[i]) << i;
        ASSERT_EQ(a.grains.tz[i], b.grains.tz[i]) << i;
        if (books) {
          ASSERT_EQ(fa.ffx[i], fb.ffx[i]) << i;
          ASSERT_EQ(fa.ffz[i], fb.ffz[i]) << i;
        }
        loaded += a.grains.fx[i] != 0.0;
      }
      EXPECT_GT(loaded, a.grains.size() / 2);
      EXPECT_EQ(ta.contacts, tb.contacts);
      EXPECT_EQ(ta.closing, tb.closing);
      EXPECT_EQ(ta.omega2, tb.omega2);
      // The dissipation diagnostic is a vector reduction over each block's contacts: its
      // round-off follows which contacts share a block.
      EXPECT_NEAR(ta.dissipation, tb.dissipation, 1e-12 * ta.dissipation);
    }
  }
}

TEST(PrunedList, IsGivenUpOnceGrainsMayHaveMovedHalfItsSkin) {
  NeighbourList nl;
  System s = stale_fluid(13u, nl, 2);
  PrunedList pl;
  EXPECT_FALSE(pl.usable(nl, 2));  // never pruned
  pl.skin = 0.04;
  pl.prune(s, nl, 2);
  EXPECT_TRUE(pl.usable(nl, 2));
  EXPECT_FALSE(pl.usable(nl, 1));  // split for two threads
  EXPECT_FALSE(pl.usable(nl, 3));
  pl.moved_by(0.0199);
  EXPECT_TRUE(pl.usable(nl, 2));
  pl.moved_by(0.0001);  // two grains closing by 0.02 each take up the whole inner skin
  EXPECT_FALSE(pl.usable(nl, 2));
  pl.prune(s, nl, 2);
  EXPECT_TRUE(pl.usable(nl, 2));
  nl.build(s, 2);  // a new Verlet list (perhaps re-sorted): the pruning is of the old one
  EXPECT_FALSE(pl.usable(nl, 2));
  pl.prune(s, nl, 2);
  pl.invalidate();
  EXPECT_FALSE(pl.usable(nl, 2));
  // The force loop then walks the Verlet list: the same forces as without.
  System a = s;
  ForceBuffers fa, fb;
  compute_forces(a, nl, fa, 2, Kernel{true, true, false});
  compute_forces(s, nl, fb, 2, Kernel{true, true, false}, &pl);
  for (std::size_t i = 0; i < s.grains.size(); ++i) ASSERT_EQ(a.grains.fx[i], s.grains.fx[i]);
}

TEST(Drift, MeasuresTheLargestStep) {
  for (const int threads : {1, 2, 3}) {
    System s = test::random_fluid(0.3, {14.0, 10.0, 10.0}, 0.1, 6u);
    NeighbourList nl;
    nl.build(s, threads);
    std::mt19937 rng(6u);
    std::normal_distribution<double> nd;
    Grains& g = s.grains;
    for (std::size_t i = 0; i < g.size(); ++i) g.vx[i] = nd(rng), g.vy[i] = nd(rng), g.vz[i] = nd(rng);
    g.vz[g.size() / 2] = -30.0;
    double want = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i)
      want = std::max(want, 1e-6 * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]));
    NeighbourList::Displacement moved;
    drift(s, 0.001, threads, nl, moved);
    EXPECT_NEAR(moved.step2, want, 1e-14 * want) << threads << " thread(s)";
  }
}

namespace {

// A frictional, heated, dense run with an intruder pulled hard enough that the guard sub-steps.
Simulation pulled_run(double prune_skin, int threads) {
  System s = test::random_fluid(0.45, {16.0, 11.0, 11.0}, 0.1, 21u, 3.0, 1.5);
  assign_maxwell_spins(s, 1.0, 21u);
  s.external_force = 5000.0;  // as StepGuard.LargeForceDenseFluidRunsWithTheBooksClosed
  StepParams p;
  p.n_kick = 25;
  p.xi = 1.0;
  p.seed = 5;
  p.threads = threads;
  p.prune_skin = prune_skin;
  return Simulation(std::move(s), p);
}

}  // namespace

TEST(PrunedList, ChangesNoBitOfARun) {
  for (const int threads : {1, 2}) {
    Simulation ref = pulled_run(0.0, threads);
    ref.advance(1500);
    ASSERT_GT(ref.guard_stats().substeps, 0);
    ASSERT_GT(ref.neighbours().builds, 5);
    for (const double skin : {0.004, 0.025, 0.2}) {
      SCOPED_TRACE(::testing::Message() << threads << " thread(s), prune skin " << skin);
      Simulation sim = pulled_run(skin, threads);
      sim.advance(1500);
      EXPECT_GT(sim.pruned().prunes, sim.neighbours().builds);  // re-pruned between builds too
      const Grains& a = ref.system().grains;
      const Grains& b = sim.system().grains;
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.id[i], b.id[i]);
        ASSERT_EQ(a.x[i], b.x[i]) << i;
        ASSERT_EQ(a.y[i], b.y[i]) << i;
        ASSERT_EQ(a.z[i], b.z[i]) << i;
        ASSERT_EQ(a.vx[i], b.vx[i]) << i;
        ASSERT_EQ(a.vz[i], b.vz[i]) << i;
        ASSERT_EQ(a.wy[i], b.wy[i]) << i;
      }
      EXPECT_EQ(ref.system().intruder.x, sim.system().intruder.x);
      EXPECT_EQ(ref.books().dissipated, sim.books().dissipated);
      EXPECT_EQ(ref.books().external_work, sim.books().external_work);
      EXPECT_EQ(ref.guard_stats().substeps, sim.guard_stats().substeps);
    }
  }
}
