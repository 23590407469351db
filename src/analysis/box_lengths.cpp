// V_s(F) side by side in boxes that differ only in their length along the force (analysis.hpp):
// the check of whether the large-F branch is the intruder running into its own periodic wake.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis {

namespace {

long key_of(double v, double scale) { return std::isfinite(v) ? std::lround(v * scale) : -1; }

// Forces of two runs are one force when they agree to well below any sweep's spacing.
bool same_force(double a, double b) {
  return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b));
}

}  // namespace

LocalSlope local_slope(double F1, double V1, double se1, double F2, double V2, double se2, double level,
                       std::size_t seeds1, std::size_t seeds2) {
  LocalSlope s;
  s.F_lo = F1, s.F_hi = F2;
  if (!(V1 > 0.0) || !(V2 > 0.0) || !(F1 > 0.0) || !(F2 > 0.0) || F1 == F2) return s;
  const double lf = std::log(F2 / F1);
  s.slope.value = std::log(V2 / V1) / lf;
  s.slope.se = std::hypot(se1 / V1, se2 / V2) / std::fabs(lf);
  double dof = INFINITY;
  if (seeds1 >= 2 && seeds2 >= 2) {
    // The two forces' parts, each with its seeds' dof; one sweep's forces share their seeds, so
    // no more than the larger set's n - 1.
    const double v1 = std::pow(se1 / V1, 2), v2 = std::pow(se2 / V2, 2);
    const double n1 = static_cast<double>(seeds1), n2 = static_cast<double>(seeds2);
    dof = std::min(satterthwaite_dof({v1, v2}, {n1 - 1.0, n2 - 1.0}), std::max(n1, n2) - 1.0);
  }
  s.slope = t_interval_dof(s.slope.value, s.slope.se, dof, level);
  return s;
}

std::vector<BoxFamily> box_families(const std::vector<ForceGroup>& groups, double level) {
  // Only boxes with known edges can be compared; a missing box is no length.
  // Lengths at one time step: groups at two time steps are a time-step check, not two boxes.
  std::map<std::tuple<long, long, long, long, long, long>, BoxFamily> by;
  for (const auto& g : groups) {
    if (!std::isfinite(g.box[0]) || g.runs.empty()) continue;
    BoxFamily& f = by[{key_of(g.phi, 1e4), key_of(g.k, 1e3), key_of(g.xi, 1e4), key_of(g.box[1], 1e3),
                       key_of(g.box[2], 1e3), key_of(g.dt, 1e9)}];
    f.phi = g.phi, f.k = g.k, f.xi = g.xi, f.Ly = g.box[1], f.Lz = g.box[2];
    BoxLength l;
    l.Lx = g.box[0];
    l.group = &g;
    for (std::size_t i = 0; i + 1 < g.runs.size(); ++i) {
      const RunData &a = *g.runs[i], &b = *g.runs[i + 1];
      l.slopes.push_back(
          local_slope(a.force, a.V_s, a.V_s_se, b.force, b.V_s, b.V_s_se, level, a.seeds, b.seeds));
    }
    f.lengths.push_back(std::move(l));
  }
  std::vector<BoxFamily> out;
  for (auto& [key, f] : by) {
    if (f.lengths.size() < 2) continue;
    std::sort(f.lengths.begin(), f.lengths.end(),
              [](const BoxLength& a, const BoxLength& b) { return a.Lx < b.Lx; });
    // (force, length index): a group may hold one force twice (two sweeps of one box), so the
    // lengths that have a force are counted, not its runs.
    std::vector<std::pair<double, std::size_t>> all;
    for (std::size_t l = 0; l < f.lengths.size(); ++l)
      for (auto* r : f.lengths[l].group->runs) all.push_back({r->force, l});
    std::sort(all.begin(), all.end());
    for (std::size_t i = 0; i < all.size();) {
      std::size_t j = i, lengths = 0;
      for (; j < all.size() && same_force(all[j].first, all[i].first); ++j)
        lengths += j == i || all[j].second != all[j - 1].second;
      if (lengths >= 2) f.forces.push_back(all[i].first);
      i = j;
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace imd::analysis
