// Reading run directories (summary.json, ensemble.csv, scene.toml and the per-seed files) and
// turning sweep directories into their points.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "csv_table.hpp"
#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/json_file.hpp"
#include "intrudermd/io/scene.hpp"

namespace imd::analysis {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw InputError(p.string() + ": cannot read (not a run directory?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The numbers at `key`: an array's elements, or a lone number as one; null -> NaN; empty when the
// key is absent. The caller checks the count.
std::vector<double> json_numbers(const Json& j, const std::string& key, const std::string& file) {
  const auto it = j.find(key);
  if (it == j.end()) return {};
  std::vector<double> out;
  for (const Json& v : it->is_array() ? *it : Json::array({*it})) {
    if (!v.is_number() && !v.is_null())
      throw InputError(file + ": key \"" + key + "\" holds " + v.dump() + ", not a number");
    out.push_back(v.is_null() ? kNaN : v.get<double>());
  }
  return out;
}

// seed_NNN<suffix> files of a run directory, in seed order.
std::vector<std::string> seed_files(const fs::path& dir, const std::string& suffix) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("seed_", 0) == 0 && n.size() > suffix.size() &&
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The comma-separated fields of one CSV line, empty ones kept (a trailing comma ends one).
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> f(1);
  for (char c : line) {
    if (c == ',')
      f.emplace_back();
    else
      f.back().push_back(c);
  }
  return f;
}

// One field as a number: empty (a value the run does not know, such as the standard error of one
// seed) and nan are NaN.
double csv_number(const std::string& field, const fs::path& p, std::size_t lineno,
                  const std::string& column) {
  if (field.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size())
    throw InputError(p.string() + ":" + std::to_string(lineno) + ": column " + column + ": '" + field +
                     "' is not a number");
  return v;
}

// seed_NNN.csv (the per-seed series), in seed order.
std::vector<std::string> seed_series(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() <= 9 || n.rfind("seed_", 0) != 0 || n.compare(n.size() - 4, 4, ".csv") != 0) continue;
    const std::string mid = n.substr(5, n.size() - 9);
    if (std::all_of(mid.begin(), mid.end(), [](unsigned char c) { return std::isdigit(c); }))
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::vector<std::vector<double>> csv_columns(const fs::path& p, const std::vector<std::string>& names) {
  std::istringstream in(slurp(p));
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (lineno > 1 || line.empty() || line[0] != '#') break;
  }
  if (lineno == 0 || line.empty() || line[0] == '#') throw InputError(p.string() + ": no header line");
  const std::vector<std::string> header = split_fields(line);
  std::vector<std::size_t> at;
  for (const auto& name : names) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw InputError(p.string() + ":" + std::to_string(lineno) + ": no column " + name);
    at.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<std::vector<double>> out(names.size());
  while (std::getline(in, line)) {
    ++lineno;
    const std::vector<std::string> f = split_fields(line);
    if (f.size() != header.size())
      throw InputError(p.string() + ":" + std::to_string(lineno) + ": " + std::to_string(f.size()) +
                       " fields, header has " + std::to_string(header.size()));
    for (std::size_t k = 0; k < at.size(); ++k) out[k].push_back(csv_number(f[at[k]], p, lineno, names[k]));
  }
  return out;
}

