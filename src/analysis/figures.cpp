// `intrudermd figures`: tables and gnuplot scripts for the paper's figures, rendered to PNG when
// gnuplot is installed.
#include "intrudermd/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "intrudermd/analysis.hpp"
#include "intrudermd/errors.hpp"
#include "intrudermd/output_file.hpp"

namespace imd::analysis {

namespace fs = std::filesystem;

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "NaN";
  char b[48];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// Short labels for file names and keys: 0.1, 0.465, 2500 (phi to 3 digits: 0.09999 is 0.1).
std::string tag(double v, int digits = 4) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
std::string phi_tag(double phi) { return tag(phi, 3); }

// File names from base names, the box appended only where one base name has runs in two or more
// boxes: an analysis of one box keeps the names REPORT.md links to.
std::vector<std::string> file_names(const std::vector<std::pair<std::string, Box>>& items) {
  std::map<std::string, std::set<std::string>> boxes;
  for (const auto& [base, box] : items) boxes[base].insert(box_tag(box));
  std::vector<std::string> out;
  for (const auto& [base, box] : items) out.push_back(boxes[base].size() > 1 ? base + "_" + box_tag(box) : base);
  return out;
}

// Per force group: "fig<n>_phi<phi>_k<k>", with the box where needed.
std::vector<std::string> group_names(const std::string& fig, const std::vector<ForceGroup>& groups) {
  std::vector<std::pair<std::string, Box>> items;
  for (const auto& g : groups) items.push_back({fig + "_phi" + phi_tag(g.phi) + "_k" + tag(g.k), g.box});
  return file_names(items);
}

// ", box 30 x 15 x 15" for titles.
std::string box_title(const Box& b) { return ", box " + box_text(b); }

constexpr const char* kHeader =
    "set terminal pngcairo size 1000,700 enhanced font ',12'\n"
    "set encoding utf8\n"
    "set key top left box opaque\n"
    "set grid back lc rgb '#dddddd'\n";

// Colours by curve index, distinguishable in print.
const char* colour(std::size_t i) {
  static const char* c[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
                            "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#000000"};
  return c[i % (sizeof c / sizeof *c)];
}

class Writer {
 public:
  explicit Writer(const FiguresOptions& o) : o_(o) { fs::create_directories(o.out); }

  void table(Figure& f, const std::string& file, const std::string& text) {
    write(file, text);
    f.tables.push_back(file);
  }
  void script(Figure& f, const std::string& text) {
    write(f.name + ".gp", std::string(kHeader) + "set output '" + f.name + ".png'\n" + text);
    figures.push_back(f);
  }
  std::vector<Figure> figures;

 private:
  void write(const std::string& file, const std::string& text) {
    write_file_atomically((fs::path(o_.out) / file).string(), text);
  }
  const FiguresOptions& o_;
};

// --- Fig. 1: the velocity field around the intruder --------------------------------------------
// Field files hold velocities in the grains' COM frame (their first line says so). Files
// without that line hold lab-frame velocities, and the lab frame drifts (total momentum F t): at
// t = 100 and F = 10 the drift is about half the thermal speed, at F = 1000 it dwarfs it, so in
// the lab frame every grain looks aligned with +x. For those the grains' COM velocity of the same instant comes from
// the seed's final state (same t) and is subtracted when that file exists.
struct FieldRow {
  double rx, ry, ux, uy;
  bool aligned;
};
struct FieldCount {
  std::size_t aligned = 0, total = 0, aligned_lab = 0;
  std::size_t seeds_com = 0;  // seeds whose velocities were taken in the COM frame
};
std::vector<FieldRow> read_field(const std::string& path, FieldCount& n) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  std::array<double, 3> com{0.0, 0.0, 0.0};
  const std::string stem = path.substr(0, path.size() - std::string("_field.csv").size());
  std::string first;
  std::getline(in, first);
  in.seekg(0);
  if (first.find("centre-of-mass frame") != std::string::npos) {
    ++n.seeds_com;  // written in the COM frame already
  } else if (fs::exists(stem + "_final.xyz")) {
    const Velocities v = read_grain_velocities(stem + "_final.xyz");
    for (const auto& u : v)
      for (int a = 0; a < 3; ++a) com[a] += u[a] / static_cast<double>(v.size());
    ++n.seeds_com;
  }
  std::vector<FieldRow> out;
  std::string line;
  bool header = false;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line.rfind("id,rx,ry,rz,vx,vy,vz,aligned", 0) != 0)
        throw InputError(path + ":" + std::to_string(lineno) + ": expected the header id,rx,ry,rz,vx,vy,vz,aligned");
      header = true;
      continue;
    }
    double v[8];
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
                    &v[7]) != 8)
      throw InputError(path + ":" + std::to_string(lineno) + ": expected 8 numbers");
    const double ux = v[4] - com[0], uy = v[5] - com[1], uz = v[6] - com[2];
    const double s = std::sqrt(ux * ux + uy * uy + uz * uz);
    const bool aligned = s > 0.0 && std::acos(std::clamp(ux / s, -1.0, 1.0)) < 0.2 * std::numbers::pi;
    // Unit velocity (the paper normalises lengths to one), then projected on x-y.
    out.push_back({v[1], v[2], s > 0 ? ux / s : 0.0, s > 0 ? uy / s : 0.0, aligned});
    n.aligned += aligned;
    n.aligned_lab += v[7] > 0.5;
    ++n.total;
  }
  return out;
}

