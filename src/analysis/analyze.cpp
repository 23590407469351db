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

namespace imd::analysis {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v, int digits = 6) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string json_est(const Estimate& e) {
  return "{\"value\": " + fmt(e.value, 9) + ", \"se\": " + fmt(e.se) + ", \"ci\": [" + fmt(e.lo) + ", " +
         fmt(e.hi) + "]}";
}

std::string md_est(const Estimate& e) {
  if (!std::isfinite(e.value)) return "-";
  char b[160];
  if (e.se == 0.0) std::snprintf(b, sizeof b, "%.4g (fixed)", e.value);
  else std::snprintf(b, sizeof b, "%.4g +- %.2g [%.4g, %.4g]", e.value, e.se, e.lo, e.hi);
  return b;
}

std::string json_bootstrap(const BootstrapExponent& b) {
  return "{\"ok\": " + std::string(b.ok ? "true" : "false") + ", \"seeds\": " + std::to_string(b.seeds) +
         ", \"resamples\": " + std::to_string(b.resamples) + ", \"points\": " + std::to_string(b.points) +
         ", \"t_from\": " + fmt(b.t_from) + ", \"all_seeds\": " + fmt(b.full) + ", \"percentile\": " +
         json_est(b.percentile) + ", \"half_in_percentile\": " + (b.ok && b.percentile.contains(0.5) ? "true" : "false") +
         ", \"expanded\": " + json_est(b.expanded) + ", \"half_in_expanded\": " +
         (b.ok && b.expanded.contains(0.5) ? "true" : "false") + ", \"class\": \"" + b.label + "\"}";
}

std::string json_critical(const CriticalForce& c) {
  return "{\"creep\": " + std::string(c.creep ? "true" : "false") + ", \"F_stuck\": " + fmt(c.F_stuck) +
         ", \"F_moving\": " + fmt(c.F_moving) + ", \"stuck\": " + std::to_string(c.stuck) + ", \"moving\": " +
         std::to_string(c.moving) + ", \"outliers\": " + std::to_string(c.outliers) + ", \"linear_chi2\": " +
         fmt(c.linear.chi2) + ", \"linear_dof\": " + std::to_string(c.linear.dof) + ", \"linear_p\": " +
         fmt(c.linear.p_value) + ", \"fit_ok\": " + (c.fit_ok ? "true" : "false") + ", \"F_c\": " + json_est(c.F_c) +
         ", \"beta\": " + json_est(c.beta) + ", \"A\": " + json_est(c.A) + ", \"F_c_in_bracket\": " +
         (c.F_c_in_bracket ? "true" : "false") + ", \"chi2\": " + fmt(c.q.chi2) + ", \"dof\": " +
         std::to_string(c.q.dof) + "}";
}

// GCC 12 reports a bogus overlap (-Wrestrict) in std::string's insert when a literal is prepended to
// a temporary string, as here: GCC bug 105329.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
std::string json_box(const Box& b) { return "[" + fmt(b[0]) + ", " + fmt(b[1]) + ", " + fmt(b[2]) + "]"; }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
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
std::string box_length_section(const std::vector<BoxFamily>& families, std::FILE* md) {
  if (!families.empty())
    std::fprintf(md, "\n## V_s(F) against the box length Lx (same phi, k, xi and cross-section; a box too short for a fast "
                     "intruder puts it in its own periodic wake)\n");
  std::string js;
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
          char b[96];
          std::snprintf(b, sizeof b, " %.5g +- %.2g |", r->V_s, r->V_s_se);
          row += b;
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
    js += std::string(js.empty() ? "" : ",\n") + "    {\"phi\": " + fmt(f.phi) + ", \"k\": " + fmt(f.k) + ", \"xi\": " +
          fmt(f.xi) + ", \"cross_section\": [" + fmt(f.Ly) + ", " + fmt(f.Lz) + "], \"forces_in_two_or_more\": [";
    for (std::size_t i = 0; i < f.forces.size(); ++i) js += (i ? ", " : "") + fmt(f.forces[i], 9);
    js += "],\n     \"lengths\": [";
    for (std::size_t li = 0; li < f.lengths.size(); ++li) {
      const BoxLength& l = f.lengths[li];
      js += std::string(li ? ",\n       " : "") + "{\"Lx\": " + fmt(l.Lx) + ", \"points\": [";
      for (std::size_t i = 0; i < l.group->runs.size(); ++i) {
        const RunData& r = *l.group->runs[i];
        js += std::string(i ? ", " : "") + "{\"force\": " + fmt(r.force, 9) + ", \"V_s\": " + fmt(r.V_s, 9) +
              ", \"V_s_se\": " + fmt(r.V_s_se) + "}";
      }
      js += "], \"local_slopes\": [";
      for (std::size_t i = 0; i < l.slopes.size(); ++i)
        js += std::string(i ? ", " : "") + "{\"F_lo\": " + fmt(l.slopes[i].F_lo, 9) + ", \"F_hi\": " +
              fmt(l.slopes[i].F_hi, 9) + ", \"slope\": " + json_est(l.slopes[i].slope) + "}";
      js += "]}";
    }
    js += "]}";
  }
  return js;
}

}  // namespace

