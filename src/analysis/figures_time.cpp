// Figs. 2 and 5: the intruder's velocity V(t) and its transverse displacement d_rms(t).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "figure_script.hpp"

namespace imd::analysis::figure {

void fig2(Writer& w, const std::vector<ForceGroup>& groups) {
  const std::vector<std::string> names = group_names("fig2", groups);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const ForceGroup& g = groups[gi];
    Figure f;
    f.name = names[gi];
    f.caption = "Fig. 2: V(t) averaged over seeds (band: standard error), one curve per F";
    std::ostringstream t, gp;
    t << "# V(t) in the grains' COM frame, mean and standard error over seeds; one block per force\n";
    const std::string title = "φ = " + phi_tag(g.phi) + ", k = " + tag(g.k) + box_title(g.box) +
                              ": intruder velocity V(t), mean over seeds (band: ± s.e.)";
    gp << "set title " << quoted(title) << "\nset xlabel 't  (units of (m R_1^2/u)^{1/2})'\n"
       << "set ylabel 'V(t)  (R_1 per unit time)'\nset key outside right top\nplot ";
    const std::string file = f.name + ".dat";
    for (std::size_t i = 0; i < g.runs.size(); ++i) {
      const RunData& r = *g.runs[i];
      t << "# F = " << num(r.force) << " (" << r.seeds << " seeds)\n# t V V_se\n";
      for (std::size_t j = 0; j < r.t.size(); ++j)
        t << num(r.t[j]) << ' ' << num(r.V[j]) << ' ' << num(r.V_se[j]) << '\n';
      t << "\n\n";
      gp << (i ? ", \\\n     " : "") << quoted(file) << " index " << i
         << " u 1:($2-$3):($2+$3) w filledcurves fs transparent solid 0.2 noborder lc rgb '" << colour(i)
         << "' notitle, '' index " << i << " u 1:2 w l lw 1.5 lc rgb '" << colour(i)
         << "' t 'F = " << tag(r.force) << "'";
    }
    gp << '\n';
    w.table(f, file, t.str());
    w.script(f, gp.str(), {1100, 700});
  }
}

namespace {

// The tables and plot clauses of Fig. 5, built force by force.
struct Fig5 {
  std::ostringstream d, e, late;  // d_rms(t), local exponents, late-time bootstrap rows
  std::string a, b;               // the plot clauses of panels (a) and (b)
  std::size_t late_rows = 0;
  double t_ref = kNaN, d_ref = kNaN;  // where the t^(1/2) line is drawn through
};

void fig5_headers(Fig5& x) {
  x.d << "# d_rms(t) = <dy^2 + dz^2>^(1/2) relative to the grains' COM, over seeds; one block per force\n";
  x.e << "# local exponent d ln d_rms / d ln t (4 windows per decade) of the seed-averaged curve; one block "
         "per force.\n"
      << "# se is the regression's along one curve, whose points are correlated: far too small, not drawn\n";
  x.late
      << "# late-time exponent of d_rms over [t_from, t_to], bootstrap over seeds ("
      << BootstrapOptions{}.resamples
      << " resamples): median, 95% percentile and expanded (small-n corrected) 95% intervals; one row per "
         "force\n"
      << "# F t_from t_to seeds all_seeds median percentile_lo percentile_hi expanded_lo expanded_hi t_plot\n"
      << "# (t_plot: where the bar is drawn, the forces spread over the late window so that their bars do "
         "not overlap)\n";
}

// One force: its rows of the three tables and its curves in both panels.
void fig5_force(Fig5& x, const std::string& name, const RunData& r, std::size_t i, std::size_t n) {
  x.d << "# F = " << num(r.force) << "\n# t d_rms d_rms_se\n";
  for (std::size_t j = 0; j < r.t.size(); ++j)
    if (r.t[j] > 0 && r.d[j] > 0) x.d << num(r.t[j]) << ' ' << num(r.d[j]) << ' ' << num(r.d_se[j]) << '\n';
  x.d << "\n\n";
  x.e << "# F = " << num(r.force) << "\n# t exponent se\n";
  for (const auto& le : local_exponents(r.t, r.d))
    x.e << num(le.t) << ' ' << num(le.exponent) << ' ' << num(le.se) << '\n';
  x.e << "\n\n";
  if (!r.t.empty() && r.d.back() > 0 && !std::isfinite(x.t_ref)) x.t_ref = r.t.back(), x.d_ref = r.d.back();
  // The legend carries the late-time exponent with its error from the seeds (bootstrap, expanded
  // 95% interval) when the per-seed series are there; the regression's own error along one curve
  // is far too small to print.
  const BootstrapExponent bx = bootstrap_late_exponent(r.t, r.seed_r2);
  char label[160];
  if (bx.ok)
    std::snprintf(label, sizeof label, "F = %g: %.2f [%.2f, %.2f] (%s)", r.force, bx.percentile.value,
                  bx.expanded.lo, bx.expanded.hi, bx.label.c_str());
  else
    std::snprintf(label, sizeof label, "F = %g (%s)", r.force, classify_transverse(r.t, r.d).label.c_str());
  const std::string c = colour(i);
  x.a += (i ? ", \\\n     " : "") + quoted(name + ".dat") + " index " + std::to_string(i) +
         " u 1:2 w l lw 1.5 lc rgb '" + c + "' t " + quoted(label);
  // Panel (b) takes the colours of (a)'s legend: its own names only the reference lines and bars.
  x.b += ", \\\n     " + quoted(name + "_exponent.dat") + " index " + std::to_string(i) +
         " u 1:2 w lp pt 7 ps 0.7 lc rgb '" + c + "' notitle";
  if (!bx.ok) return;
  // One bar per force inside the late window (log-spaced by force index): the median and the
  // expanded interval, the error from the seeds, not from the one averaged curve.
  const double t_plot = bx.t_from * std::pow(r.t.back() / bx.t_from, (i + 0.5) / static_cast<double>(n));
  x.late << num(r.force) << ' ' << num(bx.t_from) << ' ' << num(r.t.back()) << ' ' << bx.seeds << ' '
         << num(bx.full) << ' ' << num(bx.percentile.value) << ' ' << num(bx.percentile.lo) << ' '
         << num(bx.percentile.hi) << ' ' << num(bx.expanded.lo) << ' ' << num(bx.expanded.hi) << ' '
         << num(t_plot) << '\n';
  const std::string row = "every ::" + std::to_string(x.late_rows) + "::" + std::to_string(x.late_rows);
  x.b += ", \\\n     " + quoted(name + "_late.dat") + " " + row +
         " u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '" + c + "' " +
         (x.late_rows ? "notitle" : "t 'late t ≥ " + tag(bx.t_from) + ": bootstrap median, expanded 95%'");
  ++x.late_rows;
}

// The runs of Fig. 5: the paper's forces when all are there, else every force of the group.
std::vector<const RunData*> fig5_runs(const ForceGroup& g) {
  const std::vector<double> paper{50, 100, 400, 1500, 2500};
  std::vector<const RunData*> runs;
  for (double F : paper)
    for (auto* r : g.runs)
      if (std::abs(r->force - F) < 1e-9 * F) runs.push_back(r);
  return runs.size() == paper.size() ? runs : g.runs;
}

}  // namespace

