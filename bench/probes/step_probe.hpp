#pragma once
// What the OpenMP probes of the time step share (probe_omp_sync_count, probe_omp_region_times):
// libgomp's own entry point behind one the probe defines, and the step they watch, the
// benchmarks' systems (bench/fixtures.hpp) with the full model or the elastic step.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "../fixtures.hpp"

namespace imd::probe {

// libgomp's `name`, which the probe's own definition of it hides; exits if there is none.
template <class F>
F libgomp_next(const char* name) {
  void* f = dlsym(RTLD_NEXT, name);
  if (!f) {
    std::fprintf(stderr, "probe: libgomp has no %s\n", name);
    std::exit(1);
  }
  return reinterpret_cast<F>(f);
}

// The simulation of `model` ("full": friction, noise and F as at t = 0 of the protocol; else the
// elastic fluid) with n particles on `threads` threads.
inline std::unique_ptr<Simulation> step_simulation(const char* model, std::size_t n, int threads) {
  StepParams p;
  p.threads = threads;
  p.seed = bench::kSeed;
  const bool full = std::strcmp(model, "full") == 0;
  p.xi = full ? bench::kXi : 0.0;
  p.n_kick = bench::kNKick;
  return std::make_unique<Simulation>(full ? bench::full_model_system(n) : bench::prepared(n).fluid, p);
}

}  // namespace imd::probe
