// The crossover against phi per definition: V_cross constant, F_cross linear in phi, over the phi
// where the definition stands (seed_stats.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>

#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis {

namespace {

bool same(double a, double b) {
  return (!std::isfinite(a) && !std::isfinite(b)) || std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(a));
}
bool same_place(const ForceGroup& a, const ForceGroup& b) {
  return same(a.k, b.k) && same(a.xi, b.xi) && same(a.dt, b.dt) && same(a.box[0], b.box[0]) &&
         same(a.box[1], b.box[1]) && same(a.box[2], b.box[2]);
}

// sum_i c_i y_i with independent y_i (se s_i, dof d_i): its se and Welch-Satterthwaite dof.
std::pair<double, double> linear_combination(const std::vector<double>& c, const std::vector<double>& s,
                                             const std::vector<double>& d) {
  std::vector<double> v;
  double var = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) v.push_back(c[i] * c[i] * s[i] * s[i]), var += v.back();
  return {std::sqrt(var), satterthwaite_dof(v, d)};
}

// The tests of one definition over the groups (in phi order) where it has a value with an error
// and is not a rejected fit.
CrossoverAcrossPhi::Definition test_definition(const std::string& name,
                                               const std::vector<const SeedGroupStats*>& groups,
                                               double level) {
  CrossoverAcrossPhi::Definition d;
  d.name = name;
  std::vector<double> lV, slV, dV, F, sF, dF;
  for (const SeedGroupStats* g : groups) {
    const auto it = std::find_if(g->crossovers.begin(), g->crossovers.end(),
                                 [&](const CrossoverDefinition& c) { return c.name == name; });
    char phi_text[32];
    std::snprintf(phi_text, sizeof phi_text, "%.4g", g->group->phi);
    const std::string phi = phi_text;
    if (it == g->crossovers.end() || !(it->V_cross.value > 0.0)) {
      d.left_out.push_back(phi + " (undefined)");
      continue;
    }
    if (it->is_rejected) {
      d.left_out.push_back(phi + " (rejected)");
      continue;
    }
    if (!(it->V_cross.se > 0.0) || !(it->F_cross.se > 0.0)) {
      d.left_out.push_back(phi + " (no error)");
      continue;
    }
    d.phi.push_back(g->group->phi);
    lV.push_back(std::log(it->V_cross.value)), slV.push_back(it->V_cross.se / it->V_cross.value);
    dV.push_back(it->V_dof);
    F.push_back(it->F_cross.value), sF.push_back(it->F_cross.se), dF.push_back(it->F_dof);
  }
  const std::size_t n = d.phi.size();
  if (n < 2) return d;
  const MeanFit m = weighted_mean(lV, slV);
  double sw = 0.0;
  for (double s : slV) sw += 1.0 / (s * s);
  std::vector<double> c;
  c.reserve(slV.size());
  for (double s : slV) c.push_back(1.0 / (s * s) / sw);
  const auto [se, dof] = linear_combination(c, slV, dV);
  d.V_mean = exp_estimate(t_interval_dof(m.mean.value, se, dof, level));
  d.V_dof = dof;
  d.V_constant = m.q;
  if (n < 3) return d;
  const LineFit l = fit_line(d.phi, F, sF);
  double wx = 0.0, w = 0.0;
  for (std::size_t i = 0; i < n; ++i) wx += d.phi[i] / (sF[i] * sF[i]), w += 1.0 / (sF[i] * sF[i]);
  const double xm = wx / w;
  double sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) sxx += (d.phi[i] - xm) * (d.phi[i] - xm) / (sF[i] * sF[i]);
  c.clear();
  for (std::size_t i = 0; i < n; ++i) c.push_back((d.phi[i] - xm) / (sF[i] * sF[i]) / sxx);
  const auto [fse, fdof] = linear_combination(c, sF, dF);
  d.F_slope = t_interval_dof(l.slope.value, fse, fdof, level);
  d.F_dof = fdof;
  d.F_line = l.q;
  return d;
}

}  // namespace

std::vector<CrossoverAcrossPhi> crossovers_across_phi(const std::vector<SeedGroupStats>& groups,
                                                      double level) {
  std::vector<CrossoverAcrossPhi> out;
  for (const SeedGroupStats& g : groups) {
    if (g.crossovers.empty()) continue;  // one force, too few, or a threshold curve
    auto it = std::find_if(out.begin(), out.end(), [&](const CrossoverAcrossPhi& c) {
      return same_place(*c.groups.front()->group, *g.group);
    });
    if (it == out.end()) {
      out.push_back({});
      it = std::prev(out.end());
      it->k = g.group->k, it->xi = g.group->xi, it->dt = g.group->dt, it->box = g.group->box;
    }
    it->groups.push_back(&g);
  }
  out.erase(
      std::remove_if(out.begin(), out.end(), [](const CrossoverAcrossPhi& c) { return c.groups.size() < 2; }),
      out.end());
  for (CrossoverAcrossPhi& c : out) {
    std::sort(c.groups.begin(), c.groups.end(),
              [](const SeedGroupStats* a, const SeedGroupStats* b) { return a->group->phi < b->group->phi; });
    for (const CrossoverDefinition& def : c.groups.front()->crossovers) {
      c.definitions.push_back(test_definition(def.name, c.groups, level));
      const Estimate& m = c.definitions.back().V_mean;
      if (!std::isfinite(m.value)) continue;
      c.V_sys_lo = std::isfinite(c.V_sys_lo) ? std::min(c.V_sys_lo, m.value) : m.value;
      c.V_sys_hi = std::isfinite(c.V_sys_hi) ? std::max(c.V_sys_hi, m.value) : m.value;
    }
  }
  return out;
}

}  // namespace imd::analysis
