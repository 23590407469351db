#pragma once
// Sweeps: one scene, some keys varied over lists of values (their Cartesian product), every point
// run as an ensemble into its own directory. Points already complete are skipped, so a stopped
// sweep resumes where it was; the prepared t = 0 states are shared through the cache, so every
// force of a (phi, k, seed) reuses one preparation.
#include <string>
#include <utility>
#include <vector>

#include "intrudermd/ensemble.hpp"
#include "intrudermd/scene.hpp"

namespace imd {

struct SweepPoint {
  std::vector<std::pair<std::string, std::string>> sets;  // key, value (TOML text)
  std::string label;                                      // directory name, e.g. drive.force=10
};

struct Sweep {
  std::string name;
  std::string source;      // sweep file
  std::string scene_file;  // resolved path of the scene
  std::vector<std::pair<std::string, std::string>> fixed;  // [set] overrides for every point
  std::vector<SweepPoint> points;
};

// Reads a sweep file:
//   name = "fig3"            (optional; default: the file's stem)
//   scene = "paper_phi030_k3.toml"   (relative to the sweep file, or to data/scenes/)
//   [set]   "run.duration" = 200.0   (overrides for every point)
//   [vary]  "drive.force" = [1.0, 10.0, 100.0]   (one or more keys; Cartesian product)
// Every key is checked against the scene's key table now, so a typo fails before any run.
Sweep load_sweep(const std::string& path);

// The scene of one point (scene file, then [set], then the point's values).
Scene point_scene(const Sweep& sw, const SweepPoint& p);

struct SweepOptions {
  std::string out;   // sweep directory (default runs/<name>)
  EnsembleOptions ensemble;  // per point (out is set per point)
};

// Runs every incomplete point; returns the number of points run now.
int run_sweep(const Sweep& sw, const SweepOptions& opt, const std::string& command_line);

}  // namespace imd
