// Runs gathered into the sets the paper fits: V_s(F) at fixed (phi, k, xi, box, dt), T_s(xi) at
// fixed (phi, k, F, box, dt), and 1/mu_m(phi) per (k, box, dt).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "intrudermd/analysis/analysis.hpp"

namespace imd::analysis {

namespace {

// Keys round to well below the spacing of any sweep's values, so 0.465 and 0.4650001 are one group.
long key_of(double v, double scale) { return std::isfinite(v) ? std::lround(v * scale) : -1; }

using BoxKey = std::tuple<long, long, long>;
BoxKey box_key(const Box& b) { return {key_of(b[0], 1e3), key_of(b[1], 1e3), key_of(b[2], 1e3)}; }
// Time steps are powers of two times 1e-4 or so: 1e9 keeps 0.0005 and 0.00025 apart, 0.0005 and
// 0.00050000001 together.
long dt_key(double dt) { return key_of(dt, 1e9); }

// A standard error a weighted fit can use: one seed has none (NaN).
bool has_error(double se) { return se > 0.0 && std::isfinite(se); }

std::string edge(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// Intervals of fits over `runs` take the t quantile of their seeds (analysis.hpp, "Conventions"):
// each point's standard error has seeds - 1 dof, and the points of one sweep share their seeds,
// so no estimate has more than n - 1 for the n distinct seeds (seed ids where every run lists
// them, else the largest count). Without every run's seed count, the errors count as known.
FitOptions seed_options(const std::vector<const RunData*>& runs) {
  FitOptions o;
  std::set<std::uint64_t> ids;
  bool all_ids = true;
  std::size_t most = 0;
  for (const RunData* r : runs) {
    if (r->seeds < 2) return FitOptions{};
    o.point_dof.push_back(static_cast<double>(r->seeds) - 1.0);
    most = std::max(most, r->seeds);
    all_ids = all_ids && !r->seed_ids.empty();
    ids.insert(r->seed_ids.begin(), r->seed_ids.end());
  }
  o.dof_cap = static_cast<double>(all_ids ? std::max(ids.size(), most) : most) - 1.0;
  return o;
}

}  // namespace

std::string box_text(const Box& b) {
  if (!std::isfinite(b[0])) return "box unknown";
  return edge(b[0]) + " x " + edge(b[1]) + " x " + edge(b[2]);
}

// GCC 12 reports a bogus overlap (-Wrestrict) in std::string's insert when a literal is prepended to
// a temporary string, as here: GCC bug 105329.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
std::string box_tag(const Box& b) {
  if (!std::isfinite(b[0])) return "Lunknown";
  return "L" + edge(b[0]) + "x" + edge(b[1]) + "x" + edge(b[2]);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

std::vector<ForceGroup> force_groups(const std::vector<RunData>& runs) {
  std::map<std::tuple<long, long, long, BoxKey, long>, ForceGroup> by;
  for (const auto& r : runs) {
    if (!(r.k > 0.0)) continue;  // no intruder: nothing is pulled
    ForceGroup& g =
        by[{key_of(r.phi, 1e4), key_of(r.k, 1e3), key_of(r.xi, 1e4), box_key(r.box), dt_key(r.dt)}];
    g.phi = r.phi, g.k = r.k, g.xi = r.xi, g.box = r.box, g.dt = r.dt;
    g.runs.push_back(&r);
  }
  std::vector<ForceGroup> out;
  for (auto& [key, g] : by) {
    std::sort(g.runs.begin(), g.runs.end(), [](auto* a, auto* b) { return a->force < b->force; });
    std::vector<double> F, V, S;
    std::vector<const RunData*> weighted;
    for (auto* r : g.runs) {
      if (!has_error(r->V_s_se)) {
        g.unweighted.push_back(r);
        continue;
      }
      weighted.push_back(r);
      F.push_back(r->force), V.push_back(r->V_s), S.push_back(r->V_s_se);
    }
    const FitOptions seeds = seed_options(weighted);
    if (F.size() >= 3) {
      CrossoverOptions free;
      static_cast<FitOptions&>(free) = seeds;
      g.free = fit_crossover(F, V, S, free);
      CrossoverOptions fx = free;
      fx.fix_exponents = true;
      g.fixed = fit_crossover(F, V, S, fx);
    }
    if (F.size() >= 2) {
      MobilityOptions mo;
      static_cast<FitOptions&>(mo) = seeds;
      g.mobility = fit_mobility(F, V, S, mo);
      CriticalOptions co;
      static_cast<FitOptions&>(co) = seeds;
      g.critical = fit_critical_force(F, V, S, co);
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<TemperatureGroup> temperature_groups(const std::vector<RunData>& runs) {
  std::map<std::tuple<long, long, long, BoxKey, long>, TemperatureGroup> by;
  for (const auto& r : runs) {
    if (!(r.xi > 0.0) || !(r.T_s > 0.0) || !has_error(r.T_s_se)) continue;
    TemperatureGroup& g =
        by[{key_of(r.phi, 1e4), key_of(r.k, 1e3), key_of(r.force, 1e6), box_key(r.box), dt_key(r.dt)}];
    g.phi = r.phi, g.k = r.k, g.force = r.force, g.box = r.box;
    g.runs.push_back(&r);
  }
  std::vector<TemperatureGroup> out;
  for (auto& [key, g] : by) {
    std::sort(g.runs.begin(), g.runs.end(), [](auto* a, auto* b) { return a->xi < b->xi; });
    std::vector<double> xi, T, S;
    for (auto* r : g.runs) xi.push_back(r->xi), T.push_back(r->T_s), S.push_back(r->T_s_se);
    std::vector<double> distinct = xi;
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    if (distinct.size() < 3) continue;
    g.fit = fit_power_law(xi, T, S, seed_options(g.runs));
    FitOptions scaled;
    scaled.absolute_sigma = false;
    g.fit_scaled = fit_power_law(xi, T, S, scaled);
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<DivergenceSet> divergence_sets(const std::vector<ForceGroup>& groups, double phi_J) {
  std::map<std::tuple<long, BoxKey, long>, DivergenceSet> by;
  for (const auto& g : groups) {
    if (!g.mobility.found || !(g.mobility.mu.value > 0.0) || g.critical.creep) continue;
    DivergenceSet& d = by[{key_of(g.k, 1e3), box_key(g.box), dt_key(g.dt)}];
    d.k = g.k, d.box = g.box;
    const double mu = g.mobility.mu.value;
    d.phi.push_back(g.phi);
    d.inv_mu.push_back(1.0 / mu);
    d.inv_mu_se.push_back(g.mobility.mu.se / (mu * mu));  // delta method
    d.inv_mu_dof.push_back(g.mobility.mu.dof);
  }
  std::vector<DivergenceSet> out;
  for (auto& [key, d] : by) {
    if (d.phi.size() < 3) continue;
    const double pmax = *std::max_element(d.phi.begin(), d.phi.end());
    // Each 1/mu_m carries its mobility's dof; the densities are independent packings (no cap).
    FitOptions o;
    if (std::all_of(d.inv_mu_dof.begin(), d.inv_mu_dof.end(), [](double v) { return v > 0.0; }))
      o.point_dof = d.inv_mu_dof;
    if (phi_J > pmax) d.fixed = fit_divergence(d.phi, d.inv_mu, d.inv_mu_se, phi_J, o);
    if (d.phi.size() >= 4) d.free = fit_divergence(d.phi, d.inv_mu, d.inv_mu_se, {}, o);
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace imd::analysis
