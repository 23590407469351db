// The progress line's numbers: the share done counts every unit, the rate and the time left only
// the work of this session (a resumed run must not claim the earlier session's work as speed).
#include <gtest/gtest.h>

#include "intrudermd/ensemble/progress.hpp"

using namespace imd;

TEST(Progress, ResumedWorkCountsAsDoneButNotAsSpeed) {
  // Two units of 1e6 particle-steps each: t from -1 to 1 at dt 0.01 with 5000 particles.
  const ProgressUnit u{-1.0, 1.0, 0.01, 5000.0};
  ASSERT_DOUBLE_EQ(u.work(), 1e6);
  Progress p("test", {u, u, u, u}, 30.0, true);
  p.done(0);          // finished in an earlier session
  p.update(1, 0.0);   // resumed from its checkpoint at t = 0 (half done before)
  p.update(1, 0.5);   // a quarter of it done now
  p.update(2, -1.0);  // starts afresh
  p.update(2, 0.0);   // half of it done now
  Progress::Figures f = p.figures(10.0);
  EXPECT_EQ(f.done, 1u);
  EXPECT_EQ(f.units, 4u);
  EXPECT_DOUBLE_EQ(f.fraction, (1.0 + 0.75 + 0.5) / 4.0);
  EXPECT_DOUBLE_EQ(f.rate, (0.25e6 + 0.5e6) / 10.0);                    // this session only
  EXPECT_DOUBLE_EQ(f.eta, (4e6 - 2.25e6) / ((0.25e6 + 0.5e6) / 10.0));  // the work left at that rate
  p.done(1);
  f = p.figures(10.0);
  EXPECT_EQ(f.done, 2u);
  EXPECT_DOUBLE_EQ(f.rate, (0.5e6 + 0.5e6) / 10.0);
}

TEST(Progress, NothingRunYetHasNoEta) {
  Progress p("test", {ProgressUnit{0.0, 1.0, 0.1, 10.0}}, 30.0, true);
  EXPECT_LT(p.figures(5.0).eta, 0.0);
  p.update(0, 0.0);
  EXPECT_LT(p.figures(5.0).eta, 0.0);  // the baseline alone is no progress
  p.update(0, 0.5);
  EXPECT_DOUBLE_EQ(p.figures(5.0).eta, 5.0);
}
