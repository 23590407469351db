// The box in the analysis: runs in different boxes never share a fit, the box is read from the
// run's scene (or its summary), and V_s(F) is compared across box lengths with local exponents
// whose values and errors are known.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/scene.hpp"
#include "support.hpp"

using namespace imd;
using namespace imd::analysis;
namespace fs = std::filesystem;

namespace {

const analysis::Box kShort{30.0, 15.0, 15.0}, kLong{120.0, 15.0, 15.0};

// V_s(F) of the crossover form with crossover force Fc, exact, 1% errors, in `box`.
std::vector<RunData> crossover_runs(const analysis::Box& box, double Fc, double phi = 0.3) {
  std::vector<RunData> out;
  for (double F : {1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0, 2500.0}) {
    RunData r;
    r.phi = phi, r.k = 3.0, r.xi = 1.0, r.box = box, r.force = F;
    r.V_s = crossover_model(F, Fc, 5.0, 1.0, 0.5, 2.0);
    r.V_s_se = 0.01 * r.V_s;
    out.push_back(r);
  }
  return out;
}

std::vector<RunData> joined(std::vector<RunData> a, const std::vector<RunData>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

TEST(BoxGroups, RunsAtAnotherTimeStepGetTheirOwnFit) {
  // A time-step check: the same (phi, k, xi, box) at dt 0.0005 and 0.00025 with different V_s(F)
  // (as if the step moved it). Pooled, the fits would mix the two; kept apart, each is exact and
  // the V_s at one force can be compared.
  std::vector<RunData> coarse = crossover_runs(kShort, 100.0), fine = crossover_runs(kShort, 150.0);
  for (auto& r : coarse) r.dt = 0.0005;
  for (auto& r : fine) r.dt = 0.00025;
  const auto groups = force_groups(joined(coarse, fine));
  ASSERT_EQ(groups.size(), 2u);
  std::vector<double> dts{groups[0].dt, groups[1].dt};
  std::sort(dts.begin(), dts.end());
  EXPECT_EQ(dts, (std::vector<double>{0.00025, 0.0005}));
  for (const auto& g : groups) {
    ASSERT_EQ(g.runs.size(), 8u);
    for (auto* r : g.runs) EXPECT_EQ(r->dt, g.dt);
    ASSERT_TRUE(g.free.ok);
    const double Fc = g.dt == 0.0005 ? 100.0 : 150.0;
    EXPECT_NEAR(g.free.F_cross.value, Fc, 1e-3 * Fc);
    EXPECT_LT(g.free.q.chi2, 1e-6);
  }
  // Runs without a scene (dt unknown) stay one group, as before.
  EXPECT_EQ(force_groups(crossover_runs(kShort, 100.0)).size(), 1u);
}

TEST(BoxGroups, OneSeedRunsAreKeptButLeftOutOfTheWeightedFits) {
  // The exact crossover data plus two runs of one seed (no standard error, NaN as read from
  // null) far off the law: they stay in the group and out of every weighted fit, which stays exact.
  std::vector<RunData> runs = crossover_runs(kShort, 100.0);
  for (double F : {5.0, 50.0}) {
    RunData r = runs[0];
    r.force = F, r.V_s = 10.0 * crossover_model(F, 100.0, 5.0, 1.0, 0.5, 2.0), r.V_s_se = kNaN, r.seeds = 1;
    runs.push_back(r);
  }
  const auto groups = force_groups(runs);
  ASSERT_EQ(groups.size(), 1u);
  const ForceGroup& g = groups[0];
  EXPECT_EQ(g.runs.size(), 10u);
  ASSERT_EQ(g.unweighted.size(), 2u);
  EXPECT_EQ(g.unweighted[0]->force, 5.0);
  ASSERT_TRUE(g.free.ok);
  EXPECT_NEAR(g.free.F_cross.value, 100.0, 1e-1);
  EXPECT_LT(g.free.q.chi2, 1e-6);
  EXPECT_EQ(g.free.q.dof, 8 - 4);
  // A group whose every run has one seed: no fit at all, and no error.
  std::vector<RunData> single = crossover_runs(kShort, 100.0);
  for (auto& r : single) r.V_s_se = kNaN, r.seeds = 1;
  const auto only = force_groups(single);
  ASSERT_EQ(only.size(), 1u);
  EXPECT_EQ(only[0].unweighted.size(), 8u);
  EXPECT_FALSE(only[0].free.ok);
  EXPECT_FALSE(only[0].fixed.ok);
  EXPECT_FALSE(only[0].mobility.found);
}

TEST(BoxGroups, RunsInAnotherBoxLengthGetTheirOwnFit) {
  // The same (phi, k, xi) in two boxes with different crossovers: merged, neither fit would be
  // exact; kept apart, each recovers its own F_cross.
  const std::vector<RunData> runs = joined(crossover_runs(kShort, 100.0), crossover_runs(kLong, 400.0));
  const auto groups = force_groups(runs);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].box, kShort);
  EXPECT_EQ(groups[1].box, kLong);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(groups[i].runs.size(), 8u);
    for (auto* r : groups[i].runs) EXPECT_EQ(r->box, groups[i].box);
    ASSERT_TRUE(groups[i].free.ok);
    EXPECT_NEAR(groups[i].free.F_cross.value, i ? 400.0 : 100.0, 1e-3 * (i ? 400.0 : 100.0));
    EXPECT_NEAR(groups[i].free.large_exponent.value, 0.5, 1e-5);
    EXPECT_LT(groups[i].free.q.chi2, 1e-6);
  }
}