void fig1(Writer& w, const std::vector<ForceGroup>& groups) {
  const std::vector<std::string> names = group_names("fig1", groups);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const ForceGroup& g = groups[gi];
    std::vector<const RunData*> with;
    for (auto* r : g.runs)
      if (!r->fields.empty()) with.push_back(r);
    if (with.empty()) continue;
    // The paper's panels: F = 10 and F = 600 (nearest on a log scale).
    std::vector<const RunData*> pick;
    for (double target : {10.0, 600.0}) {
      const RunData* best = *std::min_element(with.begin(), with.end(), [&](auto* a, auto* b) {
        return std::abs(std::log(a->force / target)) < std::abs(std::log(b->force / target));
      });
      if (std::find(pick.begin(), pick.end(), best) == pick.end()) pick.push_back(best);
    }
    Figure f;
    f.name = names[gi];
    f.caption = "Fig. 1: unit grain velocities (COM frame) within the field radius, x-y projection, aligned (< 0.2 pi of +x) in red";
    std::ostringstream gp;
    gp << "set multiplot layout 1," << pick.size() << "\nset size ratio -1\nset xlabel 'x - x_{int} (R_1)'\n"
       << "set ylabel 'y - y_{int} (R_1)'\nset xrange [-8.5:8.5]\nset yrange [-8.5:8.5]\nunset key\n";
    for (auto* r : pick) {
      // One seed's snapshot is drawn, as in the paper; the aligned count is over every seed.
      FieldCount n;
      std::vector<FieldRow> rows;
      for (std::size_t s = 0; s < r->fields.size(); ++s) {
        auto rs = read_field(r->fields[s], n);
        if (s == 0) rows = std::move(rs);
      }
      const bool com = n.seeds_com == r->fields.size();
      std::ostringstream t;
      t << "# " << r->dir << "/" << fs::path(r->fields[0]).filename().string()
        << ": relative position x y, unit velocity projected ux uy, aligned (1: within 0.2 pi of +x)\n"
        << "# velocities in the " << (com ? "grains' COM frame (COM from the final states)" : "LAB frame (final states missing)")
        << "\n# aligned over all " << r->fields.size() << " seeds: " << n.aligned << " of " << n.total
        << "; in the lab frame: " << n.aligned_lab << "\n";
      for (const auto& row : rows)
        t << num(row.rx) << ' ' << num(row.ry) << ' ' << num(row.ux) << ' ' << num(row.uy) << ' ' << row.aligned << '\n';
      const std::string file = f.name + "_F" + tag(r->force) + ".dat";
      w.table(f, file, t.str());
      char title[256];
      std::snprintf(title, sizeof title, "phi = %.3g, k = %g%s, F = %g, %s: %zu of %zu aligned (%.1f%%, %zu seeds)", g.phi,
                    g.k, box_title(g.box).c_str(), r->force, com ? "COM frame" : "LAB frame", n.aligned, n.total,
                    n.total ? 100.0 * n.aligned / n.total : 0.0, r->fields.size());
      gp << "set title '" << title << "' font ',9'\nset object 1 circle at 0,0 size " << num(g.k / 2)
         << " fc rgb '#444444' fs solid 0.4 noborder\nset object 2 circle at 0,0 size 7.5 fs empty border lc rgb '#888888' dt 2\n"
         << "plot '" << file << "' u 1:2:($5 < 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lc rgb '#bbbbbb', \\\n"
         << "     '' u 1:2:($5 > 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lw 2 lc rgb '#d62728'\n";
    }
    gp << "unset multiplot\n";
    w.script(f, gp.str());
  }
}

// --- Fig. 2: V(t) -----------------------------------------------------------------------------
void fig2(Writer& w, const std::vector<ForceGroup>& groups) {
  const std::vector<std::string> names = group_names("fig2", groups);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const ForceGroup& g = groups[gi];
    Figure f;
    f.name = names[gi];
    f.caption = "Fig. 2: V(t) averaged over seeds (band: standard error), one curve per F";
    std::ostringstream t, gp;
    t << "# V(t) in the grains' COM frame, mean and standard error over seeds; one block per force\n";
    gp << "set title 'phi = " << phi_tag(g.phi) << ", k = " << tag(g.k) << box_title(g.box)
       << ": intruder velocity V(t) (mean over seeds)'\nset xlabel 't  (units of (m R_1^2/u)^{1/2})'\n"
       << "set ylabel 'V(t)  (R_1 per unit time)'\nset key outside right top\nplot ";
    for (std::size_t i = 0; i < g.runs.size(); ++i) {
      const RunData& r = *g.runs[i];
      t << "# F = " << num(r.force) << " (" << r.seeds << " seeds)\n# t V V_se\n";
      for (std::size_t j = 0; j < r.t.size(); ++j)
        t << num(r.t[j]) << ' ' << num(r.V[j]) << ' ' << num(r.V_se[j]) << '\n';
      t << "\n\n";
      const std::string file = f.name + ".dat";
      gp << (i ? ", \\\n     " : "") << "'" << file << "' index " << i
         << " u 1:($2-$3):($2+$3) w filledcurves fs transparent solid 0.2 noborder lc rgb '" << colour(i)
         << "' notitle, '' index " << i << " u 1:2 w l lw 1.5 lc rgb '" << colour(i) << "' t 'F = " << tag(r.force) << "'";
    }
    gp << '\n';
    w.table(f, f.name + ".dat", t.str());
    w.script(f, gp.str());
  }
}

