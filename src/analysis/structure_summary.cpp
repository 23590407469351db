// A run's structure tables read off for `analyze` (structure_summary.hpp).
#include "intrudermd/analysis/structure_summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "csv_table.hpp"
#include "intrudermd/analysis/seed_stats.hpp"
#include "intrudermd/base/errors.hpp"

namespace imd::analysis {

namespace fs = std::filesystem;

namespace {

// The columns of an ensemble table: t, a quantity, its standard error, the seeds of each row.
struct Column {
  std::vector<double> t, v, se, seeds;
};

Column read_column(const fs::path& p, const std::string& name) {
  auto c = csv_columns(p, {"t", name, name + "_se", "seeds"});
  if (c[0].empty()) throw InputError(p.string() + ": no rows");
  return {std::move(c[0]), std::move(c[1]), std::move(c[2]), std::move(c[3])};
}

std::size_t nearest_row(const std::vector<double>& t, double want) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (std::fabs(t[i] - want) < std::fabs(t[best] - want)) best = i;
  return best;
}

std::size_t seeds_of(double s) { return std::isfinite(s) && s > 0 ? static_cast<std::size_t>(s) : 0; }

TimedEstimate row(const Column& c, std::size_t i) {
  return {c.t[i], t_interval(c.v[i], c.se[i], seeds_of(c.seeds[i]))};
}

void read_msd(const fs::path& p, StructureSummary& s) {
  const Column c = read_column(p, "msd");
  s.msd = true;
  const double t_end = c.t.back();
  for (double want : {10.0, 50.0, 100.0, 200.0}) {
    if (want > t_end * (1 + 1e-9)) continue;
    s.msd_asked.push_back(want);
    s.msd_at.push_back(row(c, nearest_row(c.t, want)));
  }
  const std::size_t a = nearest_row(c.t, t_end / 10), b = c.t.size() - 1;
  if (a == b) return;
  if (!(c.v[a] > 0.0) || !(c.v[b] > 0.0))
    throw InputError(p.string() + ": column msd: not positive at t = " + std::to_string(c.t[a]) + " or " +
                     std::to_string(c.t[b]) + " (the late exponent needs its logarithm)");
  const double span = std::log(c.t[b] / c.t[a]);
  const double value = std::log(c.v[b] / c.v[a]) / span;
  const double se = std::hypot(c.se[a] / c.v[a], c.se[b] / c.v[b]) / span;
  s.late_exponent = t_interval(value, se, std::min(seeds_of(c.seeds[a]), seeds_of(c.seeds[b])));
  s.exponent_from = c.t[a];
  s.exponent_to = c.t[b];
}

void read_alpha2(const fs::path& p, StructureSummary& s) {
  const Column c = read_column(p, "alpha2");
  const auto peak = std::max_element(c.v.begin(), c.v.end());
  s.alpha2_peak = row(c, static_cast<std::size_t>(peak - c.v.begin()));
}

void read_crystal(const fs::path& p, StructureSummary& s) {
  const Column c = read_column(p, "solid_fraction");
  s.crystal = true;
  s.solid_first = row(c, 0);
  s.solid_last = row(c, c.t.size() - 1);
}

}  // namespace

StructureSummary structure_summary(const std::string& dir) {
  StructureSummary s;
  const fs::path msd = fs::path(dir) / "msd_ensemble.csv", crystal = fs::path(dir) / "crystal_ensemble.csv";
  if (fs::exists(msd)) {
    read_msd(msd, s);
    read_alpha2(msd, s);
  }
  if (fs::exists(crystal)) read_crystal(crystal, s);
  return s;
}

}  // namespace imd::analysis
