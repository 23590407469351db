// Gathers the statistics over seeds for one analysis (seed_stats.hpp): computation only, the
// writers are in seed_report.cpp.
#include <algorithm>
#include <cmath>

#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis {

namespace {

bool same(double a, double b) { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(a)); }
bool same_box(const Box& a, const Box& b) { return same(a[0], b[0]) && same(a[1], b[1]) && same(a[2], b[2]); }
bool same_xi(double a, double b) { return (!std::isfinite(a) && !std::isfinite(b)) || same(a, b); }

// Every pair of groups at one (k, xi, box) and two phi, both with crossovers.
std::vector<SeedAnalysis::Ratio> ratios_of(const std::vector<SeedGroupStats>& gs, double level) {
  std::vector<SeedAnalysis::Ratio> out;
  for (const auto& a : gs)
    for (const auto& b : gs) {
      const ForceGroup &ga = *a.group, &gb = *b.group;
      if (!(ga.phi < gb.phi) || !same(ga.k, gb.k) || !same_xi(ga.xi, gb.xi) || !same_box(ga.box, gb.box))
        continue;
      if (a.crossovers.empty() || b.crossovers.empty()) continue;
      SeedAnalysis::Ratio r{&a, &b, crossover_ratios(a, b, level)};
      for (const auto& c : r.ratios) {
        if (!std::isfinite(c.ratio.value)) continue;
        r.lo = std::isfinite(r.lo) ? std::min(r.lo, c.ratio.value) : c.ratio.value;
        r.hi = std::isfinite(r.hi) ? std::max(r.hi, c.ratio.value) : c.ratio.value;
      }
      if (!r.ratios.empty()) out.push_back(std::move(r));
    }
  return out;
}

SeedAnalysis::Displacement displacement_of(const RunData& r, const ResampleOptions& o) {
  SeedAnalysis::Displacement d;
  d.run = &r;
  if (r.t.empty()) return d;
  d.t_end = r.t.back();
  const std::size_t n = r.seed_V.empty() ? r.seeds : r.seed_V.size();
  d.d_end = t_interval(r.d.back(), r.d_se.back(), n, o.level);
  if (!r.seed_r2.empty()) {
    BootstrapOptions bo;
    bo.level = o.level;
    d.exponent = bootstrap_late_exponent(r.t, r.seed_r2, std::nullopt, bo);
  }
  if (!r.seed_dy.empty() && std::isfinite(r.steady_from))
    d.window = window_msd(r.t, r.seed_dy, r.seed_dz, r.steady_from,
                          std::isfinite(r.steady_to) ? r.steady_to : r.t.back(), 8, o);
  return d;
}

}  // namespace

SeedAnalysis seed_analysis(const std::vector<RunData>& runs, const std::vector<ForceGroup>& groups,
                           const std::vector<DivergenceSet>& divergence, const ResampleOptions& o) {
  SeedAnalysis a;
  for (const auto& g : groups)
    if (g.runs.size() >= 2) a.groups.push_back(seed_group_stats(g, o));
  a.ratios = ratios_of(a.groups, o.level);
  a.across_phi = crossovers_across_phi(a.groups, o.level);
  for (const auto& d : divergence)
    a.divergence.push_back({&d, joint_region(d.free, o.level), divergence_by_range(d, 4, o.level)});
  for (const auto& r : runs)
    if (r.k > 0.0) a.displacements.push_back(displacement_of(r, o));
  return a;
}

}  // namespace imd::analysis
