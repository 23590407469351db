// Probe of the storage layouts with the engine's own streaming passes (issue 21): the measured
// drift (imd::drift with the list's displacement check, as Simulation::open_step runs it), the
// joined kicks and a plain half kick (imd::joined_kicks, imd::half_kick, the full model's kernel:
// friction, books, guard) on grains of the paper's phi 0.30 size (N = 36070), in the layouts
//   one_thread     one System of N grains, the passes on one thread
//   shared         one System of N grains, the passes on two threads (the engine today: each pass
//                  opens a region and splits the shared arrays by index)
//   own_systems    two threads in one process, each with a System of its half of the grains,
//                  allocated and first touched by that thread; a region per pass, in which each
//                  thread runs the pass on its own System alone (threads = 1: no nested region)
//   two_processes  two processes (fork, as MPI ranks), each a System of its half
// The grains' values are drawn (positions in the box, velocities, spins, forces, torques and
// frictional forces): the passes' arithmetic does not depend on them, their bytes do not change.
// Output: one tidy table, tab-separated, `layout pass thread us_per_pass`; thread is the OpenMP
// thread, the process's rank, or `wall` for the time of the whole pass (a region's, the slower
// thread's included). Each pass is timed after one untimed warm-up pass.
//
// Built with the benchmarks (build/bench/probe_layouts_engine), run by `make probe-layouts`, which
// writes bench/results/layouts_engine.tsv. Alone: probe_layouts_engine [--n N] [--passes P].
// Time it on a quiet machine only.
#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "intrudermd/forces/forces.hpp"
#include "intrudermd/integrate/integrator.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "probe_options.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDt = 0.0005;                       // the paper's step
constexpr imd::Kernel kFullModel{true, true, true};  // friction, books, guard
constexpr std::array<const char*, 3> kPasses{"drift", "joined_kicks", "half_kick"};

// A system's grains with drawn values, its force buffers and a list whose build positions are
// the grains' (so the drift measures the displacements, as in a run).
struct Part {
  imd::System sys;
  imd::ForceBuffers buf;
  imd::NeighbourList nl;
};

std::unique_ptr<Part> make_part(std::size_t n, unsigned seed) {
  auto p = std::make_unique<Part>();
  p->sys.box.L = {70.0, 30.0, 30.0};
  imd::Grains& g = p->sys.grains;
  g.resize(n);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    g.x[i] = 70.0 * uniform(rng), g.y[i] = 30.0 * uniform(rng), g.z[i] = 30.0 * uniform(rng);
    g.vx[i] = normal(rng), g.vy[i] = normal(rng), g.vz[i] = normal(rng);
    g.wx[i] = normal(rng), g.wy[i] = normal(rng), g.wz[i] = normal(rng);
    g.fx[i] = 10.0 * normal(rng), g.fy[i] = 10.0 * normal(rng), g.fz[i] = 10.0 * normal(rng);
    g.tx[i] = normal(rng), g.ty[i] = normal(rng), g.tz[i] = normal(rng);
    g.id[i] = static_cast<std::uint32_t>(i);
  }
  p->buf.resize(1, n);
  for (std::size_t i = 0; i < n; ++i)
    p->buf.ffx[i] = normal(rng), p->buf.ffy[i] = normal(rng), p->buf.ffz[i] = normal(rng);
  p->nl.x0 = g.x;
  p->nl.y0 = g.y;
  p->nl.z0 = g.z;
  return p;
}

