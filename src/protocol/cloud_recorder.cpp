#include "intrudermd/protocol/cloud_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "intrudermd/analysis/cloud_table.hpp"
#include "intrudermd/io/output_file.hpp"
#include "intrudermd/observables/observables.hpp"

namespace imd {

CloudRecorder::CloudRecorder(const Scene& s)
    : scene_(s),
      every_(std::max<std::int64_t>(1, std::llround(s.cloud_interval / s.dt))),
      sums_(cloud_grid(s)) {}

void CloudRecorder::record(const Simulation& sim, std::int64_t step) {
  if (step % every_ != 0 || sim.time() < scene_.steady_start - 1e-9) return;
  const System& sys = sim.system();
  std::vector<std::uint8_t> touching;
  const std::vector<CloudContact> contacts = touching_pairs(sys, sim.neighbours(), touching);
  add_cloud_sample(sys, contacts, touching, grain_com_velocity(sys), sums_);
}

void CloudRecorder::write(const std::string& path) const {
  write_file_atomically(path, cloud_seed_csv(scene_, sums_));
}

CloudRecord CloudRecorder::record() const { return {true, sums_.samples, sums_.sum}; }

}  // namespace imd
