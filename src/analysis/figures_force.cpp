// Figs. 3 and 4: the steady velocity V_s(F) with its fits, against the box length, and the
// inverse mobility against phi.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "figure_script.hpp"

namespace imd::analysis::figure {

namespace {

std::string crossover_expr(const CrossoverFit& c) {
  // V = Vc [(F/Fc)^(-s a1) + (F/Fc)^(-s a2)]^(-1/s)
  const std::string Fc = num(c.F_cross.value), Vc = num(c.V_cross.value), s = num(c.sharpness),
                    a1 = num(c.small_exponent.value), a2 = num(c.large_exponent.value);
  return Vc + "*((x/" + Fc + ")**(-" + s + "*" + a1 + ") + (x/" + Fc + ")**(-" + s + "*" + a2 + "))**(-1.0/" +
         s + ")";
}

// The x range of a V_s(F) figure: the forces run, a factor 2 either side, so that fitted lines
// are drawn where there are data and do not stretch the axes.
std::string xrange_of_forces(const std::vector<const ForceGroup*>& gs) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const ForceGroup* g : gs)
    for (auto* r : g->runs)
      if (r->force > 0.0) lo = std::min(lo, r->force), hi = std::max(hi, r->force);
  if (!(hi > 0.0)) return "";
  return "set xrange [" + num(lo / 2) + ":" + num(hi * 2) + "]\n";
}

// The points of a group a log axis cannot show (V_s <= 0), for the figure's note.
std::string hidden_vs(const ForceGroup& g, const std::string& series) {
  std::vector<double> F, V;
  for (auto* r : g.runs) F.push_back(r->force), V.push_back(r->V_s);
  return hidden_points_note(series, "V_s", F, V);
}

// Whether a log axis shows any point of the group (gnuplot warns about a block it cannot draw).
bool any_positive_vs(const ForceGroup& g) {
  return std::any_of(g.runs.begin(), g.runs.end(), [](const RunData* r) { return r->V_s > 0.0; });
}

// Whether a length has a slope to draw (gnuplot warns about an empty block).
bool any_slope(const BoxLength& l) {
  return std::any_of(l.slopes.begin(), l.slopes.end(),
                     [](const LocalSlope& s) { return std::isfinite(s.slope.value); });
}

// The V_s(F) table of one group: F V_s V_s_se seeds. A one-seed point has no standard error
// (NaN); the scripts draw it without a bar (the table writes it as NaN) instead of dropping it.
std::string vs_rows(const ForceGroup& g) {
  std::ostringstream t;
  for (auto* r : g.runs)
    t << num(r->force) << ' ' << num(r->V_s) << ' ' << num(r->V_s_se) << ' ' << r->seeds << '\n';
  return t.str();
}

