// The grains' structure against time (msd_ensemble.csv, crystal_ensemble.csv; docs/design/
// structure.md): fluid, glass or crystal read off four panels, one curve per run of the same box
// and intruder. A fluid's MSD turns from t^2 to t and its F_s decays to zero; a glass's MSD has
// a plateau, its F_s too, and alpha2 peaks at the cage-breaking time; a crystal's solid-like
// fraction grows. Bands: the 95% t interval over each row's seeds.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "csv_table.hpp"
#include "figure_script.hpp"
#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis::figure {

namespace fs = std::filesystem;

namespace {

// One table's columns with each named column's band: "t c c_lo c_hi ..." per row, the band the
// row's t quantile times its standard error. The lower end of the first column's band, drawn on a
// log axis when `log_first`, is the mean itself where it is not positive: that band keeps its upper
// half.
std::string banded_rows(const fs::path& file, const std::vector<std::string>& cols, bool log_first) {
  std::vector<std::string> names{"t", "seeds"};
  for (const auto& c : cols) names.insert(names.end(), {c, c + "_se"});
  const std::vector<std::vector<double>> v = csv_columns(file, names);
  std::ostringstream out;
  for (std::size_t i = 0; i < v[0].size(); ++i) {
    const double q = t_quantile(0.95, static_cast<std::size_t>(std::max(0.0, v[1][i])));
    out << num(v[0][i]);
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double m = v[2 + 2 * c][i], h = q * v[3 + 2 * c][i];
      const double lo = log_first && c == 0 && !(m - h > 0.0) ? m : m - h;
      out << ' ' << num(m) << ' ' << num(lo) << ' ' << num(m + h);
    }
    out << '\n';
  }
  return out.str();
}

struct StructureRuns {
  Box box = kNoBox;
  double k = kNaN;
  std::vector<const RunData*> runs;
};

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Runs with a structure table, grouped by box and intruder, each group's runs by phi.
std::vector<StructureRuns> structure_runs(const std::vector<RunData>& runs) {
  std::vector<StructureRuns> groups;
  for (const RunData& r : runs) {
    if (!fs::exists(fs::path(r.dir) / "msd_ensemble.csv") &&
        !fs::exists(fs::path(r.dir) / "crystal_ensemble.csv"))
      continue;
    auto g = std::find_if(groups.begin(), groups.end(), [&](const StructureRuns& s) {
      return same(s.k, r.k) && std::equal(s.box.begin(), s.box.end(), r.box.begin(), same);
    });
    if (g == groups.end()) g = groups.insert(groups.end(), StructureRuns{r.box, r.k, {}});
    g->runs.push_back(&r);
  }
  for (auto& g : groups)
    std::stable_sort(g.runs.begin(), g.runs.end(),
                     [](const RunData* a, const RunData* b) { return a->phi < b->phi; });
  return groups;
}

std::string label(const RunData& r) {
  return "φ = " + phi_tag(r.phi) + (r.force > 0.0 ? ", F = " + tag(r.force) : "") + " (" +
         std::to_string(r.seeds) + " seeds)";
}

// One panel: each run's block of `file` (gnuplot index i), the band and the mean of columns
// `mean` (its band the two after it).
std::string panel(const std::string& file, const std::vector<const RunData*>& runs,
                  const std::vector<bool>& has, int mean) {
  std::ostringstream p;
  std::size_t block = 0;
  bool first = true;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!has[i]) continue;
    const std::string c = colour(i);
    p << (first ? "plot " : ", \\\n     ") << quoted(file) << " index " << block << " u 1:" << mean + 1 << ':'
      << mean + 2 << " w filledcurves fs transparent solid 0.2 noborder lc rgb '" << c
      << "' notitle, \\\n     " << quoted(file) << " index " << block << " u 1:" << mean
      << " w lines lw 2 lc rgb '" << c << "' t " << quoted(label(*runs[i]));
    first = false;
    ++block;
  }
  p << '\n';
  return p.str();
}

}  // namespace

