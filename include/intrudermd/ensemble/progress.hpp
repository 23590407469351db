#pragma once
// Progress of a batch of work units (the seeds of an ensemble, the tasks of a sweep) as one line on
// stderr: units done, the share of the simulated particle-steps reached, the rate of this session
// and the time left. A unit's first report is where it starts in this session (a resumed seed
// starts at its checkpoint), so the rate and the ETA count only the work done and left now, not
// what an earlier session did. On a terminal the line is rewritten twice a second; in a log (a
// Slurm task's output) a full line is written every `interval` seconds.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

namespace imd {

struct ProgressUnit {
  double t_begin = 0.0, t_end = 0.0;  // simulated-time range (the elastic phase starts below 0)
  double dt = 1.0;                    // time step
  double particles = 0.0;
  double work() const { return (t_end - t_begin) / dt * particles; }  // particle-steps
};

class Progress {
 public:
  Progress(std::string what, std::vector<ProgressUnit> units, double interval, bool quiet);
  void update(std::size_t unit, double t);  // the unit has reached simulated time t
  void done(std::size_t unit);              // finished now, or (never reported) done before
  void finish();                            // the last line

  // The numbers of the line (for tests): share of all work done, this session's particle-steps
  // per second, seconds left (negative: unknown yet).
  struct Figures {
    std::size_t done = 0, units = 0;
    double fraction = 0.0, rate = 0.0, eta = -1.0;
  };
  Figures figures(double wall) const;

 private:
  void print(bool force);

  std::string what_;
  std::vector<ProgressUnit> units_;
  std::vector<double> reached_, baseline_;  // simulated time; baseline < -inf: not reported yet
  std::vector<bool> done_;
  double interval_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_, last_{};
  mutable std::mutex m_;
};

}  // namespace imd
