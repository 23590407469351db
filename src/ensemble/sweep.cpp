#include "intrudermd/sweep.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "intrudermd/errors.hpp"

namespace fs = std::filesystem;

namespace imd {

namespace {

// A TOML value as the text `--set` accepts.
std::string value_text(const toml::node& n, const std::string& where) {
  if (auto v = n.value_exact<double>()) {
    std::ostringstream o;
    o.precision(17);
    o << *v;
    std::string t = o.str();
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  }
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  if (const toml::array* a = n.as_array()) {
    std::string t = "[";
    for (std::size_t i = 0; i < a->size(); ++i) t += (i ? ", " : "") + value_text(*a->get(i), where);
    return t + "]";
  }
  throw InputError(where + ": values must be numbers or arrays of numbers");
}

std::string short_value(const std::string& v) {
  std::string s;
  for (char c : v)
    if (c != ' ' && c != '[' && c != ']') s += c == ',' ? 'x' : c;
  return s;
}

}  // namespace

Sweep load_sweep(const std::string& path) {
  Sweep sw;
  sw.source = path;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << path << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": malformed TOML: " << e.description();
    throw InputError(o.str());
  }
  const fs::path dir = fs::path(path).parent_path();
  sw.name = fs::path(path).stem().string();
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key == "name") {
      auto v = node.value_exact<std::string>();
      if (!v) throw InputError(path + ": name must be a string");
      sw.name = *v;
    } else if (key == "scene") {
      auto v = node.value_exact<std::string>();
      if (!v) throw InputError(path + ": scene must be a path string");
      fs::path p = dir / *v;
      if (!fs::exists(p)) p = fs::path("data/scenes") / *v;
      if (!fs::exists(p)) throw InputError(path + ": scene file " + *v + " not found (next to the sweep file or in data/scenes/)");
      sw.scene_file = p.string();
    } else if (key == "set" || key == "vary") {
      const toml::table* t = node.as_table();
      if (!t) throw InputError(path + ": [" + key + "] must be a table of \"section.key\" = value");
      for (const auto& [name, value] : *t) {
        const std::string where = path + ": " + key + "." + std::string(name.str());
        if (key == "set") {
          sw.fixed.emplace_back(std::string(name.str()), value_text(value, where));
        } else {
          const toml::array* a = value.as_array();
          if (!a || a->empty()) throw InputError(where + " must be a non-empty array of values");
          std::vector<std::string> values;
          for (std::size_t i = 0; i < a->size(); ++i) values.push_back(value_text(*a->get(i), where));
          axes.emplace_back(std::string(name.str()), values);
        }
      }
    } else {
      throw InputError(path + ": unknown key '" + key + "'; a sweep has name, scene, [set] and [vary]");
    }
  }
  if (sw.scene_file.empty()) throw InputError(path + ": scene is missing");
  if (axes.empty()) throw InputError(path + ": [vary] is missing or empty");
  // Cartesian product, first axis slowest.
  std::vector<SweepPoint> points(1);
  for (const auto& [key, values] : axes) {
    std::vector<SweepPoint> next;
    for (const SweepPoint& p : points)
      for (const auto& v : values) {
        SweepPoint q = p;
        q.sets.emplace_back(key, v);
        q.label += (q.label.empty() ? "" : "_") + key + "=" + short_value(v);
        next.push_back(q);
      }
    points.swap(next);
  }
  sw.points = points;
  // Check every key and value now: a typo must not surface hours into a sweep.
  for (const SweepPoint& p : sw.points) {
    try {
      point_scene(sw, p);
    } catch (const InputError& e) {
      throw InputError(path + ": point " + p.label + ": " + e.what());
    }
  }
  return sw;
}

Scene point_scene(const Sweep& sw, const SweepPoint& p) {
  Scene s = load_scene(sw.scene_file);
  for (const auto& [k, v] : sw.fixed) apply_override(s, k + "=" + v);
  for (const auto& [k, v] : p.sets) apply_override(s, k + "=" + v);
  s.name = sw.name + "/" + p.label;
  validate(s);
  return s;
}

int run_sweep(const Sweep& sw, const SweepOptions& opt, const std::string& command_line) {
  const fs::path root = opt.out.empty() ? fs::path("runs") / sw.name : fs::path(opt.out);
  fs::create_directories(root);
  int ran = 0;
  std::size_t index = 0;
  for (const SweepPoint& p : sw.points) {
    ++index;
    const fs::path dir = root / p.label;
    if (fs::exists(dir / "summary.json")) {
      std::fprintf(stderr, "[intrudermd] sweep %s: point %zu/%zu %s complete, skipped\n", sw.name.c_str(),
                   index, sw.points.size(), p.label.c_str());
      continue;
    }
    // An interrupted point (no summary): its partial outputs are discarded and it reruns whole;
    // the preparation cache keeps its t = 0 states.
    if (fs::exists(dir)) fs::remove_all(dir);
    std::fprintf(stderr, "[intrudermd] sweep %s: point %zu/%zu %s\n", sw.name.c_str(), index,
                 sw.points.size(), p.label.c_str());
    EnsembleOptions e = opt.ensemble;
    e.out = dir.string();
    e.force = false;
    run_ensemble(point_scene(sw, p), e, command_line);
    ++ran;
  }
  // The index of points, for the analysis.
  std::ofstream idx(root / "sweep.csv");
  idx << "# sweep " << sw.name << " of " << sw.scene_file << "\npoint";
  for (const auto& kv : sw.points.front().sets) idx << "," << kv.first;
  idx << ",complete\n";
  for (const SweepPoint& p : sw.points) {
    idx << p.label;
    for (const auto& kv : p.sets) idx << "," << kv.second;
    idx << "," << (fs::exists(root / p.label / "summary.json") ? 1 : 0) << "\n";
  }
  return ran;
}

}  // namespace imd
