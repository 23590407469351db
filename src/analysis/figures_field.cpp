// Fig. 1: the grains' velocities around the intruder, the aligned ones highlighted.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "csv_table.hpp"
#include "field_frames.hpp"
#include "figure_script.hpp"
#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis::figure {

namespace fs = std::filesystem;

namespace {

// Per panel, over its seeds: the aligned counts in each frame, and per seed with both frames the
// aligned fraction in each, the drift, and the steady-window estimate where the series exists.
struct FieldCount {
  std::size_t com_aligned = 0, com_total = 0, lab_aligned = 0, lab_total = 0;
  std::size_t seeds_com = 0, seeds_lab = 0;
  std::vector<double> com_fraction, lab_fraction, drift;
  std::vector<double> steady_lab, steady_alone;  // steady_lab_fraction per seed with a series
};

// mean +- t se over the seeds' values, "a [lo, hi]" in percent.
std::string percent_interval(const std::vector<double>& x) {
  double m = 0.0, m2 = 0.0;
  for (double v : x) m += v / static_cast<double>(x.size());
  for (double v : x) m2 += (v - m) * (v - m);
  const double se = x.size() >= 2
                        ? std::sqrt(m2 / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()))
                        : kNaN;
  const Estimate e = t_interval(m, se, x.size());
  char b[96];
  std::snprintf(b, sizeof b, "%.1f%% [%.1f, %.1f]", 100 * e.value, 100 * e.lo, 100 * e.hi);
  return b;
}

double mean(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m += v / static_cast<double>(x.size());
  return x.empty() ? kNaN : m;
}

// The steady-window estimate for one seed's field file, when its series (seed_NNN.csv, same stem)
// and the run's window, N, k and T_s are known.
void add_steady_estimate(const RunData& r, const std::string& field, const FieldFile& f, FieldCount& n) {
  const std::string series = field.substr(0, field.size() - std::string("_field.csv").size()) + ".csv";
  if (!fs::exists(series) || !std::isfinite(r.steady_from) || !std::isfinite(r.grains) ||
      !std::isfinite(r.k) || !(r.T_s > 0.0))
    return;
  const auto c = csv_columns(series, {"t", "V_x"});
  std::vector<std::array<double, 3>> com;
  for (const auto& g : f.grains) com.push_back(g.com);
  const SteadyLabFraction s = steady_lab_fraction(com, c[0], c[1], r.steady_from, r.force, r.k * r.k * r.k,
                                                  r.grains, r.T_s, 0.2 * std::numbers::pi);
  if (s.rows == 0) return;
  n.steady_lab.push_back(s.aligned);
  n.steady_alone.push_back(s.drift_alone);
}

void count_field(const RunData& r, const std::string& path, const FieldFile& f, FieldCount& n) {
  const std::size_t size = f.grains.size();
  if (f.com) {
    ++n.seeds_com;
    n.com_total += size;
    for (const auto& g : f.grains) n.com_aligned += aligned_velocity(g.com);
  }
  if (f.lab) {
    ++n.seeds_lab;
    n.lab_total += size;
    for (const auto& g : f.grains) n.lab_aligned += aligned_velocity(g.lab);
  }
  if (f.com && f.lab && size > 0) {
    n.com_fraction.push_back(aligned_share(f.grains, false));
    n.lab_fraction.push_back(aligned_share(f.grains, true));
    n.drift.push_back(f.drift);
    add_steady_estimate(r, path, f, n);
  }
}

// The aligned fraction in both frames over the seeds (t intervals), and the lab-frame fraction
// the drift alone gives (isotropic Gaussian velocities of variance T_s per component shifted by
// the seeds' mean lab COM velocity, drift_aligned_fraction); empty without both frames in every
// seed.
std::string frames_line(const RunData& r, const FieldCount& n) {
  if (n.lab_fraction.empty() || n.lab_fraction.size() != r.fields.size()) return "";
  const double drift = mean(n.drift);
  const double alone = r.T_s > 0.0 ? drift_aligned_fraction(drift, r.T_s, 0.2 * std::numbers::pi) : kNaN;
  char b[320];
  std::snprintf(b, sizeof b,
                "aligned (95%% t over %zu seeds): lab frame %s, grains' frame %s; drift alone (v_x %.3g, "
                "T_s %.3g): %.1f%%",
                n.lab_fraction.size(), percent_interval(n.lab_fraction).c_str(),
                percent_interval(n.com_fraction).c_str(), drift, r.T_s, 100 * alone);
  return b;
}

