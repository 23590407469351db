// The pair kernel: imd::compute_forces on a fixed neighbour list (built once, skin
// 0.3, storage sorted by cell), for the frictional kernel (forces + torques + dissipation) and
// the frictionless one (forces only). Counters:
//   ns_per_particle, ns_per_pair (pairs in the half list), ns_per_contact (pairs within the shell)
//   pairs_per_particle (half list), contacts_per_particle (ForceTally::contacts / N).
// "forces/friction_guard" adds the step guard's rates (Kernel{true, true, true}).
// "forces/friction_unbooked" leaves out the energy books' frictional forces
// (Kernel{true, false, false}).
// "forces_unsorted" runs the same kernel with the grains stored in id order (spatially random),
// which is what locality-sorting buys.
// "forces_pruned" walks the pruned list (PrunedList, inner skin 0.025, the default) instead of
// the Verlet list: the same bits; ns_per_pair still counts the Verlet list's pairs, and
// pruned_fraction says what share of them the pruned list keeps. "prune" times the pruning.
// "forces_full" is the alternative to per-thread accumulators (tests/support/full_list.hpp): a
// full list, each pair computed from both sides, each thread writing only its own rows, no slices
// or reduction (ns_per_pair counts the half list's pairs, as above, so the columns compare).
#include "fixtures.hpp"
#include "intrudermd/forces/forces.hpp"
#include "intrudermd/neighbour/pruned_list.hpp"
#include "support/full_list.hpp"
#include "intrudermd/engine/simulation.hpp"

