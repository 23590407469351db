#pragma once
// Deterministic parallel helpers: a static partition of [0, n) over the threads, and sums whose
// partial results are combined in thread order (an OpenMP reduction may combine in any order,
// which would break bit-identical reruns).
#include <omp.h>

#include <cstddef>
#include <vector>

namespace imd {

// Doubles between two threads' partial results in a per-thread buffer: one 64-byte cache line each,
// so that no two threads write the same line (false sharing).
inline constexpr std::size_t kThreadSlot = 8;

struct Range {
  std::size_t begin, end;
};

inline Range static_chunk(std::size_t n, int thread, int threads) {
  return {n * thread / threads, n * (thread + 1) / threads};
}

// body(t, nt) on each thread t of a team of nt (nt = threads, unless the runtime gives fewer);
// for one thread directly, without a parallel region: in libgomp a region of one thread still
// ends with a futex system call, which costs microseconds on a paravirtualised VM (without
// it the kicks and the drift run 1.2-1.8x faster at N 12007). The body should hand its loops
// to a function that takes the arrays itself: loops over arrays captured by the lambda are read through the
// closure, not vectorised, and run 10x slower.
template <class F>
void on_threads(int threads, F&& body) {
  if (threads <= 1) {
    body(0, 1);
    return;
  }
#pragma omp parallel num_threads(threads)
  body(omp_get_thread_num(), omp_get_num_threads());
}

// sum over i of f(i), for any thread count always combined in the same order for that count.
template <class F>
double parallel_sum(std::size_t n, int threads, F&& f) {
  constexpr std::size_t pad = kThreadSlot;
  std::vector<double> part(static_cast<std::size_t>(threads) * pad, 0.0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const Range r = static_chunk(n, t, omp_get_num_threads());
    double s = 0.0;
    for (std::size_t i = r.begin; i < r.end; ++i) s += f(i);
    part[t * pad] = s;
  }
  double s = 0.0;
  for (int t = 0; t < threads; ++t) s += part[t * pad];
  return s;
}

}  // namespace imd
