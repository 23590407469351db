// Writers of the statistics over seeds (seed_stats.hpp): Markdown tables and one JSON object.
#include <cmath>
#include <cstdio>
#include <string>

#include "intrudermd/analysis/seed_stats.hpp"
#include "json_values.hpp"

namespace imd::analysis {

namespace {

using json = Json;

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string interval(const Estimate& e, int digits = 4) {
  if (!std::isfinite(e.value)) return "-";
  if (!std::isfinite(e.se)) return num(e.value, digits);
  return num(e.value, digits) + " +- " + num(e.se, 2) + " [" + num(e.lo, digits) + ", " + num(e.hi, digits) +
         "]";
}

std::string where(const ForceGroup& g) { return num(g.phi) + " | " + num(g.k, 3) + " | " + box_text(g.box); }

json est(const Estimate& e) { return detail::estimate_json(e); }

void markdown_forces(const SeedAnalysis& a, std::FILE* md) {
  std::fprintf(md,
               "\n## V_s per force, t intervals for the number of seeds (95%%)\n\n"
               "Forces of one group share their seeds (the same prepared packing and noise stream at every "
               "force): \"shared\" says every seed is present at every force.\n\n"
               "| phi | k | box | seeds | shared | F | V_s +- se [t interval] | seeds at F |\n"
               "|---|---|---|---|---|---|---|---|\n");
  for (const auto& s : a.groups)
    for (std::size_t i = 0; i < s.group->runs.size(); ++i)
      std::fprintf(md, "| %s | %zu | %s | %s | %s | %zu |\n", where(*s.group).c_str(), s.seeds,
                   s.shared_seeds ? "yes" : "no", num(s.group->runs[i]->force, 6).c_str(),
                   interval(s.V[i]).c_str(), s.V_seeds[i]);
}

void markdown_crossovers(const SeedAnalysis& a, std::FILE* md) {
  std::fprintf(
      md,
      "\n## Crossover by definition (errors from resampling whole seeds; t intervals, 95%%)\n\n"
      "asymptotes: the Stokes line through the smallest forces meets b F^(1/2) through the two largest; "
      "slope 3/4: where d ln V / d ln F falls through 3/4; fit s: the crossover form with exponents 1 "
      "and 1/2 at sharpness s. A fit with p < 0.01 is rejected: its values carry errors scaled by "
      "chi2/dof, and is left out of the spread and of every comparison. The spread is over the definitions "
      "that stand. t dof: the degrees of freedom of each interval's "
      "t quantile (its own seeds: fewer than the group's where some forces have fewer seeds).\n\n"
      "| phi | k | box | seeds (method) | definition | F_cross | V_cross | t dof (F, V) | chi2/dof (p) | "
      "status |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& s : a.groups) {
    for (const auto& d : s.crossovers) {
      const bool fit = d.q.dof > 0;
      std::fprintf(
          md, "| %s | %zu (%s) | %s | %s | %s | %s, %s | %s | %s |\n", where(*s.group).c_str(), s.seeds,
          d.is_rejected ? "scaled" : s.method.c_str(), d.name.c_str(), interval(d.F_cross, 4).c_str(),
          interval(d.V_cross, 4).c_str(), num(d.F_dof, 3).c_str(), num(d.V_dof, 3).c_str(),
          fit ? (num(d.q.chi2, 3) + "/" + std::to_string(d.q.dof) + " (" + num(d.q.p_value, 2) + ")").c_str()
              : "-",
          d.is_rejected                     ? "**rejected**"
          : !std::isfinite(d.V_cross.value) ? "undefined"
          : std::isfinite(d.V_cross.se)     ? "ok"
                                            : "no error: undefined on some resamples");
    }
    if (!s.crossovers.empty())
      std::fprintf(md, "| %s | | **spread** | F_cross %s - %s | V_cross %s - %s | | | |\n",
                   where(*s.group).c_str(), num(s.F_cross_lo).c_str(), num(s.F_cross_hi).c_str(),
                   num(s.V_cross_lo).c_str(), num(s.V_cross_hi).c_str());
  }
}

void markdown_ratios_and_slopes(const SeedAnalysis& a, std::FILE* md) {
  if (!a.ratios.empty()) {
    std::fprintf(md,
                 "\n## V_cross(phi_b) / V_cross(phi_a) by definition (the paper: 1)\n\n"
                 "| k | box | phi_a -> phi_b | definition | ratio [t interval] | t dof |\n"
                 "|---|---|---|---|---|---|\n");
    for (const auto& r : a.ratios) {
      for (const auto& c : r.ratios)
        std::fprintf(md, "| %s | %s | %s -> %s | %s | %s | %s |\n", num(r.a->group->k, 3).c_str(),
                     box_text(r.a->group->box).c_str(), num(r.a->group->phi).c_str(),
                     num(r.b->group->phi).c_str(), c.name.c_str(), interval(c.ratio, 3).c_str(),
                     num(c.dof, 3).c_str());
      std::fprintf(md, "| | | | **spread over definitions** | %s - %s | |\n", num(r.lo, 3).c_str(),
                   num(r.hi, 3).c_str());
    }
  }
  std::fprintf(md,
               "\n## Local slope between the two largest forces (seeds resampled together)\n\n"
               "| phi | k | box | F | slope [t interval] | seeds (method) | t dof |\n"
               "|---|---|---|---|---|---|---|\n");
  for (const auto& s : a.groups)
    if (std::isfinite(s.top_slope.value))
      std::fprintf(md, "| %s | %s -> %s | %s | %zu (%s) | %s |\n", where(*s.group).c_str(),
                   num(s.top_F_lo, 6).c_str(), num(s.top_F_hi, 6).c_str(), interval(s.top_slope, 3).c_str(),
                   s.seeds, s.method.c_str(), num(s.top_slope_dof, 3).c_str());
}

std::string list_of(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : ", ") + num(x);
  return out.empty() ? "-" : out;
}
std::string list_of(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out.empty() ? "-" : out;
}
std::string chi2_text(const FitQuality& q) {
  return q.dof > 0 ? num(q.chi2, 3) + "/" + std::to_string(q.dof) + " (" + num(q.p_value, 2) + ")" : "-";
}

void markdown_across_phi(const SeedAnalysis& a, std::FILE* md) {
  if (a.across_phi.empty()) return;
  std::fprintf(
      md,
      "\n## Crossover against phi by definition (the paper: V_cross constant, F_cross linear)\n\n"
      "Per definition, over the phi where it stands: a fit rejected at a phi (p < 0.01) and a value "
      "without an error are left out there, never tested. V_cross: weighted mean of ln V_cross "
      "(t interval, Welch-Satterthwaite dof), chi2 about it (p: V_cross constant); F_cross: weighted "
      "line in phi (p: linear). The p-values take the seed errors as normal. The systematic "
      "error is the spread of the tested definitions' means.\n\n"
      "| k | box | definition | phi tested | left out | V_cross [t interval] | t dof | chi2/dof (p "
      "constant) | dF_cross/dphi [t interval] | chi2/dof (p line) |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& c : a.across_phi) {
    const std::string kb = num(c.k, 3) + " | " + box_text(c.box);
    for (const auto& d : c.definitions)
      std::fprintf(md, "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", kb.c_str(), d.name.c_str(),
                   list_of(d.phi).c_str(), list_of(d.left_out).c_str(), interval(d.V_mean, 4).c_str(),
                   num(d.V_dof, 3).c_str(), chi2_text(d.V_constant).c_str(), interval(d.F_slope, 4).c_str(),
                   chi2_text(d.F_line).c_str());
    std::fprintf(md, "| %s | **systematic** | | | V_cross %s - %s over the tested definitions | | | | |\n",
                 kb.c_str(), num(c.V_sys_lo).c_str(), num(c.V_sys_hi).c_str());
  }
}

void markdown_divergence(const SeedAnalysis& a, std::FILE* md) {
  if (a.divergence.empty()) return;
  std::fprintf(md,
               "\n## Divergence fit: joint (phi_J, gamma) region and its dependence on the phi range\n\n"
               "95%% joint region: delta chi2 = 5.99 about the best fit; the bounds are its projections "
               "(wider than the one-parameter intervals); corr is the correlation of phi_J and gamma.\n\n"
               "| k | box | phi range | points | phi_J [joint] | gamma [joint] | corr | chi2/dof (p) |\n"
               "|---|---|---|---|---|---|---|---|\n");
  for (const auto& d : a.divergence)
    for (const auto& r : d.ranges) {
      const JointRegion& j = r.region;
      std::fprintf(md, "| %s | %s | %s - %s | %zu | %s [%s, %s] | %s [%s, %s] | %s | %s/%d (%s) |\n",
                   num(d.set->k, 3).c_str(), box_text(d.set->box).c_str(), num(r.phi_lo).c_str(),
                   num(r.phi_hi).c_str(), r.points, num(r.fit.phi_J.value).c_str(), num(j.phi_J_lo).c_str(),
                   num(j.phi_J_hi).c_str(), num(r.fit.gamma.value, 3).c_str(), num(j.gamma_lo, 3).c_str(),
                   num(j.gamma_hi, 3).c_str(), num(j.corr, 3).c_str(), num(r.fit.q.chi2, 3).c_str(),
                   r.fit.q.dof, num(r.fit.q.p_value, 2).c_str());
    }
}

void markdown_displacements(const SeedAnalysis& a, std::FILE* md) {
  std::fprintf(
      md,
      "\n## Transverse displacement: magnitude beside the exponent (lengths in grain diameters)\n\n"
      "d_rms at the last time (since t = 0, t interval over seeds); below 1 a late exponent measures "
      "the cage, not diffusion. Window: the multi-time-origin d_rms(tau) over the steady window "
      "(needs the per-seed series).\n\n"
      "| run | phi | k | F | t_end | d_rms(t_end) [t interval] | sub-diameter | late exponent (bootstrap) | "
      "window: tau_max, d_rms(tau_max) | window: late exponent [t interval] | caged |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& d : a.displacements) {
    const RunData& r = *d.run;
    const WindowMsd& w = d.window;
    const std::string win = w.ok ? num(w.points.back().tau) + ", " + interval(w.points.back().d_rms, 3) : "-";
    std::fprintf(md, "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", r.dir.c_str(),
                 num(r.phi).c_str(), num(r.k, 3).c_str(), num(r.force, 6).c_str(), num(d.t_end).c_str(),
                 interval(d.d_end, 3).c_str(), d.d_end.value < 1.0 ? "yes" : "no",
                 d.exponent.ok
                     ? (num(d.exponent.percentile.value, 3) + " [" + num(d.exponent.expanded.lo, 3) + ", " +
                        num(d.exponent.expanded.hi, 3) + "]")
                           .c_str()
                     : "-",
                 win.c_str(), w.ok ? interval(w.late_exponent, 3).c_str() : "-",
                 w.ok ? (w.caged ? "yes" : "no") : "-");
  }
}

json group_json(const SeedGroupStats& s) {
  json j = {
      {"phi", s.group->phi},
      {"k", s.group->k},
      {"xi", s.group->xi},
      {"box", {s.group->box[0], s.group->box[1], s.group->box[2]}},
      {"seeds", s.seeds},
      {"shared_seeds", s.shared_seeds},
      {"method", s.method},
      {"points", json::array()},
      {"crossovers", json::array()},
      {"top_slope", {{"F", {s.top_F_lo, s.top_F_hi}}, {"slope", est(s.top_slope)}, {"dof", s.top_slope_dof}}},
      {"V_cross_spread", {s.V_cross_lo, s.V_cross_hi}},
      {"F_cross_spread", {s.F_cross_lo, s.F_cross_hi}}};
  for (std::size_t i = 0; i < s.V.size(); ++i)
    j["points"].push_back(
        {{"force", s.group->runs[i]->force}, {"seeds", s.V_seeds[i]}, {"V_s", est(s.V[i])}});
  for (const auto& d : s.crossovers)
    j["crossovers"].push_back({{"definition", d.name},
                               {"F_cross", est(d.F_cross)},
                               {"V_cross", est(d.V_cross)},
                               {"F_dof", d.F_dof},
                               {"V_dof", d.V_dof},
                               {"chi2", d.q.chi2},
                               {"dof", d.q.dof},
                               {"p_value", d.q.p_value},
                               {"rejected", d.is_rejected}});
  return j;
}

json region_json(const JointRegion& r) {
  return {{"ok", r.ok},
          {"phi_J", r.phi_J},
          {"gamma", r.gamma},
          {"var_phi_J", r.var_phi_J},
          {"var_gamma", r.var_gamma},
          {"cov", r.cov},
          {"corr", r.corr},
          {"delta_chi2", r.delta_chi2},
          {"axes", {r.axis_major, r.axis_minor}},
          {"angle", r.angle},
          {"phi_J_joint", {r.phi_J_lo, r.phi_J_hi}},
          {"gamma_joint", {r.gamma_lo, r.gamma_hi}}};
}

json displacement_json(const SeedAnalysis::Displacement& d) {
  json j = {{"dir", d.run->dir},
            {"force", d.run->force},
            {"t_end", d.t_end},
            {"d_rms_end", est(d.d_end)},
            {"sub_diameter", d.d_end.value < 1.0}};
  if (d.exponent.ok) j["late_exponent_bootstrap"] = est(d.exponent.expanded);
  if (d.window.ok) {
    json w = {{"window", {d.window.t_from, d.window.t_to}},
              {"method", d.window.method},
              {"late_exponent", est(d.window.late_exponent)},
              {"late_from", d.window.late_from},
              {"caged", d.window.caged},
              {"points", json::array()}};
    for (const auto& p : d.window.points)
      w["points"].push_back({p.tau, p.d_rms.value, p.d_rms.se, p.local_exponent});
    j["window_msd"] = w;
  }
  return j;
}

}  // namespace