// --- Fig. 3: V_s(F), log-log, with the fits -----------------------------------------------------
std::string crossover_expr(const CrossoverFit& c) {
  // V = Vc [(F/Fc)^(-s a1) + (F/Fc)^(-s a2)]^(-1/s)
  const std::string Fc = num(c.F_cross.value), Vc = num(c.V_cross.value), s = num(c.sharpness),
                    a1 = num(c.small_exponent.value), a2 = num(c.large_exponent.value);
  return Vc + "*((x/" + Fc + ")**(-" + s + "*" + a1 + ") + (x/" + Fc + ")**(-" + s + "*" + a2 + "))**(-1.0/" + s + ")";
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

void fig3(Writer& w, const std::vector<ForceGroup>& groups) {
  // One figure per (phi, box), the intruder sizes side by side.
  std::map<std::pair<long, std::string>, std::vector<const ForceGroup*>> byphi;
  for (const auto& g : groups)
    if (g.runs.size() >= 3) byphi[{std::lround(g.phi * 1e4), box_tag(g.box)}].push_back(&g);
  std::vector<std::pair<std::string, Box>> items;
  for (const auto& [key, gs] : byphi) items.push_back({"fig3_phi" + phi_tag(gs.front()->phi), gs.front()->box});
  const std::vector<std::string> names = file_names(items);
  std::size_t fi = 0;
  for (const auto& [key, gs] : byphi) {
    Figure f;
    f.name = names[fi++];
    f.caption = "Fig. 3: V_s(F) log-log (error bars: s.e. over seeds), crossover fit (solid), asymptotes F and F^{1/2} (dashed), crossover (open square); for a creeping group the fit V = A (F - F_c)^beta instead";
    std::ostringstream t, gp;
    t << "# V_s against F, mean and standard error over seeds; one block per intruder size k\n";
    gp << "set title 'phi = " << phi_tag(gs.front()->phi) << box_title(gs.front()->box) << ": steady intruder velocity'\nset logscale xy\nset format x '10^{%T}'\n"
       << "set format y '10^{%T}'\nset xlabel 'F  (u / R_1)'\nset ylabel 'V_s  (R_1 per unit time)'\nset key bottom right\nplot ";
    std::size_t idx = 0;
    std::string fits;
    for (const ForceGroup* g : gs) {
      t << "# k = " << num(g->k) << "\n# F V_s V_s_se seeds\n";
      for (auto* r : g->runs) t << num(r->force) << ' ' << num(r->V_s) << ' ' << num(r->V_s_se) << ' ' << r->seeds << '\n';
      t << "\n\n";
      const char* c = colour(idx);
      gp << (idx ? ", \\\n     " : "") << "'" << f.name << ".dat' index " << idx << " u 1:2:3 w yerrorbars pt 7 ps 1.2 lc rgb '"
         << c << "' t 'k = " << tag(g->k) << "'";
      char label[256];
      if (g->critical.creep) {
        // A creeping group has no crossover (its fitted one extrapolates to absurd forces): draw
        // the threshold law V = A (F - F_c)^beta above F_c instead.
        const CriticalForce& cr = g->critical;
        if (cr.fit_ok && cr.F_c_in_bracket) {  // a fit that puts F_c where points move is no fit
          // A law the data reject (few points, tiny errors) is still drawn, dashed and labelled so,
          // for the eye to see where it misses. 1e-3, not the creep test's 0.05: only a clear
          // misfit is called one on a figure.
          const bool rejected = cr.q.p_value < 1e-3;
          std::snprintf(label, sizeof label, "creep fit: F_c = %.3g(%.2g), beta = %.2f(%.0f)%s", cr.F_c.value, cr.F_c.se,
                        cr.beta.value, 100 * cr.beta.se, rejected ? ", rejected by chi2" : "");
          fits += ", \\\n     (x > " + num(cr.F_c.value) + " ? " + num(cr.A.value) + "*(x - " + num(cr.F_c.value) +
                  ")**" + num(cr.beta.value) + " : 1/0) w l lw 2 " + (rejected ? "dt 2 " : "") + "lc rgb '" + c +
                  "' t '" + label + "'";
        }
        ++idx;
        continue;
      }
      if (g->free.ok) {
        std::snprintf(label, sizeof label, "fit: a_1 = %.2f(%.0f), a_2 = %.2f(%.0f)", g->free.small_exponent.value,
                      100 * g->free.small_exponent.se, g->free.large_exponent.value, 100 * g->free.large_exponent.se);
        fits += ", \\\n     " + crossover_expr(g->free) + " w l lw 2 lc rgb '" + c + "' t '" + label + "'";
      }
      // A fixed-exponent crossover outside the forces run (a curve with no linear branch, such as
      // phi 0.465 with a1 near 2.3) extrapolates to absurd forces: analysis.md lists it, the
      // figure leaves it out.
      if (g->fixed.ok && g->fixed.cross_in_range) {
        const CrossoverFit& x = g->fixed;
        fits += ", \\\n     " + num(x.small_prefactor.value) + "*x w l dt 2 lc rgb '" + c + "' t 'V = c_1 F', " +
                num(x.large_prefactor.value) + "*x**0.5 w l dt 4 lc rgb '" + c + "' t 'V = c_2 F^{1/2}'";
        std::ostringstream cp;
        cp << "# crossover (exponents fixed at 1 and 1/2), k = " << num(g->k) << ": F_cross V_cross F_se V_se\n"
           << num(x.F_cross.value) << ' ' << num(x.V_cross.value) << ' ' << num(x.F_cross.se) << ' ' << num(x.V_cross.se)
           << '\n';
        const std::string cf = f.name + "_cross_k" + tag(g->k) + ".dat";
        w.table(f, cf, cp.str());
        std::snprintf(label, sizeof label, "F_{cross} = %.3g, V_{cross} = %.3g", x.F_cross.value, x.V_cross.value);
        fits += ", \\\n     '" + cf + "' u 1:2 w p pt 4 ps 2.5 lw 2 lc rgb '" + c + "' t '" + label + "'";
      }
      ++idx;
    }
    gp << fits << '\n';
    w.table(f, f.name + ".dat", t.str());
    w.script(f, xrange_of_forces(gs) + gp.str());
  }
}

// --- Fig. 3 against the box length: V_s(F) and its local slope, one series per Lx ---------------
// A box too short along the force lets a fast intruder run into its own periodic wake; the steep
// large-F branch then belongs to the box, not to the fluid. Side by side, the lengths show where
// V_s(F) stops depending on Lx and which exponent (1/2 or 1) the longest box gives.
void fig3_boxes(Writer& w, const std::vector<ForceGroup>& groups) {
  const std::vector<BoxFamily> fams = box_families(groups);
  // Families differ in phi, k, xi or the cross-section; the name carries phi and k, and the rest
  // only where two families would otherwise share a name.
  std::vector<std::string> names;
  std::map<std::string, int> uses;
  for (const auto& fam : fams) {
    names.push_back("fig3_boxes_phi" + phi_tag(fam.phi) + "_k" + tag(fam.k));
    ++uses[names.back()];
  }
  for (std::size_t i = 0; i < fams.size(); ++i)
    if (uses[names[i]] > 1) names[i] += "_xi" + tag(fams[i].xi) + "_" + tag(fams[i].Ly) + "x" + tag(fams[i].Lz);
  for (std::size_t fi = 0; fi < fams.size(); ++fi) {
    const BoxFamily& fam = fams[fi];
    Figure f;
    f.name = names[fi];
    f.caption = "Fig. 3 against the box length Lx (same phi, k, xi, cross-section): V_s(F) log-log with F^{1/2}, and the local slope d ln V_s / d ln F between consecutive forces with 1 and 1/2 (error bars: s.e.)";
    const std::string vfile = f.name + ".dat", sfile = f.name + "_slope.dat";
    std::ostringstream t, s, gp;
    t << "# V_s against F per box length Lx, mean and standard error over seeds; one block per Lx (ascending)\n"
      << "# phi " << num(fam.phi) << ", k " << num(fam.k) << ", xi " << num(fam.xi) << ", cross-section "
      << num(fam.Ly) << " x " << num(fam.Lz) << "\n";
    s << "# local slope s = ln(V2/V1) / ln(F2/F1) between consecutive forces of one box, at F_mid = (F1 F2)^(1/2);\n"
      << "# se = [(se1/V1)^2 + (se2/V2)^2]^(1/2) / ln(F2/F1), [lo, hi] its normal 95% interval; one block per Lx\n";
    // The F^(1/2) reference goes through the longest box's largest force with V_s > 0: the point
    // least disturbed by the wake, where the paper's large-F law would hold if anywhere.
    double F_ref = kNaN, V_ref = kNaN, L_ref = kNaN;
    for (auto l = fam.lengths.rbegin(); l != fam.lengths.rend() && !std::isfinite(F_ref); ++l)
      for (auto r = l->group->runs.rbegin(); r != l->group->runs.rend(); ++r)
        if ((*r)->V_s > 0.0 && (*r)->force > 0.0) {
          F_ref = (*r)->force, V_ref = (*r)->V_s, L_ref = l->Lx;
          break;
        }
    const std::size_t n = fam.lengths.size();
    gp << "set multiplot layout 1,2\nset title '(a) phi = " << phi_tag(fam.phi) << ", k = " << tag(fam.k) << ", cross-section "
       << tag(fam.Ly) << " x " << tag(fam.Lz) << ": V_s(F) against L_x' font ',10'\nset logscale xy\nset format x '10^{%T}'\n"
       << "set format y '10^{%T}'\nset xlabel 'F  (u / R_1)'\nset ylabel 'V_s  (R_1 per unit time)'\nset key bottom right font ',10'\nplot ";
    std::string splot = "set title '(b) local slope between consecutive forces' font ',10'\nunset logscale\nset logscale x\n"
                        "set format y '%g'\nset xlabel 'F_{mid} = (F_1 F_2)^{1/2}'\nset ylabel 'd ln V_s / d ln F'\n"
                        "set key top right font ',10'\nplot 1 w l lw 2 dt 2 lc rgb '#000000' t 'slope 1 (V = c_1 F)', "
                        "0.5 w l lw 2 dt 4 lc rgb '#000000' t 'slope 1/2 (V = c_2 F^{1/2})'";
    for (std::size_t li = 0; li < n; ++li) {
      const BoxLength& l = fam.lengths[li];
      t << "# Lx = " << num(l.Lx) << " (box " << box_text(l.group->box) << ")\n# F V_s V_s_se seeds\n";
      for (auto* r : l.group->runs) t << num(r->force) << ' ' << num(r->V_s) << ' ' << num(r->V_s_se) << ' ' << r->seeds << '\n';
      t << "\n\n";
      s << "# Lx = " << num(l.Lx) << "\n# F_mid slope slope_se F_lo F_hi slope_lo slope_hi\n";
      for (const auto& ls : l.slopes) {
        if (!std::isfinite(ls.slope.value)) {
          // A gnuplot block must keep its rows numbers; a missing slope is a comment, not a NaN row.
          s << "# " << num(ls.F_lo) << " -> " << num(ls.F_hi) << ": no slope (a V_s <= 0 or one force twice)\n";
          continue;
        }
        s << num(std::sqrt(ls.F_lo * ls.F_hi)) << ' ' << num(ls.slope.value) << ' ' << num(ls.slope.se) << ' '
          << num(ls.F_lo) << ' ' << num(ls.F_hi) << ' ' << num(ls.slope.lo) << ' ' << num(ls.slope.hi) << '\n';
      }
      s << "\n\n";
      // The lengths share forces: a small log-spaced offset keeps their error bars apart (the
      // tables hold the true forces).
      const std::string shift = num(std::pow(1.04, static_cast<double>(li) - 0.5 * static_cast<double>(n - 1)));
      const std::string c = colour(li), label = "L_x = " + tag(l.Lx);
      gp << (li ? ", \\\n     " : "") << "'" << vfile << "' index " << li << " u ($1*" << shift
         << "):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '" << c << "' t '" << label << "', '' index " << li << " u ($1*" << shift
         << "):2 w l lw 1 lc rgb '" << c << "' notitle";
      splot += ", \\\n     '" + sfile + "' index " + std::to_string(li) + " u ($1*" + shift + "):2:3 w yerrorbars pt 7 ps 1.2 lc rgb '" +
               c + "' t '" + label + "', '' index " + std::to_string(li) + " u ($1*" + shift + "):2 w l lw 1 lc rgb '" + c +
               "' notitle";
    }
    if (std::isfinite(F_ref))
      gp << ", \\\n     " << num(V_ref / std::sqrt(F_ref)) << "*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 'F^{1/2} (through L_x = "
         << tag(L_ref) << ", F = " << tag(F_ref) << ")'";
    gp << '\n' << splot << "\nunset multiplot\n";
    w.table(f, vfile, t.str());
    w.table(f, sfile, s.str());
    w.script(f, gp.str());
  }
}

// --- Fig. 4: 1/mu_m(phi) -------------------------------------------------------------------------
void fig4(Writer& w, const std::vector<ForceGroup>& groups, double phi_J) {
  const std::vector<DivergenceSet> sets = divergence_sets(groups, phi_J);
  std::vector<std::pair<std::string, Box>> items;
  for (const auto& d : sets) items.push_back({"fig4_k" + tag(d.k), d.box});
  const std::vector<std::string> names = file_names(items);
  for (std::size_t di = 0; di < sets.size(); ++di) {
    const DivergenceSet& d = sets[di];
    Figure f;
    f.name = names[di];
    f.caption = "Fig. 4: inverse mobility against phi with C (phi_J - phi)^(-gamma), phi_J free and fixed";
    std::ostringstream t, gp;
    t << "# 1/mu_m from the linear regime of V_s(F), k = " << num(d.k) << "\n# phi inv_mu inv_mu_se\n";
    for (std::size_t i = 0; i < d.phi.size(); ++i)
      t << num(d.phi[i]) << ' ' << num(d.inv_mu[i]) << ' ' << num(d.inv_mu_se[i]) << '\n';
    const std::string file = f.name + ".dat";
    w.table(f, file, t.str());
    auto curve = [](const DivergenceFit& x, const std::string& var) {
      return num(x.C.value) + "*(" + num(x.phi_J.value) + " - " + var + ")**(-" + num(x.gamma.value) + ")";
    };
    gp << "set multiplot layout 1,2\nset logscale y\nset xlabel '{/Symbol f}'\nset ylabel '1/{/Symbol m}_m  (F per V)'\n"
       << "set title '(a) k = " << tag(d.k) << box_title(d.box) << "'\nset xrange [0:*]\nset samples 400\nplot '" << file
       << "' u 1:2:3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured'";
    char label[256];
    if (d.free.ok) {
      std::snprintf(label, sizeof label, "{/Symbol f}_J = %.3f(%.0f), {/Symbol g} = %.2f(%.0f) free", d.free.phi_J.value,
                    1000 * d.free.phi_J.se, d.free.gamma.value, 100 * d.free.gamma.se);
      gp << ", \\\n     (x < " << num(d.free.phi_J.value) << " ? " << curve(d.free, "x") << " : 1/0) w l lw 2 lc rgb '#d62728' t '"
         << label << "'";
    }
    if (d.fixed.ok) {
      std::snprintf(label, sizeof label, "{/Symbol f}_J = %.2f fixed, {/Symbol g} = %.2f(%.0f)", d.fixed.phi_J.value,
                    d.fixed.gamma.value, 100 * d.fixed.gamma.se);
      gp << ", \\\n     (x < " << num(phi_J) << " ? " << curve(d.fixed, "x") << " : 1/0) w l lw 2 dt 2 lc rgb '#2ca02c' t '"
         << label << "'";
    }
    gp << "\nset title '(b) against {/Symbol f}_J - {/Symbol f}, {/Symbol f}_J = " << tag(phi_J)
       << "'\nset logscale xy\nset xrange [*:*]\nset xlabel '" << tag(phi_J) << " - {/Symbol f}'\nplot '" << file << "' u ("
       << num(phi_J) << "-$1):2:3 w yerrorbars pt 7 lc rgb '#1f77b4' t 'measured'";
    if (d.fixed.ok)
      gp << ", \\\n     " << num(d.fixed.C.value) << "*x**(-" << num(d.fixed.gamma.value) << ") w l lw 2 dt 2 lc rgb '#2ca02c' t 'fit, {/Symbol g} = "
         << tag(d.fixed.gamma.value) << "', \\\n     " << num(d.fixed.C.value) << "*x**(-1.75) w l lc rgb '#7f7f7f' t 'the paper: {/Symbol g} = 1.75'";
    gp << "\nunset multiplot\n";
    w.script(f, gp.str());
  }
}

// --- Fig. 5: d_rms(t) and its local exponent -------------------------------------------------------
void fig5(Writer& w, const std::vector<ForceGroup>& groups) {
  const std::vector<double> paper{50, 100, 400, 1500, 2500};
  const std::vector<std::string> names = group_names("fig5", groups);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const ForceGroup& g = groups[gi];
    std::vector<const RunData*> runs;
    for (double F : paper)
      for (auto* r : g.runs)
        if (std::abs(r->force - F) < 1e-9 * F) runs.push_back(r);
    if (runs.size() != paper.size()) runs = g.runs;
    Figure f;
    f.name = names[gi];
    f.caption = "Fig. 5: transverse d_rms(t) log-log with t^{1/2} (legend: late-time exponent, bootstrap median and 95% interval over seeds), and its local exponent with the late-time bootstrap median and expanded 95% interval (boxes)";
    std::ostringstream t, e, late, gp;
    t << "# d_rms(t) = <dy^2 + dz^2>^(1/2) relative to the grains' COM, over seeds; one block per force\n";
    e << "# local exponent d ln d_rms / d ln t (4 windows per decade) of the seed-averaged curve; one block per force.\n"
      << "# se is the regression's along one curve, whose points are correlated: far too small, not drawn\n";
    late << "# late-time exponent of d_rms over [t_from, t_to], bootstrap over seeds (" << BootstrapOptions{}.resamples
         << " resamples): median, 95% percentile and expanded (small-n corrected) 95% intervals; one row per force\n"
         << "# F t_from t_to seeds all_seeds median percentile_lo percentile_hi expanded_lo expanded_hi t_plot\n"
         << "# (t_plot: where the bar is drawn, the forces spread over the late window so that their bars do not overlap)\n";
    std::size_t late_rows = 0;
    double t_ref = kNaN, d_ref = kNaN;
    gp << "set multiplot layout 1,2\nset title '(a) phi = " << phi_tag(g.phi) << ", k = " << tag(g.k) << box_title(g.box)
       << "'\nset logscale xy\nset format x '10^{%T}'\nset format y '10^{%T}'\nset xlabel 't'\nset ylabel 'd_{rms}  (R_1)'\nset key bottom right font ',10'\nplot ";
    std::string eplot = "set title '(b) local exponent (lines: the seed-averaged curve; bars: late-time bootstrap over seeds)' font ',10'\nunset logscale\nset logscale x\nset format y '%g'\nset ylabel 'd ln d_{rms} / d ln t'\n"
                        "set yrange [-0.2:1.6]\nset key top right font ',9'\nplot 0.5 w l lw 2 lc rgb '#000000' t 'diffusive 1/2', 0.15 w l dt 3 lc rgb '#7f7f7f' t 'trapped < 0.15', 0.35 w l dt 2 lc rgb '#7f7f7f' t 'subdiffusive < 0.35'";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunData& r = *runs[i];
      t << "# F = " << num(r.force) << "\n# t d_rms d_rms_se\n";
      for (std::size_t j = 0; j < r.t.size(); ++j)
        if (r.t[j] > 0 && r.d[j] > 0) t << num(r.t[j]) << ' ' << num(r.d[j]) << ' ' << num(r.d_se[j]) << '\n';
      t << "\n\n";
      e << "# F = " << num(r.force) << "\n# t exponent se\n";
      for (const auto& le : local_exponents(r.t, r.d)) e << num(le.t) << ' ' << num(le.exponent) << ' ' << num(le.se) << '\n';
      e << "\n\n";
      if (!r.t.empty() && r.d.back() > 0 && !std::isfinite(t_ref)) t_ref = r.t.back(), d_ref = r.d.back();
      // The legend carries the late-time exponent with its error from the seeds (bootstrap,
      // expanded 95% interval) when the per-seed series are there; the regression's own error
      // along one curve is far too small to print.
      const BootstrapExponent bx = bootstrap_late_exponent(r.t, r.seed_r2);
      char label[160];
      if (bx.ok)
        std::snprintf(label, sizeof label, "F = %g: %.2f [%.2f, %.2f] (%s)", r.force, bx.percentile.value, bx.expanded.lo,
                      bx.expanded.hi, bx.label.c_str());
      else
        std::snprintf(label, sizeof label, "F = %g (%s)", r.force, classify_transverse(r.t, r.d).label.c_str());
      gp << (i ? ", \\\n     " : "") << "'" << f.name << ".dat' index " << i << " u 1:2 w l lw 1.5 lc rgb '" << colour(i)
         << "' t '" << label << "'";
      eplot += ", \\\n     '" + f.name + "_exponent.dat' index " + std::to_string(i) + " u 1:2 w lp pt 7 ps 0.7 lc rgb '" +
               colour(i) + "' t 'F = " + tag(r.force) + "'";
      if (bx.ok) {
        // One bar per force inside the late window (log-spaced by force index): the median and
        // the expanded interval, the error from the seeds, not from the one averaged curve.
        const double t_plot = bx.t_from * std::pow(r.t.back() / bx.t_from, (i + 0.5) / static_cast<double>(runs.size()));
        late << num(r.force) << ' ' << num(bx.t_from) << ' ' << num(r.t.back()) << ' ' << bx.seeds << ' ' << num(bx.full)
             << ' ' << num(bx.percentile.value) << ' ' << num(bx.percentile.lo) << ' ' << num(bx.percentile.hi) << ' '
             << num(bx.expanded.lo) << ' ' << num(bx.expanded.hi) << ' ' << num(t_plot) << '\n';
        const std::string row = "every ::" + std::to_string(late_rows) + "::" + std::to_string(late_rows);
        eplot += ", \\\n     '" + f.name + "_late.dat' " + row + " u 11:6:9:10 w yerrorbars pt 5 ps 1.3 lw 2 lc rgb '" +
                 colour(i) + "' " + (late_rows ? "notitle" : "t 'late t >= " + tag(bx.t_from) + ": bootstrap median, expanded 95%'");
        ++late_rows;
      }
    }
    if (std::isfinite(t_ref)) gp << ", \\\n     " << num(d_ref / std::sqrt(t_ref)) << "*x**0.5 w l lw 2 dt 2 lc rgb '#000000' t 't^{1/2}'";
    gp << '\n' << eplot << "\nunset multiplot\n";
    w.table(f, f.name + ".dat", t.str());
    w.table(f, f.name + "_exponent.dat", e.str());
    if (late_rows) w.table(f, f.name + "_late.dat", late.str());
    w.script(f, gp.str());
  }
}

