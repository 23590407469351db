#pragma once
// A seed's time series: the rows kept for its result, written to seed_NNN.csv as the run goes
// (each row flushed, so that a killed run keeps its rows up to the kill). A run resumed from its
// checkpoint cuts the rows written after the checkpoint; it writes them again.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "intrudermd/io/output_file.hpp"
#include "intrudermd/io/seed_result.hpp"
#include "intrudermd/engine/simulation.hpp"

namespace imd {

// The row of the state now. dy, dz are the intruder's transverse displacement since t = 0 in the
// grains' centre-of-mass frame (`grain_com0` and `intruder0`: the grains' centre of mass and the
// intruder, unwrapped, at t = 0). `booked`: the energy books are kept (integration.books = 1);
// without them the residual is nan.
SeriesRow measure_series_row(Simulation& sim, const Vec3& grain_com0, const Vec3& intruder0, bool booked);

class SeriesRecorder {
 public:
  // A new series at `path`: its header line.
  explicit SeriesRecorder(const std::string& path);
  // The series of a run resumed from its checkpoint at time `t_checkpoint`, which holds `rows`
  // and the file's length `bytes` when it was taken: the rows after those are cut (they are
  // redone); `note` says how many, up to what time.
  SeriesRecorder(const std::string& path, std::vector<SeriesRow> rows, std::uint64_t bytes,
                 double t_checkpoint, std::string& note);

  // Writes `row` to the file, flushed, and keeps it.
  void append(const SeriesRow& row);
  const std::vector<SeriesRow>& rows() const { return rows_; }
  std::vector<SeriesRow> take_rows() { return std::move(rows_); }
  // The file's length now: what a checkpoint records, for a resume to cut to.
  std::uint64_t bytes();
  // Closes the file, checked.
  void close();
  // Closes the file unchecked, after a failure elsewhere (the first failure is the one reported).
  void abandon() { csv_.reset(); }

 private:
  std::vector<SeriesRow> rows_;
  std::optional<OutputStream> csv_;
};

// The time of the last row of the series at `path` as written ("" when the file is missing or
// holds no row): how far a production run got before a resume of its elastic phase redoes it.
std::string last_series_time(const std::string& path);

}  // namespace imd
