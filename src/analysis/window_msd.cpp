// The transverse mean-square displacement over a window, averaged over every time origin in it
// (seed_stats.hpp).
#include <algorithm>
#include <cmath>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/analysis/seed_stats.hpp"
#include "least_squares.hpp"

namespace imd::analysis {

namespace {

// Lags in samples on a log grid from 1 to max_lag, distinct.
std::vector<std::size_t> log_lags(std::size_t max_lag, double per_decade) {
  std::vector<std::size_t> out;
  for (int k = 0;; ++k) {
    const auto l = static_cast<std::size_t>(std::llround(std::pow(10.0, k / per_decade)));
    if (l > max_lag) break;
    if (out.empty() || l > out.back()) out.push_back(l);
  }
  if (!out.empty() && out.back() < max_lag) out.push_back(max_lag);
  return out;
}

// One seed's multi-origin msd at each lag over the rows [i0, i1].
std::vector<double> seed_msd(const std::vector<double>& y, const std::vector<double>& z, std::size_t i0,
                             std::size_t i1, const std::vector<std::size_t>& lags) {
  std::vector<double> out;
  for (std::size_t l : lags) {
    double s = 0.0;
    std::size_t n = 0;
    for (std::size_t i = i0; i + l <= i1; ++i, ++n) {
      const double a = y[i + l] - y[i], b = z[i + l] - z[i];
      s += a * a + b * b;
    }
    out.push_back(n ? s / static_cast<double>(n) : kNaN);
  }
  return out;
}

}  // namespace

WindowMsd window_msd(const std::vector<double>& t, const std::vector<std::vector<double>>& dy,
                     const std::vector<std::vector<double>>& dz, double t_from, double t_to,
                     double lags_per_decade, const ResampleOptions& o) {
  WindowMsd w;
  w.t_from = t_from, w.t_to = t_to;
  w.seeds = dy.size();
  if (dz.size() != dy.size())
    throw InputError("window msd: dy has " + std::to_string(dy.size()) + " seeds, dz " +
                     std::to_string(dz.size()));
  const auto i0 = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_from) - t.begin());
  const auto end = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t_to) - t.begin());
  if (w.seeds < 2 || end < i0 + 8) return w;
  const std::size_t i1 = end - 1;
  const double dt = (t[i1] - t[i0]) / static_cast<double>(i1 - i0);
  const std::vector<std::size_t> lags = log_lags((i1 - i0) / 2, lags_per_decade);
  if (lags.size() < 3) return w;
  SeedBlocks b;
  b.columns = lags.size();
  for (std::size_t s = 0; s < w.seeds; ++s) {
    if (dy[s].size() != t.size() || dz[s].size() != t.size())
      throw InputError("window msd: seed " + std::to_string(s) + " has rows other than t's");
    b.ids.push_back(s);
    b.values.push_back(seed_msd(dy[s], dz[s], i0, i1, lags));
  }
  std::vector<std::size_t> all(w.seeds);
  for (std::size_t s = 0; s < w.seeds; ++s) all[s] = s;
  const std::vector<double> m = column_means(b, all), se = column_se(b);
  for (std::size_t k = 0; k < lags.size(); ++k) {
    MsdPoint p;
    p.tau = dt * static_cast<double>(lags[k]);
    const double d = std::sqrt(m[k]);
    p.d_rms = t_interval(d, d > 0.0 ? 0.5 * se[k] / d : kNaN, w.seeds, o.level);  // delta method
    if (k > 0 && m[k] > 0.0 && m[k - 1] > 0.0)
      p.local_exponent = 0.5 * std::log(m[k] / m[k - 1]) / std::log(double(lags[k]) / double(lags[k - 1]));
    w.points.push_back(p);
  }
  // Late fit: the last decade of lags, or the last half of them if they span less.
  std::size_t first = lags.size() / 2;
  if (lags.back() >= 10 * lags.front())
    first = static_cast<std::size_t>(
        std::find_if(lags.begin(), lags.end(), [&](std::size_t l) { return 10 * l >= lags.back(); }) -
        lags.begin());
  first = std::min(first, lags.size() - 3);  // three lags at least
  w.late_from = w.points[first].tau;
  std::vector<double> lt;
  for (std::size_t k = first; k < lags.size(); ++k) lt.push_back(std::log(double(lags[k])));
  const Resampled r = resample_seeds(
      b,
      [&](const SeedSample& ss) {
        const std::vector<double>& mm = ss.mean;
        std::vector<double> ly;
        for (std::size_t k = first; k < lags.size(); ++k)
          ly.push_back(mm[k] > 0.0 ? 0.5 * std::log(mm[k]) : kNaN);
        return std::vector<double>{detail::ols_slope(lt, ly).b};
      },
      o);
  w.method = r.method;
  if (r.ok) w.late_exponent = r.params[0];
  w.caged = w.points.back().d_rms.value < 1.0;  // lengths are in grain diameters
  w.ok = r.ok;
  return w;
}

}  // namespace imd::analysis
