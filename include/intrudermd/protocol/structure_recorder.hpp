#pragma once
// The structure of the grains against time, recorded beside a seed's series only when the scene's
// [structure] section asks for it (docs/design/structure.md): the grains' mean-square
// displacement since t = 0 in their centre-of-mass frame, alpha2 and F_s(2 pi / R1, t) at
// log-spaced and linear sample times (seed_NNN_msd.csv), and the bond order from t = 0 at a
// fixed interval (seed_NNN_crystal.csv). Each row is flushed as it is written; a checkpoint holds
// the reference positions and the files' lengths, so that a resumed run cuts what was written
// after it and writes the same bytes again.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "intrudermd/base/byte_io.hpp"
#include "intrudermd/io/output_file.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/observables/displacement.hpp"

namespace imd {

// The production steps at which the MSD is sampled in a run of `total` steps: `per_decade`
// log-spaced steps per decade from step 1 up to `per_interval` (rounded to whole steps, each kept
// once), then every multiple of `per_interval`. Empty when per_interval is 0 (off).
std::vector<std::int64_t> msd_sample_steps(std::int64_t per_interval, std::int64_t per_decade,
                                           std::int64_t total);

class StructureRecorder {
 public:
  // Whether the scene asks for any of it (otherwise no recorder exists and nothing is paid).
  static bool wanted(const Scene& s) { return s.msd_interval > 0.0 || s.crystal_interval > 0.0; }
  // A new recording of seed `index` in `dir` for a run of `total` steps from the t = 0 state `sys`
  // (the reference of the displacements): the files with their header lines.
  StructureRecorder(const Scene& s, std::int64_t total, const std::string& dir, std::size_t index,
                    const System& sys);
  // The recording of a run resumed from its checkpoint, `saved` standing at what save() wrote:
  // the rows written after the checkpoint are cut (they are redone).
  StructureRecorder(const Scene& s, std::int64_t total, const std::string& dir, std::size_t index,
                    ByteReader& saved);

  // Steps from `step` to the next sample, at most `otherwise`.
  std::int64_t steps_to_sample(std::int64_t step, std::int64_t otherwise) const;
  // Writes the rows due at production step `step` (time t), if any.
  void record(const System& sys, double t, std::int64_t step);
  // The reference and the files' lengths now, for a checkpoint.
  void save(ByteWriter& w);
  void close();
  // Closes the files unchecked, after a failure elsewhere (the first failure is the one reported).
  void abandon();

 private:
  StructureRecorder(const Scene& s, std::int64_t total, const std::string& dir, std::size_t index);
  void record_msd(const System& sys, double t);
  void record_crystal(const System& sys, double t);

  std::vector<std::int64_t> msd_steps_;
  std::int64_t crystal_every_ = 0;  // steps between bond-order rows (0: off)
  double k_ = 0.0;                  // F_s's wave number, 2 pi / R1
  double rc_ = 0.0;                 // the bond order's neighbour distance, 1.3 R1
  std::string msd_path_, crystal_path_;
  GrainReference ref_;
  std::optional<OutputStream> msd_, crystal_;
};

}  // namespace imd