void write_seed_markdown(const SeedAnalysis& a, std::FILE* md) {
  markdown_forces(a, md);
  markdown_crossovers(a, md);
  markdown_ratios_and_slopes(a, md);
  markdown_across_phi(a, md);
  markdown_divergence(a, md);
  markdown_displacements(a, md);
}

Json across_phi_json(const CrossoverAcrossPhi& c) {
  json j = {{"k", c.k},
            {"xi", c.xi},
            {"box", {c.box[0], c.box[1], c.box[2]}},
            {"phis", c.groups.size()},
            {"definitions", json::array()},
            {"V_cross_systematic", {c.V_sys_lo, c.V_sys_hi}}};
  for (const auto& d : c.definitions)
    j["definitions"].push_back({{"definition", d.name},
                                {"phi_tested", d.phi},
                                {"left_out", d.left_out},
                                {"V_cross_mean", est(d.V_mean)},
                                {"V_dof", d.V_dof},
                                {"V_chi2", d.V_constant.chi2},
                                {"V_chi2_dof", d.V_constant.dof},
                                {"p_constant", d.V_constant.p_value},
                                {"F_cross_slope", est(d.F_slope)},
                                {"F_dof", d.F_dof},
                                {"F_chi2", d.F_line.chi2},
                                {"F_chi2_dof", d.F_line.dof},
                                {"p_line", d.F_line.p_value}});
  return j;
}

