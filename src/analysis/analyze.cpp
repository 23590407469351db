// The `analyze` command: run or sweep directories -> fits, a Markdown report on stdout and
// analysis.json.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "intrudermd/analysis.hpp"
#include "intrudermd/errors.hpp"
#include "intrudermd/output_file.hpp"

#include "intrudermd/seed_stats.hpp"
#include "json_values.hpp"

namespace imd::analysis {

namespace fs = std::filesystem;
using detail::box_json;
using detail::estimate_json;

namespace {

std::string fmt(double v, int digits = 6) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// "V +- se", the error "n/a" where one seed leaves it unknown.
std::string md_pm(double v, double se) {
  char b[96];
  if (std::isnan(se)) std::snprintf(b, sizeof b, "%.5g +- n/a", v);
  else std::snprintf(b, sizeof b, "%.5g +- %.2g", v, se);
  return b;
}

// A force group's box, with its time step when the scene gave it (groups differ in either).
std::string group_where(const ForceGroup& g) {
  return box_text(g.box) + (std::isfinite(g.dt) ? ", dt " + fmt(g.dt, 4) : "");
}

std::string md_est(const Estimate& e) {
  if (!std::isfinite(e.value)) return "-";
  char b[160];
  if (e.se == 0.0) std::snprintf(b, sizeof b, "%.4g (fixed)", e.value);
  else std::snprintf(b, sizeof b, "%.4g +- %.2g [%.4g, %.4g]", e.value, e.se, e.lo, e.hi);
  return b;
}

Json bootstrap_json(const BootstrapExponent& b) {
  return {{"ok", b.ok}, {"seeds", b.seeds}, {"resamples", b.resamples}, {"points", b.points}, {"t_from", b.t_from},
          {"all_seeds", b.full}, {"percentile", estimate_json(b.percentile)},
          {"half_in_percentile", b.ok && b.percentile.contains(0.5)}, {"expanded", estimate_json(b.expanded)},
          {"half_in_expanded", b.ok && b.expanded.contains(0.5)}, {"class", b.label}};
}

Json critical_json(const CriticalForce& c) {
  return {{"creep", c.creep}, {"F_stuck", c.F_stuck}, {"F_moving", c.F_moving}, {"stuck", c.stuck},
          {"moving", c.moving}, {"outliers", c.outliers}, {"linear_chi2", c.linear.chi2},
          {"linear_dof", c.linear.dof}, {"linear_p", c.linear.p_value}, {"fit_ok", c.fit_ok},
          {"F_c", estimate_json(c.F_c)}, {"beta", estimate_json(c.beta)}, {"A", estimate_json(c.A)},
          {"F_c_in_bracket", c.F_c_in_bracket}, {"chi2", c.q.chi2}, {"dof", c.q.dof}};
}

Json crossover_json(const CrossoverFit& c) {
  return {{"ok", c.ok}, {"small_exponent", estimate_json(c.small_exponent)},
          {"large_exponent", estimate_json(c.large_exponent)}, {"F_cross", estimate_json(c.F_cross)},
          {"V_cross", estimate_json(c.V_cross)}, {"small_prefactor", estimate_json(c.small_prefactor)},
          {"large_prefactor", estimate_json(c.large_prefactor)}, {"sharpness", c.sharpness},
          {"cross_in_range", c.cross_in_range}, {"chi2", c.q.chi2}, {"dof", c.q.dof}, {"p_value", c.q.p_value}};
}

// The run of a length at force F (the first, if its box was swept twice), or null.
const RunData* at_force(const BoxLength& l, double F) {
  for (auto* r : l.group->runs)
    if (std::fabs(r->force - F) <= 1e-9 * std::max(std::fabs(F), std::fabs(r->force))) return r;
  return nullptr;
}

const LocalSlope* slope_over(const BoxLength& l, double F_lo, double F_hi) {
  for (const auto& s : l.slopes)
    if (s.F_lo == F_lo && s.F_hi == F_hi) return &s;
  return nullptr;
}

// V_s(F) side by side per box length (box_families): Markdown to md, JSON returned.
Json box_length_section(const std::vector<BoxFamily>& families, std::FILE* md) {
  if (!families.empty())
    std::fprintf(md, "\n## V_s(F) against the box length Lx (same phi, k, xi and cross-section; a box too short for a fast "
                     "intruder puts it in its own periodic wake)\n");
  Json js = Json::array();
  for (const BoxFamily& f : families) {
    std::string lens, head, rule;
    for (const auto& l : f.lengths) {
      lens += std::string(lens.empty() ? "" : ", ") + fmt(l.Lx, 4);
      head += " V_s (Lx = " + fmt(l.Lx, 4) + ") |";
      rule += "---|";
    }
    std::fprintf(md, "\n### phi = %.4g, k = %.3g, xi = %s, cross-section %s x %s: Lx = %s\n\n", f.phi, f.k,
                 std::isfinite(f.xi) ? fmt(f.xi, 3).c_str() : "unknown", fmt(f.Ly, 4).c_str(), fmt(f.Lz, 4).c_str(),
                 lens.c_str());
    if (f.forces.empty()) {
      std::fprintf(md, "(no force in two or more boxes)\n");
    } else {
      std::fprintf(md, "| F |%s longest - shortest (in combined se) |\n|---|%s---|\n", head.c_str(), rule.c_str());
      for (double F : f.forces) {
        std::string row = "| " + fmt(F, 6) + " |";
        const RunData *shortest = nullptr, *longest = nullptr;
        for (const auto& l : f.lengths) {
          const RunData* r = at_force(l, F);
          if (!r) {
            row += " - |";
            continue;
          }
          row += " " + md_pm(r->V_s, r->V_s_se) + " |";
          if (!shortest) shortest = r;
          longest = r;
        }
        const double z = (longest->V_s - shortest->V_s) / std::hypot(longest->V_s_se, shortest->V_s_se);
        std::fprintf(md, "%s %s |\n", row.c_str(), std::isfinite(z) ? fmt(z, 3).c_str() : "-");
      }
    }
    // Intervals of consecutive forces that two or more lengths share, in force order.
    std::vector<std::pair<double, double>> spans;
    for (const auto& l : f.lengths)
      for (const auto& sl : l.slopes) spans.push_back({sl.F_lo, sl.F_hi});
    std::sort(spans.begin(), spans.end());
    std::vector<std::pair<double, double>> shared;
    for (std::size_t i = 0; i < spans.size();) {
      std::size_t j = i;
      while (j < spans.size() && spans[j] == spans[i]) ++j;
      if (j - i >= 2) shared.push_back(spans[i]);
      i = j;
    }
    if (!shared.empty()) {
      std::string sh;
      for (const auto& l : f.lengths) sh += " slope (Lx = " + fmt(l.Lx, 4) + ") |";
      std::fprintf(md, "\nLocal exponent d ln V_s / d ln F between consecutive forces (error propagated from the two "
                       "V_s, taken as independent; 95%% interval):\n\n| F |%s\n|---|%s\n", sh.c_str(), rule.c_str());
      for (const auto& [lo, hi] : shared) {
        std::string row = "| " + fmt(lo, 6) + " -> " + fmt(hi, 6) + " |";
        for (const auto& l : f.lengths) {
          const LocalSlope* sl = slope_over(l, lo, hi);
          // Not md_est: a zero error (one seed) is a missing error here, not a fixed value.
          char b[128] = "-";
          if (sl && std::isfinite(sl->slope.value))
            std::snprintf(b, sizeof b, "%.3f +- %.2g [%.3f, %.3f]", sl->slope.value, sl->slope.se, sl->slope.lo, sl->slope.hi);
          row += std::string(" ") + b + " |";
        }
        std::fprintf(md, "%s\n", row.c_str());
      }
    }
    Json lengths = Json::array();
    for (const BoxLength& l : f.lengths) {
      Json points = Json::array(), slopes = Json::array();
      for (const RunData* r : l.group->runs)
        points.push_back({{"force", r->force}, {"V_s", r->V_s}, {"V_s_se", r->V_s_se}});
      for (const LocalSlope& sl : l.slopes)
        slopes.push_back({{"F_lo", sl.F_lo}, {"F_hi", sl.F_hi}, {"slope", estimate_json(sl.slope)}});
      lengths.push_back({{"Lx", l.Lx}, {"points", points}, {"local_slopes", slopes}});
    }
    js.push_back({{"phi", f.phi}, {"k", f.k}, {"xi", f.xi}, {"cross_section", {f.Ly, f.Lz}},
                  {"forces_in_two_or_more", f.forces}, {"lengths", lengths}});
  }
  return js;
}

// Runs of one seed have no standard error: listed, with what that leaves out.
void unknown_errors_note(const std::vector<RunData>& runs, Json& js, std::FILE* md) {
  Json list = Json::array();
  std::string rows;
  for (const RunData& r : runs) {
    if (!std::isnan(r.V_s_se) && !std::isnan(r.T_s_se)) continue;
    list.push_back(r.dir);
    rows += "| " + r.dir + " | " + fmt(r.force) + " | " + std::to_string(r.seeds) + " | " + md_pm(r.V_s, r.V_s_se) +
            " | " + md_pm(r.T_s, r.T_s_se) + " |\n";
  }
  js["without_standard_error"] = list;
  if (rows.empty()) return;
  std::fprintf(md, "\nNote: %zu run(s) have no standard error (one seed): their V_s and T_s are shown without an error "
                   "bar (n/a) and are left out of every weighted fit (V_s(F), mobility, creep, T_s(xi)).\n\n"
                   "| run | F | seeds | V_s | T_s |\n|---|---|---|---|---|\n%s", list.size(), rows.c_str());
}

}  // namespace

std::string analyze(const std::vector<std::string>& args, const AnalyzeOptions& o, std::FILE* md) {
  if (args.empty()) throw InputError("analyze: no run directories given");
  std::vector<RunData> runs;
  for (const auto& d : expand_run_dirs(args)) runs.push_back(read_run(d));

  Json js = {{"runs", Json::array()}, {"groups", Json::array()}, {"box_lengths", Json::array()},
             {"crossover_vs_phi", Json::array()}, {"divergence", Json::array()}, {"temperature", Json::array()}};
  std::fprintf(md, "## Runs\n\n| run | phi | k | F | V_s (summary) | t_s (detected) | <V> over [t_s, end] | tau_int | d_rms exponent (late) | transverse |\n|---|---|---|---|---|---|---|---|---|---|\n");
  std::string vmd;  // the velocity-distribution table, printed after the runs
  std::string bmd;  // the bootstrap d_rms exponents, likewise
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunData& r = runs[i];
    const SteadyState ss = detect_steady_state(r.t, r.V);
    const Motion mo = classify_transverse(r.t, r.d);
    const BootstrapExponent bx = bootstrap_late_exponent(r.t, r.seed_r2);
    if (bx.ok) {
      char b[768];
      std::snprintf(b, sizeof b, "| %s | %.4g | %.3g | %.6g | %zu | %.3g | %s | %.4g | %.4g [%.4g, %.4g] | %s | [%.4g, %.4g] | %s | %s |\n",
                    r.dir.c_str(), r.phi, r.k, r.force, bx.seeds, bx.t_from, md_est(mo.exponent).c_str(), bx.full,
                    bx.percentile.value, bx.percentile.lo, bx.percentile.hi, bx.percentile.contains(0.5) ? "yes" : "no",
                    bx.expanded.lo, bx.expanded.hi, bx.expanded.contains(0.5) ? "yes" : "no", bx.label.c_str());
      bmd += b;
    }
    Json le = Json::array();
    for (const auto& e : local_exponents(r.t, r.d)) le.push_back({e.t, e.exponent, e.se});
    std::vector<Velocities> states;
    for (const auto& f : r.final_states) states.push_back(read_grain_velocities(f));
    const VelocityDistribution vd = velocity_distribution(states);
    std::fprintf(md, "| %s | %.4g | %.3g | %.6g | %s | %s | %s | %s | %s | %s |\n", r.dir.c_str(), r.phi,
                 r.k, r.force, md_pm(r.V_s, r.V_s_se).c_str(), ss.found ? fmt(ss.t_start, 5).c_str() : "not found",
                 ss.found ? md_est(ss.mean).c_str() : "-", ss.found ? fmt(ss.block.tau_int, 3).c_str() : "-",
                 md_est(mo.exponent).c_str(), mo.label.c_str());
    if (vd.ok) {
      char b[512];
      std::snprintf(b, sizeof b, "| %s | %.3g | %zu | %s | %.3g | %.3g | %.2g |\n", r.dir.c_str(), r.xi, vd.states,
                    md_est(vd.a2).c_str(), r.a2, vd.ks_D, vd.ks_p);
      vmd += b;
    }
    js["runs"].push_back(
        {{"dir", r.dir}, {"phi", r.phi}, {"k", r.k}, {"box", box_json(r.box)}, {"force", r.force}, {"xi", r.xi},
         {"V_s", r.V_s}, {"V_s_se", r.V_s_se}, {"T_s", r.T_s}, {"T_s_se", r.T_s_se}, {"steady_found", ss.found},
         {"t_steady", ss.t_start}, {"t_mser", ss.t_mser}, {"V_time_average", estimate_json(ss.mean)},
         {"block_size", ss.block.block_size}, {"tau_int_samples", ss.block.tau_int},
         {"d_rms_exponent", estimate_json(mo.exponent)}, {"transverse", mo.label},
         {"d_rms_bootstrap", bootstrap_json(bx)}, {"d_rms_local_exponents", le},
         {"velocity", {{"states", vd.states}, {"a2_final", estimate_json(vd.a2)}, {"a2_steady", r.a2},
                       {"ks_D", vd.ks_D}, {"ks_p", vd.ks_p}}}});
  }
  if (!bmd.empty())
    std::fprintf(md, "\n## Late-time d_rms exponent, bootstrap over seeds (%zu resamples; the regression error along one "
                     "curve ignores that its points are correlated)\n\n"
                     "| run | phi | k | F | seeds | from t | regression (naive) | all seeds | bootstrap median [95%% percentile] | "
                     "1/2 inside | expanded 95%% (small-n corrected) | 1/2 inside | class (median) |\n"
                     "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n%s",
                 BootstrapOptions{}.resamples, bmd.c_str());
  if (!vmd.empty())
    std::fprintf(md, "\n## Grain velocity distribution (final states, COM frame; Gaussian: a2 = 0)\n\n"
                     "| run | xi | states | a2 (final states) | a2 (steady window, summary) | KS distance from N(0,1) | KS p |\n"
                     "|---|---|---|---|---|---|---|\n%s", vmd.c_str());

