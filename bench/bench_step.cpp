// The whole time step: imd::Simulation::advance for
//   full:    mu = 0.1, xi = 1, n_kick = 200, F = 100 on the intruder (Maxwellian spins drawn at
//            the fluid's temperature, as at t = 0 of the protocol);
//   elastic: mu = 0, xi = 0, F = 0 (the preparation stage).
// One iteration is one kick period (200 steps), and each case runs a fixed number of them
// (step_iterations: about a second at one thread), from the same prepared t = 0 state every
// call, so that two builds, repetitions and thread counts time the same trajectory: the first
// t_run time units after t = 0 (friction just switched on, the intruder accelerating), not the
// heated steady state. (A count set by a minimum time would let a faster build run further into
// the start, whose cost changes with time, and bias A/B ratios: at N 55960 a later state has
// half the guard's sub-steps.) Counters:
//   ns_per_particle_step (N = grains), builds_per_1000_steps, dangerous_builds,
//   frac_force / frac_neighbour / frac_integrate / frac_noise (the engine's phase timers, as a
//   fraction of the loop's wall time; the neighbour phase is needs_rebuild + build),
//   extra_substeps_per_1000_steps (the step guard's sub-steps beyond one per base step),
//   t_run (time since t = 0 at the end of the call), bytes_per_particle (Simulation::heap_bytes / N:
//   particle arrays, neighbour list and cells, force buffers).
// "step/..." use the engine's default guard (Guard::Adapt), on 1, 2, 4, ... threads up to the
// machine's cores (step_thread_counts): tools/thread_scaling.py turns them into the thread-scaling
// table (ns per particle-step and the speed-up over one thread) that `make bench` writes.
// "step_unguarded" is Guard::None.
// "step_skin" repeats the full model at one thread for other neighbour skins (default 0.3).
// "step_unbooked/full" is the full model without the energy books (integration.books = 0).
// "step_prune" repeats the full model at one thread for other inner skins of the pruned list
// (PrunedList; default 0.025, 0 = none): prunes_per_1000_steps, pruned_pairs_per_particle.
#include <omp.h>

#include <algorithm>
#include <vector>

#include "fixtures.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/engine/memory.hpp"
#include "intrudermd/base/timers.hpp"