TEST(BoxGroups, RunsInOneBoxFromTwoSweepsShareOneFit) {
  // One box swept in two parts (say, low and high forces): one group, one fit over all forces.
  std::vector<RunData> a = crossover_runs(kShort, 100.0), b;
  b.assign(a.begin() + 4, a.end());
  a.resize(4);
  for (auto& r : b) r.box = {30.0000001, 15.0, 15.0};  // written through another path: the same box
  const auto groups = force_groups(joined(a, b));
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].runs.size(), 8u);
  EXPECT_NEAR(groups[0].free.F_cross.value, 100.0, 0.1);
  // A different cross-section is another box too.
  std::vector<RunData> c = crossover_runs({30.0, 20.0, 20.0}, 100.0);
  EXPECT_EQ(force_groups(joined(crossover_runs(kShort, 100.0), c)).size(), 2u);
}

TEST(BoxGroups, TemperatureAndDivergenceSetsSplitByBox) {
  std::vector<RunData> runs;
  for (const analysis::Box& box : {kShort, kLong})
    for (double xi : {0.5, 1.0, 2.0}) {
      RunData r;
      r.phi = 0.3, r.k = 0.0, r.force = 0.0, r.xi = xi, r.box = box;
      r.T_s = (box == kShort ? 1.0 : 2.0) * std::pow(xi, 4.0 / 3.0), r.T_s_se = 0.01 * r.T_s;
      runs.push_back(r);
    }
  const auto tg = temperature_groups(runs);
  ASSERT_EQ(tg.size(), 2u);
  for (const auto& g : tg) {
    EXPECT_EQ(g.runs.size(), 3u);
    EXPECT_NEAR(g.fit.beta.value, 4.0 / 3.0, 1e-6);
    EXPECT_NEAR(g.fit.A.value, g.box == kShort ? 1.0 : 2.0, 1e-6);
  }

  // Four phi in each box, V = mu F exactly (so mu is exact): one divergence set per box, each with
  // its four points and its own prefactor C.
  std::vector<RunData> pulled;
  for (const analysis::Box& box : {kShort, kLong})
    for (double phi : {0.1, 0.2, 0.3, 0.4}) {
      const double mu = std::pow(0.48 - phi, 1.75) / (box == kShort ? 2.0 : 3.0);
      for (RunData r : crossover_runs(box, 1.0, phi)) {
        r.V_s = mu * r.force, r.V_s_se = 0.01 * r.V_s;
        pulled.push_back(r);
      }
    }
  const auto groups = force_groups(pulled);
  ASSERT_EQ(groups.size(), 8u);
  const auto sets = divergence_sets(groups, 0.48);
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].box, kShort);
  EXPECT_EQ(sets[1].box, kLong);
  for (const auto& d : sets) {
    EXPECT_EQ(d.phi.size(), 4u);
    ASSERT_TRUE(d.fixed.ok);
    EXPECT_NEAR(d.fixed.gamma.value, 1.75, 1e-6);
  }
  EXPECT_NEAR(sets[0].fixed.C.value, 2.0, 1e-5);
  EXPECT_NEAR(sets[1].fixed.C.value, 3.0, 1e-5);
}