  const std::vector<ForceGroup> groups = force_groups(runs);
  struct Cross {
    double phi, k;
    Box box;
    Estimate F, V;
  };
  std::vector<Cross> crosses;
  bool header = false;
  std::string cmd;  // the creep table, printed after the V_s(F) table
  for (const ForceGroup& g : groups) {
    if (g.runs.size() < 2) continue;  // one force: nothing to fit
    const CrossoverFit& free = g.free;
    const CrossoverFit& fixed = g.fixed;
    const MobilityFit& mob = g.mobility;
    const double phi = g.phi, k = g.k;
    if (!header) {
      std::fprintf(md, "\n## V_s(F) per (phi, k, box)  (crossover V = Vc[(F/Fc)^(-2a1) + (F/Fc)^(-2a2)]^(-1/2); 95%% CI)\n\n"
                       "| phi | k | box | forces | a1 (small F) | a2 (large F) | F_cross | V_cross | chi2/dof | F_cross (a1=1, a2=1/2) | V_cross (a1=1, a2=1/2) | mu_m (linear regime) | linear points | mu_m = Vc/Fc (a1=1, a2=1/2) |\n"
                       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
      header = true;
    }
    std::fprintf(md, "| %.4g | %.3g | %s | %zu | %s | %s | %s%s | %s | %s/%d | %s | %s | %s | %s | %s |\n", phi, k,
                 group_where(g).c_str(), g.runs.size(),
                 md_est(free.small_exponent).c_str(), md_est(free.large_exponent).c_str(),
                 md_est(free.F_cross).c_str(),
                 g.critical.creep ? " (creep: the crossover form does not apply)"
                 : free.ok && !free.cross_in_range ? " (outside the data)" : "",
                 md_est(free.V_cross).c_str(), fmt(free.q.chi2, 3).c_str(), free.q.dof,
                 md_est(fixed.F_cross).c_str(), md_est(fixed.V_cross).c_str(),
                 g.critical.creep ? "creep (no Stokes regime; below)" : mob.found ? md_est(mob.mu).c_str() : "no linear regime",
                 mob.found ? (std::to_string(mob.n_linear) + " (F <= " + fmt(mob.F_max_linear, 4) + ")").c_str() : "0",
                 md_est(fixed.small_prefactor).c_str());
    Json unweighted = Json::array();
    for (const RunData* r : g.unweighted) unweighted.push_back(r->dir);
    js["groups"].push_back(
        {{"phi", phi}, {"k", k}, {"xi", g.xi}, {"box", box_json(g.box)}, {"dt", g.dt}, {"forces", g.runs.size()},
         {"left_out_of_weighted_fits", unweighted},
         {"crossover_applies", !g.critical.creep}, {"crossover_free", crossover_json(free)},
         {"crossover_fixed_exponents", crossover_json(fixed)},
         {"mobility", {{"found", mob.found}, {"mu", estimate_json(mob.mu)}, {"n_linear", mob.n_linear},
                       {"F_max_linear", mob.F_max_linear}, {"slope", estimate_json(mob.slope)}}},
         {"critical", critical_json(g.critical)}});
    // The crossover form has V ~ F at small F: a curve with a threshold is not of that form, and
    // its fitted F_cross, V_cross (any size, any error) must not enter the comparison across phi.
    if (fixed.ok && !g.critical.creep) crosses.push_back({phi, k, g.box, fixed.F_cross, fixed.V_cross});
    if (g.critical.creep) {
      const CriticalForce& c = g.critical;
      char b[1024];
      std::snprintf(b, sizeof b, "| %.4g | %.3g | %s | %zu | %zu / %zu / %zu | %s | %s | %s/%d, p = %s | %s | %s | %s | %s |\n",
                    phi, k, group_where(g).c_str(), g.runs.size(), c.stuck, c.moving, c.outliers, fmt(c.F_stuck, 5).c_str(),
                    std::isfinite(c.F_moving) ? fmt(c.F_moving, 5).c_str() : "above the data",
                    fmt(c.linear.chi2, 3).c_str(), c.linear.dof, fmt(c.linear.p_value, 2).c_str(),
                    c.fit_ok ? (md_est(c.F_c) + (c.F_c_in_bracket ? "" : " (outside the bracket: the law does not fit these forces)")).c_str()
                             : (c.moving < 3 ? "needs 3 moving points" : "fit failed"),
                    c.fit_ok ? md_est(c.beta).c_str() : "-", c.fit_ok ? md_est(c.A).c_str() : "-",
                    c.fit_ok ? (fmt(c.q.chi2, 3) + "/" + std::to_string(c.q.dof)).c_str() : "-");
      cmd += b;
    }
  }
  unknown_errors_note(runs, js, md);
  if (!cmd.empty())
    std::fprintf(md, "\n## Creep: critical force (stuck: |V_s| <= 2 se; moving: V_s > 2 se; F_stuck < F_c <= F_moving)\n\n"
                     "| phi | k | box | forces | stuck / moving run / outliers | F_stuck | F_moving | V = mu F up to F_moving: chi2/dof | "
                     "F_c (V = A (F - F_c)^beta) | beta | A | chi2/dof |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n%s",
                 cmd.c_str());
  js["box_lengths"] = box_length_section(box_families(groups), md);

  // The paper: V_cross independent of phi, F_cross linear in phi (exponents fixed at 1 and 1/2).
  // Per (k, box): a group in a box too short for its forces has another crossover (the wake).
  auto key = [](double v) { return std::isfinite(v) ? std::lround(v * 1e3) : -1L; };
  std::map<std::array<long, 4>, std::vector<Cross>> cbyk;
  for (const auto& c : crosses) cbyk[{key(c.k), key(c.box[0]), key(c.box[1]), key(c.box[2])}].push_back(c);
  bool cheader = false;
  for (auto& [kk, cs] : cbyk) {
    if (cs.size() < 2) continue;
    std::vector<double> p, V, Vs, F, Fs;
    for (const auto& c : cs)
      p.push_back(c.phi), V.push_back(c.V.value), Vs.push_back(c.V.se), F.push_back(c.F.value), Fs.push_back(c.F.se);
    const MeanFit vm = weighted_mean(V, Vs);
    const LineFit fl = fit_line(p, F, Fs);
    if (!cheader) {
      std::fprintf(md, "\n## Crossover against phi (exponents fixed at 1 and 1/2)\n\n| k | box | phis | V_cross (weighted mean) | p(V_cross constant) | dF_cross/dphi | F_cross at phi = 0 | p(line) |\n|---|---|---|---|---|---|---|---|\n");
      cheader = true;
    }
    std::fprintf(md, "| %.3g | %s | %zu | %s | %s | %s | %s | %s |\n", cs.front().k, box_text(cs.front().box).c_str(), cs.size(), md_est(vm.mean).c_str(),
                 fmt(vm.q.p_value, 3).c_str(), md_est(fl.slope).c_str(), md_est(fl.intercept).c_str(),
                 fmt(fl.q.p_value, 3).c_str());
    js["crossover_vs_phi"].push_back(
        {{"k", cs.front().k}, {"box", box_json(cs.front().box)}, {"phis", cs.size()},
         {"V_cross_mean", estimate_json(vm.mean)}, {"V_cross_chi2", vm.q.chi2}, {"V_cross_p_constant", vm.q.p_value},
         {"F_cross_slope", estimate_json(fl.slope)}, {"F_cross_intercept", estimate_json(fl.intercept)},
         {"F_cross_line_p", fl.q.p_value}});
  }

  // The divergence of 1/mu_m with phi, per k.
  bool dheader = false;
  for (const DivergenceSet& ds : divergence_sets(groups, o.phi_J)) {
    if (!dheader) {
      std::fprintf(md, "\n## 1/mu_m = C (phi_J - phi)^(-gamma)\n\n| k | box | points | phi_J | gamma | C | chi2/dof |\n|---|---|---|---|---|---|---|\n");
      dheader = true;
    }
    for (const DivergenceFit* d : {&ds.free, &ds.fixed}) {
      if (!d->ok) continue;
      std::fprintf(md, "| %.3g | %s | %zu | %s | %s | %s | %s/%d |\n", ds.k, box_text(ds.box).c_str(), ds.phi.size(), md_est(d->phi_J).c_str(),
                   md_est(d->gamma).c_str(), md_est(d->C).c_str(), fmt(d->q.chi2, 3).c_str(), d->q.dof);
      js["divergence"].push_back({{"k", ds.k}, {"box", box_json(ds.box)}, {"points", ds.phi.size()},
                                  {"phi_J_fixed", d->phi_J_fixed}, {"phi_J", estimate_json(d->phi_J)},
                                  {"gamma", estimate_json(d->gamma)}, {"C", estimate_json(d->C)},
                                  {"chi2", d->q.chi2}, {"dof", d->q.dof}});
    }
  }

  // T_s against xi: the paper's T_s ~ xi^(4/3).
  bool theader = false;
  for (const TemperatureGroup& tg : temperature_groups(runs)) {
    if (!theader) {
      std::fprintf(md, "\n## T_s = A xi^beta (the paper: beta = 4/3)\n\n| phi | k | F | box | xi values | beta (seed errors) | beta (scaled by the scatter) | A | chi2/dof | p | 4/3 in the CI |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
      theader = true;
    }
    const bool in43 = tg.fit.ok && tg.fit.beta.contains(4.0 / 3.0);
    const bool in43s = tg.fit_scaled.ok && tg.fit_scaled.beta.contains(4.0 / 3.0);
    std::fprintf(md, "| %.4g | %.3g | %.4g | %s | %zu | %s | %s | %s | %s/%d | %s | %s / %s |\n", tg.phi, tg.k, tg.force,
                 box_text(tg.box).c_str(),
                 tg.runs.size(), md_est(tg.fit.beta).c_str(), md_est(tg.fit_scaled.beta).c_str(),
                 md_est(tg.fit.A).c_str(), fmt(tg.fit.q.chi2, 3).c_str(), tg.fit.q.dof, fmt(tg.fit.q.p_value, 3).c_str(),
                 in43 ? "yes" : "no", in43s ? "yes" : "no");
    js["temperature"].push_back(
        {{"phi", tg.phi}, {"k", tg.k}, {"force", tg.force}, {"box", box_json(tg.box)}, {"points", tg.runs.size()},
         {"ok", tg.fit.ok}, {"beta", estimate_json(tg.fit.beta)}, {"A", estimate_json(tg.fit.A)},
         {"chi2", tg.fit.q.chi2}, {"dof", tg.fit.q.dof}, {"p_value", tg.fit.q.p_value},
         {"beta_scaled", estimate_json(tg.fit_scaled.beta)}, {"four_thirds_in_ci", in43},
         {"four_thirds_in_ci_scaled", in43s}});
  }
  if (!header)
    std::fprintf(md, "\n(no (phi, k) with 3 or more forces: no V_s(F) fit)\n");
  const std::vector<DivergenceSet> dsets = divergence_sets(groups, o.phi_J);
  const SeedAnalysis seeds = seed_analysis(runs, groups, dsets);
  write_seed_markdown(seeds, md);
  js["seed_statistics"] = seed_json(seeds);
  if (!o.out.empty()) write_json_file(o.out, js);
  return json_text(js);
}

}  // namespace imd::analysis
