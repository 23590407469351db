// Preparation cost: random placement with overlap removal (imd::place_random) and the short
// elastic relaxation, for the paper's three grain counts. Runs once per case (placement at
// N = 55960 takes seconds); the first run also fills the cache the other benchmarks use.
#include "fixtures.hpp"

namespace imd::bench {

namespace {

void prepare_case(benchmark::State& state, std::size_t n) {
  std::unique_ptr<Prepared> p;
  for (auto _ : state) p = prepare_fresh(n);
  state.counters["phi"] = p->phi;
  state.counters["place_s"] = p->place_seconds;
  state.counters["place_distance"] = p->place_distance;
  state.counters["elastic_s"] = p->equilibrate_seconds;
  state.counters["T_after_elastic"] = p->temperature;
  state.counters["grains"] = static_cast<double>(n);
  auto& slot = prepared_cache()[n];
  if (!slot) {
    disk::save(n, *p);
    slot = std::move(p);
  }
}

}  // namespace

void register_prepare_benchmarks() {
  for (const std::size_t n : kGrainCounts)
    benchmark::RegisterBenchmark(("prepare/N:" + std::to_string(n)).c_str(), prepare_case, n)
        ->Iterations(1)
        ->Repetitions(1)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kSecond);
}

}  // namespace imd::bench
