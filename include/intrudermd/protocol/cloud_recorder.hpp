#pragma once
// A seed's cloud around the intruder (docs/design/cloud.md): every cloud.interval of simulated
// time from run.steady_start, one sample of the co-moving fields (cloud_fields.hpp) of the state
// between two steps, in a pass of its own that reads the system and its neighbour list and
// changes neither; the sums go into the seed's checkpoints and, at the end, into seed_NNN_cloud.csv
// and the seed's result. A scene with cloud.interval = 0 creates no recorder.
#include <cstdint>
#include <string>

#include "intrudermd/analysis/cloud_fields.hpp"
#include "intrudermd/base/byte_io.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/io/seed_result.hpp"

namespace imd {

class CloudRecorder {
 public:
  explicit CloudRecorder(const Scene& s);
  // Steps from production step `step` to the next sample time (a multiple of the interval).
  std::int64_t steps_to_sample(std::int64_t step) const { return every_ - step % every_; }
  // Samples the state of production step `step` when a sample falls on it.
  void record(const Simulation& sim, std::int64_t step);
  const CloudSums& sums() const { return sums_; }
  void save(ByteWriter& w) const { sums_.save(w); }
  void load(ByteReader& in) { sums_.load(in); }
  // seed_NNN_cloud.csv, written whole and atomically; the record for the seed's result.
  void write(const std::string& path) const;
  CloudRecord record() const;

 private:
  const Scene& scene_;
  std::int64_t every_;
  CloudSums sums_;
};

}  // namespace imd
