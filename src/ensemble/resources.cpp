#include "intrudermd/ensemble/resources.hpp"

#include <omp.h>
#include <sched.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include "intrudermd/base/errors.hpp"

namespace fs = std::filesystem;

namespace imd {

namespace {

// A number read from the first word of a file (false: no file, "max" or not a number).
bool read_number(const fs::path& file, double& value) {
  std::ifstream in(file);
  std::string word;
  if (!(in >> word) || word == "max") return false;
  char* end = nullptr;
  value = std::strtod(word.c_str(), &end);
  return end != word.c_str() && *end == '\0';
}

// The cgroup paths of this process: (controller list, path) per line of /proc/self/cgroup.
std::vector<std::pair<std::string, std::string>> own_cgroups() {
  std::vector<std::pair<std::string, std::string>> out;
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    const auto a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    out.emplace_back(line.substr(a + 1, b - a - 1), line.substr(b + 1));
  }
  return out;
}

// The smallest limit in `file` from the process's own cgroup up to the root of `mount` (a parent's
// limit binds its children). In a container the path may be relative to another root: then only
// the levels that exist are read.
void tightest(const fs::path& mount, const std::string& path, const std::string& file, double unlimited_above,
              MemoryLimit& best) {
  fs::path p = mount / fs::path(path).relative_path();
  for (;;) {
    double v = 0.0;
    if (read_number(p / file, v) && v > 0.0 && v < unlimited_above && (best.bytes == 0.0 || v < best.bytes)) {
      best.bytes = v;
      best.source = "the cgroup's " + file + " (" + (p / file).string() + ")";
    }
    if (p == mount || !p.has_parent_path() || p.parent_path() == p) break;
    p = p.parent_path();
  }
}

double env_number(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return 0.0;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  return end != v ? x : 0.0;
}

std::string gigabytes(double b) {
  char t[32];
  if (b < 1e9)
    std::snprintf(t, sizeof t, "%.0f MB", b / 1e6);
  else if (b < 1e12)
    std::snprintf(t, sizeof t, "%.1f GB", b / 1e9);
  else
    std::snprintf(t, sizeof t, "%.3g TB", b / 1e12);
  return t;
}

}  // namespace

MemoryLimit memory_limit() {
  MemoryLimit best;
  auto consider = [&best](double bytes, const std::string& source) {
    if (bytes > 0.0 && (best.bytes == 0.0 || bytes < best.bytes)) best = {bytes, source};
  };
  for (const auto& [controllers, path] : own_cgroups()) {
    if (controllers.empty()) tightest("/sys/fs/cgroup", path, "memory.max", 1e18, best);  // v2
    std::stringstream list(controllers);
    for (std::string c; std::getline(list, c, ',');)
      if (c == "memory") tightest("/sys/fs/cgroup/memory", path, "memory.limit_in_bytes", 1e18, best);  // v1
  }
  // Slurm gives megabytes (its default unit).
  if (const double mb = env_number("SLURM_MEM_PER_NODE"); mb > 0.0)
    consider(mb * 1048576.0,
             "the Slurm job's SLURM_MEM_PER_NODE (" + std::to_string(static_cast<long long>(mb)) + " MB)");
  if (const double mb = env_number("SLURM_MEM_PER_CPU"); mb > 0.0) {
    double cpus = env_number("SLURM_CPUS_ON_NODE");
    if (cpus <= 0.0) cpus = std::max(1.0, env_number("SLURM_CPUS_PER_TASK"));
    consider(mb * cpus * 1048576.0, "the Slurm job's SLURM_MEM_PER_CPU x CPUs (" +
                                        std::to_string(static_cast<long long>(mb)) + " MB x " +
                                        std::to_string(static_cast<long long>(cpus)) + ")");
  }
  {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kb = 0.0;
    std::string unit;
    while (in >> key >> kb >> unit)
      if (key == "MemAvailable:")
        consider(kb * 1024.0, "the machine's available memory (MemAvailable in /proc/meminfo)");
  }
  return best;
}

double seed_memory_bytes(const Scene& s, int threads) {
  // Peak resident set of one-seed runs (/usr/bin/time -v, 1 and 2 threads, N = 5e3 to 3e5, phi
  // 0.1 to 0.45, with checkpoints) fitted by: the program, per particle a part that grows with the
  // density (the neighbour list's pairs), per cell of the grid (its stencils), per particle and
  // thread (build scratch); within 7% of every measured peak, 10% added (docs/design/resources.md).
  constexpr double kProgram = 6.2e6, kPerParticle = 229.0, kPerParticlePhi = 1204.0, kPerCell = 686.0,
                   kPerParticleThread = 6.0, kMargin = 1.1;
  const double n = static_cast<double>(s.grain_count()) + 1.0;
  const double reach = s.shell + s.skin;  // the cell grid's edge
  double cells = 1.0;
  for (double L : s.box) cells *= std::max(1.0, std::floor(L / reach));
  return kMargin * (kProgram + n * (kPerParticle + kPerParticlePhi * s.actual_phi()) + kPerCell * cells +
                    kPerParticleThread * n * std::max(1, threads));
}

