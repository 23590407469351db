// Fig. 1: the grains' velocities around the intruder, the aligned ones highlighted.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "figure_script.hpp"
#include "intrudermd/analysis/seed_stats.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/json_file.hpp"

namespace imd::analysis::figure {

namespace fs = std::filesystem;

namespace {

// Field files hold velocities in the grains' COM frame where field_in_com_frame says so (the
// header as the first line, with the lab-frame COM velocity in run.json, or a prose first line
// saying so). Other files hold lab-frame velocities, and the lab frame drifts (total momentum
// F t): at t = 100 and F = 10 the drift is about half the thermal speed, at F = 1000 it dwarfs
// it, so in the lab frame every grain looks aligned with +x. For those the grains' COM velocity
// of the same instant comes from the seed's final state (same t) and is subtracted when that
// file exists.
struct FieldRow {
  double rx, ry, ux, uy;
  bool aligned;
};
struct FieldCount {
  std::size_t aligned = 0, total = 0, aligned_lab = 0;
  std::size_t seeds_com = 0;  // seeds whose velocities were taken in the COM frame
  // Per seed with a noted lab COM velocity: the aligned fraction in the grains' frame and in the
  // lab frame, and the lab COM velocity's x component (the drift).
  std::vector<double> com_fraction, lab_fraction, drift;
};

bool aligned_velocity(double ux, double uy, double uz) {
  const double s = std::sqrt(ux * ux + uy * uy + uz * uz);
  return s > 0.0 && std::acos(std::clamp(ux / s, -1.0, 1.0)) < 0.2 * std::numbers::pi;
}

// The lab-frame COM velocity run.json notes for a field file of this version (its files entry);
// false for files of earlier versions or a run.json without it.
bool noted_lab_velocity(const std::string& path, std::array<double, 3>& lab) {
  const fs::path run = fs::path(path).parent_path() / "run.json";
  if (!fs::exists(run)) return false;
  const Json j = read_json_file(run.string());
  const Json* e = &j;
  for (const char* key : {"files", "seed_NNN_field.csv", "files"}) {
    if (!e->is_object() || !e->contains(key)) return false;
    e = &(*e)[key];
  }
  const std::string name = fs::path(path).filename().string();
  if (!e->contains(name) || !(*e)[name].contains("lab_com_velocity")) return false;
  const Json& v = (*e)[name]["lab_com_velocity"];
  if (!v.is_array() || v.size() != 3)
    throw InputError(run.string() + ": files entry " + name + ": lab_com_velocity is not 3 numbers");
  for (std::size_t a = 0; a < 3; ++a) lab[a] = v[a].get<double>();
  return true;
}

constexpr const char* kFieldHeader = "id,rx,ry,rz,vx,vy,vz,aligned";

// The grains' lab-frame COM velocity to subtract from one field file (zero when it is in the COM
// frame already or the final state is missing); counts the seeds in the COM frame.
std::array<double, 3> lab_com_velocity(const std::string& path, FieldCount& n) {
  std::array<double, 3> com{0.0, 0.0, 0.0};
  const std::string stem = path.substr(0, path.size() - std::string("_field.csv").size());
  if (field_in_com_frame(path)) {
    ++n.seeds_com;
  } else if (fs::exists(stem + "_final.xyz")) {
    const Velocities v = read_grain_velocities(stem + "_final.xyz");
    for (const auto& u : v)
      for (int a = 0; a < 3; ++a) com[a] += u[a] / static_cast<double>(v.size());
    ++n.seeds_com;
  }
  return com;
}

std::vector<FieldRow> read_field(const std::string& path, FieldCount& n) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  const std::array<double, 3> com = lab_com_velocity(path, n);
  std::array<double, 3> lab{0.0, 0.0, 0.0};
  const bool has_lab = field_in_com_frame(path) && noted_lab_velocity(path, lab);
  std::size_t in_com = 0, in_lab = 0, rows = 0;
  std::vector<FieldRow> out;
  std::string line;
  bool header = false;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line.rfind(kFieldHeader, 0) != 0)
        throw InputError(path + ":" + std::to_string(lineno) + ": expected the header " + kFieldHeader);
      header = true;
      continue;
    }
    double v[8];
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                    &v[6], &v[7]) != 8)
      throw InputError(path + ":" + std::to_string(lineno) + ": expected 8 numbers");
    const double ux = v[4] - com[0], uy = v[5] - com[1], uz = v[6] - com[2];
    const double s = std::sqrt(ux * ux + uy * uy + uz * uz);
    const bool aligned = aligned_velocity(ux, uy, uz);
    ++rows;
    in_com += aligned;
    if (has_lab) in_lab += aligned_velocity(v[4] + lab[0], v[5] + lab[1], v[6] + lab[2]);
    // Unit velocity (the paper normalises lengths to one), then projected on x-y.
    out.push_back({v[1], v[2], s > 0 ? ux / s : 0.0, s > 0 ? uy / s : 0.0, aligned});
    n.aligned += aligned;
    n.aligned_lab += v[7] > 0.5;
    ++n.total;
  }
  if (has_lab && rows > 0) {
    n.com_fraction.push_back(static_cast<double>(in_com) / static_cast<double>(rows));
    n.lab_fraction.push_back(static_cast<double>(in_lab) / static_cast<double>(rows));
    n.drift.push_back(lab[0]);
  }
  return out;
}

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

