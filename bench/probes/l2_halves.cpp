// Probe of the storage layouts for the streaming passes (issue 21): the drift's pass x += c v over
// six arrays of n doubles (three written, three read), `passes` times, in each layout of
//   one_thread           one thread, the whole arrays
//   one_thread_half      one thread, the first half of the arrays only (what each thread of two
//                        streams: is a half L2-fast on its own?)
//   shared_halves        two threads, each its half of the same shared arrays by index (the
//                        engine's layout: static_chunk over shared SoA arrays), allocated and
//                        first touched by the main thread
//   shared_halves_swap   the same with the halves swapped between the threads (is it the half or
//                        the thread that is slow?)
//   shared_first_touch   shared arrays, each half first touched by the thread that streams it
//   own_arrays           two threads, each streaming arrays of its own (its half's length),
//                        allocated and first touched by that thread, inside one process
//   two_processes        two processes (fork, as MPI ranks), each its own arrays of half length
// A parallel region per pass in the thread layouts (as the engine opens one per pass); the two
// processes run their passes without synchronising. Each thread or process times its own loop,
// after one untimed warm-up pass.
// Output: one tidy table, tab-separated, `layout thread us_per_pass` (thread: the OpenMP thread
// or the process's rank), after '#' lines that name n, passes and the bytes streamed.
//
// Built by CMake with the benchmarks (build/bench/probe_l2_halves) and run by `make probe-layouts`,
// which writes bench/results/layouts_l2_halves.tsv. Alone: probe_l2_halves [--n N] [--passes P].
// Time it on a quiet machine only: on a loaded one the table says nothing.
#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>
#include "probe_options.hpp"

