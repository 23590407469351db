// Times the OpenMP regions of the time step thread by thread (issue 21): for every parallel region
// Simulation::advance opens, how long each thread waits to start (the fork), works, waits at the
// barriers inside, and how long the region takes on the master from its call to its return (the
// join included); the rest of a step is serial. So the 2-thread step splits into serial time,
// work, imbalance and synchronisation, the per-phase model the thread-scaling goal asks for.
//
// How: as probe_omp_sync_count, this program defines libgomp's GOMP_parallel and GOMP_barrier;
// the engine is linked in statically, so its calls land here. GOMP_parallel runs the region's
// body through a trampoline that stamps each thread's start and end (steady_clock, about 20 ns a
// read), GOMP_barrier stamps each thread's wait. The implicit barrier at the end of a
// worksharing loop or a `single` is a GOMP_barrier call too; the join is not (it is the region's
// end). A region is named by the function that opens it (dladdr of the caller's address: the
// probe is linked with -rdynamic) and the offset of the call in it.
// One thread opens no regions (imd::on_threads runs the body directly), so its step is timed
// whole: the 2-thread work summed over both threads, against it, is the work inflation
// (bandwidth, caches, the partition's extra pairs).
//
// Output: tidy rows `model n threads steps region calls_per_step wall_us fork_us work_mean_us
// work_max_us barrier_us tail_us join_us`, us a call: `wall_us` the master's time in the call,
// `fork_us` the mean over threads of the start delay, `work_*` the time in the body outside
// barriers (mean over threads and the busiest thread's), `barrier_us` the mean wait at the
// barriers inside, `tail_us` how much later the last thread finishes than the mean one, `join_us`
// the rest, from the last thread's end to the call's return. wall = fork + work_mean + barrier +
// tail + join. Two summary rows per case: region `serial` (the step's time outside regions, us a
// step) and `step` (us a step).
//
// Built with the benchmarks (build/bench/probe_omp_region_times); run by `make probe-regions`.
// Alone: probe_omp_region_times [--n N] [--steps S].
#include <cxxabi.h>
#include <dlfcn.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "probe_options.hpp"
#include "step_probe.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double now_us() { return std::chrono::duration<double, std::micro>(Clock::now().time_since_epoch()).count(); }

constexpr int kMaxThreads = 16;
constexpr int kMaxRegions = 64;

// One thread's stamps in the current call, on a cache line of its own.
struct alignas(64) ThreadCall {
  double start = 0.0, end = 0.0, waited = 0.0;
};

struct Region {
  const void* caller = nullptr;  // return address of the GOMP_parallel call
  long calls = 0;
  double wall = 0.0, fork = 0.0, work_mean = 0.0, work_max = 0.0, barrier = 0.0, tail = 0.0, join = 0.0;
  std::array<ThreadCall, kMaxThreads> now{};
};

std::array<Region, kMaxRegions> regions;
int region_count = 0;
bool recording = false;
thread_local Region* current = nullptr;
thread_local int current_thread = 0;

struct Trampoline {
  void (*fn)(void*);
  void* data;
  Region* region;
};

void run_body(void* p) {
  const auto* tr = static_cast<const Trampoline*>(p);
  const int t = omp_get_thread_num();
  Region* saved = current;
  const int saved_t = current_thread;
  current = tr->region, current_thread = t;
  ThreadCall* c = t < kMaxThreads && tr->region ? &tr->region->now[t] : nullptr;
  if (c) c->waited = 0.0, c->start = now_us();
  tr->fn(tr->data);
  if (c) c->end = now_us();
  current = saved, current_thread = saved_t;
}

Region* region_of(const void* caller) {
  for (int i = 0; i < region_count; ++i)
    if (regions[i].caller == caller) return &regions[i];
  if (region_count == kMaxRegions) return nullptr;
  regions[region_count].caller = caller;
  return &regions[region_count++];
}

// "Simulation::close_and_open+0x1a4": the function that opens the region, without namespace and
// arguments (for imd::on_threads, the function whose lambda it runs).
std::string region_name(const void* caller) {
  Dl_info info{};
  if (dladdr(caller, &info) == 0) return "unknown";
  if (!info.dli_sname) {  // a local symbol: its offset in the file, for addr2line -f -C -e
    char off[48];
    std::snprintf(off, sizeof off, "local@0x%lx",
                  static_cast<unsigned long>(static_cast<const char*>(caller) -
                                             static_cast<const char*>(info.dli_fbase)));
    return off;
  }
  int status = 0;
  char* d = abi::__cxa_demangle(info.dli_sname, nullptr, nullptr, &status);
  std::string name = status == 0 && d ? d : info.dli_sname;
  std::free(d);
  if (const auto at = name.find("on_threads<"); at != std::string::npos) {
    name = name.substr(at + 11);
    if (const auto l = name.find("::{lambda"); l != std::string::npos) name.resize(l);
  }
  if (const auto paren = name.find('('); paren != std::string::npos) name.resize(paren);
  if (const auto space = name.rfind(' '); space != std::string::npos) name = name.substr(space + 1);
  if (name.rfind("imd::", 0) == 0) name = name.substr(5);
  char off[32];
  std::snprintf(off, sizeof off, "+0x%lx",
                static_cast<unsigned long>(static_cast<const char*>(caller) -
                                           static_cast<const char*>(info.dli_saddr)));
  return name + off;
}

}  // namespace