namespace {

// Only a complete result is analysed: its summary.json is written last, after run.json, and a
// run that failed or stopped carries its marker.
void check_complete(const std::string& dir) {
  for (const char* marker : {"FAILED", "INTERRUPTED", "RUNNING"})
    if (fs::exists(fs::path(dir) / marker))
      throw InputError(dir + ": not a complete result (" + marker + " is there: " +
                       (std::string(marker) == "RUNNING" ? "the run is going on, or was killed; resume it"
                                                         : "rerun it, or resume it") +
                       ")");
  if (!fs::exists(fs::path(dir) / "run.json"))
    throw InputError(dir +
                     ": not a complete result (summary.json without its run.json: the run did not finish "
                     "writing its outputs)");
}

// xi, mu, dt and the box are in the resolved scene written with every run; summary.json (`s`, read
// from `sf`) may carry the box too, for a run directory copied without its scene.
void read_scene_keys(RunData& r, const std::string& dir, const Json& s, const std::string& sf) {
  const fs::path scene = fs::path(dir) / "scene.toml";
  if (fs::exists(scene)) {
    const Scene sc = load_scene(scene.string());
    r.xi = sc.xi;
    r.mu = sc.mu;
    r.dt = sc.dt;
    r.box = sc.box;
    return;
  }
  const auto b = json_numbers(s, "box", sf);
  if (b.empty())
    throw InputError(sf + ": no \"box\" key and no " + scene.string() +
                     ": the box edges are needed to keep runs in different boxes apart");
  if (b.size() != 3 || !std::all_of(b.begin(), b.end(), [](double v) { return v > 0.0; }))
    throw InputError(sf + ": key \"box\" must be three positive edges [Lx, Ly, Lz]");
  r.box = {b[0], b[1], b[2]};
}

void read_summary(RunData& r, const std::string& dir) {
  const std::string sf = (fs::path(dir) / "summary.json").string();
  const Json s = read_json_file(sf);
  if (!s.is_object()) throw InputError(sf + ": not a JSON object");
  r.force = json_number(s, "force", sf, true);
  r.phi = json_number(s, "phi", sf, true);
  r.V_s = json_number(s, "V_s", sf, true);
  r.V_s_se = json_number(s, "V_s_se", sf, true);
  r.T_s = json_number(s, "T_s", sf, false);
  r.T_s_se = json_number(s, "T_s_se", sf, false);
  r.a2 = json_number(s, "a2", sf, false);
  r.k = json_number(s, "intruder_k", sf, false);
  r.grains = json_number(s, "grains", sf, false);
  const double seeds = json_number(s, "seeds", sf, false);
  r.seeds = std::isfinite(seeds) ? static_cast<std::size_t>(seeds) : 0;
  const auto w = json_numbers(s, "steady_window", sf);
  if (w.size() == 2) r.steady_from = w[0], r.steady_to = w[1];
  read_scene_keys(r, dir, s, sf);
}

// The ensemble's series, then each seed's transverse displacement at the ensemble's times: the
// ensemble keeps the rows every seed has; a seed file must have them, at the same times.
void read_series(RunData& r, const std::string& dir) {
  {
    auto c = csv_columns(fs::path(dir) / "ensemble.csv", {"t", "V_mean", "V_se", "d_rms", "d_rms_se"});
    r.t = std::move(c[0]), r.V = std::move(c[1]), r.V_se = std::move(c[2]), r.d = std::move(c[3]);
    r.d_se = std::move(c[4]);
  }
  for (const auto& sf : seed_series(dir)) {
    const auto c = csv_columns(sf, {"t", "dy", "dz"});
    if (c[0].size() < r.t.size())
      throw InputError(sf + ": " + std::to_string(c[0].size()) + " rows, ensemble.csv has " +
                       std::to_string(r.t.size()));
    std::vector<double> r2(r.t.size());
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      if (std::fabs(c[0][i] - r.t[i]) > 1e-6 * std::max(1.0, std::fabs(r.t[i])))
        throw InputError(sf + ": row " + std::to_string(i + 1) + " has t = " + std::to_string(c[0][i]) +
                         ", ensemble.csv has t = " + std::to_string(r.t[i]));
      r2[i] = c[1][i] * c[1][i] + c[2][i] * c[2][i];
    }
    r.seed_r2.push_back(std::move(r2));
    r.seed_dy.emplace_back(c[1].begin(), c[1].begin() + static_cast<std::ptrdiff_t>(r.t.size()));
    r.seed_dz.emplace_back(c[2].begin(), c[2].begin() + static_cast<std::ptrdiff_t>(r.t.size()));
  }
}

}  // namespace

RunData read_run(const std::string& dir) {
  RunData r;
  r.dir = dir;
  check_complete(dir);
  read_summary(r, dir);
  read_series(r, dir);
  const fs::path seeds_csv = fs::path(dir) / "seeds.csv";
  if (fs::exists(seeds_csv)) {
    const auto c = csv_columns(seeds_csv, {"seed", "V_s"});
    for (double id : c[0]) r.seed_ids.push_back(static_cast<std::uint64_t>(id));
    r.seed_V = c[1];
  }
  r.final_states = seed_files(dir, "_final.xyz");
  r.fields = seed_files(dir, "_field.csv");
  if (fs::exists(fs::path(dir) / "ensemble_cloud.csv"))
    r.cloud = (fs::path(dir) / "ensemble_cloud.csv").string();
  return r;
}

bool field_in_com_frame(const std::string& field_file) {
  std::ifstream in(field_file);
  std::string first;
  if (!std::getline(in, first)) throw InputError(field_file + ": cannot read, or empty");
  return first.empty() || first[0] != '#' || first.find("centre-of-mass frame") != std::string::npos;
}

std::vector<std::string> expand_run_dirs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  // A run given twice (also as ./x, x/ or through a link, or once alone and once in its sweep)
  // is one run: counted twice it would weigh double in every fit.
  std::vector<fs::path> seen;
  auto add = [&](const std::string& dir) {
    const fs::path id = fs::weakly_canonical(fs::absolute(dir));
    if (std::find(seen.begin(), seen.end(), id) != seen.end()) return;
    seen.push_back(id);
    out.push_back(dir);
  };
  for (const auto& a : args) {
    const fs::path p(a);
    if (fs::exists(p / "summary.json")) {
      add(a);
      continue;
    }
    if (!fs::is_directory(p)) throw InputError(a + ": no such directory");
    std::vector<std::string> points;
    for (const auto& e : fs::directory_iterator(p))
      if (e.is_directory() && fs::exists(e.path() / "summary.json")) points.push_back(e.path().string());
    if (points.empty())
      throw InputError(
          a + ": neither a run directory (no summary.json) nor a sweep directory (no point with one)");
    std::sort(points.begin(), points.end());
    for (const auto& d : points) add(d);
  }
  return out;
}

}  // namespace imd::analysis
