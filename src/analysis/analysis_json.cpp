// analysis.json of `analyze` (analysis_results.hpp): the same results as the Markdown report, every
// number at full precision, NaN as null.
#include <cmath>

#include "analysis_results.hpp"
#include "json_values.hpp"

namespace imd::analysis::detail {

namespace {

Json bootstrap_json(const BootstrapExponent& b) {
  return {{"ok", b.ok},
          {"seeds", b.seeds},
          {"resamples", b.resamples},
          {"points", b.points},
          {"t_from", b.t_from},
          {"all_seeds", b.full},
          {"percentile", estimate_json(b.percentile)},
          {"half_in_percentile", b.ok && b.percentile.contains(0.5)},
          {"expanded", estimate_json(b.expanded)},
          {"half_in_expanded", b.ok && b.expanded.contains(0.5)},
          {"class", b.label}};
}

Json critical_json(const CriticalForce& c) {
  return {{"creep", c.creep},
          {"F_stuck", c.F_stuck},
          {"F_moving", c.F_moving},
          {"stuck", c.stuck},
          {"moving", c.moving},
          {"outliers", c.outliers},
          {"linear_chi2", c.linear.chi2},
          {"linear_dof", c.linear.dof},
          {"linear_p", c.linear.p_value},
          {"fit_ok", c.fit_ok},
          {"F_c", estimate_json(c.F_c)},
          {"beta", estimate_json(c.beta)},
          {"A", estimate_json(c.A)},
          {"F_c_in_bracket", c.F_c_in_bracket},
          {"chi2", c.q.chi2},
          {"dof", c.q.dof}};
}

Json crossover_json(const CrossoverFit& c) {
  return {{"ok", c.ok},
          {"small_exponent", estimate_json(c.small_exponent)},
          {"large_exponent", estimate_json(c.large_exponent)},
          {"F_cross", estimate_json(c.F_cross)},
          {"V_cross", estimate_json(c.V_cross)},
          {"small_prefactor", estimate_json(c.small_prefactor)},
          {"large_prefactor", estimate_json(c.large_prefactor)},
          {"sharpness", c.sharpness},
          {"cross_in_range", c.cross_in_range},
          {"chi2", c.q.chi2},
          {"dof", c.q.dof},
          {"p_value", c.q.p_value}};
}

Json timed_json(const TimedEstimate& e) { return {{"t", e.t}, {"estimate", estimate_json(e.value)}}; }

// The structure tables' summary (null without msd_ensemble.csv and crystal_ensemble.csv).
Json structure_json(const StructureSummary& s) {
  if (!s.msd && !s.crystal) return nullptr;
  Json at = Json::array();
  for (std::size_t i = 0; i < s.msd_at.size(); ++i)
    at.push_back(
        {{"t_asked", s.msd_asked[i]}, {"t", s.msd_at[i].t}, {"msd", estimate_json(s.msd_at[i].value)}});
  return {{"msd_at", at},
          {"late_exponent", estimate_json(s.late_exponent)},
          {"late_exponent_from", s.exponent_from},
          {"late_exponent_to", s.exponent_to},
          {"alpha2_peak", timed_json(s.alpha2_peak)},
          {"solid_fraction_first", timed_json(s.solid_first)},
          {"solid_fraction_last", timed_json(s.solid_last)}};
}

Json run_json(const RunAnalysis& a) {
  const RunData& r = *a.run;
  const SteadyState& ss = a.steady;
  const VelocityDistribution& vd = a.velocity;
  Json le = Json::array();
  for (const auto& e : a.local_exponents) le.push_back({e.t, e.exponent, e.se});
  return {{"dir", r.dir},
          {"phi", r.phi},
          {"k", r.k},
          {"box", box_json(r.box)},
          {"force", r.force},
          {"xi", r.xi},
          {"V_s", r.V_s},
          {"V_s_se", r.V_s_se},
          {"T_s", r.T_s},
          {"T_s_se", r.T_s_se},
          {"steady_found", ss.found},
          {"t_steady", ss.t_start},
          {"t_mser", ss.t_mser},
          {"V_time_average", estimate_json(ss.mean)},
          {"block_size", ss.block.block_size},
          {"tau_int_samples", ss.block.tau_int},
          {"d_rms_exponent", estimate_json(a.motion.exponent)},
          {"transverse", a.motion.label},
          {"d_rms_bootstrap", bootstrap_json(a.bootstrap)},
          {"d_rms_local_exponents", le},
          {"velocity",
           {{"states", vd.states},
            {"a2_final", estimate_json(vd.a2)},
            {"a2_steady", r.a2},
            {"ks_D", vd.ks_D},
            {"ks_p", vd.ks_p}}},
          {"structure", structure_json(a.structure)}};
}

Json group_json(const ForceGroup& g) {
  const MobilityFit& mob = g.mobility;
  Json unweighted = Json::array();
  for (const RunData* r : g.unweighted) unweighted.push_back(r->dir);
  return {{"phi", g.phi},
          {"k", g.k},
          {"xi", g.xi},
          {"box", box_json(g.box)},
          {"dt", g.dt},
          {"forces", g.runs.size()},
          {"left_out_of_weighted_fits", unweighted},
          {"crossover_applies", !g.critical.creep},
          {"interval_method", g.interval_method},
          {"crossover_free", crossover_json(g.free)},
          {"crossover_fixed_exponents", crossover_json(g.fixed)},
          {"mobility",
           {{"found", mob.found},
            {"mu", estimate_json(mob.mu)},
            {"n_linear", mob.n_linear},
            {"F_max_linear", mob.F_max_linear},
            {"slope", estimate_json(mob.slope)}}},
          {"critical", critical_json(g.critical)}};
}

Json box_family_json(const BoxFamily& f) {
  Json lengths = Json::array();
  for (const BoxLength& l : f.lengths) {
    Json points = Json::array(), slopes = Json::array();
    for (const RunData* r : l.group->runs)
      points.push_back({{"force", r->force}, {"V_s", r->V_s}, {"V_s_se", r->V_s_se}});
    for (const LocalSlope& sl : l.slopes)
      slopes.push_back({{"F_lo", sl.F_lo}, {"F_hi", sl.F_hi}, {"slope", estimate_json(sl.slope)}});
    lengths.push_back({{"Lx", l.Lx}, {"points", points}, {"local_slopes", slopes}});
  }
  return {{"phi", f.phi},
          {"k", f.k},
          {"xi", f.xi},
          {"cross_section", {f.Ly, f.Lz}},
          {"forces_in_two_or_more", f.forces},
          {"lengths", lengths}};
}

Json divergence_json(const DivergenceSet& ds, const DivergenceFit& d) {
  return {{"k", ds.k},
          {"box", box_json(ds.box)},
          {"points", ds.phi.size()},
          {"phi_J_fixed", d.phi_J_fixed},
          {"phi_J", estimate_json(d.phi_J)},
          {"gamma", estimate_json(d.gamma)},
          {"C", estimate_json(d.C)},
          {"chi2", d.q.chi2},
          {"dof", d.q.dof}};
}

Json temperature_json(const TemperatureGroup& tg) {
  return {{"phi", tg.phi},
          {"k", tg.k},
          {"force", tg.force},
          {"box", box_json(tg.box)},
          {"points", tg.runs.size()},
          {"ok", tg.fit.ok},
          {"beta", estimate_json(tg.fit.beta)},
          {"A", estimate_json(tg.fit.A)},
          {"chi2", tg.fit.q.chi2},
          {"dof", tg.fit.q.dof},
          {"p_value", tg.fit.q.p_value},
          {"beta_scaled", estimate_json(tg.fit_scaled.beta)},
          {"four_thirds_in_ci", tg.fit.ok && tg.fit.beta.contains(4.0 / 3.0)},
          {"four_thirds_in_ci_scaled", tg.fit_scaled.ok && tg.fit_scaled.beta.contains(4.0 / 3.0)}};
}

}  // namespace

Json analysis_json(const AnalysisResults& res) {
  Json js = {{"runs", Json::array()},
             {"groups", Json::array()},
             {"box_lengths", Json::array()},
             {"crossover_vs_phi", Json::array()},
             {"divergence", Json::array()},
             {"temperature", Json::array()},
             {"without_standard_error", Json::array()}};
  for (const RunAnalysis& a : res.per_run) js["runs"].push_back(run_json(a));
  for (const ForceGroup& g : res.groups)
    if (g.runs.size() >= 2) js["groups"].push_back(group_json(g));
  for (const BoxFamily& f : res.families) js["box_lengths"].push_back(box_family_json(f));
  for (const CrossoverAcrossPhi& c : res.seeds.across_phi)
    js["crossover_vs_phi"].push_back(across_phi_json(c));
  for (const DivergenceSet& ds : res.divergence)
    for (const DivergenceFit* d : {&ds.free, &ds.fixed})
      if (d->ok) js["divergence"].push_back(divergence_json(ds, *d));
  for (const TemperatureGroup& tg : res.temperature) js["temperature"].push_back(temperature_json(tg));
  for (const RunData& r : res.runs)
    if (std::isnan(r.V_s_se) || std::isnan(r.T_s_se)) js["without_standard_error"].push_back(r.dir);
  js["seed_statistics"] = seed_json(res.seeds);
  return js;
}

}  // namespace imd::analysis::detail
