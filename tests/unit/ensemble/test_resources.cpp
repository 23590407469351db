// Threads and memory against the machine, before a run starts: refused with the numbers, never
// changed behind the user's back.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/ensemble/resources.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

using namespace imd;

namespace {

std::string refusal(const std::vector<Scene>& scenes, int threads, int jobs, int cores, bool over,
                    const MemoryLimit& limit) {
  try {
    check_resources(scenes, threads, jobs, cores, over, limit);
  } catch (const InputError& e) { return e.what(); }
  return "";
}

}  // namespace

TEST(Resources, MoreThreadsThanCoresAreRefusedUnlessAskedFor) {
  const Scene s = default_scene();
  const MemoryLimit none;
  const std::string m = refusal({s}, 4096, 1, 2, false, none);
  EXPECT_NE(m.find("--threads 4096 x --jobs 1 = 4096 threads exceed the 2 cores"), std::string::npos) << m;
  EXPECT_NE(m.find("--oversubscribe"), std::string::npos) << m;
  EXPECT_NE(refusal({s}, 1, 3, 2, false, none), "");  // jobs count too
  EXPECT_EQ(refusal({s}, 2, 1, 2, false, none), "");
  EXPECT_EQ(refusal({s}, 1, 2, 2, false, none), "");
  EXPECT_EQ(refusal({s}, 4096, 1, 2, true, none), "");
  EXPECT_GE(available_cores(), 1);
}

TEST(Resources, MemoryBeyondTheLimitIsRefusedNamingBoth) {
  Scene s = default_scene();
  s.box = {60.0, 60.0, 60.0};
  s.phi = 0.3;
  const double one = seed_memory_bytes(s, 1);
  const MemoryLimit limit{3.5 * one, "the test's limit"};
  EXPECT_EQ(refusal({s}, 1, 3, 8, false, limit), "");
  const std::string m = refusal({s}, 1, 4, 8, false, limit);
  EXPECT_NE(m.find("the run needs about "), std::string::npos) << m;
  EXPECT_NE(m.find("4 seed(s) at a time of " + std::to_string(s.grain_count()) + " grains"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("the test's limit allows"), std::string::npos) << m;
  // The largest scene of a sweep decides.
  Scene big = s;
  big.box = {120.0, 120.0, 120.0};
  EXPECT_NE(refusal({s, big}, 1, 1, 8, false, limit), "");
}

// The estimate covers what the engine really holds (its heap arrays, measured by capacity), and
// grows with N, the density and the box as the measured peaks do.
TEST(Resources, EstimateCoversTheEnginesArrays) {
  const System sys = test::random_fluid(0.3, {24.0, 24.0, 24.0}, 0.1, 3, 3.0, 1.0);
  Scene s = default_scene();
  s.box = {24.0, 24.0, 24.0};
  s.phi = 0.0;
  s.count = static_cast<std::int64_t>(sys.grains.size());
  StepParams p;
  p.threads = 1;
  Simulation sim(sys, p);
  sim.advance(5);
  EXPECT_GT(seed_memory_bytes(s, 1), static_cast<double>(sim.heap_bytes()));
  Scene denser = s, larger = s;
  denser.count = s.count * 3 / 2;
  larger.box = {48.0, 48.0, 48.0};
  EXPECT_GT(seed_memory_bytes(denser, 1), seed_memory_bytes(s, 1));
  EXPECT_GT(seed_memory_bytes(larger, 1), seed_memory_bytes(s, 1));
}

TEST(Resources, SlurmMemoryIsALimit) {
  ::setenv("SLURM_MEM_PER_NODE", "1", 1);
  MemoryLimit m = memory_limit();
  EXPECT_DOUBLE_EQ(m.bytes, 1048576.0);
  EXPECT_NE(m.source.find("SLURM_MEM_PER_NODE"), std::string::npos) << m.source;
  ::unsetenv("SLURM_MEM_PER_NODE");
  ::setenv("SLURM_MEM_PER_CPU", "2", 1);
  ::setenv("SLURM_CPUS_ON_NODE", "3", 1);
  m = memory_limit();
  EXPECT_DOUBLE_EQ(m.bytes, 6.0 * 1048576.0);
  ::unsetenv("SLURM_MEM_PER_CPU");
  ::unsetenv("SLURM_CPUS_ON_NODE");
  m = memory_limit();
  EXPECT_GT(m.bytes, 6.0 * 1048576.0);  // the machine's (or the cgroup's) own limit
  EXPECT_FALSE(m.source.empty());
}