namespace {

constexpr double kStep = 1e-9;  // c of x += c v: small, so the values stay finite over any passes

struct Arrays {
  double* a[6] = {};  // x, y, z, vx, vy, vz
  std::size_t n = 0;
};

// Allocates six arrays of n doubles; touched (filled) by the caller's thread unless told not to.
Arrays allocate(std::size_t n, bool touch) {
  Arrays s;
  s.n = n;
  for (double*& p : s.a) {
    p = static_cast<double*>(std::aligned_alloc(64, (n * sizeof(double) + 63) / 64 * 64));
    if (!p) {
      std::fprintf(stderr, "probe_l2_halves: out of memory\n");
      std::exit(1);
    }
    if (touch)
      for (std::size_t i = 0; i < n; ++i) p[i] = 1.0;
  }
  return s;
}

void release(Arrays& s) {
  for (double*& p : s.a) std::free(p), p = nullptr;
}

// One pass over [b, e) of the arrays; returns its seconds.
double pass(const Arrays& s, std::size_t b, std::size_t e) {
  double* __restrict x = s.a[0];
  double* __restrict y = s.a[1];
  double* __restrict z = s.a[2];
  const double* __restrict vx = s.a[3];
  const double* __restrict vy = s.a[4];
  const double* __restrict vz = s.a[5];
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp simd
  for (std::size_t i = b; i < e; ++i) {
    x[i] += kStep * vx[i];
    y[i] += kStep * vy[i];
    z[i] += kStep * vz[i];
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void row(const char* layout, int thread, double seconds, long passes) {
  std::printf("%s\t%d\t%.3f\n", layout, thread, 1e6 * seconds / static_cast<double>(passes));
}

void one_thread(std::size_t n, long passes, bool half) {
  Arrays s = allocate(n, true);
  const std::size_t e = half ? n / 2 : n;
  pass(s, 0, e);  // warm-up, untimed: the first pass meets cold caches and fresh pages
  double t = 0.0;
  for (long p = 0; p < passes; ++p) t += pass(s, 0, e);
  row(half ? "one_thread_half" : "one_thread", 0, t, passes);
  release(s);
}

// Two threads over the halves of one set of shared arrays; swap: thread t streams half 1 - t;
// first_touch: each half filled by the thread that streams it.
void shared_halves(std::size_t n, long passes, bool swap, bool first_touch) {
  Arrays s = allocate(n, !first_touch);
  double t[2] = {0.0, 0.0};
  const auto half = [&](int thread) {
    const int h = swap ? 1 - thread : thread;
    return std::pair<std::size_t, std::size_t>{n * h / 2, n * (h + 1) / 2};
  };
  if (first_touch) {
#pragma omp parallel num_threads(2)
    {
      const auto [b, e] = half(omp_get_thread_num());
      for (double* p : s.a)
        for (std::size_t i = b; i < e; ++i) p[i] = 1.0;
    }
  }
  for (long p = -1; p < passes; ++p) {  // pass -1: warm-up, untimed
#pragma omp parallel num_threads(2)
    {
      const int thread = omp_get_thread_num();
      const auto [b, e] = half(thread);
      const double dt = pass(s, b, e);
      if (p >= 0) t[thread] += dt;
    }
  }
  const char* name = first_touch ? "shared_first_touch" : (swap ? "shared_halves_swap" : "shared_halves");
  for (int thread = 0; thread < 2; ++thread) row(name, thread, t[thread], passes);
  release(s);
}

// Two threads, each with arrays of its own half's length, allocated and first touched by itself.
void own_arrays(std::size_t n, long passes) {
  Arrays own[2];
  double t[2] = {0.0, 0.0};
#pragma omp parallel num_threads(2)
  {
    const int thread = omp_get_thread_num();
    own[thread] = allocate(n * (thread + 1) / 2 - n * thread / 2, true);
  }
  for (long p = -1; p < passes; ++p) {  // pass -1: warm-up, untimed
#pragma omp parallel num_threads(2)
    {
      const int thread = omp_get_thread_num();
      const double dt = pass(own[thread], 0, own[thread].n);
      if (p >= 0) t[thread] += dt;
    }
  }
  for (int thread = 0; thread < 2; ++thread) row("own_arrays", thread, t[thread], passes);
  for (Arrays& s : own) release(s);
}

// Two processes, each with its own arrays of half length; they start together (a byte on a
// pipe) and report their seconds through a pipe each.
void two_processes(std::size_t n, long passes) {
  int go[2];
  if (pipe(go) != 0) std::exit(1);
  int result[2][2];
  pid_t child[2];
  for (int rank = 0; rank < 2; ++rank) {
    if (pipe(result[rank]) != 0) std::exit(1);
    child[rank] = fork();
    if (child[rank] < 0) std::exit(1);
    if (child[rank] == 0) {
      close(go[1]);
      Arrays s = allocate(n * (rank + 1) / 2 - n * rank / 2, true);
      char byte;
      if (read(go[0], &byte, 1) != 1) _exit(1);
      pass(s, 0, s.n);  // warm-up, untimed
      double t = 0.0;
      for (long p = 0; p < passes; ++p) t += pass(s, 0, s.n);
      if (write(result[rank][1], &t, sizeof t) != static_cast<ssize_t>(sizeof t)) _exit(1);
      _exit(0);
    }
    close(result[rank][1]);
  }
  close(go[0]);
  const char bytes[2] = {1, 1};
  if (write(go[1], bytes, 2) != 2) std::exit(1);
  close(go[1]);
  for (int rank = 0; rank < 2; ++rank) {
    double t = 0.0;
    const bool ok = read(result[rank][0], &t, sizeof t) == static_cast<ssize_t>(sizeof t);
    int status = 0;
    waitpid(child[rank], &status, 0);
    if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "probe_l2_halves: process %d failed\n", rank);
      std::exit(1);
    }
    row("two_processes", rank, t, passes);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const imd::probe::Options opt = imd::probe::parse_options(
      argc, argv, "probe_l2_halves: the streaming pass x += c v over six arrays in each storage layout",
      "passes", 3000);
  const std::size_t n = opt.n;
  const long passes = opt.repeats;
  std::printf("# x += c v over six arrays of n doubles; n %zu (%.2f MB), %ld passes\n", n, n * 48 / 1e6,
              passes);
  std::printf("layout\tthread\tus_per_pass\n");
  std::fflush(stdout);  // before the fork: the children must not print the parent's buffer again
  one_thread(n, passes, false);
  one_thread(n, passes, true);
  shared_halves(n, passes, false, false);
  shared_halves(n, passes, true, false);
  shared_halves(n, passes, false, true);
  own_arrays(n, passes);
  std::fflush(stdout);
  two_processes(n, passes);
}