extern "C" {

void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  using Real = void (*)(void (*)(void*), void*, unsigned, unsigned);
  static const Real real = imd::probe::libgomp_next<Real>("GOMP_parallel");
  Region* r = recording ? region_of(__builtin_return_address(0)) : nullptr;
  Trampoline tr{fn, data, r};
  const double entry = now_us();
  real(run_body, &tr, num_threads, flags);
  const double exit = now_us();
  if (!r) return;
  const int nt = static_cast<int>(
      std::min<unsigned>(num_threads == 0 ? omp_get_max_threads() : num_threads, kMaxThreads));
  double fork = 0.0, work_sum = 0.0, work_max = 0.0, waited = 0.0, finish = 0.0, slowest = 0.0;
  for (int t = 0; t < nt; ++t) {
    const ThreadCall& c = r->now[t];
    const double work = c.end - c.start - c.waited;
    fork += c.start - entry, work_sum += work, waited += c.waited;
    work_max = std::max(work_max, work);
    finish += c.end - entry;
    slowest = std::max(slowest, c.end - entry);
  }
  ++r->calls;
  r->wall += exit - entry;
  r->fork += fork / nt;
  r->work_mean += work_sum / nt;
  r->work_max += work_max;
  r->barrier += waited / nt;
  r->tail += slowest - finish / nt;
  r->join += exit - entry - slowest;
}

void GOMP_barrier() {
  using Real = void (*)();
  static const Real real = imd::probe::libgomp_next<Real>("GOMP_barrier");
  if (!current || current_thread >= kMaxThreads) {
    real();
    return;
  }
  const double t0 = now_us();
  real();
  current->now[current_thread].waited += now_us() - t0;
}
}

namespace {

void time_case(const char* model, std::size_t n, int threads, long steps) {
  const std::unique_ptr<imd::Simulation> owned = imd::probe::step_simulation(model, n, threads);
  imd::Simulation& sim = *owned;
  sim.advance(steps / 10 + 1);  // warm the caches, the lists and the thread pool
  for (int i = 0; i < region_count; ++i) regions[i] = Region{};
  region_count = 0;
  recording = true;
  const double t0 = now_us();
  sim.advance(steps);
  const double total = now_us() - t0;
  recording = false;
  const double s = static_cast<double>(steps);
  double in_regions = 0.0;
  std::sort(regions.begin(), regions.begin() + region_count,
            [](const Region& a, const Region& b) { return a.wall > b.wall; });
  for (int i = 0; i < region_count; ++i) {
    const Region& r = regions[i];
    const double c = static_cast<double>(r.calls);
    in_regions += r.wall;
    std::printf("%s\t%zu\t%d\t%ld\t%s\t%.4f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\n", model, n, threads,
                steps, region_name(r.caller).c_str(), c / s, r.wall / c, r.fork / c, r.work_mean / c,
                r.work_max / c, r.barrier / c, r.tail / c, r.join / c);
  }
  std::printf("%s\t%zu\t%d\t%ld\tserial\t1\t%.3f\t0\t%.3f\t%.3f\t0\t0\t0\n", model, n, threads, steps,
              (total - in_regions) / s, (total - in_regions) / s, (total - in_regions) / s);
  std::printf("%s\t%zu\t%d\t%ld\tstep\t1\t%.3f\t\t\t\t\t\t\n", model, n, threads, steps, total / s);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const imd::probe::Options opt = imd::probe::parse_options(
      argc, argv, "probe_omp_region_times: the OpenMP regions of a step, timed thread by thread", "steps",
      1000);
  std::printf(
      "model\tn\tthreads\tsteps\tregion\tcalls_per_step\twall_us\tfork_us\twork_mean_us\twork_max_us\t"
      "barrier_us\ttail_us\tjoin_us\n");
  for (const char* model : {"full", "elastic"})
    for (const int threads : {1, 2}) time_case(model, opt.n, threads, opt.repeats);
}