BarrierWait barrier_wait(const char* wait_policy, const char* spin_count) {
  const auto trimmed = [](const char* v) {
    std::string t(v);
    const auto b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  };
  if (spin_count) {
    std::string c = trimmed(spin_count);
    std::transform(c.begin(), c.end(), c.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (c == "infinite" || c == "infinity") return BarrierWait::Spin;
    char* end = nullptr;
    const double n = std::strtod(c.c_str(), &end);
    // libgomp takes a count with an optional k, M, G or T multiplier; it ignores what it cannot read.
    if (!c.empty() && end != c.c_str() && (*end == '\0' || std::strchr("kKmMgGtT", *end)))
      return n > 0.0 ? BarrierWait::Spin : BarrierWait::Sleep;
  }
  if (wait_policy) {
    std::string w = trimmed(wait_policy);
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (w == "passive") return BarrierWait::Sleep;
  }
  return BarrierWait::Spin;
}

BarrierWait barrier_wait() {
  return barrier_wait(std::getenv("OMP_WAIT_POLICY"), std::getenv("GOMP_SPINCOUNT"));
}

int available_cores() {
  // With OMP_PLACES or OMP_PROC_BIND set, libgomp binds the initial thread to its first place as
  // the program starts, so the affinity mask then names one core; the threads run on the union of
  // the places, which libgomp drew from the mask it started with.
  int cores = 0;
  if (const int places = omp_get_num_places(); places > 0) {
    std::set<int> cpus;
    for (int p = 0; p < places; ++p) {
      std::vector<int> ids(static_cast<std::size_t>(std::max(0, omp_get_place_num_procs(p))));
      omp_get_place_proc_ids(p, ids.data());
      cpus.insert(ids.begin(), ids.end());
    }
    cores = static_cast<int>(cpus.size());
  } else {
    cpu_set_t set;
    CPU_ZERO(&set);
    cores = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
  }
  // A CPU quota (cgroup v2 cpu.max "quota period", v1 cfs_quota_us / cfs_period_us) caps what the
  // affinity mask allows.
  for (const auto& [controllers, path] : own_cgroups()) {
    double quota = 0.0, period = 0.0;
    if (controllers.empty()) {
      std::ifstream in(fs::path("/sys/fs/cgroup") / fs::path(path).relative_path() / "cpu.max");
      std::string q;
      if (in >> q >> period && q != "max") quota = std::strtod(q.c_str(), nullptr);
    } else if (controllers.find("cpu") != std::string::npos) {
      for (const char* mount : {"/sys/fs/cgroup/cpu", "/sys/fs/cgroup/cpu,cpuacct"}) {
        const fs::path dir = fs::path(mount) / fs::path(path).relative_path();
        if (read_number(dir / "cpu.cfs_quota_us", quota) && read_number(dir / "cpu.cfs_period_us", period))
          break;
        quota = 0.0;
      }
    }
    if (quota > 0.0 && period > 0.0)
      cores = std::min(cores, std::max(1, static_cast<int>(std::ceil(quota / period))));
  }
  return std::max(1, cores);
}

void check_resources(const std::vector<Scene>& scenes, int threads, int jobs, int cores, bool oversubscribe,
                     const MemoryLimit& limit) {
  threads = std::max(1, threads);
  jobs = std::max(1, jobs);
  if (!oversubscribe && static_cast<long long>(threads) * jobs > cores)
    throw InputError("--threads " + std::to_string(threads) + " x --jobs " + std::to_string(jobs) + " = " +
                     std::to_string(static_cast<long long>(threads) * jobs) + " threads exceed the " +
                     std::to_string(cores) +
                     " cores this process may use; lower them, or pass --oversubscribe "
                     "to run them anyway (slower; the thread count is part of the result's identity and is "
                     "never changed for you)");
  if (limit.bytes <= 0.0 || scenes.empty()) return;
  double largest = 0.0;
  for (const Scene& s : scenes) largest = std::max(largest, seed_memory_bytes(s, threads));
  const double need = largest * jobs;
  if (need > limit.bytes) {
    const Scene& s = *std::max_element(scenes.begin(), scenes.end(), [&](const Scene& a, const Scene& b) {
      return seed_memory_bytes(a, threads) < seed_memory_bytes(b, threads);
    });
    throw InputError("the run needs about " + gigabytes(need) + " of memory (" + std::to_string(jobs) +
                     " seed(s) at a time of " + std::to_string(s.grain_count()) + " grains, " +
                     gigabytes(largest) + " each) but " + limit.source + " allows " + gigabytes(limit.bytes) +
                     "; run fewer seeds at a time (--jobs), or a smaller box or grains.phi");
  }
}

}  // namespace imd