std::string analyze(const std::vector<std::string>& args, const AnalyzeOptions& o, std::FILE* md) {
  if (args.empty()) throw InputError("analyze: no run directories given");
  std::vector<RunData> runs;
  for (const auto& d : expand_run_dirs(args)) runs.push_back(read_run(d));

  std::string js = "{\n  \"runs\": [\n";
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
    std::string le = "[";
    for (const auto& e : local_exponents(r.t, r.d))
      le += std::string(le.size() > 1 ? ", " : "") + "[" + fmt(e.t) + ", " + fmt(e.exponent) + ", " + fmt(e.se) + "]";
    le += "]";
    std::vector<Velocities> states;
    for (const auto& f : r.final_states) states.push_back(read_grain_velocities(f));
    const VelocityDistribution vd = velocity_distribution(states);
    std::fprintf(md, "| %s | %.4g | %.3g | %.6g | %.5g +- %.2g | %s | %s | %s | %s | %s |\n", r.dir.c_str(), r.phi,
                 r.k, r.force, r.V_s, r.V_s_se, ss.found ? fmt(ss.t_start, 5).c_str() : "not found",
                 ss.found ? md_est(ss.mean).c_str() : "-", ss.found ? fmt(ss.block.tau_int, 3).c_str() : "-",
                 md_est(mo.exponent).c_str(), mo.label.c_str());
    if (vd.ok) {
      char b[512];
      std::snprintf(b, sizeof b, "| %s | %.3g | %zu | %s | %.3g | %.3g | %.2g |\n", r.dir.c_str(), r.xi, vd.states,
                    md_est(vd.a2).c_str(), r.a2, vd.ks_D, vd.ks_p);
      vmd += b;
    }
    js += "    {\"dir\": " + json_string(r.dir) + ", \"phi\": " + fmt(r.phi) + ", \"k\": " + fmt(r.k) +
          ", \"box\": " + json_box(r.box) + ", \"force\": " + fmt(r.force, 9) + ", \"xi\": " + fmt(r.xi) +
          ", \"V_s\": " + fmt(r.V_s, 9) +
          ", \"V_s_se\": " + fmt(r.V_s_se) + ", \"T_s\": " + fmt(r.T_s, 9) + ", \"T_s_se\": " + fmt(r.T_s_se) +
          ", \"steady_found\": " + (ss.found ? "true" : "false") + ", \"t_steady\": " + fmt(ss.t_start) + ", \"t_mser\": " + fmt(ss.t_mser) +
          ", \"V_time_average\": " + json_est(ss.mean) + ", \"block_size\": " + fmt(double(ss.block.block_size)) +
          ", \"tau_int_samples\": " + fmt(ss.block.tau_int) + ", \"d_rms_exponent\": " + json_est(mo.exponent) +
          ", \"transverse\": " + json_string(mo.label) + ", \"d_rms_bootstrap\": " + json_bootstrap(bx) +
          ", \"d_rms_local_exponents\": " + le + ", \"velocity\": {\"states\": " + std::to_string(vd.states) +
          ", \"a2_final\": " + json_est(vd.a2) + ", \"a2_steady\": " + fmt(r.a2) + ", \"ks_D\": " + fmt(vd.ks_D) +
          ", \"ks_p\": " + fmt(vd.ks_p) + "}}" + (i + 1 < runs.size() ? "," : "") + "\n";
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
  js += "  ],\n  \"groups\": [\n";

  const std::vector<ForceGroup> groups = force_groups(runs);
  struct Cross {
    double phi, k;
    Box box;
    Estimate F, V;
  };
  std::vector<Cross> crosses;
  bool first_group = true;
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
                 box_text(g.box).c_str(), g.runs.size(),
                 md_est(free.small_exponent).c_str(), md_est(free.large_exponent).c_str(),
                 md_est(free.F_cross).c_str(),
                 g.critical.creep ? " (creep: the crossover form does not apply)"
                 : free.ok && !free.cross_in_range ? " (outside the data)" : "",
                 md_est(free.V_cross).c_str(), fmt(free.q.chi2, 3).c_str(), free.q.dof,
                 md_est(fixed.F_cross).c_str(), md_est(fixed.V_cross).c_str(),
                 g.critical.creep ? "creep (no Stokes regime; below)" : mob.found ? md_est(mob.mu).c_str() : "no linear regime",
                 mob.found ? (std::to_string(mob.n_linear) + " (F <= " + fmt(mob.F_max_linear, 4) + ")").c_str() : "0",
                 md_est(fixed.small_prefactor).c_str());
    auto jcross = [&](const CrossoverFit& c) {
      return "{\"ok\": " + std::string(c.ok ? "true" : "false") + ", \"small_exponent\": " + json_est(c.small_exponent) +
             ", \"large_exponent\": " + json_est(c.large_exponent) + ", \"F_cross\": " + json_est(c.F_cross) +
             ", \"V_cross\": " + json_est(c.V_cross) + ", \"small_prefactor\": " + json_est(c.small_prefactor) +
             ", \"large_prefactor\": " + json_est(c.large_prefactor) + ", \"sharpness\": " + fmt(c.sharpness) +
             ", \"cross_in_range\": " + (c.cross_in_range ? "true" : "false") + ", \"chi2\": " + fmt(c.q.chi2) +
             ", \"dof\": " + std::to_string(c.q.dof) + ", \"p_value\": " + fmt(c.q.p_value) + "}";
    };
    js += std::string(first_group ? "" : ",\n") + "    {\"phi\": " + fmt(phi) + ", \"k\": " + fmt(k) +
          ", \"xi\": " + fmt(g.xi) + ", \"box\": " + json_box(g.box) + ", \"forces\": " + std::to_string(g.runs.size()) +
          ", \"crossover_applies\": " + (g.critical.creep ? "false" : "true") +
          ",\n     \"crossover_free\": " + jcross(free) +
          ",\n     \"crossover_fixed_exponents\": " + jcross(fixed) + ",\n     \"mobility\": {\"found\": " +
          (mob.found ? "true" : "false") + ", \"mu\": " + json_est(mob.mu) + ", \"n_linear\": " +
          std::to_string(mob.n_linear) + ", \"F_max_linear\": " + fmt(mob.F_max_linear) + ", \"slope\": " +
          json_est(mob.slope) + "},\n     \"critical\": " + json_critical(g.critical) + "}";
    first_group = false;
    // The crossover form has V ~ F at small F: a curve with a threshold is not of that form, and
    // its fitted F_cross, V_cross (any size, any error) must not enter the comparison across phi.
    if (fixed.ok && !g.critical.creep) crosses.push_back({phi, k, g.box, fixed.F_cross, fixed.V_cross});
    if (g.critical.creep) {
      const CriticalForce& c = g.critical;
      char b[1024];
      std::snprintf(b, sizeof b, "| %.4g | %.3g | %s | %zu | %zu / %zu / %zu | %s | %s | %s/%d, p = %s | %s | %s | %s | %s |\n",
                    phi, k, box_text(g.box).c_str(), g.runs.size(), c.stuck, c.moving, c.outliers, fmt(c.F_stuck, 5).c_str(),
                    std::isfinite(c.F_moving) ? fmt(c.F_moving, 5).c_str() : "above the data",
                    fmt(c.linear.chi2, 3).c_str(), c.linear.dof, fmt(c.linear.p_value, 2).c_str(),
                    c.fit_ok ? (md_est(c.F_c) + (c.F_c_in_bracket ? "" : " (outside the bracket: the law does not fit these forces)")).c_str()
                             : (c.moving < 3 ? "needs 3 moving points" : "fit failed"),
                    c.fit_ok ? md_est(c.beta).c_str() : "-", c.fit_ok ? md_est(c.A).c_str() : "-",
                    c.fit_ok ? (fmt(c.q.chi2, 3) + "/" + std::to_string(c.q.dof)).c_str() : "-");
      cmd += b;
    }
  }
  if (!cmd.empty())
    std::fprintf(md, "\n## Creep: critical force (stuck: |V_s| <= 2 se; moving: V_s > 2 se; F_stuck < F_c <= F_moving)\n\n"
                     "| phi | k | box | forces | stuck / moving run / outliers | F_stuck | F_moving | V = mu F up to F_moving: chi2/dof | "
                     "F_c (V = A (F - F_c)^beta) | beta | A | chi2/dof |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n%s",
                 cmd.c_str());
  js += "\n  ],\n  \"box_lengths\": [\n" + box_length_section(box_families(groups), md);
  js += "\n  ],\n  \"crossover_vs_phi\": [\n";

  // The paper: V_cross independent of phi, F_cross linear in phi (exponents fixed at 1 and 1/2).
  // Per (k, box): a group in a box too short for its forces has another crossover (the wake).
  auto key = [](double v) { return std::isfinite(v) ? std::lround(v * 1e3) : -1L; };
  std::map<std::array<long, 4>, std::vector<Cross>> cbyk;
  for (const auto& c : crosses) cbyk[{key(c.k), key(c.box[0]), key(c.box[1]), key(c.box[2])}].push_back(c);
  bool first_c = true, cheader = false;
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
    js += std::string(first_c ? "" : ",\n") + "    {\"k\": " + fmt(cs.front().k) + ", \"box\": " +
          json_box(cs.front().box) + ", \"phis\": " +
          std::to_string(cs.size()) + ", \"V_cross_mean\": " + json_est(vm.mean) + ", \"V_cross_chi2\": " +
          fmt(vm.q.chi2) + ", \"V_cross_p_constant\": " + fmt(vm.q.p_value) + ", \"F_cross_slope\": " +
          json_est(fl.slope) + ", \"F_cross_intercept\": " + json_est(fl.intercept) + ", \"F_cross_line_p\": " +
          fmt(fl.q.p_value) + "}";
    first_c = false;
  }
  js += "\n  ],\n  \"divergence\": [\n";

  // The divergence of 1/mu_m with phi, per k.
  bool first_div = true;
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
      js += std::string(first_div ? "" : ",\n") + "    {\"k\": " + fmt(ds.k) + ", \"box\": " + json_box(ds.box) +
            ", \"points\": " +
            std::to_string(ds.phi.size()) + ", \"phi_J_fixed\": " + (d->phi_J_fixed ? "true" : "false") +
            ", \"phi_J\": " + json_est(d->phi_J) + ", \"gamma\": " + json_est(d->gamma) + ", \"C\": " +
            json_est(d->C) + ", \"chi2\": " + fmt(d->q.chi2) + ", \"dof\": " + std::to_string(d->q.dof) + "}";
      first_div = false;
    }
  }
  js += "\n  ],\n  \"temperature\": [\n";

  // T_s against xi: the paper's T_s ~ xi^(4/3).
  bool first_t = true;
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
    js += std::string(first_t ? "" : ",\n") + "    {\"phi\": " + fmt(tg.phi) + ", \"k\": " + fmt(tg.k) +
          ", \"force\": " + fmt(tg.force) + ", \"box\": " + json_box(tg.box) + ", \"points\": " + std::to_string(tg.runs.size()) +
          ", \"ok\": " + (tg.fit.ok ? "true" : "false") + ", \"beta\": " + json_est(tg.fit.beta) + ", \"A\": " +
          json_est(tg.fit.A) + ", \"chi2\": " + fmt(tg.fit.q.chi2) + ", \"dof\": " + std::to_string(tg.fit.q.dof) +
          ", \"p_value\": " + fmt(tg.fit.q.p_value) + ", \"beta_scaled\": " + json_est(tg.fit_scaled.beta) +
          ", \"four_thirds_in_ci\": " + (in43 ? "true" : "false") + ", \"four_thirds_in_ci_scaled\": " +
          (in43s ? "true" : "false") + "}";
    first_t = false;
  }
  if (!header)
    std::fprintf(md, "\n(no (phi, k) with 3 or more forces: no V_s(F) fit)\n");
  const std::vector<DivergenceSet> dsets = divergence_sets(groups, o.phi_J);
  const SeedAnalysis seeds = seed_analysis(runs, groups, dsets);
  write_seed_markdown(seeds, md);
  js += "\n  ],\n  \"seed_statistics\": " + seed_json(seeds) + "\n}\n";

  if (!o.out.empty()) {
    write_file_atomically(o.out, js);
  }
  return js;
}

}  // namespace imd::analysis
