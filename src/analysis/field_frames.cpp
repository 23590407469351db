// One field file's grain velocities in the grains' COM frame and in the lab frame (field_frames.hpp).
#include "field_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/json_file.hpp"

namespace imd::analysis::figure {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFieldHeader = "id,rx,ry,rz,vx,vy,vz,aligned";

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

// The time an earlier version's first line names ("... at t = 100.000, lab frame; ..."), NaN
// when it names none.
double first_line_time(const std::string& path) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  const std::size_t at = first.find("at t = ");
  double t = kNaN;
  if (first.rfind('#', 0) != 0 || at == std::string::npos ||
      std::sscanf(first.c_str() + at, "at t = %lf", &t) != 1)
    return kNaN;
  return t;
}

// The grains' lab COM velocity of a lab-frame file: the final state's mean velocity, else the
// drift of the total momentum; `source` none when neither is known.
std::array<double, 3> lab_com_of_lab_file(const RunData& r, const std::string& path, FrameSource& source) {
  std::array<double, 3> com{0.0, 0.0, 0.0};
  const std::string final_state =
      path.substr(0, path.size() - std::string("_field.csv").size()) + "_final.xyz";
  if (fs::exists(final_state)) {
    const Velocities v = read_grain_velocities(final_state);
    for (const auto& u : v)
      for (int a = 0; a < 3; ++a) com[a] += u[a] / static_cast<double>(v.size());
    source = FrameSource::final_state;
    return com;
  }
  const double t = first_line_time(path), m_int = r.k * r.k * r.k;
  const double v_g = (r.force * t - m_int * r.V_s) / (r.grains + m_int);
  source = std::isfinite(v_g) ? FrameSource::momentum : FrameSource::none;
  if (std::isfinite(v_g)) com[0] = v_g;
  return com;
}

std::vector<std::array<double, 5>> field_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  std::vector<std::array<double, 5>> out;  // rx, ry, vx, vy, vz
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
    out.push_back({v[1], v[2], v[4], v[5], v[6]});
  }
  return out;
}

}  // namespace

bool aligned_velocity(const std::array<double, 3>& v) {
  const double s = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return s > 0.0 && std::acos(std::clamp(v[0] / s, -1.0, 1.0)) < 0.2 * std::numbers::pi;
}

double aligned_share(const std::vector<FieldGrain>& g, bool lab) {
  if (g.empty()) return kNaN;
  std::size_t n = 0;
  for (const auto& x : g) n += aligned_velocity(lab ? x.lab : x.com);
  return static_cast<double>(n) / static_cast<double>(g.size());
}

FieldFile read_field_file(const RunData& r, const std::string& path) {
  FieldFile f;
  // lab = file + add, com = file - sub.
  std::array<double, 3> add{0.0, 0.0, 0.0}, sub{0.0, 0.0, 0.0};
  if (field_in_com_frame(path)) {
    f.com = true;
    f.lab = noted_lab_velocity(path, add);
    f.source = f.lab ? FrameSource::noted : FrameSource::none;
    f.drift = f.lab ? add[0] : kNaN;
  } else {
    f.lab = true;
    sub = lab_com_of_lab_file(r, path, f.source);
    f.com = f.source != FrameSource::none;
    f.drift = f.com ? sub[0] : kNaN;
  }
  for (const auto& row : field_rows(path)) {
    FieldGrain g{row[0], row[1], {}, {}};
    for (int a = 0; a < 3; ++a) {
      g.com[a] = row[2 + a] - sub[a];
      g.lab[a] = row[2 + a] + add[a];
    }
    f.grains.push_back(g);
  }
  return f;
}

}  // namespace imd::analysis::figure
