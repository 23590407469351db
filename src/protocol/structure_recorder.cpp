#include "intrudermd/protocol/structure_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/state_file.hpp"
#include "intrudermd/observables/structure.hpp"
#include "intrudermd/protocol/protocol.hpp"

namespace imd {

namespace {

std::int64_t steps_of(double interval, double dt) {
  return interval > 0.0 ? std::max<std::int64_t>(1, std::llround(interval / dt)) : 0;
}

// The file at `path` cut back to the `bytes` its checkpoint recorded, opened for appending; a file
// shorter than that was truncated or replaced since, and is refused.
void reopen_at(std::optional<OutputStream>& file, const std::string& path, std::uint64_t bytes) {
  const std::uint64_t size = std::filesystem::exists(path) ? std::filesystem::file_size(path) : 0;
  if (size < bytes)
    throw CheckpointError(path + ": shorter (" + std::to_string(size) + " bytes) than its checkpoint says (" +
                          std::to_string(bytes) + "): the file was truncated or replaced; rerun this seed");
  std::filesystem::resize_file(path, bytes);
  file.emplace(path, true);
}

std::uint64_t length(std::optional<OutputStream>& file) {
  return file ? static_cast<std::uint64_t>(file->tell()) : 0;
}

}  // namespace

std::vector<std::int64_t> msd_sample_steps(std::int64_t per_interval, std::int64_t per_decade,
                                           std::int64_t total) {
  std::vector<std::int64_t> steps;
  if (per_interval <= 0) return steps;
  const std::int64_t log_end = std::min(per_interval, total + 1);
  for (std::int64_t j = 0; per_decade > 0; ++j) {
    const std::int64_t s = std::llround(std::pow(10.0, static_cast<double>(j) / per_decade));
    if (s >= log_end) break;
    if (steps.empty() || s > steps.back()) steps.push_back(s);
  }
  for (std::int64_t s = per_interval; s <= total; s += per_interval) steps.push_back(s);
  return steps;
}

StructureRecorder::StructureRecorder(const Scene& s, std::int64_t total, const std::string& dir,
                                     std::size_t index)
    : msd_steps_(msd_sample_steps(steps_of(s.msd_interval, s.dt), s.msd_per_decade, total)),
      crystal_every_(steps_of(s.crystal_interval, s.dt)),
      k_(2.0 * std::numbers::pi / s.core),
      rc_(1.3 * s.core),
      msd_path_(seed_path(dir, index, "_msd.csv")),
      crystal_path_(seed_path(dir, index, "_crystal.csv")) {}

StructureRecorder::StructureRecorder(const Scene& s, std::int64_t total, const std::string& dir,
                                     std::size_t index, const System& sys)
    : StructureRecorder(s, total, dir, index) {
  // The header is the first line; the frame and the units are in run.json (structure_ensemble.cpp).
  if (s.msd_interval > 0.0) {
    ref_ = grain_reference(sys);
    msd_.emplace(msd_path_, false);
    msd_->print("t,msd,msd_x,alpha2,F_s\n");
    msd_->flush();
  }
  if (crystal_every_ > 0) {
    crystal_.emplace(crystal_path_, false);
    crystal_->print("t,q6,solid_fraction,neighbours\n");
    crystal_->flush();
  }
}

StructureRecorder::StructureRecorder(const Scene& s, std::int64_t total, const std::string& dir,
                                     std::size_t index, ByteReader& saved)
    : StructureRecorder(s, total, dir, index) {
  const auto msd_bytes = saved.get<std::uint64_t>();
  const auto crystal_bytes = saved.get<std::uint64_t>();
  saved.get(ref_.position);
  saved.get(ref_.com);
  if (s.msd_interval > 0.0) reopen_at(msd_, msd_path_, msd_bytes);
  if (crystal_every_ > 0) reopen_at(crystal_, crystal_path_, crystal_bytes);
}

std::int64_t StructureRecorder::steps_to_sample(std::int64_t step, std::int64_t otherwise) const {
  std::int64_t n = otherwise;
  const auto next = std::upper_bound(msd_steps_.begin(), msd_steps_.end(), step);
  if (next != msd_steps_.end()) n = std::min(n, *next - step);
  if (crystal_every_ > 0) n = std::min(n, crystal_every_ - step % crystal_every_);
  return n;
}

void StructureRecorder::record(const System& sys, double t, std::int64_t step) {
  if (msd_ && std::binary_search(msd_steps_.begin(), msd_steps_.end(), step)) record_msd(sys, t);
  if (crystal_ && step % crystal_every_ == 0) record_crystal(sys, t);
}

void StructureRecorder::record_msd(const System& sys, double t) {
  const DisplacementMoments m = displacement_moments(grain_displacements(sys, ref_), k_);
  msd_->print("%s,%.9g,%.9g,%.9g,%.9g\n", exact_number(t).c_str(), m.msd, m.msd_x, m.alpha2, m.fs);
  msd_->flush();
}

void StructureRecorder::record_crystal(const System& sys, double t) {
  const BondOrder b = bond_order(sys, rc_);
  crystal_->print("%s,%.9g,%.9g,%.9g\n", exact_number(t).c_str(), b.q6, b.solid_fraction, b.neighbours);
  crystal_->flush();
}

void StructureRecorder::save(ByteWriter& w) {
  w.put<std::uint64_t>(length(msd_));
  w.put<std::uint64_t>(length(crystal_));
  w.put(ref_.position);
  w.put(ref_.com);
}

void StructureRecorder::close() {
  if (msd_) msd_->close();
  if (crystal_) crystal_->close();
}

void StructureRecorder::abandon() {
  msd_.reset();
  crystal_.reset();
}

}  // namespace imd