Json seed_json(const SeedAnalysis& a) {
  json j = {{"groups", json::array()},
            {"V_cross_ratios", json::array()},
            {"divergence", json::array()},
            {"displacements", json::array()}};
  for (const auto& s : a.groups) j["groups"].push_back(group_json(s));
  for (const auto& r : a.ratios) {
    json x = {{"k", r.a->group->k},
              {"box", {r.a->group->box[0], r.a->group->box[1], r.a->group->box[2]}},
              {"phi", {r.a->group->phi, r.b->group->phi}},
              {"spread", {r.lo, r.hi}},
              {"ratios", json::array()}};
    for (const auto& c : r.ratios)
      x["ratios"].push_back({{"definition", c.name}, {"ratio", est(c.ratio)}, {"dof", c.dof}});
    j["V_cross_ratios"].push_back(x);
  }
  for (const auto& d : a.divergence) {
    json x = {{"k", d.set->k},
              {"box", {d.set->box[0], d.set->box[1], d.set->box[2]}},
              {"all_phi", region_json(d.free_region)},
              {"by_range", json::array()}};
    for (const auto& r : d.ranges)
      x["by_range"].push_back({{"phi", {r.phi_lo, r.phi_hi}},
                               {"points", r.points},
                               {"chi2", r.fit.q.chi2},
                               {"dof", r.fit.q.dof},
                               {"p_value", r.fit.q.p_value},
                               {"region", region_json(r.region)}});
    j["divergence"].push_back(x);
  }
  for (const auto& d : a.displacements) j["displacements"].push_back(displacement_json(d));
  return j;
}

}  // namespace imd::analysis
