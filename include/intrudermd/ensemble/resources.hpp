#pragma once
// What a run asks of the machine, checked before anything is allocated or written: its threads
// against the cores, its memory against the limit it runs under. The thread count is part of a
// result's identity (checkpoint and cache keys), so it is never changed behind the user's back:
// a request the machine cannot serve is refused with the numbers, or run as asked when the user
// says --oversubscribe.
#include <cstddef>
#include <string>
#include <vector>

#include "intrudermd/io/scene.hpp"

namespace imd {

// The memory a process may use and where that limit comes from.
struct MemoryLimit {
  double bytes = 0.0;
  std::string source;  // e.g. "the cgroup's memory.max (/sys/fs/cgroup/memory.max)"
};

// The tightest of: the cgroup's memory limit (v2 memory.max up the hierarchy, or v1
// memory.limit_in_bytes), the Slurm job's SLURM_MEM_PER_NODE or SLURM_MEM_PER_CPU x its CPUs on
// the node, and the machine's available memory (MemAvailable). bytes = 0 when none is known.
MemoryLimit memory_limit();

// Peak resident bytes of one seed of `s` on `threads` threads (the particle arrays, neighbour
// lists, force buffers, the preparation's copy and a checkpoint's buffer), calibrated against
// measured peaks (docs/design/resources.md).
double seed_memory_bytes(const Scene& s, int threads);

// Refuses (InputError, naming the numbers and the way out) `jobs` seeds at a time with `threads`
// threads each when jobs x threads exceeds `cores` unless `oversubscribe`, and when the largest
// of `scenes` run `jobs` at a time would not fit in `limit`.
void check_resources(const std::vector<Scene>& scenes, int threads, int jobs, int cores, bool oversubscribe,
                     const MemoryLimit& limit);

// The cores this process's threads may run on: OpenMP's places where they are set (OMP_PLACES,
// OMP_PROC_BIND), else its CPU affinity mask; a CPU quota of its cgroup caps either.
int available_cores();

// How OpenMP's threads wait at a barrier. The step meets two or three a step, and a thread that
// sleeps there wakes too late on a paravirtualised machine: at 12005 grains two such threads run
// at half the speed of one, two spinning threads at 1.47x (bench/results/wait_policy.txt).
enum class BarrierWait { Spin, Sleep };

// As libgomp reads it at start-up: GOMP_SPINCOUNT, where it is a number or "infinite", decides
// (0: sleep at once); otherwise OMP_WAIT_POLICY=passive sleeps and anything else spins first.
// The arguments are the two variables' values (nullptr: unset).
BarrierWait barrier_wait(const char* wait_policy, const char* spin_count);
// The same from this process's environment.
BarrierWait barrier_wait();

}  // namespace imd