// The steady-window estimate of the lab-frame fraction beside the snapshot's (empty without the
// series of every seed).
std::string steady_line(const RunData& r, const FieldCount& n) {
  if (n.steady_lab.empty() || n.steady_lab.size() != r.fields.size()) return "";
  char b[320];
  std::snprintf(
      b, sizeof b,
      "steady-window estimate, lab frame (the COM-frame velocities taken as stationary over t >= %g, "
      "shifted by v_g(t) = (F t - m_int V_x(t))/(N + m_int) of each seed's series; 95%% t over %zu "
      "seeds): %s; drift alone over the same rows: %s",
      r.steady_from, n.steady_lab.size(), percent_interval(n.steady_lab).c_str(),
      percent_interval(n.steady_alone).c_str());
  return b;
}

// The runs drawn: the paper's panels are F = 10 and F = 600 (the nearest on a log scale).
std::vector<const RunData*> panel_runs(const ForceGroup& g) {
  std::vector<const RunData*> with;
  for (auto* r : g.runs)
    if (!r->fields.empty()) with.push_back(r);
  std::vector<const RunData*> pick;
  if (with.empty()) return pick;
  for (double target : {10.0, 600.0}) {
    const RunData* best = *std::min_element(with.begin(), with.end(), [&](auto* a, auto* b) {
      return std::abs(std::log(a->force / target)) < std::abs(std::log(b->force / target));
    });
    if (std::find(pick.begin(), pick.end(), best) == pick.end()) pick.push_back(best);
  }
  return pick;
}

const char* source_text(FrameSource s) {
  switch (s) {
    case FrameSource::noted:
      return "grains' COM frame as written, lab frame plus run.json's lab_com_velocity";
    case FrameSource::final_state:
      return "lab frame as written, grains' COM frame less the final state's COM velocity";
    case FrameSource::momentum:
      return "lab frame as written, grains' COM frame less the drift (F t - m_int V_s)/(N + m_int)";
    case FrameSource::none:
      break;
  }
  return "one frame only (no COM velocity known)";
}

// The two arrow sets of one frame's panel: columns ux, ux + 1 the unit velocity, `aligned` the flag.
std::string arrows(const std::string& file, int ux, int aligned) {
  std::ostringstream p;
  for (const bool a : {false, true}) {
    p << (a ? "     '' u 1:2:($" : "plot " + quoted(file) + " u 1:2:($") << aligned
      << (a ? " > 0.5" : " < 0.5") << " ? 0.8*$" << ux << " : 1/0):(0.8*$" << ux + 1
      << ") w vectors head size 0.25,20 "
      << (a ? "lw 2 lc rgb '#d62728' t 'aligned: angle with +x < 0.2π'\n"
            : "lc rgb '#bbbbbb' t 'not aligned', \\\n");
  }
  return p.str();
}

// Unit velocity projected on x-y (the paper normalises lengths to one), and whether aligned.
std::string unit_columns(const std::array<double, 3>& v) {
  const double s = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return num(s > 0 ? v[0] / s : 0.0) + ' ' + num(s > 0 ? v[1] / s : 0.0) + ' ' +
         std::to_string(static_cast<int>(aligned_velocity(v)));
}

double percent(std::size_t a, std::size_t n) { return n ? 100.0 * static_cast<double>(a) / n : kNaN; }

// One force's panels: the grains' frame above, the lab frame below (empty when the lab velocities
// of the first seed are not known).
struct Panels {
  std::string com, lab;
  bool all_com = true;
};

