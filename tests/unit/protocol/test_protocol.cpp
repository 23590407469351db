// The paper's preparation protocol through imd::prepare: the t = 0 state after the elastic phase
// has no core overlap up to the paper's densest scene, a Maxwellian velocity distribution, and
// an amorphous structure; the fluid/glassy verdict comes from the elastic-phase msd.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/observables/structure.hpp"
#include "intrudermd/engine/simulation.hpp"

using namespace imd;

namespace {

// A reduced box at the paper's densities, k = 3, the paper's 50 time units of elastic evolution.
Scene reduced(double phi) {
  Scene s = parse_scene("[box]\nlengths = [14.0, 11.0, 11.0]\n[intruder]\nk = 3.0\n[grains]\nphi = 0.1\n",
                        "reduced");
  s.phi = phi;
  validate(s);
  return s;
}

}  // namespace

class Prepared : public ::testing::TestWithParam<double> {};

TEST_P(Prepared, OverlapFreeMaxwellianAmorphous) {
  const Scene s = reduced(GetParam());
  PreparationReport rep;
  // One thread: a system this small spends more in OpenMP barriers than in forces.
  const System sys = prepare(s, derive_seed(7, 0), 1, "", rep);
  const double n = static_cast<double>(sys.grains.size());
  EXPECT_GT(min_core_gap(sys), 0.0);
  EXPECT_NEAR(sys.core_volume_fraction(), GetParam(), 2e-4);
  // Maxwellian: for a Gaussian, a2 has standard deviation 0.73/sqrt(N) (delta method on the
  // chi^2_3 moments 3, 15, 105, 945); 5 sigma: false alarm 6e-7.
  EXPECT_LT(std::abs(rep.a2), 5.0 * 0.73 / std::sqrt(n)) << "a2 = " << rep.a2;
  // KS distance of 3N components from N(0, T): 1.95/sqrt(3N) is the 0.1% critical value (T is
  // fitted, which only makes the test conservative); the equal-speed start has D ~ 0.1.
  EXPECT_LT(rep.ks, 1.95 / std::sqrt(3.0 * n)) << "KS = " << rep.ks;
  // Equal speeds at t = -50 relaxed: the speed distribution is no longer a delta.
  EXPECT_GT(rep.temperature, 0.0);
  // Amorphous: a crystal has Q6 >= 0.35 (sc) to 0.57 (fcc), a dense liquid a few hundredths
  // (measured 0.03-0.06 here: its bonds are correlated, so above the 1/sqrt(N_b) of independent
  // bonds); with few bonds (phi = 0.1) chance alone reaches 1.92/sqrt(N_b) with probability 1e-6.
  // At 0.465 crystallites nucleate (below), and a solid fraction f adds about f x 0.57 (fcc) to
  // Q6: the bound there is the liquid's 0.06 plus the most the solid-fraction check below allows
  // (0.25), still well under a crystal's 0.35. (One realisation, and round-off decides which:
  // the same seed gives 8% solid and Q6 < 0.1, or 13.5% and 0.119, with two force loops that
  // differ only in their summation order.)
  const BondOrder b = bond_order(sys, 1.3);
  EXPECT_DOUBLE_EQ(b.q6, rep.q6);
  const double liquid_q6 = std::max(0.1, 1.92 / std::sqrt(static_cast<double>(b.bonds)));
  EXPECT_LT(rep.q6, GetParam() < 0.4 ? liquid_q6 : 0.06 + 0.57 * 0.25);
  // Crystallites (ten Wolde criterion): none below freezing. At 0.465 the soft shell puts the
  // effective hard-sphere fraction near 0.57 (above melting, 0.545): crystallites begin to
  // nucleate during the 50 time units (measured: 8% and 13.5% solid-like grains); the state must still be
  // mostly amorphous, and the glassy/fluid verdict is reported.
  EXPECT_LT(rep.solid_fraction, GetParam() < 0.4 ? 0.02 : 0.25);
  std::printf("  phi %.3f: N %zu, T0 %.3f, a2 %.4f, KS %.4f, msd %.2f (%s), Q6 %.4f, solid %.3f, %.1f s\n",
              GetParam(), sys.grains.size(), rep.temperature, rep.a2, rep.ks, rep.msd,
              rep.fluid ? "fluid" : "glassy", rep.q6, rep.solid_fraction, rep.wall);
}

INSTANTIATE_TEST_SUITE_P(PaperDensities, Prepared, ::testing::Values(0.10, 0.30, 0.465));

// The elastic phase runs without the energy books (nothing checks them there; the production
// keeps books of its own), so without the guard's ledger, whose pass would cost nearly every
// step; the production keeps them as the scene asks, and the other parameters are the scene's.
TEST(StepParams, ThePreparationRunsWithoutTheBooks) {
  Scene s = reduced(0.30);
  for (const std::int64_t books : {1, 0}) {
    s.books = books;
    const StepParams prep = step_params(s, 7, 1, false), production = step_params(s, 7, 1, true);
    EXPECT_FALSE(prep.books);
    EXPECT_EQ(production.books, books != 0);
    EXPECT_FALSE(features_of(System{}, prep).books);
    EXPECT_EQ(prep.dt, production.dt);
    EXPECT_EQ(prep.xi, 0.0);
    EXPECT_EQ(production.xi, s.xi);
  }
}
