// Counts the OpenMP synchronisation of the time step (issue 21): the parallel regions opened and
// the explicit barriers and `single` constructs met per step of Simulation::advance, for the
// benchmarks' systems (bench/fixtures.hpp: the paper's box, k = 3; the full model and the
// elastic step) on 1 and 2 threads. It counts calls, it times nothing, so it runs on a loaded
// machine too.
//
// How: this program defines libgomp's entry points GOMP_parallel, GOMP_barrier and
// GOMP_single_start itself; the engine's libraries are linked into it statically, so their calls
// land here, are counted, and go on to libgomp's own (dlsym RTLD_NEXT). Every region also ends
// in a barrier of its own (the join), which no call marks: a region is a fork and a join. A
// barrier or `single` met outside a team of two or more threads waits for nobody (libgomp
// returns at once) and is not counted.
// Output: one tidy table, `model n threads steps regions_per_step barriers_per_step
// singles_per_step builds prunes` (builds and prunes: the list builds and prunings in those
// steps, each of which opens regions of its own).
//
// Built with the benchmarks (build/bench/probe_omp_sync_count); run by `make probe-layouts`.
// Alone: probe_omp_sync_count [--n N] [--steps S].
#include <dlfcn.h>
#include <omp.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "probe_options.hpp"
#include "step_probe.hpp"

namespace {

std::atomic<long> regions{0}, barriers{0}, singles{0};

}  // namespace

extern "C" {

void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  using Real = void (*)(void (*)(void*), void*, unsigned, unsigned);
  static const Real real = imd::probe::libgomp_next<Real>("GOMP_parallel");
  regions.fetch_add(1, std::memory_order_relaxed);
  real(fn, data, num_threads, flags);
}

void GOMP_barrier() {
  using Real = void (*)();
  static const Real real = imd::probe::libgomp_next<Real>("GOMP_barrier");
  if (omp_get_num_threads() > 1) barriers.fetch_add(1, std::memory_order_relaxed);  // per thread
  real();
}

bool GOMP_single_start() {
  using Real = bool (*)();
  static const Real real = imd::probe::libgomp_next<Real>("GOMP_single_start");
  if (omp_get_num_threads() > 1) singles.fetch_add(1, std::memory_order_relaxed);  // per thread
  return real();
}
}

namespace {

void count(const char* model, std::size_t n, int threads, long steps) {
  const std::unique_ptr<imd::Simulation> owned = imd::probe::step_simulation(model, n, threads);
  imd::Simulation& sim = *owned;
  const std::int64_t builds0 = sim.neighbours().builds, prunes0 = sim.pruned().prunes;
  regions = 0, barriers = 0, singles = 0;
  sim.advance(steps);
  const double s = static_cast<double>(steps);
  // A barrier or single is met by every thread of the team: counted once per team here.
  std::printf("%s\t%zu\t%d\t%ld\t%.3f\t%.3f\t%.3f\t%lld\t%lld\n", model, n, threads, steps,
              static_cast<double>(regions.load()) / s, static_cast<double>(barriers.load()) / threads / s,
              static_cast<double>(singles.load()) / threads / s,
              static_cast<long long>(sim.neighbours().builds - builds0),
              static_cast<long long>(sim.pruned().prunes - prunes0));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const imd::probe::Options opt = imd::probe::parse_options(
      argc, argv, "probe_omp_sync_count: OpenMP regions, barriers and singles a step, counted", "steps",
      1000);
  const std::size_t n = opt.n;
  const long steps = opt.repeats;
  std::printf(
      "model\tn\tthreads\tsteps\tregions_per_step\tbarriers_per_step\tsingles_per_step\tbuilds\tprunes\n");
  for (const char* model : {"full", "elastic"})
    for (const int threads : {1, 2}) count(model, n, threads, steps);
}