// The fitted curves of one group in Fig. 3 (plot clauses, each starting with ", \").
std::string fig3_fits(Writer& w, Figure& f, const ForceGroup& g, const char* c) {
  std::string fits;
  char label[256];
  if (g.critical.creep) {
    // A creeping group has no crossover (its fitted one extrapolates to absurd forces): draw the
    // threshold law V = A (F - F_c)^beta above F_c instead.
    const CriticalForce& cr = g.critical;
    if (!(cr.fit_ok && cr.F_c_in_bracket)) return fits;  // a fit that puts F_c where points move is no fit
    // A law the data reject (few points, tiny errors) is still drawn, dashed and labelled so, for
    // the eye to see where it misses. 1e-3, not the creep test's 0.05: only a clear misfit is
    // called one on a figure.
    const bool rejected = cr.q.p_value < 1e-3;
    std::snprintf(label, sizeof label, "k = %g, creep fit: F_c = %.3g(%.2g), β = %.2f(%.0f)%s", g.k,
                  cr.F_c.value, cr.F_c.se, cr.beta.value, 100 * cr.beta.se,
                  rejected ? ", rejected by χ²" : "");
    return ", \\\n     (x > " + num(cr.F_c.value) + " ? " + num(cr.A.value) + "*(x - " + num(cr.F_c.value) +
           ")**" + num(cr.beta.value) + " : 1/0) w l lw 2 " + (rejected ? "dt 2 " : "") + "lc rgb '" + c +
           "' t " + quoted(label);
  }
  if (g.free.ok) {
    std::snprintf(label, sizeof label, "k = %g, fit: a_1 = %.2f(%.0f), a_2 = %.2f(%.0f)", g.k,
                  g.free.small_exponent.value, 100 * g.free.small_exponent.se, g.free.large_exponent.value,
                  100 * g.free.large_exponent.se);
    fits += ", \\\n     " + crossover_expr(g.free) + " w l lw 2 lc rgb '" + c + "' t " + quoted(label);
  }
  // A fixed-exponent crossover outside the forces run (a curve with no linear branch, such as phi
  // 0.465 with a1 near 2.3) extrapolates to absurd forces: analysis.md lists it, the figure
  // leaves it out.
  if (g.fixed.ok && g.fixed.cross_in_range) {
    const CrossoverFit& x = g.fixed;
    const std::string k = "k = " + tag(g.k) + ", ";
    fits += ", \\\n     " + num(x.small_prefactor.value) + "*x w l dt 2 lc rgb '" + c + "' t " +
            quoted(k + "V = c_1 F") + ", " + num(x.large_prefactor.value) + "*x**0.5 w l dt 4 lc rgb '" + c +
            "' t " + quoted(k + "V = c_2 F^{1/2}");
    std::ostringstream cp;
    cp << "# crossover (exponents fixed at 1 and 1/2), k = " << num(g.k) << ": F_cross V_cross F_se V_se\n"
       << num(x.F_cross.value) << ' ' << num(x.V_cross.value) << ' ' << num(x.F_cross.se) << ' '
       << num(x.V_cross.se) << '\n';
    const std::string cf = f.name + "_cross_k" + tag(g.k) + ".dat";
    w.table(f, cf, cp.str());
    std::snprintf(label, sizeof label, "k = %g, crossover: F_{cross} = %.3g, V_{cross} = %.3g", g.k,
                  x.F_cross.value, x.V_cross.value);
    fits += ", \\\n     " + quoted(cf) + " u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '" + c + "' t " + quoted(label);
  }
  return fits;
}

}  // namespace

void fig3(Writer& w, const std::vector<ForceGroup>& groups) {
  // One figure per (phi, box), the intruder sizes side by side.
  std::map<std::pair<long, std::string>, std::vector<const ForceGroup*>> byphi;
  for (const auto& g : groups)
    if (g.runs.size() >= 3) byphi[{std::lround(g.phi * 1e4), box_tag(g.box)}].push_back(&g);
  std::vector<std::pair<std::string, Box>> items;
  items.reserve(byphi.size());
  for (const auto& [key, gs] : byphi)
    items.push_back({"fig3_phi" + phi_tag(gs.front()->phi), gs.front()->box});
  const std::vector<std::string> names = file_names(items);
  std::size_t fi = 0;
  for (const auto& [key, gs] : byphi) {
    Figure f;
    f.name = names[fi++];
    std::ostringstream t;
    t << "# V_s against F, mean and standard error over seeds; one block per intruder size k\n";
    std::string plot, fits;
    std::vector<std::string> hidden;
    for (std::size_t idx = 0; idx < gs.size(); ++idx) {
      const ForceGroup& g = *gs[idx];
      t << "# k = " << num(g.k) << "\n# F V_s V_s_se seeds\n" << vs_rows(g) << "\n\n";
      const char* c = colour(idx);
      if (any_positive_vs(g))
        plot += (plot.empty() ? "" : ", \\\n     ") + quoted(f.name + ".dat") + " index " +
                std::to_string(idx) +
                " u 1:2:(strcol(3) eq 'NaN' ? 0 : $3) w yerrorbars pt 7 ps 1.2 lc rgb '" + c +
                "' t 'k = " + tag(g.k) + "'";
      fits += fig3_fits(w, f, g, c);
      hidden.push_back(hidden_vs(g, "k = " + tag(g.k)));
    }
    if (plot.empty()) continue;  // no V_s > 0: nothing a log axis can show
    const std::string note = hidden_points_line(hidden);
    f.caption =
        "Fig. 3: V_s(F) log-log (error bars: s.e. over seeds), crossover fit (solid), asymptotes F and "
        "F^{1/2} "
        "(dashed), crossover (open square); for a creeping group the fit V = A (F - F_c)^β instead" +
        (note.empty() ? "" : "; " + note);
    std::ostringstream gp;
    gp << xrange_of_forces(gs) << "set title "
       << quoted_lines("φ = " + phi_tag(gs.front()->phi) + box_title(gs.front()->box) +
                       ": steady intruder velocity" + (note.empty() ? "" : "\n" + note))
       << "\nset logscale xy\nset format x '10^{%T}'\nset format y '10^{%T}'\nset xlabel 'F  (u / R_1)'\n"
       << "set ylabel 'V_s  (R_1 per unit time)'\nset key below vertical Left reverse maxrows 4\nplot "
       << plot << fits << '\n';
    w.table(f, f.name + ".dat", t.str());
    w.script(f, gp.str(), {1000, 800});
  }
}