void fig_structure(Writer& w, const std::vector<RunData>& runs) {
  const std::vector<StructureRuns> groups = structure_runs(runs);
  std::vector<std::pair<std::string, Box>> items;
  items.reserve(groups.size());
  for (const auto& g : groups)
    items.push_back({"structure" + (g.k > 0.0 ? "_k" + tag(g.k) : std::string()), g.box});
  const std::vector<std::string> names = file_names(items);
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const StructureRuns& g = groups[gi];
    Figure f;
    f.name = names[gi];
    f.caption =
        "the grains' structure against time: MSD, non-Gaussian α_2 and self-intermediate scattering "
        "F_s(2π/R_1) "
        "in their centre-of-mass frame, and ten Wolde's solid-like fraction (mean and 95% t interval over "
        "the "
        "seeds)";
    std::vector<bool> has_msd, has_crystal;
    std::string msd, crystal;
    for (const RunData* r : g.runs) {
      const fs::path m = fs::path(r->dir) / "msd_ensemble.csv", c = fs::path(r->dir) / "crystal_ensemble.csv";
      has_msd.push_back(fs::exists(m));
      has_crystal.push_back(fs::exists(c));
      if (has_msd.back())
        msd += "# " + r->dir + "/msd_ensemble.csv: " + label(*r) +
               "\n# t msd lo hi alpha2 lo hi F_s lo hi\n" + banded_rows(m, {"msd", "alpha2", "F_s"}, true) +
               "\n\n";
      if (has_crystal.back())
        crystal += "# " + r->dir + "/crystal_ensemble.csv: " + label(*r) + "\n# t solid_fraction lo hi\n" +
                   banded_rows(c, {"solid_fraction"}, false) + "\n\n";
    }
    const bool any_msd = std::count(has_msd.begin(), has_msd.end(), true) > 0;
    const bool any_crystal = std::count(has_crystal.begin(), has_crystal.end(), true) > 0;
    const std::string msd_file = f.name + "_msd.dat", crystal_file = f.name + "_crystal.dat";
    if (any_msd) w.table(f, msd_file, msd);
    if (any_crystal) w.table(f, crystal_file, crystal);
    const std::string title =
        "grains' structure" + (g.k > 0.0 ? ", intruder k = " + tag(g.k) : ", no intruder") + box_title(g.box);
    const int panels = (any_msd ? 3 : 0) + (any_crystal ? 1 : 0);
    std::ostringstream gp;
    gp << "set multiplot layout " << (panels > 2 ? 2 : 1) << ',' << (panels > 1 ? 2 : 1) << " title "
       << quoted(title) << "\nset key top left font ',9'\nset xlabel 't'\n";
    if (any_msd) {
      gp << "set logscale xy\nset format x '10^{%T}'\nset format y '10^{%T}'\nset title '(a) mean-square "
            "displacement'\nset ylabel 'MSD  (R_1^2)'\n"
         << panel(msd_file, g.runs, has_msd, 2)
         << "unset logscale\nset logscale x\nset format y '%g'\nset key top left\nset title '(b) "
            "non-Gaussian "
            "parameter'\nset ylabel 'α_2'\n"
         << panel(msd_file, g.runs, has_msd, 5)
         << "set title '(c) self-intermediate scattering'\nset ylabel 'F_s(2π/R_1, t)'\nset key bottom left\n"
         << panel(msd_file, g.runs, has_msd, 8) << "unset logscale\nset format x '%g'\n";
    }
    if (any_crystal)
      gp << "set title '" << (any_msd ? "(d)" : "(a)")
         << " solid-like fraction (ten Wolde, Q_6)'\nset ylabel 'solid-like fraction'\nset key "
            "top left\n"
         << panel(crystal_file, g.runs, has_crystal, 2);
    gp << "unset multiplot\n";
    w.script(f, gp.str(), {1200, panels > 2 ? 900 : 500});
  }
}

}  // namespace imd::analysis::figure