TEST(BoxLengths, LocalSlopeOfAnExactPowerLawAndItsError) {
  // V = 2 F^0.7 exactly, 3% and 4% errors: the slope is 0.7 and its error the quadrature sum of
  // the relative errors over ln(F2/F1).
  const double F1 = 100, F2 = 300, V1 = 2 * std::pow(F1, 0.7), V2 = 2 * std::pow(F2, 0.7);
  const LocalSlope s = local_slope(F1, V1, 0.03 * V1, F2, V2, 0.04 * V2);
  EXPECT_NEAR(s.slope.value, 0.7, 1e-12);
  EXPECT_NEAR(s.slope.se, 0.05 / std::log(3.0), 1e-12);
  EXPECT_NEAR(s.slope.hi - s.slope.lo, 2 * 1.959963985 * s.slope.se, 1e-8);  // no seed counts: known errors
  EXPECT_TRUE(std::isinf(s.slope.dof));
  // 8 seeds at F1, 4 at F2: the parts 3^2 and 4^2 (in 1e-4 / ln^2 3) with 7 and 3 dof,
  // Welch-Satterthwaite 25^2 / (9^2/7 + 16^2/3) = 6.4496 dof, t quantile 2.40615 (scipy).
  const LocalSlope st = local_slope(F1, V1, 0.03 * V1, F2, V2, 0.04 * V2, 0.95, 8, 4);
  EXPECT_NEAR(st.slope.dof, 625.0 / (81.0 / 7.0 + 256.0 / 3.0), 1e-9);
  EXPECT_NEAR(st.slope.hi - st.slope.lo, 2 * 2.4061504961 * st.slope.se, 1e-8);
  // Both 4 seeds: the Satterthwaite dof (near 6) are capped at 3, the seeds being shared.
  const LocalSlope s4 = local_slope(F1, V1, 0.03 * V1, F2, V2, 0.04 * V2, 0.95, 4, 4);
  EXPECT_DOUBLE_EQ(s4.slope.dof, 3.0);
  EXPECT_NEAR(s4.slope.hi - s4.slope.lo, 2 * 3.1824463053 * s4.slope.se, 1e-8);
  // A V_s that is not positive has no logarithm: no slope, not a wrong one.
  EXPECT_TRUE(std::isnan(local_slope(F1, -0.01, 0.02, F2, V2, 0.1).slope.value));
  EXPECT_TRUE(std::isnan(local_slope(F1, V1, 0.1, F2, 0.0, 0.1).slope.value));
}

TEST(BoxLengths, FamiliesCompareTheSameForcesAcrossLengths) {
  // Lx = 30: V = F^0.9 at every force of crossover_runs; Lx = 60 and 120: V = 1.5 F^0.5 at
  // 10 ... 2500 (the wake sweeps' forces). A box of another cross-section stays out.
  auto power = [](const analysis::Box& box, std::vector<double> forces, double A, double b) {
    std::vector<RunData> out;
    for (double F : forces) {
      RunData r;
      r.phi = 0.3, r.k = 3.0, r.xi = 1.0, r.box = box, r.force = F;
      r.V_s = A * std::pow(F, b), r.V_s_se = 0.02 * r.V_s;
      out.push_back(r);
    }
    return out;
  };
  const std::vector<double> all{1, 3, 10, 30, 100, 300, 1000, 2500}, wake{10, 30, 100, 300, 1000, 2500};
  std::vector<RunData> runs = power(kShort, all, 1.0, 0.9);
  runs = joined(runs, power({60.0, 15.0, 15.0}, wake, 1.5, 0.5));
  runs = joined(runs, power(kLong, wake, 1.5, 0.5));
  runs = joined(runs, power({60.0, 20.0, 20.0}, wake, 1.5, 0.5));
  const auto groups = force_groups(runs);
  ASSERT_EQ(groups.size(), 4u);
  const auto fam = box_families(groups);
  ASSERT_EQ(fam.size(), 1u);
  const BoxFamily& f = fam[0];
  EXPECT_EQ(f.Ly, 15.0);
  ASSERT_EQ(f.lengths.size(), 3u);
  EXPECT_EQ(f.lengths[0].Lx, 30.0);
  EXPECT_EQ(f.lengths[1].Lx, 60.0);
  EXPECT_EQ(f.lengths[2].Lx, 120.0);
  EXPECT_EQ(f.forces, wake);  // 1 and 3 are in one box only
  for (const auto& l : f.lengths) {
    const double b = l.Lx == 30.0 ? 0.9 : 0.5;
    ASSERT_EQ(l.slopes.size(), l.group->runs.size() - 1);
    for (const auto& s : l.slopes) {
      EXPECT_NEAR(s.slope.value, b, 1e-12) << l.Lx << " " << s.F_lo;
      EXPECT_NEAR(s.slope.se, std::sqrt(2.0) * 0.02 / std::log(s.F_hi / s.F_lo), 1e-12);
    }
  }
  // Consecutive forces of each box: 1 -> 3 in the short box, 10 -> 30 first in the long ones.
  EXPECT_EQ(f.lengths[0].slopes.front().F_lo, 1.0);
  EXPECT_EQ(f.lengths[2].slopes.front().F_lo, 10.0);
  EXPECT_EQ(f.lengths[2].slopes.back().F_hi, 2500.0);
  // One length only: nothing to compare.
  EXPECT_TRUE(box_families(force_groups(power(kShort, all, 1.0, 0.9))).empty());
}