void fig5(Writer& w, const std::vector<ForceGroup>& groups) {
  const std::vector<std::string> names = group_names("fig5", groups);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const ForceGroup& g = groups[gi];
    const std::vector<const RunData*> runs = fig5_runs(g);
    Figure f;
    f.name = names[gi];
    Fig5 x;
    fig5_headers(x);
    for (std::size_t i = 0; i < runs.size(); ++i) fig5_force(x, f.name, *runs[i], i, runs.size());
    if (std::isfinite(x.t_ref))
      x.a += ", \\\n     " + num(x.d_ref / std::sqrt(x.t_ref)) +
             "*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 't^{1/2}'";
    // The bars need the per-seed series (seed_NNN.csv); without them the figure says so rather
    // than promise what it cannot draw.
    const std::string bars = x.late_rows ? "bars: late-time bootstrap over seeds"
                                         : "no late-time error bars: no per-seed series (seed_NNN.csv)";
    f.caption =
        "Fig. 5: transverse d_rms(t) log-log with t^{1/2}, and its local exponent (lines: the seed-averaged "
        "curve; " +
        bars + (x.late_rows ? ", median and expanded 95% interval)" : ")");
    // Both keys below; the panels share margins that fit the longer one.
    const std::string margins =
        panel_margins(2, std::max(runs.size() + 1, std::size_t{3} + (x.late_rows ? 1 : 0)));
    std::ostringstream gp;
    gp << "set multiplot layout 1,2 title "
       << quoted("φ = " + phi_tag(g.phi) + ", k = " + tag(g.k) + box_title(g.box) +
                 ": transverse displacement of the intruder")
       << " font ',13'\n"
       << margins << "set title "
       << quoted_lines("(a) d_{rms}(t)\nlegend: late-time exponent [expanded 95%] (regime)") << "\n"
       << "set logscale xy\nset format x '10^{%T}'\nset format y '10^{%T}'\nset xlabel 't'\nset ylabel "
          "'d_{rms}  (R_1)'\n"
       << "set key below vertical Left reverse font ',10'\nplot " << x.a << '\n'
       << "set title " << quoted_lines("(b) local exponent, colours as in (a)\n" + literal(bars)) << "\n"
       << "unset logscale\nset logscale x\nset format y '%g'\nset ylabel 'd ln d_{rms} / d ln t'\nset yrange "
          "[-0.2:1.6]\n"
       << "set key below vertical Left reverse font ',10'\n"
       << "plot 0.5 w l lw 2 lc rgb '#000000' t 'diffusive: 1/2', 0.15 w l dt 3 lc rgb '#7f7f7f' t 'trapped: "
          "< 0.15', "
          "0.35 w l dt 2 lc rgb '#7f7f7f' t 'subdiffusive: < 0.35'"
       << x.b << "\nunset multiplot\n";
    w.table(f, f.name + ".dat", x.d.str());
    w.table(f, f.name + "_exponent.dat", x.e.str());
    if (x.late_rows) w.table(f, f.name + "_late.dat", x.late.str());
    w.script(f, gp.str(), {1300, 820});
  }
}

}  // namespace imd::analysis::figure
