// Benchmark driver: registers the cases in a fixed order (preparation first, so its timing is
// of a cold start and it fills the cache), records the build in the JSON context, and runs.
//
//   make bench                                   # all cases, 5 repetitions, JSON in build/
//   build/bench/intrudermd_bench --benchmark_filter='^step/' --benchmark_repetitions=3
//   INTRUDERMD_BENCH_CACHE=/tmp/imd ...          # reuse prepared fluids across runs
//
// Every case reports ns_per_<unit> (wall), cpu_ns_per_<unit> (process CPU, all threads) and
// cpu_util = CPU / (wall x threads). On a shared machine an omp:2 case whose cpu_util is far below
// 1 did not get two cores: its wall time measures the scheduler, not the code (libgomp's active
// barrier waits make this dramatic; OMP_WAIT_POLICY=passive caps the damage).
#include <omp.h>

#include <cstdlib>

#include "fixtures.hpp"
#include "intrudermd/base/version.hpp"

int main(int argc, char** argv) {
  imd::bench::register_prepare_benchmarks();
  imd::bench::register_pair_benchmarks();
  imd::bench::register_neighbour_benchmarks();
  imd::bench::register_integrate_benchmarks();
  imd::bench::register_step_benchmarks();
  imd::bench::register_machine_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("intrudermd_git", imd::git_version());
  benchmark::AddCustomContext("intrudermd_cxx_flags", INTRUDERMD_CXX_FLAGS);
  benchmark::AddCustomContext("omp_max_threads", std::to_string(omp_get_max_threads()));
  // How the threads wait at barriers decides the omp:2 cases (bench/RESULTS.md, "Waiting at
  // barriers"): the table says which it was.
  for (const char* v : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"}) {
    const char* value = std::getenv(v);
    benchmark::AddCustomContext(v, value ? value : "unset");
  }
#ifdef INTRUDERMD_TIMERS
  benchmark::AddCustomContext("phase_timers", "on");
#else
  benchmark::AddCustomContext("phase_timers", "off");
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
