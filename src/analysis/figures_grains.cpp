// The heated grains: T_s(xi) and the velocity distribution against the Gaussian.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "figure_script.hpp"

namespace imd::analysis::figure {

// --- T_s(xi) --------------------------------------------------------------------------------------
void fig_ts(Writer& w, const std::vector<TemperatureGroup>& tgs) {
  std::vector<std::pair<std::string, Box>> items;
  items.reserve(tgs.size());
  for (const auto& g : tgs)
    items.push_back({"ts_xi_phi" + phi_tag(g.phi) + (g.k > 0 ? "_k" + tag(g.k) : ""), g.box});
  const std::vector<std::string> names = file_names(items);
  for (std::size_t ti = 0; ti < tgs.size(); ++ti) {
    const TemperatureGroup& g = tgs[ti];
    Figure f;
    f.name = names[ti];
    f.caption = "T_s(ξ) log-log: the fitted power law and the paper's ξ^{4/3}";
    std::ostringstream t, gp;
    t << "# steady grain temperature against the noise strength (mean, s.e. over seeds)\n# xi T_s T_s_se\n";
    // A decade or less of xi has one decade tick or none: the ticks are the noise strengths run.
    std::string tics;
    for (auto* r : g.runs) {
      t << num(r->xi) << ' ' << num(r->T_s) << ' ' << num(r->T_s_se) << '\n';
      tics += (tics.empty() ? "" : ", ") + num(r->xi);
    }
    w.table(f, f.name + ".dat", t.str());
    const std::string title = "φ = " + phi_tag(g.phi) +
                              (g.k > 0 ? ", k = " + tag(g.k) : std::string(", no intruder")) +
                              box_title(g.box) + ": heated grain temperature";
    gp << "set title " << quoted(title) << "\nset logscale xy\nset xlabel 'ξ'\nset ylabel 'T_s  (u / k_B)'\n"
       << "set xtics (" << tics << ")\nset format x '%g'\nset key top left\n"
       << "set xrange [" << num(g.runs.front()->xi / 1.5) << ":" << num(g.runs.back()->xi * 1.5) << "]\nplot "
       << quoted(f.name + ".dat") << " u 1:2:3 w yerrorbars pt 7 ps 1.3 lc rgb '#1f77b4' t 'measured'";
    if (g.fit.ok) {
      char label[200];
      std::snprintf(label, sizeof label, "fit: β = %.3f ± %.3f (scatter-scaled ± %.3f)", g.fit.beta.value,
                    g.fit.beta.se, g.fit_scaled.beta.se);
      gp << ", \\\n     " << num(g.fit.A.value) << "*x**" << num(g.fit.beta.value)
         << " w l lw 2 lc rgb '#d62728' t " << quoted(label) << ", \\\n     " << num(g.fit.A.value)
         << "*x**(4.0/3) w l dt 2 lw 2 lc rgb '#000000' t 'the paper: ξ^{4/3} (through the fit at ξ = 1)'";
    }
    gp << '\n';
    w.script(f, gp.str());
  }
}

// --- the velocity distribution ----------------------------------------------------------------------
namespace {

// The runs drawn: the heated ones, else the smallest force of each group (it disturbs the
// grains least), else any run with final states.
std::vector<const RunData*> velocity_runs(const std::vector<RunData>& runs,
                                          const std::vector<TemperatureGroup>& tgs,
                                          const std::vector<ForceGroup>& groups) {
  std::vector<const RunData*> pick;
  for (const auto& g : tgs)
    for (auto* r : g.runs)
      if (!r->final_states.empty()) pick.push_back(r);
  if (pick.empty())
    for (const auto& g : groups)
      for (auto* r : g.runs)
        if (!r->final_states.empty()) {
          pick.push_back(r);
          break;
        }
  if (pick.empty())
    for (const auto& r : runs)
      if (!r.final_states.empty()) pick.push_back(&r);
  return pick;
}

}  // namespace

void fig_velocity(Writer& w, const std::vector<RunData>& runs, const std::vector<TemperatureGroup>& tgs,
                  const std::vector<ForceGroup>& groups) {
  const std::vector<const RunData*> pick = velocity_runs(runs, tgs, groups);
  if (pick.empty()) return;
  Figure f;
  f.name = "velocity_distribution";
  f.caption =
      "grain velocity components c = u_a / (T/m)^{1/2} (final states, COM frame) against the Gaussian, and "
      "the ratio";
  std::ostringstream t, gp;
  t << "# pooled velocity components of the final states, scaled to unit variance per state; one block per "
       "run\n";
  std::string a = "plot exp(-x*x/2)/sqrt(2*pi) w l lw 2 lc rgb '#000000' t 'Gaussian'";
  std::string b = "plot 0 w l lw 2 lc rgb '#000000' notitle";
  for (std::size_t i = 0; i < pick.size(); ++i) {
    const RunData& r = *pick[i];
    std::vector<Velocities> states;
    for (const auto& s : r.final_states) states.push_back(read_grain_velocities(s));
    const VelocityDistribution vd = velocity_distribution(states);
    t << "# " << r.dir << ": phi " << num(r.phi) << ", k " << num(r.k) << ", F " << num(r.force) << ", xi "
      << num(r.xi) << ", " << vd.states << " states, a2 = " << num(vd.a2.value) << " +- " << num(vd.a2.se)
      << ", KS D = " << num(vd.ks_D) << "\n# c density density_se\n";
    for (std::size_t j = 0; j < vd.c.size(); ++j)
      if (vd.density[j] > 0)
        t << num(vd.c[j]) << ' ' << num(vd.density[j]) << ' ' << num(vd.density_se[j]) << '\n';
    t << "\n\n";
    char label[200];
    if (r.k > 0)
      std::snprintf(label, sizeof label, "φ = %.3g, k = %g, F = %g: a_2 = %.3f ± %.3f", r.phi, r.k, r.force,
                    vd.a2.value, vd.a2.se);
    else
      std::snprintf(label, sizeof label, "φ = %.3g, ξ = %g: a_2 = %.3f ± %.3f", r.phi, r.xi, vd.a2.value,
                    vd.a2.se);
    const std::string blk = quoted(f.name + ".dat") + " index " + std::to_string(i);
    a += ", \\\n     " + blk + " u 1:2:3 w yerrorbars pt 7 ps 0.6 lc rgb '" + colour(i) + "' t " +
         quoted(label);
    b += ", \\\n     " + blk + " u 1:($2/g($1) - 1):($3/g($1)) w yerrorbars pt 7 ps 0.6 lc rgb '" +
         colour(i) + "' notitle";
  }
  gp << "g(x) = exp(-x*x/2)/sqrt(2*pi)\nset multiplot layout 1,2 title 'grain velocity components against "
        "the Gaussian'"
     << " font ',13'\n"
     << panel_margins(1, pick.size() + 1) << "set title '(a) velocity distribution'\nset logscale y\n"
     << "set format y '10^{%T}'\nset xlabel 'c = u_a / (T/m)^{1/2}'\nset ylabel 'P(c)'\nset key below "
        "vertical Left reverse font ',10'\n"
     << "set xrange [-5:5]\n"
     << a << "\nset title '(b) relative deviation from the Gaussian, colours as in (a)'\n"
     << "unset key\nunset logscale y\nset format y '%g'\nset ylabel 'P(c) / Gaussian - 1'\nset xrange "
        "[-4:4]\nset yrange [-0.5:0.5]\n"
     << b << "\nunset multiplot\n";
  w.table(f, f.name + ".dat", t.str());
  w.script(f, gp.str(), {1300, 700});
}

}  // namespace imd::analysis::figure
