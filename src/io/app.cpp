#include "intrudermd/app.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "intrudermd/errors.hpp"
#include "intrudermd/observables.hpp"
#include "intrudermd/preparation.hpp"
#include "intrudermd/simulation.hpp"

namespace imd {

namespace {

// Built-in demo scene until scenes are read from files: a small box at phi = 0.30, k = 3.
int run_builtin(int seeds) {
  const double t_prep = 50.0, t_run = 20.0, t_steady = 10.0;
  std::vector<double> vs;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < seeds; ++s) {
    System sys;
    sys.box.L = {24.0, 12.0, 12.0};
    sys.grain_law = ContactLaw{1.0, 1.1, 10.0, 0.0};
    sys.intruder = Intruder::make(3.0, 1.0, 0);
    sys.intruder_law = sys.grain_law.scaled(3.0);
    const double phi = 0.30;
    const std::size_t n = static_cast<std::size_t>(std::lround(
        (phi * sys.box.volume() - M_PI / 6.0 * 27.0) / (M_PI / 6.0)));
    const std::uint32_t seed = 1000u + static_cast<std::uint32_t>(s);
    place_random(sys, n, seed);
    assign_equal_speeds(sys, 1.0, seed);
    StepParams p;
    p.seed = seed;
    p.xi = 0.0;
    Simulation sim(std::move(sys), p);
    sim.set_time_origin(-t_prep);
    sim.advance(std::lround(t_prep / p.dt));
    System& st = sim.system();
    assign_maxwell_spins(st, grain_temperature(st).translational, seed);
    st.grain_law.mu = st.intruder_law.mu = 0.1;
    st.external_force = 10.0;
    p.xi = 1.0;
    sim.reconfigure(p);
    const std::int64_t steps = std::lround(t_run / p.dt);
    double sum = 0.0;
    long count = 0;
    for (std::int64_t k = 0; k < steps; k += 200) {
      sim.advance(200);
      if (sim.time() >= t_prep + t_run - t_steady - 1e-9 - t_prep) {
        sum += intruder_relative_velocity(sim.system())[0];
        ++count;
      }
    }
    vs.push_back(sum / count);
    std::fprintf(stderr, "seed %d: V_s = %.4f (N = %zu, T = %.3f)\n", s, vs.back(), n,
                 grain_temperature(sim.system()).translational);
  }
  double m = 0, v = 0;
  for (double x : vs) m += x;
  m /= vs.size();
  for (double x : vs) v += (x - m) * (x - m);
  const double se = vs.size() > 1 ? std::sqrt(v / (vs.size() - 1) / vs.size()) : 0.0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("V_s = %.4f +- %.4f over %zu seeds (%.1f s)\n", m, se, vs.size(), wall);
  return 0;
}

}  // namespace

int app_main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "run";
  if (cmd == "run") return run_builtin(argc > 2 ? std::atoi(argv[2]) : 4);
  std::fprintf(stderr, "usage: intrudermd run [seeds]\n");
  return 2;
}

}  // namespace imd