namespace {

// The local slopes of one box length: F_mid slope slope_se F_lo F_hi slope_lo slope_hi.
std::string slope_rows(const BoxLength& l) {
  std::ostringstream s;
  for (const auto& ls : l.slopes) {
    if (!std::isfinite(ls.slope.value)) {
      // A gnuplot block must keep its rows numbers; a missing slope is a comment, not a NaN row.
      s << "# " << num(ls.F_lo) << " -> " << num(ls.F_hi) << ": no slope (a V_s <= 0 or one force twice)\n";
      continue;
    }
    s << num(std::sqrt(ls.F_lo * ls.F_hi)) << ' ' << num(ls.slope.value) << ' ' << num(ls.slope.se) << ' '
      << num(ls.F_lo) << ' ' << num(ls.F_hi) << ' ' << num(ls.slope.lo) << ' ' << num(ls.slope.hi) << '\n';
  }
  return s.str();
}

// The F^(1/2) reference of a box family goes through the longest box's largest force with
// V_s > 0: the point least disturbed by the wake, where the paper's large-F law would hold if
// anywhere. Returns the plot clause (empty when no point qualifies).
std::string half_power_reference(const BoxFamily& fam) {
  for (auto l = fam.lengths.rbegin(); l != fam.lengths.rend(); ++l)
    for (auto r = l->group->runs.rbegin(); r != l->group->runs.rend(); ++r)
      if ((*r)->V_s > 0.0 && (*r)->force > 0.0)
        return ", \\\n     " + num((*r)->V_s / std::sqrt((*r)->force)) +
               "*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 'F^{1/2} (through L_x = " + tag(l->Lx) +
               ", F = " + tag((*r)->force) + ")'";
  return "";
}

// Families differ in phi, k, xi or the cross-section; the name carries phi and k, and the rest
// only where two families would otherwise share a name.
std::vector<std::string> family_names(const std::vector<BoxFamily>& fams) {
  std::vector<std::string> names;
  std::map<std::string, int> uses;
  for (const auto& fam : fams) {
    names.push_back("fig3_boxes_phi" + phi_tag(fam.phi) + "_k" + tag(fam.k));
    ++uses[names.back()];
  }
  for (std::size_t i = 0; i < fams.size(); ++i)
    if (uses[names[i]] > 1)
      names[i] += "_xi" + tag(fams[i].xi) + "_" + tag(fams[i].Ly) + "x" + tag(fams[i].Lz);
  return names;
}

}  // namespace