// The aligned fraction in both frames over the seeds (t intervals), and the lab-frame fraction
// the drift alone gives (isotropic Gaussian velocities of variance T_s per component shifted by
// the seeds' mean lab COM velocity, drift_aligned_fraction); empty without noted lab velocities.
std::string frames_line(const RunData& r, const FieldCount& n) {
  if (n.lab_fraction.empty() || n.lab_fraction.size() != r.fields.size()) return "";
  double drift = 0.0;
  for (double v : n.drift) drift += v / static_cast<double>(n.drift.size());
  const double alone = r.T_s > 0.0 ? drift_aligned_fraction(drift, r.T_s, 0.2 * std::numbers::pi) : kNaN;
  char b[320];
  std::snprintf(b, sizeof b,
                "aligned (95%% t over %zu seeds): lab frame %s, grains' frame %s; drift alone (v_x %.3g, "
                "T_s %.3g): %.1f%%",
                n.lab_fraction.size(), percent_interval(n.lab_fraction).c_str(),
                percent_interval(n.com_fraction).c_str(), drift, r.T_s, 100 * alone);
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

// One panel: its table (one seed's snapshot, as in the paper; the aligned count over every seed)
// and its plot. `com` says whether every seed was taken in the grains' COM frame.
std::string panel(Writer& w, Figure& f, const RunData& r, char letter, bool& com) {
  FieldCount n;
  std::vector<FieldRow> rows;
  for (std::size_t s = 0; s < r.fields.size(); ++s) {
    auto rs = read_field(r.fields[s], n);
    if (s == 0) rows = std::move(rs);
  }
  com = n.seeds_com == r.fields.size();
  std::ostringstream t;
  t << "# " << r.dir << "/" << fs::path(r.fields[0]).filename().string()
    << ": relative position x y, unit velocity projected ux uy, aligned (1: within 0.2 pi of +x)\n"
    << "# velocities in the "
    << (com ? "grains' COM frame (COM from the final states)" : "LAB frame (final states missing)")
    << "\n# aligned over all " << r.fields.size() << " seeds: " << n.aligned << " of " << n.total
    << "; in the lab frame: " << n.aligned_lab << "\n";
  const std::string frames = frames_line(r, n);
  if (!frames.empty()) t << "# " << frames << "\n";
  for (const auto& row : rows)
    t << num(row.rx) << ' ' << num(row.ry) << ' ' << num(row.ux) << ' ' << num(row.uy) << ' ' << row.aligned
      << '\n';
  const std::string file = f.name + "_F" + tag(r.force) + ".dat";
  w.table(f, file, t.str());
  char title[256];
  std::snprintf(title, sizeof title, "(%c) F = %g: %zu of %zu aligned (%.1f%%, %zu seeds)", letter, r.force,
                n.aligned, n.total, n.total ? 100.0 * n.aligned / n.total : 0.0, r.fields.size());
  return "set title " + quoted(title) + "\nplot " + quoted(file) +
         " u 1:2:($5 < 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lc rgb '#bbbbbb' t 'not "
         "aligned', \\\n"
         "     '' u 1:2:($5 > 0.5 ? 0.8*$3 : 1/0):(0.8*$4) w vectors head size 0.25,20 lw 2 lc rgb '#d62728' "
         "t 'aligned: angle with +x < 0.2π'\n";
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
        "red";
    std::string panels;
    bool all_com = true;
    for (std::size_t i = 0; i < pick.size(); ++i) {
      bool com = true;
      panels += panel(w, f, *pick[i], static_cast<char>('a' + i), com);
      all_com = all_com && com;
    }
    // The panels share everything but the force: the common part is the figure's title, and each
    // panel's own title is short enough not to run into its neighbour's.
    const std::string title = "φ = " + phi_tag(g.phi) + ", k = " + tag(g.k) + box_title(g.box) +
                              ": unit grain velocities (" + (all_com ? "grains' COM frame" : "LAB frame") +
                              "), x–y projection\ndisc: the intruder; dashed circle: the field radius";
    std::ostringstream gp;
    gp << "set multiplot layout 1," << pick.size() << " title " << quoted_lines(title) << " font ',13'\n"
       << "set size ratio -1\nset xlabel 'x - x_{int}  (R_1)'\nset ylabel 'y - y_{int}  (R_1)'\n"
       << "set xrange [-8.5:8.5]\nset yrange [-8.5:8.5]\nset key below horizontal box opaque\n"
       << "set object 1 circle at 0,0 size " << num(g.k / 2) << " fc rgb '#444444' fs solid 0.4 noborder\n"
       << "set object 2 circle at 0,0 size 7.5 fs empty border lc rgb '#888888' dt 2\n"
       << panels << "unset multiplot\n";
    w.script(f, gp.str(), {600 * static_cast<int>(pick.size()), 680});
  }
}

}  // namespace imd::analysis::figure
