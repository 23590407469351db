// Stand-alone probe (not built by CMake): g++ -O3 -march=native -fopenmp l2_halves.cpp -o l2_halves
// && ./l2_halves GAP (GAP: bytes between the arrays in one block; -1: separate allocations).
// Six arrays of n doubles, x += c v as the drift does, on 2 threads (halves; swap 1 gives each
// thread the other half), per-thread time of the loop. On the 2-vCPU EPYC development VM,
// at n = 36070 (the paper's N at phi 0.30; 1.73 MB) one half runs 3.4x slower than the other,
// whichever thread runs it, whatever the layout (GAP) or the values; at n 12000-24000 and 60000
// the halves run alike. Single-threaded, either half alone is L2-fast (each is 0.87 MB). So at this
// N the streaming passes cannot scale to two threads there, and no code change fixes it.
#include <omp.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>
int main(int argc, char** argv) {
  for (size_t n : {12000ul, 24000ul, 36070ul, 60000ul}) {
    std::vector<double*> a(6);
    const long gap = std::atol(argv[1]);  // bytes between arrays beyond n * 8 (-1: separate mallocs)
    double* block =
        gap >= 0 ? static_cast<double*>(std::aligned_alloc(4096, 6 * (n * 8 + gap + 4096))) : nullptr;
    for (int k = 0; k < 6; ++k) {
      a[k] = gap >= 0 ? block + k * (n + gap / 8) : static_cast<double*>(std::aligned_alloc(64, n * 8 + 64));
      for (size_t i = 0; i < n; ++i) a[k][i] = 1.0;
    }
    for (int swap : {0, 1}) {
      double tt[2] = {0, 0};
      for (int it = 0; it < 3000; ++it) {
#pragma omp parallel num_threads(2)
        {
          int t = omp_get_thread_num();
          int c = swap ? 1 - t : t;
          size_t b = n * c / 2, e = n * (c + 1) / 2;
          double* __restrict x = a[0];
          double* __restrict y = a[1];
          double* __restrict z = a[2];
          const double* __restrict vx = a[3];
          const double* __restrict vy = a[4];
          const double* __restrict vz = a[5];
          auto t0 = std::chrono::steady_clock::now();
#pragma omp simd
          for (size_t i = b; i < e; ++i) {
            x[i] += 1e-9 * vx[i];
            y[i] += 1e-9 * vy[i];
            z[i] += 1e-9 * vz[i];
          }
          tt[t] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
      }
      std::printf("n %zu (%.2f MB) swap %d: thread0 %.2f us thread1 %.2f us\n", n, n * 48 / 1e6, swap,
                  tt[0] / 3 * 1e3, tt[1] / 3 * 1e3);
    }
    if (gap < 0)
      for (auto p : a) std::free(p);
    else
      std::free(block);
  }
}