// --- Fig. 3 against the box length: V_s(F) and its local slope, one series per Lx ---------------
// A box too short along the force lets a fast intruder run into its own periodic wake; the steep
// large-F branch then belongs to the box, not to the fluid. Side by side, the lengths show where
// V_s(F) stops depending on Lx and which exponent (1/2 or 1) the longest box gives.
void fig3_boxes(Writer& w, const std::vector<ForceGroup>& groups) {
  const std::vector<BoxFamily> fams = box_families(groups);
  const std::vector<std::string> names = family_names(fams);
  for (std::size_t fi = 0; fi < fams.size(); ++fi) {
    const BoxFamily& fam = fams[fi];
    Figure f;
    f.name = names[fi];
    const std::string vfile = f.name + ".dat", sfile = f.name + "_slope.dat";
    std::ostringstream t, s;
    t << "# V_s against F per box length Lx, mean and standard error over seeds; one block per Lx "
         "(ascending)\n"
      << "# phi " << num(fam.phi) << ", k " << num(fam.k) << ", xi " << num(fam.xi) << ", cross-section "
      << num(fam.Ly) << " x " << num(fam.Lz) << "\n";
    s << "# local slope s = ln(V2/V1) / ln(F2/F1) between consecutive forces of one box, at F_mid = (F1 "
         "F2)^(1/2);\n"
      << "# se = [(se1/V1)^2 + (se2/V2)^2]^(1/2) / ln(F2/F1), [lo, hi] its normal 95% interval; one block "
         "per Lx\n";
    const std::size_t n = fam.lengths.size();
    std::size_t slope_blocks = 0;
    std::string a, b;
    std::vector<std::string> hidden;
    for (std::size_t li = 0; li < n; ++li) {
      const BoxLength& l = fam.lengths[li];
      t << "# Lx = " << num(l.Lx) << " (box " << box_text(l.group->box) << ")\n# F V_s V_s_se seeds\n"
        << vs_rows(*l.group) << "\n\n";
      // gnuplot counts only blocks with rows: a length without slopes is a comment in the block
      // before, and the next length's index is the next block's.
      if (any_slope(l))
        s << "# Lx = " << num(l.Lx) << "\n# F_mid slope slope_se F_lo F_hi slope_lo slope_hi\n"
          << slope_rows(l) << "\n\n";
      else
        s << "# Lx = " << num(l.Lx) << ": no slope\n" << slope_rows(l);
      // The lengths share forces: a small log-spaced offset keeps their error bars apart (the
      // tables hold the true forces).
      const std::string shift =
          num(std::pow(1.04, static_cast<double>(li) - 0.5 * static_cast<double>(n - 1)));
      const std::string c = colour(li), label = "L_x = " + tag(l.Lx), i = std::to_string(li);
      if (any_positive_vs(*l.group))
        a += (a.empty() ? "" : ", \\\n     ") + quoted(vfile) + " index " + i + " u ($1*" + shift +
             "):2:(strcol(3) eq 'NaN' ? 0 : $3) w yerrorbars pt 7 ps 1.2 lc rgb '" + c + "' t '" + label +
             "', '' index " + i + " u ($1*" + shift + "):2 w l lw 1 lc rgb '" + c + "' notitle";
      if (any_slope(l)) {
        const std::string si = std::to_string(slope_blocks++);
        b += ", \\\n     " + quoted(sfile) + " index " + si + " u ($1*" + shift +
             "):2:(strcol(3) eq 'NaN' ? 0 : $3) w yerrorbars pt 7 ps 1.2 lc rgb '" + c +
             "' notitle, '' index " + si + " u ($1*" + shift + "):2 w l lw 1 lc rgb '" + c + "' notitle";
      }
      hidden.push_back(hidden_vs(*l.group, label));
    }
    if (a.empty()) continue;  // no V_s > 0 in any box: nothing a log axis can show
    const std::string note = hidden_points_line(hidden);
    f.caption =
        "Fig. 3 against the box length Lx (same φ, k, ξ, cross-section): V_s(F) log-log with F^{1/2}, and "
        "the local "
        "slope d ln V_s / d ln F between consecutive forces with 1 and 1/2 (error bars: s.e.)" +
        (note.empty() ? "" : "; " + note);
    std::ostringstream gp;
    gp << "set multiplot layout 1,2 title "
       << quoted("φ = " + phi_tag(fam.phi) + ", k = " + tag(fam.k) + ", cross-section " + tag(fam.Ly) +
                 " × " + tag(fam.Lz) + ": V_s(F) against the box length L_x")
       << " font ',13'\n"
       << panel_margins(note.empty() ? 1 : 2, std::max<std::size_t>(n + 1, 2)) << "set title "
       << quoted_lines("(a) V_s(F)" + (note.empty() ? "" : "\n" + note)) << " font ',10'\n"
       << "set logscale xy\nset format x '10^{%T}'\nset format y '10^{%T}'\nset xlabel 'F  (u / R_1)'\n"
       << "set ylabel 'V_s  (R_1 per unit time)'\nset key below vertical Left reverse font ',10'\nplot " << a
       << half_power_reference(fam) << '\n'
       << "set title '(b) local slope between consecutive forces, colours as in (a)' font ',10'\nunset "
          "logscale\n"
       << "set logscale x\nset format y '%g'\nset xlabel 'F_{mid} = (F_1 F_2)^{1/2}'\nset ylabel 'd ln V_s / "
          "d ln F'\n"
       << "set key below vertical Left reverse font ',10'\nplot 1 w l lw 2 dt 2 lc rgb '#000000' t 'slope 1 "
          "(V = c_1 F)', "
          "0.5 w l lw 2 dt 4 lc rgb '#000000' t 'slope 1/2 (V = c_2 F^{1/2})'"
       << b << "\nunset multiplot\n";
    w.table(f, vfile, t.str());
    w.table(f, sfile, s.str());
    w.script(f, gp.str(), {1300, 760});
  }
}

