// Validation: fast head-on impacts under the adaptive guard (integration.guard = 2) against the
// exact restitution of the contact law. Friction acts on the whole relative velocity with
// |F_f| = mu |F_n|, so a head-on impact is inelastic with e = sqrt((1 - mu) / (1 + mu)) (MODEL.md,
// "Traps"), for grain and intruder pairs alike. The unit test (test_step_guard) tries 3 speeds x
// 8 entry phases; this scans 10 speeds from 15 to 200 x 32 entry phases x k = 0, 3, 5 (960
// impacts) at the paper's dt = 0.0005, and the books (the residual against its bound) through
// every step.
//
// Requirement: outgoing relative speed within 1% of e u. The runs are deterministic (no noise),
// so there is no sampling error and no false-alarm rate beyond the build: the guard's defaults
// were chosen with a worst error of 0.63% on a similar scan, so the 1% threshold leaves a factor
// 1.6 for other entry phases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "intrudermd/engine/books_check.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

using namespace imd;

TEST(Validation, FastImpactsKeepTheExactRestitutionAtEveryPhaseAndSpeed) {
  const double mu = 0.1, dt = 0.0005, e = std::sqrt((1.0 - mu) / (1.0 + mu));
  for (const double k : {0.0, 3.0, 5.0}) {
    double worst = 0.0, worst_books = 0.0, worst_u = 0.0;
    for (const double u : {15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 70.0, 100.0, 150.0, 200.0}) {
      for (int m = 0; m < 32; ++m) {
        StepParams p;
        p.dt = dt;
        p.xi = 0.0;
        p.threads = 1;
        p.guard = Guard::Adapt;
        Simulation sim(test::head_on_pair(k, mu, u, m / 32.0, dt), p);
        for (std::int64_t n = 0; n < test::head_on_steps(u, dt); ++n) {
          ASSERT_NO_THROW(sim.advance(1)) << "k " << k << " u " << u << " phase " << m;
          const BooksCheck b = check_books(sim, sim.total_energy(), 2e-3);
          worst_books = std::max(worst_books, std::abs(b.residual) / b.tolerance);
        }
        const System& y = sim.system();
        const double out = (k > 0.0 ? y.intruder.v[0] : y.grains.vx[1]) - y.grains.vx[0];
        const double err = std::abs(out / (e * u) - 1.0);
        if (err > worst) worst = err, worst_u = u;
        EXPECT_LT(err, 0.01) << "k " << k << " u " << u << " phase " << m / 32.0;
      }
    }
    std::printf(
        "  k %.0f: worst restitution error %.3f%% (at u = %.0f), worst books |residual| / bound %.2f\n", k,
        100.0 * worst, worst_u, worst_books);
    EXPECT_LT(worst_books, 1.0) << "k " << k;
  }
}