// One force: its table (one seed's snapshot, as in the paper; the aligned counts over every seed)
// and its plots in both frames.
Panels panel(Writer& w, Figure& f, const RunData& r, char com_letter, char lab_letter) {
  FieldCount n;
  FieldFile first;
  for (std::size_t s = 0; s < r.fields.size(); ++s) {
    FieldFile ff = read_field_file(r, r.fields[s]);
    count_field(r, r.fields[s], ff, n);
    if (s == 0) first = std::move(ff);
  }
  Panels p;
  p.all_com = n.seeds_com == r.fields.size();
  std::ostringstream t;
  t << "# " << r.dir << "/" << fs::path(r.fields[0]).filename().string()
    << ": relative position x y; unit velocity projected ux uy and aligned (1: within 0.2 pi of +x) in the "
       "grains' COM frame (columns 3-5) and in the lab frame (columns 6-8)\n"
    << "# velocities: " << source_text(first.source) << "\n# aligned over all " << r.fields.size()
    << " seeds: " << n.com_aligned << " of " << n.com_total << "; in the lab frame: " << n.lab_aligned
    << " of " << n.lab_total << "\n";
  for (const std::string& line : {frames_line(r, n), steady_line(r, n)})
    if (!line.empty()) t << "# " << line << "\n";
  for (const auto& g : first.grains)
    t << num(g.rx) << ' ' << num(g.ry) << ' ' << unit_columns(g.com) << ' ' << unit_columns(g.lab) << '\n';
  const std::string file = f.name + "_F" + tag(r.force) + ".dat";
  w.table(f, file, t.str());
  char title[160];
  std::snprintf(title, sizeof title, "(%c) F = %g, %s: %.1f%% aligned (%zu seeds)", com_letter, r.force,
                p.all_com ? "grains' frame" : "LAB frame", percent(n.com_aligned, n.com_total),
                r.fields.size());
  p.com = "set title " + quoted(title) + "\n" + arrows(file, 3, 5);
  if (!first.lab || !first.com) return p;
  const double alone = r.T_s > 0.0 && !n.drift.empty()
                           ? drift_aligned_fraction(mean(n.drift), r.T_s, 0.2 * std::numbers::pi)
                           : kNaN;
  std::snprintf(title, sizeof title, "(%c) F = %g, lab: %.1f%% aligned, drift alone %.1f%%", lab_letter,
                r.force, percent(n.lab_aligned, n.lab_total), 100 * alone);
  p.lab = "set title " + quoted(title) + "\n" + arrows(file, 6, 8);
  return p;
}

}  // namespace

void fig1(Writer& w, const std::vector<ForceGroup>& groups) {
  const std::vector<std::string> names = group_names("fig1", groups);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const ForceGroup& g = groups[gi];
    const std::vector<const RunData*> pick = panel_runs(g);
    if (pick.empty()) continue;
    Figure f;
    f.name = names[gi];
    f.caption =
        "Fig. 1: unit grain velocities within the field radius, x-y projection, aligned (< 0.2π of +x) in "
        "red; the grains' COM frame above, the lab frame (the paper's) below";
    std::vector<Panels> panels;
    bool all_com = true, all_lab = true;
    for (std::size_t i = 0; i < pick.size(); ++i) {
      panels.push_back(
          panel(w, f, *pick[i], static_cast<char>('a' + i), static_cast<char>('a' + pick.size() + i)));
      all_com = all_com && panels.back().all_com;
      all_lab = all_lab && !panels.back().lab.empty();
    }
    // The panels share everything but the force and the frame: the common part is the figure's
    // title, and each panel's own title is short enough not to run into its neighbour's. One
    // column (600 px) takes the title in shorter lines than two or more.
    const std::string frames =
        all_lab ? "grains' COM frame above, lab frame below" : (all_com ? "grains' COM frame" : "LAB frame");
    const std::string head = "φ = " + phi_tag(g.phi) + ", k = " + tag(g.k) + box_title(g.box);
    const bool narrow = pick.size() == 1;
    const std::string title =
        narrow ? head + "\nunit grain velocities, x–y projection\n" + frames +
                     "\ndisc: the intruder; dashed circle: the field radius"
               : head + ": unit grain velocities (" + frames +
                     "), x–y projection\ndisc: the intruder; dashed circle: the field radius";
    const std::size_t rows = all_lab ? 2 : 1;
    std::ostringstream gp;
    gp << "set multiplot layout " << rows << "," << pick.size() << " title " << quoted_lines(title)
       << " font ',13'\n"
       << "set size ratio -1\nset xlabel 'x - x_{int}  (R_1)'\nset ylabel 'y - y_{int}  (R_1)'\n"
       << "set xrange [-8.5:8.5]\nset yrange [-8.5:8.5]\nset key below horizontal box opaque\n"
       << "set object 1 circle at 0,0 size " << num(g.k / 2) << " fc rgb '#444444' fs solid 0.4 noborder\n"
       << "set object 2 circle at 0,0 size 7.5 fs empty border lc rgb '#888888' dt 2\n";
    for (const auto& p : panels) gp << p.com;
    if (all_lab)
      for (const auto& p : panels) gp << p.lab;
    gp << "unset multiplot\n";
    w.script(f, gp.str(),
             {600 * static_cast<int>(pick.size()), 680 * static_cast<int>(rows) + (narrow ? 40 : 0)});
  }
}

}  // namespace imd::analysis::figure
