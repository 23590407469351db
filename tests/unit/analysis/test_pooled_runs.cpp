// Pooling the runs of one point: two seed sets of one protocol are one ensemble of all their seeds
// (the pooled mean and standard error are those computed from every seed at once), a seed given
// twice is refused, and a run of another window stays a point of its own.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"

namespace {

using imd::analysis::RunData;

struct MeanSe {
  double mean, se;
};

MeanSe mean_se(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  const double m = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  return {m, std::sqrt(ss / (n - 1.0) / n)};
}

// A run of `V` (per seed, steady V_s), `T` (per seed, T_s) and the per-seed series v[seed][row]
// and d2[seed][row] (squared transverse displacement), summarised as the ensemble files are.
RunData run(const char* dir, std::uint64_t first_id, const std::vector<double>& V,
            const std::vector<double>& T, const std::vector<std::vector<double>>& v,
            const std::vector<std::vector<double>>& d2, double from = 20.0) {
  RunData r;
  r.dir = dir;
  r.force = 3.0, r.phi = 0.1, r.k = 3.0, r.xi = 1.0, r.mu = 0.1, r.dt = 0.0005;
  r.box = {120.0, 15.0, 15.0};
  r.steady_from = from, r.steady_to = 60.0;
  for (std::size_t s = 0; s < V.size(); ++s) r.seed_ids.push_back(first_id + s);
  r.seed_V = V;
  r.seeds = V.size();
  const MeanSe mv = mean_se(V), mt = mean_se(T);
  r.V_s = mv.mean, r.V_s_se = mv.se, r.T_s = mt.mean, r.T_s_se = mt.se, r.a2 = 0.01;
  for (std::size_t i = 0; i < v.front().size(); ++i) {
    std::vector<double> vi, di;
    for (std::size_t s = 0; s < v.size(); ++s) vi.push_back(v[s][i]), di.push_back(d2[s][i]);
    const MeanSe a = mean_se(vi), b = mean_se(di);
    r.t.push_back(20.0 * static_cast<double>(i + 1));
    r.V.push_back(a.mean), r.V_se.push_back(a.se);
    r.d.push_back(std::sqrt(b.mean)), r.d_se.push_back(b.se / (2.0 * std::sqrt(b.mean)));
  }
  return r;
}

const std::vector<double> kV1{0.31, 0.45, 0.28, 0.40}, kV2{0.36, 0.52, 0.25};
const std::vector<double> kT1{2.7, 2.9, 2.8, 2.75}, kT2{2.6, 3.0, 2.85};
const std::vector<std::vector<double>> kv1{{0.2, 0.3}, {0.5, 0.4}, {0.1, 0.2}, {0.3, 0.5}},
    kv2{{0.4, 0.1}, {0.6, 0.7}, {0.2, 0.3}};
const std::vector<std::vector<double>> kd1{{1.0, 2.0}, {1.5, 3.5}, {0.5, 1.0}, {2.0, 2.5}},
    kd2{{0.8, 4.0}, {1.2, 2.2}, {3.0, 1.5}};

template <class T>
std::vector<T> joined(std::vector<T> a, const std::vector<T>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

TEST(PooledRuns, TwoSeedSetsOfOneProtocolAreOneEnsembleOfAllTheirSeeds) {
  const RunData all = run("all", 100, joined(kV1, kV2), joined(kT1, kT2), joined(kv1, kv2), joined(kd1, kd2));
  const auto out =
      imd::analysis::pooled_runs({run("A", 100, kV1, kT1, kv1, kd1), run("B", 200, kV2, kT2, kv2, kd2)});
  ASSERT_EQ(out.size(), 1u);
  const RunData& p = out.front();
  EXPECT_EQ(p.dir, "A + B");
  EXPECT_EQ(p.seeds, 7u);
  EXPECT_NEAR(p.V_s, all.V_s, 1e-14);
  EXPECT_NEAR(p.V_s_se, all.V_s_se, 1e-14);
  EXPECT_NEAR(p.T_s, all.T_s, 1e-14);
  EXPECT_NEAR(p.T_s_se, all.T_s_se, 1e-14);
  for (std::size_t i = 0; i < all.t.size(); ++i) {
    EXPECT_NEAR(p.V[i], all.V[i], 1e-14);
    EXPECT_NEAR(p.V_se[i], all.V_se[i], 1e-14);
    EXPECT_NEAR(p.d[i], all.d[i], 1e-14);
    EXPECT_NEAR(p.d_se[i], all.d_se[i], 1e-14);
  }
  EXPECT_EQ(p.seed_ids.size(), 7u);
}

TEST(PooledRuns, ASeedInBothRunsIsRefusedNamingThem) {
  try {
    imd::analysis::pooled_runs({run("A", 100, kV1, kT1, kv1, kd1), run("B", 103, kV2, kT2, kv2, kd2)});
    FAIL() << "shared seed 103 accepted";
  } catch (const imd::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("A and B"), std::string::npos) << what;
    EXPECT_NE(what.find("seed 103"), std::string::npos) << what;
  }
  // Even when the windows differ: the same trajectories would count twice.
  EXPECT_THROW(imd::analysis::pooled_runs(
                   {run("A", 100, kV1, kT1, kv1, kd1), run("B", 103, kV2, kT2, kv2, kd2, 15.0)}),
               imd::InputError);
}

TEST(PooledRuns, AnotherWindowOrAnotherForceStaysAPointOfItsOwn) {
  const auto windows = imd::analysis::pooled_runs(
      {run("A", 100, kV1, kT1, kv1, kd1), run("B", 200, kV2, kT2, kv2, kd2, 15.0)});
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_EQ(windows[0].dir, "A");
  EXPECT_EQ(windows[1].dir, "B");
  RunData other = run("B", 200, kV2, kT2, kv2, kd2);
  other.force = 10.0;
  EXPECT_EQ(imd::analysis::pooled_runs({run("A", 100, kV1, kT1, kv1, kd1), other}).size(), 2u);
}
