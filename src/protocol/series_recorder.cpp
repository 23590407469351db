#include "intrudermd/protocol/series_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/io/state_file.hpp"

namespace imd {

namespace {

// Where a resumed run stands relative to what its CSV already holds: cuts the rows written after
// the checkpoint (they are redone) and says how much simulated time that is.
std::string rewind_series(const std::string& csv, std::uint64_t bytes, double t_checkpoint) {
  const std::uint64_t size = std::filesystem::exists(csv) ? std::filesystem::file_size(csv) : 0;
  if (size < bytes)
    throw CheckpointError(csv + ": shorter (" + std::to_string(size) + " bytes) than its checkpoint says (" +
                          std::to_string(bytes) + "): the series was truncated or replaced; rerun this seed");
  std::string tail;
  {
    std::ifstream in(csv, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(bytes));
    tail.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::filesystem::resize_file(csv, bytes);
  std::size_t rows = 0;
  double t_last = t_checkpoint;
  std::size_t line = 0;
  while (line < tail.size()) {
    const std::size_t end = tail.find('\n', line);
    if (end == std::string::npos) break;  // a torn last line: also cut
    t_last = std::strtod(tail.c_str() + line, nullptr);
    ++rows;
    line = end + 1;
  }
  std::ostringstream o;
  o << "resumed from its checkpoint at t = " << t_checkpoint << "; " << rows
    << " series rows written after it (up to t = " << t_last << ", " << std::max(0.0, t_last - t_checkpoint)
    << " time units) are redone";
  return o.str();
}

}  // namespace

SeriesRow measure_series_row(Simulation& sim, const Vec3& grain_com0, const Vec3& intruder0, bool booked) {
  const System& y = sim.system();
  SeriesRow row{};
  row.t = sim.time();
  if (y.intruder.present) {
    const Vec3 v = intruder_relative_velocity(y);
    const Vec3 p = y.intruder.unwrapped(y.box.L);
    row.vx = v[0], row.vy = v[1], row.vz = v[2];
    const Vec3 com = grain_com_position(y);
    row.dy = (p[1] - intruder0[1]) - (com[1] - grain_com0[1]);
    row.dz = (p[2] - intruder0[2]) - (com[2] - grain_com0[2]);
  }
  const GrainTemperature T = grain_temperature(y);
  row.T_trans = T.translational, row.T_rot = T.rotational;
  row.energy = sim.total_energy();
  row.residual = booked ? sim.books().residual(row.energy) : std::numeric_limits<double>::quiet_NaN();
  return row;
}

SeriesRecorder::SeriesRecorder(const std::string& path) {
  csv_.emplace(path, false);
  // The header is the first line; the frame and the units are in run.json (file_notes.cpp).
  csv_->print("t,V_x,V_y,V_z,dy,dz,T_trans,T_rot,E_total,E_residual\n");
}

SeriesRecorder::SeriesRecorder(const std::string& path, std::vector<SeriesRow> rows, std::uint64_t bytes,
                               double t_checkpoint, std::string& note)
    : rows_(std::move(rows)) {
  note = rewind_series(path, bytes, t_checkpoint);
  csv_.emplace(path, true);
}

void SeriesRecorder::append(const SeriesRow& row) {
  csv_->print("%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.12g,%.6g\n", exact_number(row.t).c_str(), row.vx,
              row.vy, row.vz, row.dy, row.dz, row.T_trans, row.T_rot, row.energy, row.residual);
  csv_->flush();
  rows_.push_back(row);
}

std::uint64_t SeriesRecorder::bytes() { return static_cast<std::uint64_t>(csv_->tell()); }

void SeriesRecorder::close() { csv_->close(); }

std::string last_series_time(const std::string& path) {
  if (!std::filesystem::exists(path)) return {};
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#' && line[0] != 't') last = line;
  return last.substr(0, last.find(','));
}

}  // namespace imd