namespace imd::bench {

namespace {

inline constexpr std::int64_t kStepsPerIteration = 200;
inline constexpr double kPrune = StepParams{}.prune_skin;  // the engine's default inner skin

// Kick periods per case: about 4e7 particle-steps (12007: 17, 36070: 6, 55960: 4).
benchmark::IterationCount step_iterations(std::size_t n) {
  return static_cast<benchmark::IterationCount>(200000 / n + 1);
}

void step_case(benchmark::State& state, std::size_t n, int threads, bool full, double skin, Guard guard,
               bool books, double prune_skin) {
  StepParams p;
  p.prune_skin = prune_skin;
  p.guard = guard;
  p.books = books;
  p.skin = skin;
  p.threads = threads;
  p.seed = kSeed;
  p.xi = full ? kXi : 0.0;
  p.n_kick = kNKick;
  Simulation sim(full ? full_model_system(n) : prepared(n).fluid, p);
  const std::int64_t builds0 = sim.neighbours().builds;
  const std::int64_t dangerous0 = sim.neighbours().dangerous;
  const std::int64_t prunes0 = sim.pruned().prunes;
  const PhaseTimers timers0 = sim.timers();
  const GuardStats guard0 = sim.guard_stats();
  const LoopClock clock;
  try {
    for (auto _ : state) sim.advance(kStepsPerIteration);
  } catch (const SimulationError& e) {
    state.SkipWithError(e.what());
    return;
  }
  const double wall = clock.wall_seconds();
  const double steps = static_cast<double>(state.iterations() * kStepsPerIteration);
  clock.report(state, "particle_step", kStepsPerIteration * static_cast<double>(n), threads);
  state.counters["builds_per_1000_steps"] =
      1000.0 * static_cast<double>(sim.neighbours().builds - builds0) / steps;
  state.counters["prunes_per_1000_steps"] =
      1000.0 * static_cast<double>(sim.pruned().prunes - prunes0) / steps;
  state.counters["pruned_pairs_per_particle"] =
      static_cast<double>(sim.pruned().pair_count()) / static_cast<double>(n);
  state.counters["dangerous_builds"] = static_cast<double>(sim.neighbours().dangerous - dangerous0);
  const char* names[] = {"frac_force", "frac_neighbour", "frac_integrate", "frac_noise"};
  for (int ph = 0; ph < 4; ++ph)
    state.counters[names[ph]] = (sim.timers().seconds[ph] - timers0.seconds[ph]) / wall;
  state.counters["extra_substeps_per_1000_steps"] =
      1000.0 * static_cast<double>(sim.guard_stats().substeps - guard0.substeps) / steps;
  state.counters["t_run"] = sim.time();
  state.counters["T_grains"] = grain_temperature(sim.system()).translational;
  state.counters["V_intruder"] = intruder_relative_velocity(sim.system())[0];
  state.counters["pairs_per_particle"] =
      static_cast<double>(sim.neighbours().pair_count()) / static_cast<double>(n);
  state.counters["contacts_per_particle"] =
      static_cast<double>(sim.last_tally().contacts) / static_cast<double>(n);
  state.counters["bytes_per_particle"] = static_cast<double>(sim.heap_bytes()) / static_cast<double>(n);
}

// 1 and 2 threads, then doublings up to the machine's cores, and the cores themselves.
std::vector<int> step_thread_counts() {
  const int cores = std::max(2, omp_get_num_procs());
  std::vector<int> counts{1, 2};
  for (int t = 4; t < cores; t *= 2) counts.push_back(t);
  if (counts.back() != cores) counts.push_back(cores);
  return counts;
}

}  // namespace

void register_step_benchmarks() {
  for (const bool full : {true, false})
    for (const std::size_t n : kGrainCounts)
      for (const int t : step_thread_counts())
        benchmark::RegisterBenchmark(case_name(full ? "step/full" : "step/elastic", n, t).c_str(), step_case,
                                     n, t, full, 0.3, Guard::Adapt, true, kPrune)
            ->MeasureProcessCPUTime()
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond)
            ->Iterations(step_iterations(n));
  // What the energy books cost: the full model without them (the same trajectory).
  for (const std::size_t n : kGrainCounts)
    for (const int t : kThreadCounts)
      benchmark::RegisterBenchmark(case_name("step_unbooked/full", n, t).c_str(), step_case, n, t, true, 0.3,
                                   Guard::Adapt, false, kPrune)
          ->MeasureProcessCPUTime()
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(step_iterations(n));
  // What the step guard costs: the full model at one thread with Guard::None.
  for (const std::size_t n : kGrainCounts)
    benchmark::RegisterBenchmark(case_name("step_unguarded/full", n, 1).c_str(), step_case, n, 1, true, 0.3,
                                 Guard::None, true, kPrune)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(step_iterations(n));
  // The skin trades list length (force cost) against build frequency: the full model, one thread.
  for (const std::size_t n : kGrainCounts)
    for (const double skin : {0.15, 0.2, 0.4, 0.5}) {
      char tag[32];
      std::snprintf(tag, sizeof tag, "step_skin/full/skin:%.2f", skin);
      benchmark::RegisterBenchmark(case_name(tag, n, 1).c_str(), step_case, n, 1, true, skin, Guard::Adapt,
                                   true, kPrune)
          ->MeasureProcessCPUTime()
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(step_iterations(n))
          ->Repetitions(3);
    }
  // The pruned list's inner skin trades its length against how often it is re-picked.
  for (const std::size_t n : kGrainCounts)
    for (const double prune : {0.0, 0.01, 0.015, 0.025, 0.05, 0.1}) {
      char tag[40];
      std::snprintf(tag, sizeof tag, "step_prune/full/prune:%.3f", prune);
      benchmark::RegisterBenchmark(case_name(tag, n, 1).c_str(), step_case, n, 1, true, 0.3, Guard::Adapt,
                                   true, prune)
          ->MeasureProcessCPUTime()
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond)
          ->Iterations(step_iterations(n));
    }
}

}  // namespace imd::bench
