// The Markdown report of `analyze` (analysis_results.hpp): one table per kind of result, in the
// order a reader checks them.
#include <cmath>
#include <cstdio>
#include <string>

#include "analysis_results.hpp"

namespace imd::analysis::detail {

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
  if (std::isnan(se))
    std::snprintf(b, sizeof b, "%.5g +- n/a", v);
  else
    std::snprintf(b, sizeof b, "%.5g +- %.2g", v, se);
  return b;
}

// A force group's box, with its time step when the scene gave it (groups differ in either).
std::string group_where(const ForceGroup& g) {
  return box_text(g.box) + (std::isfinite(g.dt) ? ", dt " + fmt(g.dt, 4) : "");
}

// The interval's quantile after it: "t7" (Student t, 7 dof; Welch-Satterthwaite dof are not
// whole), "z" (normal: errors taken as known); nothing for other intervals.
std::string md_quantile(double dof) {
  if (std::isnan(dof)) return "";
  if (std::isinf(dof)) return " z";
  char b[32];
  std::snprintf(b, sizeof b, " t%.2g", dof);
  return b;
}

std::string md_est(const Estimate& e) {
  if (!std::isfinite(e.value)) return "-";
  char b[160];
  if (e.se == 0.0)
    std::snprintf(b, sizeof b, "%.4g (fixed)", e.value);
  else
    std::snprintf(b, sizeof b, "%.4g +- %.2g [%.4g, %.4g]%s", e.value, e.se, e.lo, e.hi,
                  md_quantile(e.dof).c_str());
  return b;
}

bool fitted(const ForceGroup& g) { return g.runs.size() >= 2; }  // one force: nothing to fit

void runs_table(const AnalysisResults& res, std::FILE* md) {
  std::fprintf(md,
               "## Runs\n\n| run | phi | k | F | V_s (summary) | t_s (detected) | <V> over [t_s, end] | "
               "tau_int | d_rms exponent (late) | transverse |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const RunAnalysis& a : res.per_run) {
    const RunData& r = *a.run;
    const SteadyState& ss = a.steady;
    std::fprintf(md, "| %s | %.4g | %.3g | %.6g | %s | %s | %s | %s | %s | %s |\n", r.dir.c_str(), r.phi, r.k,
                 r.force, md_pm(r.V_s, r.V_s_se).c_str(), ss.found ? fmt(ss.t_start, 5).c_str() : "not found",
                 ss.found ? md_est(ss.mean).c_str() : "-", ss.found ? fmt(ss.block.tau_int, 3).c_str() : "-",
                 md_est(a.motion.exponent).c_str(), a.motion.label.c_str());
  }
}

void bootstrap_table(const AnalysisResults& res, std::FILE* md) {
  std::string rows;
  for (const RunAnalysis& a : res.per_run) {
    const RunData& r = *a.run;
    const BootstrapExponent& bx = a.bootstrap;
    if (!bx.ok) continue;
    char b[768];
    std::snprintf(b, sizeof b,
                  "| %s | %.4g | %.3g | %.6g | %zu | %.3g | %s | %.4g | %.4g [%.4g, %.4g] | %s | [%.4g, "
                  "%.4g] | %s | %s |\n",
                  r.dir.c_str(), r.phi, r.k, r.force, bx.seeds, bx.t_from, md_est(a.motion.exponent).c_str(),
                  bx.full, bx.percentile.value, bx.percentile.lo, bx.percentile.hi,
                  bx.percentile.contains(0.5) ? "yes" : "no", bx.expanded.lo, bx.expanded.hi,
                  bx.expanded.contains(0.5) ? "yes" : "no", bx.label.c_str());
    rows += b;
  }
  if (rows.empty()) return;
  std::fprintf(
      md,
      "\n## Late-time d_rms exponent, bootstrap over seeds (%zu resamples; the regression error along one "
      "curve ignores that its points are correlated)\n\n"
      "| run | phi | k | F | seeds | from t | regression (naive) | all seeds | bootstrap median [95%% "
      "percentile] | "
      "1/2 inside | expanded 95%% (small-n corrected) | 1/2 inside | class (median) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n%s",
      BootstrapOptions{}.resamples, rows.c_str());
}