namespace imd::bench {

namespace {

struct PairFixture {
  System sys;
  NeighbourList nl;
};

const PairFixture& pair_fixture(std::size_t n, bool sorted) {
  static std::map<std::pair<std::size_t, bool>, std::unique_ptr<PairFixture>> cache;
  auto& slot = cache[{n, sorted}];
  if (!slot) {
    slot = std::make_unique<PairFixture>();
    slot->sys = sorted ? full_model_system(n) : unsorted(full_model_system(n));
    slot->nl.skin = 0.3;
    slot->nl.sort_every = sorted ? 1 : 0;
    slot->nl.build(slot->sys, 2);
  }
  return *slot;
}

// Times evaluate() (one force evaluation, warmed once) and sets the counters every force case
// has; `pairs` is the Verlet list's count. Returns the last evaluation's tally.
template <class Evaluate>
ForceTally time_forces(benchmark::State& state, std::size_t n, int threads, double pairs,
                       Evaluate&& evaluate) {
  ForceTally tally = evaluate();  // warm the buffers
  const LoopClock clock;
  for (auto _ : state) {
    tally = evaluate();
    benchmark::DoNotOptimize(tally);
    benchmark::ClobberMemory();
  }
  clock.report(state, "particle", static_cast<double>(n), threads);
  state.counters["ns_per_pair"] = clock.ns_per(state, pairs);
  state.counters["cpu_ns_per_pair"] =
      1e9 * clock.cpu_seconds() / (static_cast<double>(state.iterations()) * pairs);
  state.counters["ns_per_contact"] = clock.ns_per(state, static_cast<double>(tally.contacts));
  state.counters["contacts_per_particle"] = static_cast<double>(tally.contacts) / n;
  if (tally.overlap.found) state.SkipWithError("core overlap in the fixture");
  return tally;
}

template <bool Friction, bool Books = true, bool Guarded = false>
void forces_case(benchmark::State& state, std::size_t n, int threads, bool sorted) {
  const PairFixture& fx = pair_fixture(n, sorted);
  System sys = fx.sys;  // the kernel writes forces: work on a private copy of the fixture
  const NeighbourList& nl = fx.nl;
  ForceBuffers buf;
  const double pairs = static_cast<double>(nl.pair_count());
  time_forces(state, n, threads, pairs, [&] {
    return compute_forces(sys, nl, buf, threads, Kernel{Friction, Books, Guarded});
  });
  state.counters["pairs_per_particle"] = pairs / n;
  state.counters["intruder_list"] = static_cast<double>(nl.intruder.size());
}

template <bool Friction>
void forces_pruned_case(benchmark::State& state, std::size_t n, int threads, bool sorted) {
  const PairFixture& fx = pair_fixture(n, sorted);
  System sys = fx.sys;
  const NeighbourList& nl = fx.nl;
  PrunedList pl;
  pl.skin = StepParams{}.prune_skin;
  pl.prune(sys, nl, threads);
  ForceBuffers buf;
  const double pairs = static_cast<double>(nl.pair_count());
  time_forces(state, n, threads, pairs, [&] {
    return compute_forces(sys, nl, buf, threads, Kernel{Friction, true, false}, &pl);
  });
  state.counters["pruned_fraction"] = static_cast<double>(pl.pair_count()) / pairs;
}

void prune_case(benchmark::State& state, std::size_t n, int threads, bool sorted) {
  const PairFixture& fx = pair_fixture(n, sorted);
  PrunedList pl;
  pl.skin = StepParams{}.prune_skin;
  pl.prune(fx.sys, fx.nl, threads);
  const LoopClock clock;
  for (auto _ : state) {
    pl.prune(fx.sys, fx.nl, threads);
    benchmark::ClobberMemory();
  }
  const double pairs = static_cast<double>(fx.nl.pair_count());
  clock.report(state, "particle", static_cast<double>(n), threads);
  state.counters["ns_per_pair"] = clock.ns_per(state, pairs);
  state.counters["pruned_fraction"] = static_cast<double>(pl.pair_count()) / pairs;
}

template <bool Friction>
void forces_full_case(benchmark::State& state, std::size_t n, int threads, bool sorted) {
  const PairFixture& fx = pair_fixture(n, sorted);
  System sys = fx.sys;
  const NeighbourList& nl = fx.nl;
  const FullList full = mirror(nl, sys.grains.size());
  ForceBuffers buf;
  time_forces(state, n, threads, static_cast<double>(nl.pair_count()), [&] {
    return compute_forces_full(sys, nl, full, buf, threads, Kernel{Friction, true, false});
  });
}

void add(const std::string& name, void (*fn)(benchmark::State&, std::size_t, int, bool), std::size_t n,
         int threads, bool sorted) {
  benchmark::RegisterBenchmark(case_name(name, n, threads).c_str(), fn, n, threads, sorted)
      ->MeasureProcessCPUTime()
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.3);
}

}  // namespace

void register_pair_benchmarks() {
  for (const std::size_t n : kGrainCounts)
    for (const int t : kThreadCounts) {
      add("forces/friction", forces_case<true>, n, t, true);
      add("forces/frictionless", forces_case<false>, n, t, true);
      add("forces/friction_unbooked", forces_case<true, false, false>, n, t, true);
      add("forces_pruned/friction", forces_pruned_case<true>, n, t, true);
      add("forces_pruned/frictionless", forces_pruned_case<false>, n, t, true);
      add("prune", prune_case, n, t, true);
    }
  // The step guard's extra work in the kernel (closing rates and stiffnesses), one thread.
  for (const std::size_t n : kGrainCounts)
    add("forces/friction_guard", forces_case<true, true, true>, n, 1, true);
  // Locality: the frictional kernel on unsorted storage, middle density only.
  for (const int t : kThreadCounts)
    add("forces_unsorted/friction", forces_case<true>, kGrainCounts[1], t, false);
  // The alternative to per-thread accumulators.
  for (const std::size_t n : kGrainCounts)
    for (const int t : kThreadCounts) {
      add("forces_full/friction", forces_full_case<true>, n, t, true);
      add("forces_full/frictionless", forces_full_case<false>, n, t, true);
    }
}

}  // namespace imd::bench
