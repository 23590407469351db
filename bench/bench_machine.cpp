// The machine's own limits, for the roofline of the force loop (bench/RESULTS.md): the memory
// bandwidth of a triad a = b + s c over arrays far larger than the caches (counter bytes_per_s:
// 24 bytes moved per element, the write-allocate read of a not counted), and the peak
// double-precision rate of independent fused multiply-adds (flops_per_s: 2 per FMA), per thread
// count. Both are what this binary's compiler flags reach, not the datasheet's numbers.
#include <omp.h>

#include "fixtures.hpp"
#include "intrudermd/base/aligned.hpp"

namespace imd::bench {

namespace {

void triad_case(benchmark::State& state, int threads) {
  const std::size_t n = std::size_t{1} << 24;  // 3 x 128 MB
  Array a(n), b(n), c(n);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) a[i] = 0.0, b[i] = 1.0, c[i] = 2.0;  // first touch per thread
  const double s = 3.0;
  for (auto _ : state) {
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::ClobberMemory();
  }
  state.counters["bytes_per_s"] =
      benchmark::Counter(24.0 * static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}

void fma_case(benchmark::State& state, int threads) {
  constexpr int lanes = 64;  // independent accumulators: hides the FMA latency, fills the vectors
  constexpr long reps = 1 << 22;
  double sink = 0.0;
  for (auto _ : state) {
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
      alignas(64) double acc[lanes];
      for (int l = 0; l < lanes; ++l) acc[l] = 1.0 + 1e-3 * l + omp_get_thread_num();
      const double m = 0.999999, a = 1e-7;
      for (long r = 0; r < reps; ++r) {
#pragma omp simd
        for (int l = 0; l < lanes; ++l) acc[l] = __builtin_fma(acc[l], m, a);
      }
      for (int l = 0; l < lanes; ++l) sink += acc[l];
    }
  }
  benchmark::DoNotOptimize(sink);
  state.counters["flops_per_s"] =
      benchmark::Counter(2.0 * lanes * reps * threads, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

void register_machine_benchmarks() {
  for (const int t : kThreadCounts) {
    benchmark::RegisterBenchmark(("machine/triad/omp:" + std::to_string(t)).c_str(), triad_case, t)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
    benchmark::RegisterBenchmark(("machine/fma/omp:" + std::to_string(t)).c_str(), fma_case, t)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5);
  }
}

}  // namespace imd::bench