TEST(BoxLengths, TextAndFileTag) {
  EXPECT_EQ(box_text(kLong), "120 x 15 x 15");
  EXPECT_EQ(box_tag(kLong), "L120x15x15");
  EXPECT_EQ(box_tag({70.0, 30.0, 30.0}), "L70x30x30");
  EXPECT_EQ(box_text(kNoBox), "box unknown");
}

namespace {

// A run directory with a summary (box in it or not) and, when asked, the resolved scene.
fs::path run_dir(const std::string& tag, const analysis::Box* scene_box, const std::string& summary_box) {
  const fs::path d = test::scratch_dir(tag);
  fs::remove_all(d);
  fs::create_directories(d);
  if (scene_box) {
    Scene s = default_scene();
    s.box = *scene_box;
    s.phi = 0.3;
    std::ofstream(d / "scene.toml") << to_toml(s);
  }
  std::ofstream(d / "run.json") << "{}\n";  // a complete result has its run.json
  std::ofstream(d / "summary.json")
      << "{\n  \"intruder_k\": 3,\n  \"phi\": 0.3,\n"
      << summary_box << "  \"force\": 10,\n  \"seeds\": 4,\n  \"V_s\": 1.0,\n  \"V_s_se\": 0.01\n}\n";
  std::ofstream e(d / "ensemble.csv");
  e << "t,V_mean,V_se,d_rms,d_rms_se,T_mean,T_se,seeds\n0,0,0,0,0,1,0,4\n0.5,1,0.1,0.1,0.01,1,0,4\n";
  return d;
}

}  // namespace

TEST(BoxReader, BoxFromTheSceneElseTheSummaryElseAnError) {
  {
    const fs::path d = run_dir("box_scene", &kLong, "");
    EXPECT_EQ(read_run(d.string()).box, kLong);
    fs::remove_all(d);
  }
  {
    // The scene wins: it is what the run was made from.
    const fs::path d = run_dir("box_both", &kLong, "  \"box\": [30, 15, 15],\n");
    EXPECT_EQ(read_run(d.string()).box, kLong);
    fs::remove_all(d);
  }
  {
    const fs::path d = run_dir("box_summary", nullptr, "  \"box\": [60, 15, 15.5],\n");
    EXPECT_EQ(read_run(d.string()).box, (analysis::Box{60.0, 15.0, 15.5}));
    fs::remove_all(d);
  }
  auto error_of = [](const fs::path& d) -> std::string {
    try {
      read_run(d.string());
    } catch (const InputError& e) { return e.what(); }
    return "";
  };
  {
    const fs::path d = run_dir("box_none", nullptr, "");
    const std::string e = error_of(d);
    EXPECT_NE(e.find((d / "summary.json").string()), std::string::npos) << e;
    EXPECT_NE(e.find("\"box\""), std::string::npos) << e;
    EXPECT_NE(e.find("scene.toml"), std::string::npos) << e;
    fs::remove_all(d);
  }
  for (const char* bad : {"  \"box\": [60, 15],\n", "  \"box\": [60, -15, 15],\n", "  \"box\": null,\n"}) {
    const fs::path d = run_dir("box_bad", nullptr, bad);
    const std::string e = error_of(d);
    EXPECT_NE(e.find("summary.json: key \"box\" must be three positive edges"), std::string::npos)
        << bad << e;
    fs::remove_all(d);
  }
}
