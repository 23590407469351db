#pragma once
// Deterministic parallel helpers: a static partition of [0, n) over the threads, and sums whose
// partial results are combined in thread order (an OpenMP reduction may combine in any order,
// which would break bit-identical reruns).
#include <omp.h>

#include <cstddef>
#include <vector>

namespace imd {

struct Range {
  std::size_t begin, end;
};

inline Range static_chunk(std::size_t n, int thread, int threads) {
  return {n * thread / threads, n * (thread + 1) / threads};
}

// sum over i of f(i), for any thread count always combined in the same order for that count.
template <class F>
double parallel_sum(std::size_t n, int threads, F&& f) {
  constexpr int pad = 8;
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
