#pragma once
// Small builders shared by the tests.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/base/system.hpp"

namespace imd::test {

// An empty system in a periodic box with the paper's contact law; k > 0 adds an intruder.
inline System make_system(Vec3 L, double mu, double k = 0.0) {
  System s;
  s.box.L = L;
  s.grain_law = ContactLaw{1.0, 1.1, 10.0, mu};
  if (k > 0.0) {
    s.intruder = Intruder::make(k, 1.0, 0);
    s.intruder_law = s.grain_law.scaled(k);
  }
  return s;
}

// A grain (id 0) at speed u along +x towards a resting partner: a grain (k = 0) or an intruder of
// size k. The pair starts just outside the shell, shifted by `phase` (in [0, 1)) of one step's
// flight at dt, so that the impact meets the step grid at every entry phase.
inline System head_on_pair(double k, double mu, double u, double phase, double dt) {
  System s = make_system({40.0, 20.0, 20.0}, mu, k);
  const double contact = k > 0.0 ? s.intruder_law.shell : s.grain_law.shell;
  const double x0 = 10.0, gap = 0.05 + phase * u * dt;
  if (k > 0.0) {
    s.grains.resize(1);
    s.intruder.x = {x0 + contact + gap, 10.0, 10.0};
  } else {
    s.grains.resize(2);
    s.grains.x[1] = x0 + contact + gap, s.grains.y[1] = 10.0, s.grains.z[1] = 10.0;
  }
  s.grains.x[0] = x0, s.grains.y[0] = 10.0, s.grains.z[0] = 10.0;
  s.grains.vx[0] = u;
  return s;
}

// Steps for a head-on impact at speed u to cross the shell twice at the slowest outgoing speed.
inline std::int64_t head_on_steps(double u, double dt) {
  return static_cast<std::int64_t>(std::ceil(1.0 / (u * dt))) + 40;
}

// Grain count for a core volume fraction phi (intruder included) in box L.
inline std::size_t grains_for(double phi, const Vec3& L, double k = 0.0) {
  const double v = L[0] * L[1] * L[2];
  const double vi = k > 0.0 ? std::numbers::pi / 6.0 * k * k * k : 0.0;
  return static_cast<std::size_t>(std::lround((phi * v - vi) / (std::numbers::pi / 6.0)));
}

// A random, overlap-free fluid at phi with equal speeds (and optional intruder of size k).
inline System random_fluid(double phi, Vec3 L, double mu, std::uint32_t seed, double k = 0.0,
                           double speed = 1.0) {
  System s = make_system(L, mu, k);
  place_random(s, grains_for(phi, L, k), seed);
  assign_equal_speeds(s, speed, seed);
  return s;
}

// A dense elastic fluid with an intruder of size k: random placement with no pair inside the
// shell (min distance 1.1, so the start holds no potential energy), equal speeds 1, then t = 1 of
// elastic evolution at dt = 0.0005 on one thread, so the start is a fluid, not the placement's.
inline System elastic_fluid(double phi, Vec3 L, double k, std::uint32_t seed) {
  System sys = make_system(L, 0.0, k);
  place_random(sys, grains_for(phi, L, k), seed, 1.1);
  assign_equal_speeds(sys, 1.0, seed);
  StepParams p;
  p.dt = 0.0005;
  p.xi = 0.0;
  p.threads = 1;
  p.seed = 31;
  Simulation sim(std::move(sys), p);
  sim.advance(2000);
  return sim.system();
}

// A random permutation of 0..n-1 from a fixed state (splitmix64 + Fisher-Yates), for shuffling
// storage order.
inline std::vector<std::uint32_t> random_permutation(std::size_t n, std::uint64_t state) {
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  auto next = [&]() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  for (std::size_t i = n - 1; i > 0; --i) std::swap(order[i], order[next() % (i + 1)]);
  return order;
}

// A scratch directory for this test process (under the system's temporary directory).
inline std::filesystem::path scratch_dir(const std::string& tag) {
  const auto d = std::filesystem::temp_directory_path() / ("imd_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// The tiny scene the sweep, task and figure tests run: seconds per sweep, several series rows.
// `extra` is appended as more TOML (e.g. a [drive] table).
inline std::string tiny_scene_toml(double run_duration, double steady_start, const std::string& extra = "") {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4);  // TOML floats need their decimal point
  o << "[box]\nlengths = [12.0, 8.0, 8.0]\n[grains]\nphi = 0.2\n[intruder]\nk = 3.0\n"
    << "[preparation]\nduration = 0.3\n[run]\nduration = " << run_duration
    << "\nsteady_start = " << steady_start << "\n[output]\nseries_interval = 0.05\n[seeds]\ncount = 2\n"
    << extra;
  return o.str();
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One seed's outputs in `dir` on one thread, resuming what a checkpoint there holds: how the
// resume tests run a seed by itself.
inline SeedOutput resumable_seed_output(const std::filesystem::path& dir) {
  SeedOutput o;
  o.dir = dir.string();
  o.threads = 1;
  o.resume = true;
  return o;
}

}  // namespace imd::test