void velocity_table(const AnalysisResults& res, std::FILE* md) {
  std::string rows;
  for (const RunAnalysis& a : res.per_run) {
    const RunData& r = *a.run;
    const VelocityDistribution& vd = a.velocity;
    if (!vd.ok) continue;
    char b[512];
    std::snprintf(b, sizeof b, "| %s | %.3g | %zu | %s | %.3g | %.3g | %.2g |\n", r.dir.c_str(), r.xi,
                  vd.states, md_est(vd.a2).c_str(), r.a2, vd.ks_D, vd.ks_p);
    rows += b;
  }
  if (rows.empty()) return;
  std::fprintf(md,
               "\n## Grain velocity distribution (final states, COM frame; Gaussian: a2 = 0)\n\n"
               "| run | xi | states | a2 (final states) | a2 (steady window, summary) | KS distance from "
               "N(0,1) | KS p |\n"
               "|---|---|---|---|---|---|---|\n%s",
               rows.c_str());
}

void force_groups_table(const AnalysisResults& res, std::FILE* md) {
  bool header = false;
  for (const ForceGroup& g : res.groups) {
    if (!fitted(g)) continue;
    const CrossoverFit& free = g.free;
    const CrossoverFit& fixed = g.fixed;
    const MobilityFit& mob = g.mobility;
    if (!header) {
      std::fprintf(md,
                   "\n## V_s(F) per (phi, k, box)  (crossover V = Vc[(F/Fc)^(-2a1) + (F/Fc)^(-2a2)]^(-1/2); "
                   "95%% CI)\n\n"
                   "| phi | k | box | forces | a1 (small F) | a2 (large F) | F_cross | V_cross | chi2/dof | "
                   "F_cross (a1=1, a2=1/2) | V_cross (a1=1, a2=1/2) | mu_m (linear regime) | linear points | "
                   "mu_m = Vc/Fc (a1=1, a2=1/2) | intervals |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
      header = true;
    }
    std::fprintf(
        md, "| %.4g | %.3g | %s | %zu | %s | %s | %s%s | %s | %s/%d | %s | %s | %s | %s | %s | %s |\n", g.phi,
        g.k, group_where(g).c_str(), g.runs.size(), md_est(free.small_exponent).c_str(),
        md_est(free.large_exponent).c_str(), md_est(free.F_cross).c_str(),
        g.critical.creep                  ? " (creep: the crossover form does not apply)"
        : free.ok && !free.cross_in_range ? " (outside the data)"
                                          : "",
        md_est(free.V_cross).c_str(), fmt(free.q.chi2, 3).c_str(), free.q.dof, md_est(fixed.F_cross).c_str(),
        md_est(fixed.V_cross).c_str(),
        g.critical.creep ? "creep (no Stokes regime; below)"
        : mob.found      ? md_est(mob.mu).c_str()
                         : "no linear regime",
        mob.found ? (std::to_string(mob.n_linear) + " (F <= " + fmt(mob.F_max_linear, 4) + ")").c_str() : "0",
        md_est(fixed.small_prefactor).c_str(), g.interval_method.c_str());
  }
}

// Runs of one seed have no standard error: listed, with what that leaves out.
void unknown_errors_note(const AnalysisResults& res, std::FILE* md) {
  std::size_t n = 0;
  std::string rows;
  for (const RunData& r : res.runs) {
    if (!std::isnan(r.V_s_se) && !std::isnan(r.T_s_se)) continue;
    ++n;
    rows += "| " + r.dir + " | " + fmt(r.force) + " | " + std::to_string(r.seeds) + " | " +
            md_pm(r.V_s, r.V_s_se) + " | " + md_pm(r.T_s, r.T_s_se) + " |\n";
  }
  if (rows.empty()) return;
  std::fprintf(
      md,
      "\nNote: %zu run(s) have no standard error (one seed): their V_s and T_s are shown without an error "
      "bar (n/a) and are left out of every weighted fit (V_s(F), mobility, creep, T_s(xi)).\n\n"
      "| run | F | seeds | V_s | T_s |\n|---|---|---|---|---|\n%s",
      n, rows.c_str());
}

void creep_table(const AnalysisResults& res, std::FILE* md) {
  std::string rows;
  for (const ForceGroup& g : res.groups) {
    if (!fitted(g) || !g.critical.creep) continue;
    const CriticalForce& c = g.critical;
    char b[1024];
    std::snprintf(
        b, sizeof b,
        "| %.4g | %.3g | %s | %zu | %zu / %zu / %zu | %s | %s | %s/%d, p = %s | %s | %s | %s | %s |\n", g.phi,
        g.k, group_where(g).c_str(), g.runs.size(), c.stuck, c.moving, c.outliers, fmt(c.F_stuck, 5).c_str(),
        std::isfinite(c.F_moving) ? fmt(c.F_moving, 5).c_str() : "above the data",
        fmt(c.linear.chi2, 3).c_str(), c.linear.dof, fmt(c.linear.p_value, 2).c_str(),
        c.fit_ok ? (md_est(c.F_c) +
                    (c.F_c_in_bracket ? "" : " (outside the bracket: the law does not fit these forces)"))
                       .c_str()
                 : (c.moving < 3 ? "needs 3 moving points" : "fit failed"),
        c.fit_ok ? md_est(c.beta).c_str() : "-", c.fit_ok ? md_est(c.A).c_str() : "-",
        c.fit_ok ? (fmt(c.q.chi2, 3) + "/" + std::to_string(c.q.dof)).c_str() : "-");
    rows += b;
  }
  if (rows.empty()) return;
  std::fprintf(
      md,
      "\n## Creep: critical force (stuck: |V_s| <= 2 se; moving: V_s > 2 se; F_stuck < F_c <= F_moving)\n\n"
      "| phi | k | box | forces | stuck / moving run / outliers | F_stuck | F_moving | V = mu F up to "
      "F_moving: chi2/dof | "
      "F_c (V = A (F - F_c)^beta) | beta | A | chi2/dof "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|\n%s",
      rows.c_str());
}

const LocalSlope* slope_over(const BoxLength& l, double F_lo, double F_hi) {
  for (const auto& s : l.slopes)
    if (s.F_lo == F_lo && s.F_hi == F_hi) return &s;
  return nullptr;
}

// The local exponents of one family's lengths over the force intervals they share.
void box_slopes_table(const BoxComparison& c, const std::string& rule, std::FILE* md) {
  const BoxFamily& f = *c.family;
  std::string sh;
  for (const auto& l : f.lengths) sh += " slope (Lx = " + fmt(l.Lx, 4) + ") |";
  std::fprintf(md,
               "\nLocal exponent d ln V_s / d ln F between consecutive forces (error propagated from the two "
               "V_s, taken as independent; 95%% interval, t quantile of the two seed sets' "
               "Welch-Satterthwaite dof):\n\n| F |%s\n|---|%s\n",
               sh.c_str(), rule.c_str());
  for (const auto& [lo, hi] : c.shared_spans) {
    std::string row = "| " + fmt(lo, 6) + " -> " + fmt(hi, 6) + " |";
    for (const auto& l : f.lengths) {
      const LocalSlope* sl = slope_over(l, lo, hi);
      // Not md_est: a zero error (one seed) is a missing error here, not a fixed value.
      char b[128] = "-";
      if (sl && std::isfinite(sl->slope.value))
        std::snprintf(b, sizeof b, "%.3f +- %.2g [%.3f, %.3f]%s", sl->slope.value, sl->slope.se, sl->slope.lo,
                      sl->slope.hi, md_quantile(sl->slope.dof).c_str());
      row += std::string(" ") + b + " |";
    }
    std::fprintf(md, "%s\n", row.c_str());
  }
}

// V_s(F) of one family side by side per box length, then its local exponents.
void box_family_tables(const BoxComparison& c, std::FILE* md) {
  const BoxFamily& f = *c.family;
  std::string lens, head, rule;
  for (const auto& l : f.lengths) {
    lens += std::string(lens.empty() ? "" : ", ") + fmt(l.Lx, 4);
    head += " V_s (Lx = " + fmt(l.Lx, 4) + ") |";
    rule += "---|";
  }
  std::fprintf(md, "\n### phi = %.4g, k = %.3g, xi = %s, cross-section %s x %s: Lx = %s\n\n", f.phi, f.k,
               std::isfinite(f.xi) ? fmt(f.xi, 3).c_str() : "unknown", fmt(f.Ly, 4).c_str(),
               fmt(f.Lz, 4).c_str(), lens.c_str());
  if (c.rows.empty()) {
    std::fprintf(md, "(no force in two or more boxes)\n");
  } else {
    std::fprintf(md, "| F |%s longest - shortest (in combined se) |\n|---|%s---|\n", head.c_str(),
                 rule.c_str());
    for (const BoxForceRow& br : c.rows) {
      std::string row = "| " + fmt(br.F, 6) + " |";
      for (const RunData* r : br.at_length) {
        row += ' ';
        row += r ? md_pm(r->V_s, r->V_s_se) : std::string("-");
        row += " |";
      }
      std::fprintf(md, "%s %s |\n", row.c_str(), std::isfinite(br.z) ? fmt(br.z, 3).c_str() : "-");
    }
  }
  if (!c.shared_spans.empty()) box_slopes_table(c, rule, md);
}

void box_lengths_section(const AnalysisResults& res, std::FILE* md) {
  if (!res.box_comparisons.empty())
    std::fprintf(md,
                 "\n## V_s(F) against the box length Lx (same phi, k, xi and cross-section; a box too short "
                 "for a fast "
                 "intruder puts it in its own periodic wake)\n");
  for (const BoxComparison& c : res.box_comparisons) box_family_tables(c, md);
}

void divergence_table(const AnalysisResults& res, std::FILE* md) {
  if (res.divergence.empty()) return;
  std::fprintf(md,
               "\n## 1/mu_m = C (phi_J - phi)^(-gamma)\n\n| k | box | points | phi_J | gamma | C | chi2/dof "
               "|\n|---|---|---|---|---|---|---|\n");
  for (const DivergenceSet& ds : res.divergence)
    for (const DivergenceFit* d : {&ds.free, &ds.fixed}) {
      if (!d->ok) continue;
      std::fprintf(md, "| %.3g | %s | %zu | %s | %s | %s | %s/%d |\n", ds.k, box_text(ds.box).c_str(),
                   ds.phi.size(), md_est(d->phi_J).c_str(), md_est(d->gamma).c_str(), md_est(d->C).c_str(),
                   fmt(d->q.chi2, 3).c_str(), d->q.dof);
    }
}

// T_s against xi: the paper's T_s ~ xi^(4/3).
void temperature_table(const AnalysisResults& res, std::FILE* md) {
  if (res.temperature.empty()) return;
  std::fprintf(md,
               "\n## T_s = A xi^beta (the paper: beta = 4/3)\n\n| phi | k | F | box | xi values | beta (seed "
               "errors) | beta (scaled by the scatter) | A | chi2/dof | p | 4/3 in the CI "
               "|\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const TemperatureGroup& tg : res.temperature) {
    const bool in43 = tg.fit.ok && tg.fit.beta.contains(4.0 / 3.0);
    const bool in43s = tg.fit_scaled.ok && tg.fit_scaled.beta.contains(4.0 / 3.0);
    std::fprintf(md, "| %.4g | %.3g | %.4g | %s | %zu | %s | %s | %s | %s/%d | %s | %s / %s |\n", tg.phi,
                 tg.k, tg.force, box_text(tg.box).c_str(), tg.runs.size(), md_est(tg.fit.beta).c_str(),
                 md_est(tg.fit_scaled.beta).c_str(), md_est(tg.fit.A).c_str(), fmt(tg.fit.q.chi2, 3).c_str(),
                 tg.fit.q.dof, fmt(tg.fit.q.p_value, 3).c_str(), in43 ? "yes" : "no", in43s ? "yes" : "no");
  }
}

}  // namespace

void write_analysis_markdown(const AnalysisResults& res, std::FILE* md) {
  std::fprintf(md,
               "Intervals are 95%%. After an interval, tN names its Student t quantile with N degrees of "
               "freedom (the seeds behind it; Welch-Satterthwaite where they differ between points), z a "
               "normal quantile (errors taken as known).\n\n");
  runs_table(res, md);
  bootstrap_table(res, md);
  velocity_table(res, md);
  force_groups_table(res, md);
  unknown_errors_note(res, md);
  creep_table(res, md);
  box_lengths_section(res, md);
  divergence_table(res, md);
  temperature_table(res, md);
  write_structure_markdown(res, md);
  bool any_fit = false;
  for (const ForceGroup& g : res.groups) any_fit = any_fit || fitted(g);
  if (!any_fit) std::fprintf(md, "\n(no (phi, k) with 3 or more forces: no V_s(F) fit)\n");
  write_seed_markdown(res.seeds, md);
}

}  // namespace imd::analysis::detail
