// Neighbour lists: imd::NeighbourList::build (binning, optional re-sort of the grain storage,
// grain-grain half list, intruder list, displacement bookkeeping) on a fixed configuration, with
// sort_every = 1 (re-sort at every build, the default) and 0 (never), and the per-step
// displacement check imd::NeighbourList::needs_rebuild. "neighbour_build_unsorted" builds on
// storage in id order (spatially random), the state a run with sort_every = 0 stays in.
#include "fixtures.hpp"

namespace imd::bench {

namespace {

void build_case(benchmark::State& state, std::size_t n, int threads, int sort_every, bool sorted) {
  System sys = sorted ? full_model_system(n) : unsorted(full_model_system(n));
  NeighbourList nl;
  nl.skin = 0.3;
  nl.sort_every = sort_every;
  nl.build(sys, threads);  // first build: grid and stencil set up, not timed
  const LoopClock clock;
  for (auto _ : state) {
    nl.build(sys, threads);
    benchmark::DoNotOptimize(nl.list.data());
    benchmark::ClobberMemory();
  }
  clock.report(state, "particle", static_cast<double>(n), threads);
  state.counters["ns_per_pair"] = clock.ns_per(state, static_cast<double>(nl.pair_count()));
  state.counters["pairs_per_particle"] = static_cast<double>(nl.pair_count()) / n;
  state.counters["cells"] = static_cast<double>(nl.cells.count());
  state.counters["grains_per_cell"] = static_cast<double>(n) / nl.cells.count();
}

void needs_rebuild_case(benchmark::State& state, std::size_t n, int threads) {
  System sys = full_model_system(n);
  NeighbourList nl;
  nl.build(sys, threads);
  bool rebuild = false;
  const LoopClock clock;
  for (auto _ : state) {
    rebuild = nl.needs_rebuild(sys, threads);
    benchmark::DoNotOptimize(rebuild);
  }
  clock.report(state, "particle", static_cast<double>(n), threads);
}

}  // namespace

void register_neighbour_benchmarks() {
  for (const std::size_t n : kGrainCounts)
    for (const int t : kThreadCounts)
      for (const int s : {1, 0})
        benchmark::RegisterBenchmark(
            case_name("neighbour_build/sort_every:" + std::to_string(s), n, t).c_str(), build_case, n, t, s,
            true)
            ->MeasureProcessCPUTime()
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.3);
  for (const int t : kThreadCounts)
    benchmark::RegisterBenchmark(
        case_name("neighbour_build_unsorted/sort_every:0", kGrainCounts[1], t).c_str(), build_case,
        kGrainCounts[1], t, 0, false)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.3);
  for (const std::size_t n : kGrainCounts)
    for (const int t : kThreadCounts)
      benchmark::RegisterBenchmark(case_name("needs_rebuild", n, t).c_str(), needs_rebuild_case, n, t)
          ->MeasureProcessCPUTime()
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond)
          ->MinTime(0.2);
}

}  // namespace imd::bench
