// Memory: what the engine holds per particle, and that a second thread adds only its force,
// torque and frictional-force accumulators (ForceBuffers' slices), no other per-particle copy.
#include <gtest/gtest.h>

#include "intrudermd/memory.hpp"
#include "intrudermd/simulation.hpp"
#include "support.hpp"

namespace {

struct Held {
  std::size_t total, scratch_bytes, list_entries, scratch_entries, stride;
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
  return {sim.heap_bytes(), bytes, sim.neighbours().list.size(), rows, imd::padded(n)};
}

TEST(Memory, PerParticleBytesAndOnlyAccumulatorsPerThread) {
  imd::System probe = imd::test::random_fluid(0.3, {16.0, 12.0, 12.0}, 0.1, 11, 3.0);
  const double n = static_cast<double>(probe.grains.size());
  const Held one = held(1), two = held(2);
  // At least the 15 double arrays of the grains and their 4 int arrays, the positions at the last
  // build, and the 3 frictional-force arrays: 18 + 3 doubles + 4 ints = 184 bytes a grain; and
  // the list with its owners, 8 bytes an entry.
  EXPECT_GE(static_cast<double>(one.total), 184.0 * n + 8.0 * static_cast<double>(one.list_entries));
  // A second thread adds its slices, 9 components of the padded length, 8 bytes each, and a few
  // per-thread counters (tally, reach: < 1 kB), besides the list build's candidate rows.
  const double slices = 9.0 * 8.0 * static_cast<double>(one.stride);
  const double extra = (static_cast<double>(two.total) - static_cast<double>(two.scratch_bytes)) -
                       (static_cast<double>(one.total) - static_cast<double>(one.scratch_bytes));
  EXPECT_GE(extra, slices);
  EXPECT_LE(extra, slices + 1024.0);
  // The candidate rows are split between the threads, not copied: the two threads' rows hold
  // about what one thread's did (each row buffer is sized for its thread's candidates).
  EXPECT_GE(one.scratch_entries, one.list_entries);
  EXPECT_LE(static_cast<double>(two.scratch_entries), 1.25 * static_cast<double>(one.scratch_entries));
  std::printf("  N %.0f: %.0f bytes/grain (1 thread), %.0f (2 threads), list %.1f entries/grain\n", n,
              one.total / n, two.total / n, one.list_entries / n);
}

}  // namespace
