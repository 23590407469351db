#pragma once
// Phase timers: wall time per phase of the step. Compiled out (zero cost) without
// INTRUDERMD_TIMERS, so they never distort a benchmark build that turns them off.
#include <array>
#include <chrono>
#include <string_view>

namespace imd {

enum class Phase : int { Force, Neighbour, Integrate, Noise, Count };

inline constexpr std::array<std::string_view, static_cast<int>(Phase::Count)> kPhaseNames = {
    "force", "neighbour", "integrate", "noise"};

struct PhaseTimers {
  std::array<double, static_cast<int>(Phase::Count)> seconds{};
  double total() const {
    double s = 0.0;
    for (double v : seconds) s += v;
    return s;
  }
};

// RAII timer for one phase.
class ScopedPhase {
 public:
#ifdef INTRUDERMD_TIMERS
  ScopedPhase(PhaseTimers& t, Phase p) : t_(t), p_(p), start_(std::chrono::steady_clock::now()) {}
  ~ScopedPhase() {
    t_.seconds[static_cast<int>(p_)] +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  PhaseTimers& t_;
  Phase p_;
  std::chrono::steady_clock::time_point start_;
#else
  ScopedPhase(PhaseTimers&, Phase) {}
#endif
};

}  // namespace imd