// --- T_s(xi) --------------------------------------------------------------------------------------
void fig_ts(Writer& w, const std::vector<TemperatureGroup>& tgs) {
  std::vector<std::pair<std::string, Box>> items;
  for (const auto& g : tgs) items.push_back({"ts_xi_phi" + phi_tag(g.phi) + (g.k > 0 ? "_k" + tag(g.k) : ""), g.box});
  const std::vector<std::string> names = file_names(items);
  for (std::size_t ti = 0; ti < tgs.size(); ++ti) {
    const TemperatureGroup& g = tgs[ti];
    Figure f;
    f.name = names[ti];
    f.caption = "T_s(xi) log-log: the fitted power law and the paper's xi^{4/3}";
    std::ostringstream t, gp;
    t << "# steady grain temperature against the noise strength (mean, s.e. over seeds)\n# xi T_s T_s_se\n";
    for (auto* r : g.runs) t << num(r->xi) << ' ' << num(r->T_s) << ' ' << num(r->T_s_se) << '\n';
    w.table(f, f.name + ".dat", t.str());
    gp << "set title 'phi = " << phi_tag(g.phi) << (g.k > 0 ? ", k = " + tag(g.k) : std::string(", no intruder"))
       << box_title(g.box) << ": heated grain temperature'\nset logscale xy\nset xlabel '{/Symbol x}'\nset ylabel 'T_s  (u / k_B)'\n"
       << "set xrange [" << num(g.runs.front()->xi / 1.5) << ":" << num(g.runs.back()->xi * 1.5) << "]\nplot '" << f.name
       << ".dat' u 1:2:3 w yerrorbars pt 7 ps 1.3 lc rgb '#1f77b4' t 'measured'";
    if (g.fit.ok) {
      char label[200];
      std::snprintf(label, sizeof label, "fit: {/Symbol b} = %.3f +- %.3f (scatter-scaled +- %.3f)", g.fit.beta.value,
                    g.fit.beta.se, g.fit_scaled.beta.se);
      gp << ", \\\n     " << num(g.fit.A.value) << "*x**" << num(g.fit.beta.value) << " w l lw 2 lc rgb '#d62728' t '" << label
         << "', \\\n     " << num(g.fit.A.value) << "*x**(4.0/3) w l dt 2 lw 2 lc rgb '#000000' t 'the paper: {/Symbol x}^{4/3} (through the fit at {/Symbol x} = 1)'";
    }
    gp << '\n';
    w.script(f, gp.str());
  }
}