// The pass `which` on `part` with `threads`; returns a value of its results so that nothing is
// optimised away.
double run_pass(int which, Part& part, int threads) {
  switch (which) {
    case 0: {
      imd::NeighbourList::Displacement moved;
      imd::drift(part.sys, kDt, threads, part.nl, moved);
      return moved.max2;
    }
    case 1:
      return imd::joined_kicks(part.sys, part.buf, kFullModel, kDt, kDt, threads).vmax2;
    default:
      return imd::half_kick(part.sys, part.buf, kFullModel, kDt, threads).vmax2;
  }
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void row(const char* layout, int which, const std::string& thread, double seconds, long passes) {
  std::printf("%s\t%s\t%s\t%.3f\n", layout, kPasses[which], thread.c_str(),
              1e6 * seconds / static_cast<double>(passes));
}

double sink = 0.0;  // the passes' results, printed at the end

void whole(std::size_t n, long passes, int threads) {
  auto part = make_part(n, 1);
  for (int which = 0; which < static_cast<int>(kPasses.size()); ++which) {
    sink += run_pass(which, *part, threads);  // warm-up, untimed
    const Clock::time_point t0 = Clock::now();
    for (long p = 0; p < passes; ++p) sink += run_pass(which, *part, threads);
    row(threads == 1 ? "one_thread" : "shared", which, "wall", seconds_since(t0), passes);
  }
}

void own_systems(std::size_t n, long passes) {
  std::unique_ptr<Part> parts[2];
#pragma omp parallel num_threads(2)
  {
    const int t = omp_get_thread_num();
    parts[t] = make_part(n * (t + 1) / 2 - n * t / 2, 1 + t);
  }
  for (int which = 0; which < static_cast<int>(kPasses.size()); ++which) {
    double own[2] = {0.0, 0.0}, found[2] = {0.0, 0.0};
    Clock::time_point t0;
    for (long p = -1; p < passes; ++p) {  // pass -1: warm-up, untimed
      if (p == 0) t0 = Clock::now();
#pragma omp parallel num_threads(2)
      {
        const int t = omp_get_thread_num();
        const Clock::time_point s = Clock::now();
        found[t] += run_pass(which, *parts[t], 1);
        if (p >= 0) own[t] += seconds_since(s);
      }
    }
    const double wall = seconds_since(t0);
    sink += found[0] + found[1];
    for (int t = 0; t < 2; ++t) row("own_systems", which, std::to_string(t), own[t], passes);
    row("own_systems", which, "wall", wall, passes);
  }
}

void two_processes(std::size_t n, long passes) {
  int go[2];
  if (pipe(go) != 0) std::exit(1);
  int result[2][2];
  pid_t child[2];
  constexpr std::size_t kCount = kPasses.size();
  for (int rank = 0; rank < 2; ++rank) {
    if (pipe(result[rank]) != 0) std::exit(1);
    child[rank] = fork();
    if (child[rank] < 0) std::exit(1);
    if (child[rank] == 0) {
      close(go[1]);
      auto part = make_part(n * (rank + 1) / 2 - n * rank / 2, 1 + rank);
      char byte;
      if (read(go[0], &byte, 1) != 1) _exit(1);
      double t[kCount];
      for (std::size_t which = 0; which < kCount; ++which) {
        sink += run_pass(static_cast<int>(which), *part, 1);  // warm-up, untimed
        const Clock::time_point t0 = Clock::now();
        for (long p = 0; p < passes; ++p) sink += run_pass(static_cast<int>(which), *part, 1);
        t[which] = seconds_since(t0);
      }
      if (write(result[rank][1], t, sizeof t) != static_cast<ssize_t>(sizeof t)) _exit(1);
      _exit(sink == 12345.678 ? 3 : 0);  // uses the results
    }
    close(result[rank][1]);
  }
  close(go[0]);
  const char bytes[2] = {1, 1};
  if (write(go[1], bytes, 2) != 2) std::exit(1);
  close(go[1]);
  double t[2][kCount];
  for (int rank = 0; rank < 2; ++rank) {
    const bool ok = read(result[rank][0], t[rank], sizeof t[rank]) == static_cast<ssize_t>(sizeof t[rank]);
    int status = 0;
    waitpid(child[rank], &status, 0);
    if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "probe_layouts_engine: process %d failed\n", rank);
      std::exit(1);
    }
  }
  for (std::size_t which = 0; which < kCount; ++which)
    for (int rank = 0; rank < 2; ++rank)
      row("two_processes", static_cast<int>(which), std::to_string(rank), t[rank][which], passes);
}

}  // namespace

int main(int argc, char** argv) {
  const imd::probe::Options opt = imd::probe::parse_options(
      argc, argv, "probe_layouts_engine: the engine's drift and kicks in each storage layout", "passes",
      3000);
  const std::size_t n = opt.n;
  const long passes = opt.repeats;
  std::printf("# the engine's passes (full model's kernel), n %zu grains, %ld passes each\n", n, passes);
  std::printf("layout\tpass\tthread\tus_per_pass\n");
  std::fflush(stdout);  // before the fork: the children must not print the parent's buffer again
  whole(n, passes, 1);
  whole(n, passes, 2);
  own_systems(n, passes);
  std::fflush(stdout);
  two_processes(n, passes);
  std::fprintf(stderr, "# checksum %g\n", sink);
}
