#pragma once
// A scene: one run description, read from a TOML file. Every key has a default, a range and a
// line of documentation in one table (scene.cpp), which drives parsing, validation, `--set`
// overrides, the resolved scene written with every run, and the key table of docs/user-guide.md.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "intrudermd/base/system.hpp"

namespace imd {

struct Scene {
  std::string name = "default";
  std::string source = "(built-in)";  // file it came from, for error messages

  // [box]
  std::array<double, 3> box{70.0, 30.0, 30.0};
  // [grains]
  double phi = 0.0;        // core volume fraction, intruder included (0 = use count)
  std::int64_t count = 0;  // grain count (0 = from phi)
  double core = 1.0, shell = 1.1, v0 = 10.0, mass = 1.0;
  // [intruder]
  double k = 3.0;  // diameter in units of R1 (0 = no intruder)
  // [drive]
  double force = 10.0, mu = 0.1, xi = 1.0;
  std::int64_t n_kick = 200;
  // [integration]
  double dt = 0.0005, skin = 0.3, prune_skin = 0.025;
  std::int64_t sort_every = 1;
  std::int64_t guard = 2;         // 0 none, 1 check, 2 adaptive sub-steps (imd::Guard)
  double books_tolerance = 2e-3;  // c of books_check.hpp (0: no check)
  std::int64_t books = 1;         // 1: energy books kept (and checked); 0: not kept (StepParams::books)
  // [preparation]
  double prep_duration = 50.0, initial_speed = 1.0, placement_distance = 1.1;
  // [run]
  double duration = 200.0, steady_start = 100.0;
  // [output]
  double series_interval = 0.5, snapshot_interval = 0.0, field_radius = 7.5;
  // [seeds]
  std::int64_t seeds = 25, base_seed = 1;
  // [structure] (docs/design/structure.md; 0: off, at no cost)
  double msd_interval = 0.0;         // time between linear samples of the grain MSD, alpha2, F_s
  std::int64_t msd_per_decade = 10;  // log-spaced samples per decade below msd_interval
  double crystal_interval = 0.0;     // time between rows of the bond order (Q6, solid fraction)
  // [cloud]: the co-moving fields around the intruder (cloud_fields.hpp; interval 0: not sampled)
  double cloud_interval = 0.0, cloud_behind = 15.0, cloud_ahead = 15.0, cloud_radius = 7.5;
  double cloud_dx = 0.5, cloud_dr = 0.5, cloud_width = 0.5;

  // Derived.
  std::size_t grain_count() const;  // from count, or from phi
  double actual_phi() const;        // phi the grain count really gives
  bool phi_given() const { return phi > 0.0; }
};

// Reads a scene file; unknown keys, wrong types and out-of-range values are InputErrors naming
// the file, the key and the allowed range.
Scene load_scene(const std::string& path);
// Parses TOML text (for tests and the embedded default scene).
Scene parse_scene(const std::string& text, const std::string& source);
// The built-in default scene (the same text as data/scenes/default.toml).
Scene default_scene();
// Applies "section.key=value" overrides.
void apply_override(Scene& s, const std::string& assignment);
// Cross-key checks (box against interaction range, phi/count consistency, window in run).
void validate(const Scene& s);
// The resolved scene as TOML, every key written.
std::string to_toml(const Scene& s);
// The key table as Markdown (`intrudermd keys`, docs/user-guide.md).
std::string key_table_markdown();

// The physical system the scene describes (no particles placed yet).
System make_system(const Scene& s);

}  // namespace imd