// --- Fig. 4: 1/mu_m(phi) -------------------------------------------------------------------------
void fig4(Writer& w, const std::vector<ForceGroup>& groups, double phi_J) {
  const std::vector<DivergenceSet> sets = divergence_sets(groups, phi_J);
  std::vector<std::pair<std::string, Box>> items;
  items.reserve(sets.size());
  for (const auto& d : sets) items.push_back({"fig4_k" + tag(d.k), d.box});
  const std::vector<std::string> names = file_names(items);
  for (std::size_t di = 0; di < sets.size(); ++di) {
    const DivergenceSet& d = sets[di];
    Figure f;
    f.name = names[di];
    std::ostringstream t, gp;
    t << "# 1/mu_m from the linear regime of V_s(F), k = " << num(d.k) << "\n# phi inv_mu inv_mu_se\n";
    for (std::size_t i = 0; i < d.phi.size(); ++i)
      t << num(d.phi[i]) << ' ' << num(d.inv_mu[i]) << ' ' << num(d.inv_mu_se[i]) << '\n';
    const std::string file = f.name + ".dat";
    w.table(f, file, t.str());
    std::vector<double> phis(d.phi.begin(), d.phi.end()), inv(d.inv_mu.begin(), d.inv_mu.end());
    std::string note = hidden_points_note("", "1/μ_m", phis, inv);
    if (!note.empty()) note = "not shown on the log axes: " + note.replace(note.find("(F = "), 5, "(φ = ");
    f.caption = "Fig. 4: inverse mobility against φ with C (φ_J - φ)^(-γ), φ_J free and fixed" +
                (note.empty() ? "" : "; " + note);
    auto curve = [](const DivergenceFit& x, const std::string& var) {
      return num(x.C.value) + "*(" + num(x.phi_J.value) + " - " + var + ")**(-" + num(x.gamma.value) + ")";
    };
    gp << "set multiplot layout 1,2 title "
       << quoted("k = " + tag(d.k) + box_title(d.box) + ": inverse mobility 1/μ_m") << " font ',13'"
       << (note.empty() ? "" : "\nset label 1 " + quoted(note) + " at screen 0.5,0.03 center font ',10'")
       << "\nset logscale y\nset xlabel 'φ'\nset ylabel '1/μ_m  (F per V)'\n"
       << "set title '(a) against φ'\nset xrange [0:*]\nset samples 400\nset key top left\nplot "
       << quoted(file)
       << " u 1:2:(strcol(3) eq 'NaN' ? 0 : $3) w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured'";
    char label[256];
    if (d.free.ok) {
      std::snprintf(label, sizeof label, "φ_J = %.3f(%.0f), γ = %.2f(%.0f) free", d.free.phi_J.value,
                    1000 * d.free.phi_J.se, d.free.gamma.value, 100 * d.free.gamma.se);
      gp << ", \\\n     (x < " << num(d.free.phi_J.value) << " ? " << curve(d.free, "x")
         << " : 1/0) w l lw 2 lc rgb '#d62728' t " << quoted(label);
    }
    if (d.fixed.ok) {
      std::snprintf(label, sizeof label, "φ_J = %.2f fixed, γ = %.2f(%.0f)", d.fixed.phi_J.value,
                    d.fixed.gamma.value, 100 * d.fixed.gamma.se);
      gp << ", \\\n     (x < " << num(phi_J) << " ? " << curve(d.fixed, "x")
         << " : 1/0) w l lw 2 dt 2 lc rgb '#2ca02c' t " << quoted(label);
    }
    gp << "\nset title '(b) against φ_J - φ, φ_J = " << tag(phi_J)
       << " fixed'\nset logscale xy\nset xrange [*:*]\n"
       << "set xlabel '" << tag(phi_J) << " - φ'\nset key top right\nplot " << quoted(file) << " u ("
       << num(phi_J)
       << "-$1):2:(strcol(3) eq 'NaN' ? 0 : $3) w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured'";
    if (d.fixed.ok)
      gp << ", \\\n     " << num(d.fixed.C.value) << "*x**(-" << num(d.fixed.gamma.value)
         << ") w l lw 2 dt 2 lc rgb '#2ca02c' t 'fit, γ = " << tag(d.fixed.gamma.value) << "', \\\n     "
         << num(d.fixed.C.value) << "*x**(-1.75) w l lc rgb '#7f7f7f' t 'the paper: γ = 1.75'";
    gp << "\nunset multiplot\n";
    w.script(f, gp.str(), {1300, 650});
  }
}

}  // namespace imd::analysis::figure