// --- the velocity distribution ----------------------------------------------------------------------
void fig_velocity(Writer& w, const std::vector<RunData>& runs, const std::vector<TemperatureGroup>& tgs,
                  const std::vector<ForceGroup>& groups) {
  std::vector<const RunData*> pick;
  for (const auto& g : tgs)
    for (auto* r : g.runs)
      if (!r->final_states.empty()) pick.push_back(r);
  if (pick.empty())
    for (const auto& g : groups)
      for (auto* r : g.runs)
        if (!r->final_states.empty()) {
          pick.push_back(r);  // the smallest force of each group disturbs the grains least
          break;
        }
  if (pick.empty())
    for (const auto& r : runs)
      if (!r.final_states.empty()) pick.push_back(&r);
  if (pick.empty()) return;
  Figure f;
  f.name = "velocity_distribution";
  f.caption = "grain velocity components c = u_a / (T/m)^{1/2} (final states, COM frame) against the Gaussian, and the ratio";
  std::ostringstream t, gp;
  t << "# pooled velocity components of the final states, scaled to unit variance per state; one block per run\n";
  std::string a = "plot exp(-x*x/2)/sqrt(2*pi) w l lw 2 lc rgb '#000000' t 'Gaussian'";
  std::string b = "plot 0 w l lw 2 lc rgb '#000000' notitle";
  for (std::size_t i = 0; i < pick.size(); ++i) {
    const RunData& r = *pick[i];
    std::vector<Velocities> states;
    for (const auto& s : r.final_states) states.push_back(read_grain_velocities(s));
    const VelocityDistribution vd = velocity_distribution(states);
    t << "# " << r.dir << ": phi " << num(r.phi) << ", k " << num(r.k) << ", F " << num(r.force) << ", xi " << num(r.xi)
      << ", " << vd.states << " states, a2 = " << num(vd.a2.value) << " +- " << num(vd.a2.se) << ", KS D = " << num(vd.ks_D)
      << "\n# c density density_se\n";
    for (std::size_t j = 0; j < vd.c.size(); ++j)
      if (vd.density[j] > 0) t << num(vd.c[j]) << ' ' << num(vd.density[j]) << ' ' << num(vd.density_se[j]) << '\n';
    t << "\n\n";
    char label[200];
    if (r.k > 0)
      std::snprintf(label, sizeof label, "phi %.3g, k %g, F %g: a_2 = %.3f +- %.3f", r.phi, r.k, r.force, vd.a2.value, vd.a2.se);
    else
      std::snprintf(label, sizeof label, "phi %.3g, xi %g: a_2 = %.3f +- %.3f", r.phi, r.xi, vd.a2.value, vd.a2.se);
    const std::string blk = "'" + f.name + ".dat' index " + std::to_string(i);
    a += ", \\\n     " + blk + " u 1:2:3 w yerrorbars pt 7 ps 0.6 lc rgb '" + colour(i) + "' t '" + label + "'";
    b += ", \\\n     " + blk + " u 1:($2/g($1) - 1):($3/g($1)) w yerrorbars pt 7 ps 0.6 lc rgb '" + colour(i) + "' notitle";
  }
  gp << "g(x) = exp(-x*x/2)/sqrt(2*pi)\nset multiplot layout 1,2\nset title '(a) velocity distribution'\nset logscale y\n"
     << "set format y '10^{%T}'\nset xlabel 'c = u_a / (T/m)^{1/2}'\nset ylabel 'P(c)'\nset key bottom center font ',9'\n"
     << "set xrange [-5:5]\n" << a << "\nset title '(b) relative deviation from the Gaussian'\nunset logscale y\nset format y '%g'\n"
     << "unset key\nset ylabel 'P(c) / Gaussian - 1'\nset xrange [-4:4]\nset yrange [-0.5:0.5]\n" << b << "\nunset multiplot\n";
  w.table(f, f.name + ".dat", t.str());
  w.script(f, gp.str());
}

}  // namespace

