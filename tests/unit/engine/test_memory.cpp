// Memory: what the engine holds per particle, and that a second thread adds no per-particle copy:
// only its imports (the pairs it computes for its own grains across the threads' boundary).
#include <gtest/gtest.h>

#include "intrudermd/engine/memory.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

namespace {

struct Held {
  std::size_t total, scratch_bytes, list_entries, scratch_entries, imports;
};

Held held(int threads) {
  imd::System s = imd::test::random_fluid(0.3, {16.0, 12.0, 12.0}, 0.1, 11, 3.0);
  imd::StepParams p;
  p.threads = threads;
  p.xi = 0.0;
  imd::Simulation sim(std::move(s), p);
  sim.advance(300);  // a few builds: the buffers at their working sizes
  std::size_t rows = 0, bytes = 0;
  for (const auto& r : sim.neighbours().scratch) rows += r.size(), bytes += imd::capacity_bytes(r);
  const std::size_t n = sim.system().grains.size();
  (void)n;
  return {sim.heap_bytes(), bytes, sim.neighbours().list.size(), rows, sim.neighbours().import_owner.size()};
}

TEST(Memory, PerParticleBytesAndOnlyAccumulatorsPerThread) {
  imd::System probe = imd::test::random_fluid(0.3, {16.0, 12.0, 12.0}, 0.1, 11, 3.0);
  const double n = static_cast<double>(probe.grains.size());
  const Held one = held(1), two = held(2);
  // At least the 15 double arrays of the grains and their 4 int arrays, the positions at the last
  // build, and the 3 frictional-force arrays: 18 + 3 doubles + 4 ints = 184 bytes a grain; and
  // the list with its owners, 8 bytes an entry.
  EXPECT_GE(static_cast<double>(one.total), 184.0 * n + 8.0 * static_cast<double>(one.list_entries));
  // A second thread adds its imports: 8 bytes each in the list, up to as much again in the
  // build's scratch, either at up to twice its size in capacity; and a few per-thread counters
  // (< 1 kB). Nothing per particle: the 9 accumulator slices it once had (72 bytes a grain) are
  // gone, and the imports are a fraction of the pairs.
  const double imports = static_cast<double>(two.imports);
  const double extra = (static_cast<double>(two.total) - static_cast<double>(two.scratch_bytes)) -
                       (static_cast<double>(one.total) - static_cast<double>(one.scratch_bytes));
  EXPECT_EQ(one.imports, 0u);
  EXPECT_GT(two.imports, 0u);
  EXPECT_GE(extra, 8.0 * imports);
  EXPECT_LE(extra, 32.0 * imports + 1024.0);
  EXPECT_LT(imports, 0.25 * static_cast<double>(two.list_entries));
  std::printf("  a second thread: %.1f bytes/grain, %.0f imports (%.1f%% of the pairs)\n", extra / n, imports,
              100.0 * imports / static_cast<double>(two.list_entries));
  // The candidate rows are split between the threads, not copied: the two threads' rows hold
  // about what one thread's did (each row buffer is sized for its thread's candidates).
  EXPECT_GE(one.scratch_entries, one.list_entries);
  EXPECT_LE(static_cast<double>(two.scratch_entries), 1.25 * static_cast<double>(one.scratch_entries));
  std::printf("  N %.0f: %.0f bytes/grain (1 thread), %.0f (2 threads), list %.1f entries/grain\n", n,
              one.total / n, two.total / n, one.list_entries / n);
}

}  // namespace
