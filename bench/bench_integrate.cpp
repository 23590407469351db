// The streaming kernels of the time step: imd::half_kick (booked with friction, and without
// friction),
// imd::drift (alone, with the rebuild check fused in as the time loop runs it, and followed by
// the separate check NeighbourList::needs_rebuild for comparison) and the noise kick
// imd::apply_kick. Memory-bound loops over the grain arrays; their
// cost per particle sets the floor under the whole step.
#include "fixtures.hpp"
#include "intrudermd/integrate/integrator.hpp"
#include "intrudermd/noise/noise.hpp"

namespace imd::bench {

namespace {

System streaming_system(std::size_t n) {
  System sys = full_model_system(n);
  // Zero forces: repeated half kicks then leave the velocities alone (same arithmetic cost).
  for (Array* a :
       {&sys.grains.fx, &sys.grains.fy, &sys.grains.fz, &sys.grains.tx, &sys.grains.ty, &sys.grains.tz})
    std::fill(a->begin(), a->end(), 0.0);
  sys.intruder.f = sys.intruder.t = Vec3{};
  return sys;
}

// Times pass() (one streaming pass; it returns what DoNotOptimize should keep) and reports ns
// per particle.
template <class Pass>
void time_pass(benchmark::State& state, std::size_t n, int threads, Pass&& pass) {
  const LoopClock clock;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pass());
    benchmark::ClobberMemory();
  }
  clock.report(state, "particle", static_cast<double>(n), threads);
}

// The frictional kick (spins, and friction's work booked) or the frictionless one.
template <bool Friction>
void half_kick_case(benchmark::State& state, std::size_t n, int threads) {
  System sys = streaming_system(n);
  ForceBuffers buf;
  buf.resize(threads, n);
  time_pass(state, n, threads, [&] {
    return half_kick(sys, buf, Kernel{Friction, true, false}, 0.0005, threads).vmax2;
  });
}

void drift_case(benchmark::State& state, std::size_t n, int threads) {
  System sys = streaming_system(n);
  time_pass(state, n, threads, [&] { return drift(sys, 0.0005, threads); });
}

// The drift the time loop runs: with the neighbour list's displacement check fused in, followed
// by the rebuild criterion (the list is never rebuilt here: positions drift from the last build).
void drift_measured_case(benchmark::State& state, std::size_t n, int threads) {
  System sys = streaming_system(n);
  NeighbourList nl;
  nl.build(sys, threads);
  time_pass(state, n, threads, [&] {
    NeighbourList::Displacement moved;
    benchmark::DoNotOptimize(drift(sys, 0.0005, threads, nl, moved));
    return nl.needs_rebuild(sys, moved);
  });
}

// The same work unfused (the fused drift's baseline): drift, then needs_rebuild's own pass.
void drift_then_check_case(benchmark::State& state, std::size_t n, int threads) {
  System sys = streaming_system(n);
  NeighbourList nl;
  nl.build(sys, threads);
  time_pass(state, n, threads, [&] {
    benchmark::DoNotOptimize(drift(sys, 0.0005, threads));
    return nl.needs_rebuild(sys, threads);
  });
}

// The closing half kick of one step joined with the opening one of the next, booked (the full
// model's kick between plain steps).
void joined_kicks_case(benchmark::State& state, std::size_t n, int threads) {
  System sys = streaming_system(n);
  ForceBuffers buf;
  buf.resize(threads, n);
  time_pass(state, n, threads, [&] {
    return joined_kicks(sys, buf, Kernel{true, true, false}, 0.0005, 0.0005, threads).vmax2;
  });
}

void kick_case(benchmark::State& state, std::size_t n, int threads) {
  System sys = streaming_system(n);
  const double amplitude = kick_amplitude(kXi, kNKick * 0.0005);
  std::uint64_t k = 0;
  time_pass(state, n, threads,
            [&] { return apply_kick(sys.grains, kSeed, ++k, amplitude, threads).translational; });
}

void add(const std::string& name, void (*fn)(benchmark::State&, std::size_t, int), std::size_t n, int t) {
  benchmark::RegisterBenchmark(case_name(name, n, t).c_str(), fn, n, t)
      ->MeasureProcessCPUTime()
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond)
      ->MinTime(0.1);
}

}  // namespace

void register_integrate_benchmarks() {
  for (const std::size_t n : kGrainCounts)
    for (const int t : kThreadCounts) {
      add("half_kick/friction", half_kick_case<true>, n, t);
      add("half_kick/translation", half_kick_case<false>, n, t);
      add("joined_kicks/friction", joined_kicks_case, n, t);
      add("drift", drift_case, n, t);
      add("drift_measured", drift_measured_case, n, t);
      add("drift_then_check", drift_then_check_case, n, t);
      add("noise_kick", kick_case, n, t);
    }
}

}  // namespace imd::bench