namespace {

// Single-quoted for sh: a figure directory with spaces, quotes or $ is one word, never a command.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

bool gnuplot_available(const std::string& gnuplot) {
  const std::string cmd = gnuplot + " -e \"set terminal pngcairo\" > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

FiguresResult make_figures(const std::vector<std::string>& args, const FiguresOptions& o) {
  std::vector<RunData> runs;
  for (const auto& d : expand_run_dirs(args)) runs.push_back(read_run(d));
  const std::vector<ForceGroup> groups = force_groups(runs);
  const std::vector<TemperatureGroup> tgs = temperature_groups(runs);
  Writer w(o);
  fig1(w, groups);
  fig2(w, groups);
  fig3(w, groups);
  fig3_boxes(w, groups);
  fig4(w, groups, o.phi_J);
  fig5(w, groups);
  fig_ts(w, tgs);
  fig_velocity(w, runs, tgs, groups);

  FiguresResult res;
  res.figures = w.figures;
  res.gnuplot_found = o.render && gnuplot_available(o.gnuplot);
  if (!res.gnuplot_found) return res;
  for (Figure& f : res.figures) {
    const fs::path png = fs::path(o.out) / (f.name + ".png");
    const fs::path log = fs::path(o.out) / (f.name + ".log");
    fs::remove(png);
    // Scripts name their tables relative to the figure directory.
    const std::string cmd = "cd " + shell_quote(o.out) + " && " + o.gnuplot + " " + shell_quote(f.name + ".gp") + " > " +
                            shell_quote(f.name + ".log") + " 2>&1";
    const int rc = std::system(cmd.c_str());
    f.rendered = rc == 0 && fs::exists(png) && fs::file_size(png) > 0;
    if (!f.rendered) {
      fs::remove(png);  // what a failing gnuplot left is not the figure
      std::ifstream in(log);
      std::stringstream ss;
      ss << in.rdbuf();
      f.error = ss.str().empty() ? "gnuplot exit status " + std::to_string(rc) : ss.str();
    } else if (fs::exists(log) && fs::file_size(log) == 0) {
      fs::remove(log);
    }
  }
  return res;
}

}  // namespace imd::analysis
