#pragma once
// Systems shared by the benchmarks, each prepared once per process and cached in static storage:
// the paper's box 70 x 30 x 30 with its grain counts for k = 3 (docs/model.md), random placement,
// equal speeds, then a short elastic run (mu = 0, xi = 0, F = 0) so the configuration is a fluid
// rather than the placement's artefact (close pairs parked at the placement distance).
// The full-model fixtures then switch on friction, noise and F as at t = 0 of the protocol, so
// the benchmarks time the first few thousand steps after t = 0, not the heated steady state.
//
// The benchmarks never use Google Benchmark's own ->Threads(): one benchmark thread drives the
// engine, and the engine's OpenMP thread count is an argument of each case ("omp:T").
#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/base/system.hpp"

namespace imd::bench {

// The paper's grain counts for k = 3: phi = 0.100, 0.300 and 0.465 (its "0.45").
inline constexpr std::array<std::size_t, 3> kGrainCounts{12007, 36070, 55960};
inline constexpr std::array<int, 2> kThreadCounts{1, 2};
inline constexpr double kIntruderSize = 3.0;
inline constexpr std::uint32_t kSeed = 20240;
inline constexpr double kStartSpeed = 1.0;           // equal-speed start, as src/app/app.cpp
inline constexpr std::int64_t kElasticSteps = 1000;  // t = 0.5 of elastic relaxation

// The full model's switches (docs/model.md): mu = 0.1, xi = 1, n_kick = 200, F = 100.
inline constexpr double kMu = 0.1;
inline constexpr double kXi = 1.0;
inline constexpr int kNKick = 200;
inline constexpr double kForce = 100.0;

struct Prepared {
  System fluid;                 // elastic fluid after kElasticSteps (mu = 0), storage sorted by cell
  double phi = 0.0;             // core volume fraction, intruder included
  double place_distance = 0.0;  // distance factor place_random reached (asked: the scenes' 1.1)
  double place_seconds = 0.0;
  double equilibrate_seconds = 0.0;
  double temperature = 0.0;  // translational grain temperature after the elastic run
  std::int64_t builds = 0;   // neighbour builds during the elastic run
};

inline System empty_box(double mu) {
  System s;
  s.box.L = {70.0, 30.0, 30.0};
  s.grain_law = ContactLaw{1.0, 1.1, 10.0, mu};
  s.intruder = Intruder::make(kIntruderSize, 1.0, 0);
  s.intruder_law = s.grain_law.scaled(kIntruderSize);
  return s;
}

// Places n grains, gives them equal speeds and relaxes them elastically; times both stages.
inline std::unique_ptr<Prepared> prepare_fresh(std::size_t n) {
  using clock = std::chrono::steady_clock;
  auto p = std::make_unique<Prepared>();
  System sys = empty_box(0.0);
  const auto t0 = clock::now();
  // As the scenes place (preparation.placement_distance = 1.1): a closer start leaves pairs deep
  // in the shell whose energy heats the fluid to T ~ 6 at phi = 0.465, and the step guard then
  // sub-steps most steps: a benchmark of the start, not of a run.
  p->place_distance = place_random(sys, n, kSeed, 1.1);
  const auto t1 = clock::now();
  assign_equal_speeds(sys, kStartSpeed, kSeed);
  StepParams sp;
  sp.xi = 0.0;
  sp.seed = kSeed;
  sp.threads = 1;  // the prepared state must not depend on the machine's thread count
  Simulation sim(std::move(sys), sp);
  sim.advance(kElasticSteps);
  const auto t2 = clock::now();
  p->fluid = sim.system();
  p->phi = p->fluid.core_volume_fraction();
  p->place_seconds = std::chrono::duration<double>(t1 - t0).count();
  p->equilibrate_seconds = std::chrono::duration<double>(t2 - t1).count();
  p->temperature = grain_temperature(p->fluid).translational;
  p->builds = sim.neighbours().builds;
  std::fprintf(stderr,
               "# prepared N = %zu (phi = %.4f): placement %.2f s (distance %.4f), elastic %lld "
               "steps %.2f s, T = %.3f, %lld builds\n",
               n, p->phi, p->place_seconds, p->place_distance, static_cast<long long>(kElasticSteps),
               p->equilibrate_seconds, p->temperature, static_cast<long long>(p->builds));
  return p;
}

inline std::map<std::size_t, std::unique_ptr<Prepared>>& prepared_cache() {
  static std::map<std::size_t, std::unique_ptr<Prepared>> cache;
  return cache;
}

// Optional disk cache for development (placement plus relaxation at N = 55960 takes ~10 s, far
// more on a loaded machine): with INTRUDERMD_BENCH_CACHE=<dir> the prepared fluids are read from
// and written to <dir>. Raw native-endian dump keyed by N, seed, elastic steps and a format tag;
// not portable, and stale if the engine's preparation changes (delete the files then).
namespace disk {

inline std::string path(std::size_t n) {
  const char* dir = std::getenv("INTRUDERMD_BENCH_CACHE");
  if (!dir || !*dir) return {};
  return std::string(dir) + "/fluid_N" + std::to_string(n) + "_seed" + std::to_string(kSeed) + "_steps" +
         std::to_string(kElasticSteps) + "_v3.bin";
}

template <class T>
void io(std::fstream& f, T& v, bool write) {
  if (write)
    f.write(reinterpret_cast<const char*>(&v), sizeof(T));
  else
    f.read(reinterpret_cast<char*>(&v), sizeof(T));
}

template <class V>
void io_vector(std::fstream& f, V& v, std::size_t n, bool write) {
  if (!write) v.resize(n);
  if (write)
    f.write(reinterpret_cast<const char*>(v.data()), n * sizeof(v[0]));
  else
    f.read(reinterpret_cast<char*>(v.data()), n * sizeof(v[0]));
}

inline bool transfer(Prepared& p, std::fstream& f, bool write) {
  System& s = p.fluid;
  Grains& g = s.grains;
  std::size_t n = g.size();
  io(f, n, write);
  for (Array* a :
       {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx, &g.fy, &g.fz, &g.tx, &g.ty, &g.tz})
    io_vector(f, *a, n, write);
  io_vector(f, g.ix, n, write);
  io_vector(f, g.iy, n, write);
  io_vector(f, g.iz, n, write);
  io_vector(f, g.id, n, write);
  io(f, g.mass, write);
  io(f, g.inertia, write);
  io(f, s.box, write);
  io(f, s.intruder, write);
  io(f, s.grain_law, write);
  io(f, s.intruder_law, write);
  io(f, s.external_force, write);
  io(f, p.phi, write);
  io(f, p.place_distance, write);
  io(f, p.place_seconds, write);
  io(f, p.equilibrate_seconds, write);
  io(f, p.temperature, write);
  io(f, p.builds, write);
  return static_cast<bool>(f);
}

inline std::unique_ptr<Prepared> load(std::size_t n) {
  const std::string file = path(n);
  if (file.empty()) return nullptr;
  std::fstream f(file, std::ios::in | std::ios::binary);
  if (!f) return nullptr;
  auto p = std::make_unique<Prepared>();
  if (!transfer(*p, f, false) || p->fluid.grains.size() != n) return nullptr;
  std::fprintf(stderr, "# loaded N = %zu from %s\n", n, file.c_str());
  return p;
}

inline void save(std::size_t n, Prepared& p) {
  const std::string file = path(n);
  if (file.empty()) return;
  std::fstream f(file, std::ios::out | std::ios::binary | std::ios::trunc);
  if (!f || !transfer(p, f, true)) std::fprintf(stderr, "# could not write %s\n", file.c_str());
}

}  // namespace disk

// The prepared elastic fluid of n grains (prepared on first use).
inline const Prepared& prepared(std::size_t n) {
  auto& slot = prepared_cache()[n];
  if (!slot) slot = disk::load(n);
  if (!slot) {
    slot = prepare_fresh(n);
    disk::save(n, *slot);
  }
  return *slot;
}

// The t = 0 state of the full model: Maxwellian spins at the fluid's temperature, mu on, F on.
inline System full_model_system(std::size_t n) {
  const Prepared& p = prepared(n);
  System s = p.fluid;
  assign_maxwell_spins(s, p.temperature, kSeed);
  s.grain_law.mu = s.intruder_law.mu = kMu;
  s.external_force = kForce;
  return s;
}

// The same fluid with its grain storage put back in id order. Placement draws positions by id,
// so this order is spatially random: what the kernels see if storage is never sorted.
inline System unsorted(System s) {
  std::vector<std::uint32_t> order(s.grains.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[s.grains.id[i]] = static_cast<std::uint32_t>(i);
  s.grains.permute(order);
  return s;
}

inline std::string case_name(const std::string& base, std::size_t n, int threads) {
  return base + "/N:" + std::to_string(n) + "/omp:" + std::to_string(threads);
}

inline double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall-clock nanoseconds spent inside the benchmark loop per unit of `work_per_iteration`, and
// the process CPU time (all threads, spin-waits included) over the same span. On a shared
// machine the wall figure carries the other users' load; cpu_util = CPU / (wall x threads)
// says how much of the cores the run actually had.
class LoopClock {
 public:
  LoopClock() : start_(std::chrono::steady_clock::now()), cpu_start_(process_cpu_seconds()) {}
  double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  double cpu_seconds() const { return process_cpu_seconds() - cpu_start_; }
  double ns_per(const benchmark::State& state, double work_per_iteration) const {
    return 1e9 * wall_seconds() / (static_cast<double>(state.iterations()) * work_per_iteration);
  }
  // Sets <prefix>ns_per_<unit> (wall), cpu_ns_per_<unit> (process CPU) and cpu_util.
  void report(benchmark::State& state, const std::string& unit, double work_per_iteration,
              int threads) const {
    const double wall = wall_seconds(), cpu = cpu_seconds();
    const double work = static_cast<double>(state.iterations()) * work_per_iteration;
    state.counters["ns_per_" + unit] = 1e9 * wall / work;
    state.counters["cpu_ns_per_" + unit] = 1e9 * cpu / work;
    state.counters["cpu_util"] = cpu / (wall * threads);
  }

 private:
  std::chrono::steady_clock::time_point start_;
  double cpu_start_;
};

// Registration entry points, one per file; main() calls them in a fixed order.
void register_prepare_benchmarks();
void register_pair_benchmarks();
void register_neighbour_benchmarks();
void register_integrate_benchmarks();
void register_step_benchmarks();
void register_machine_benchmarks();

}  // namespace imd::bench
