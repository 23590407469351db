// Pooling the runs of one point: the seeds of two ensembles of the same protocol are one ensemble.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"

namespace imd::analysis {

namespace {

long key_of(double v, double scale) { return std::isfinite(v) ? std::lround(v * scale) : -1; }

// A mean and its standard error over n seeds (se = s / sqrt(n), s the sample deviation).
struct Moments {
  double n = 0.0, mean = 0.0, se = 0.0;
};

// The mean and standard error of the union of two sets of seeds, from each set's own: the
// pooled sample variance is the within-set sums of squares plus the spread of the set means.
Moments pooled(const Moments& a, const Moments& b) {
  if (a.n == 0.0) return b;
  const double n = a.n + b.n;
  const double mean = (a.n * a.mean + b.n * b.mean) / n;
  const auto squares = [mean](const Moments& m) {
    const double s2 = std::isfinite(m.se) ? m.se * m.se * m.n : 0.0;  // one seed: no spread of its own
    return (m.n - 1.0) * s2 + m.n * (m.mean - mean) * (m.mean - mean);
  };
  return {n, mean, std::sqrt((squares(a) + squares(b)) / (n - 1.0) / n)};
}

// Whether b's seeds join a's (one protocol: the same steady window and series times), or b stays
// a point of its own (another window: an independent estimate of the same V_s, as a second seed
// set is); InputError when they share a seed, for then they are not independent at all.
bool poolable(const RunData& a, const RunData& b) {
  const std::set<std::uint64_t> ids(a.seed_ids.begin(), a.seed_ids.end());
  for (std::uint64_t id : b.seed_ids)
    if (ids.count(id))
      throw InputError(a.dir + " and " + b.dir + " are the same point with seed " + std::to_string(id) +
                       " in both: not independent samples; pass one of them (or give the other "
                       "seeds of its own: seeds.base)");
  if (a.seed_V.empty() || b.seed_V.empty()) return false;  // no seeds.csv: nothing to pool from
  if (key_of(a.steady_from, 1e6) != key_of(b.steady_from, 1e6) ||
      key_of(a.steady_to, 1e6) != key_of(b.steady_to, 1e6) || a.t.size() != b.t.size())
    return false;
  for (std::size_t i = 0; i < a.t.size(); ++i)
    if (std::fabs(a.t[i] - b.t[i]) > 1e-6 * std::max(1.0, std::fabs(a.t[i]))) return false;
  return true;
}

// b's seeds added to a's.
void add_seeds(RunData& a, const RunData& b) {
  const double na = static_cast<double>(a.seed_V.size()), nb = static_cast<double>(b.seed_V.size());
  a.dir += " + " + b.dir;
  a.seed_ids.insert(a.seed_ids.end(), b.seed_ids.begin(), b.seed_ids.end());
  a.seed_V.insert(a.seed_V.end(), b.seed_V.begin(), b.seed_V.end());
  double sum = 0.0;
  for (double v : a.seed_V) sum += v;
  a.V_s = sum / static_cast<double>(a.seed_V.size());
  double ss = 0.0;
  for (double v : a.seed_V) ss += (v - a.V_s) * (v - a.V_s);
  const double n = static_cast<double>(a.seed_V.size());
  a.V_s_se = std::sqrt(ss / (n - 1.0) / n);
  const Moments T = pooled({na, a.T_s, a.T_s_se}, {nb, b.T_s, b.T_s_se});
  a.T_s = T.mean, a.T_s_se = T.se;
  a.a2 = (na * a.a2 + nb * b.a2) / n;
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    const Moments v = pooled({na, a.V[i], a.V_se[i]}, {nb, b.V[i], b.V_se[i]});
    a.V[i] = v.mean, a.V_se[i] = v.se;
    // d_rms is sqrt of the mean d^2 over seeds, its error by the delta method: pool the d^2.
    const Moments d2 = pooled({na, a.d[i] * a.d[i], 2.0 * a.d[i] * a.d_se[i]},
                              {nb, b.d[i] * b.d[i], 2.0 * b.d[i] * b.d_se[i]});
    a.d[i] = std::sqrt(d2.mean);
    a.d_se[i] = a.d[i] > 0.0 ? d2.se / (2.0 * a.d[i]) : 0.0;
  }
  a.seeds = a.seed_V.size();
  a.seed_r2.insert(a.seed_r2.end(), b.seed_r2.begin(), b.seed_r2.end());
  a.seed_dy.insert(a.seed_dy.end(), b.seed_dy.begin(), b.seed_dy.end());
  a.seed_dz.insert(a.seed_dz.end(), b.seed_dz.begin(), b.seed_dz.end());
  a.final_states.insert(a.final_states.end(), b.final_states.begin(), b.final_states.end());
  a.fields.insert(a.fields.end(), b.fields.begin(), b.fields.end());
  a.cloud.clear();
}

}  // namespace

std::vector<RunData> pooled_runs(std::vector<RunData> runs) {
  using Key = std::tuple<long, long, long, long, long, long, long, long, long>;
  std::map<Key, std::vector<std::size_t>> at;  // the point's runs in `out`
  std::vector<RunData> out;
  out.reserve(runs.size());
  for (RunData& r : runs) {
    const Key key{key_of(r.phi, 1e4),    key_of(r.k, 1e3),      key_of(r.xi, 1e4),
                  key_of(r.mu, 1e4),     key_of(r.box[0], 1e3), key_of(r.box[1], 1e3),
                  key_of(r.box[2], 1e3), key_of(r.dt, 1e9),     key_of(r.force, 1e6)};
    std::vector<std::size_t>& same = at[key];
    bool joined = false;
    for (std::size_t i : same)  // every earlier run of the point is checked for shared seeds
      if (poolable(out[i], r) && !joined) add_seeds(out[i], r), joined = true;
    if (!joined) {
      same.push_back(out.size());
      out.push_back(std::move(r));
    }
  }
  return out;
}

}  // namespace imd::analysis
