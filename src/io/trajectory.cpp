#include "intrudermd/io/trajectory.hpp"

#include <filesystem>
#include <fstream>
#include <limits>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/base/errors.hpp"

namespace imd {

namespace {

// The value of `key=` on a frame's comment line (bare, as this program writes it).
std::string header_value(const std::string& line, const std::string& key) {
  const std::string k = " " + key + "=";
  const std::size_t p = line.find(k);
  if (p == std::string::npos) return {};
  const std::size_t b = p + k.size();
  return line.substr(b, line.find(' ', b) - b);
}

}  // namespace

Trajectory::~Trajectory() {
  if (f_) std::fclose(f_);
}

Trajectory Trajectory::create(const std::string& path) {
  Trajectory t;
  t.path_ = path;
  t.f_ = std::fopen(path.c_str(), "w");
  if (!t.f_) throw IoError(path + ": cannot write the trajectory");
  return t;
}

Trajectory Trajectory::resume(const std::string& path, std::int64_t step, std::size_t expected,
                              std::string& note) {
  if (!std::filesystem::exists(path))
    throw CheckpointError(path + ": missing, but the checkpoint has " + std::to_string(expected) +
                          " frames in it; rerun this seed");
  std::uint64_t keep = 0;
  std::size_t kept = 0, cut = 0;
  {
    std::ifstream in(path, std::ios::binary);
    std::string line, header;
    while (true) {
      if (!std::getline(in, line)) break;
      const std::size_t n = std::strtoull(line.c_str(), nullptr, 10);
      if (n == 0 || !std::getline(in, header)) break;
      std::size_t rows = 0;
      while (rows < n && in.ignore(std::numeric_limits<std::streamsize>::max(), '\n')) ++rows;
      const bool complete = rows == n && !in.eof();
      const std::string s = header_value(header, "step");
      const long long at = s.empty() ? -1 : std::strtoll(s.c_str(), nullptr, 10);
      if (!complete || s.empty() || at > step) {
        // The frames after the checkpoint, and a frame torn by a kill, are redone.
        cut += complete;
        if (!complete) break;
        continue;
      }
      if (cut > 0) break;  // a kept frame after a cut one: not this run's file
      keep = static_cast<std::uint64_t>(in.tellg());
      ++kept;
    }
  }
  if (kept != expected)
    throw CheckpointError(path + ": holds " + std::to_string(kept) +
                          " frame(s) up to the checkpoint's step " + std::to_string(step) +
                          ", the checkpoint expects " + std::to_string(expected) +
                          ": the trajectory was truncated or replaced; rerun this seed");
  std::error_code ec;
  std::filesystem::resize_file(path, keep, ec);
  if (ec) throw IoError(path + ": cannot cut the frames after the checkpoint: " + ec.message());
  note = cut == 0   ? ""
         : cut == 1 ? "1 trajectory frame written after it is redone"
                    : std::to_string(cut) + " trajectory frames written after it are redone";
  Trajectory t;
  t.path_ = path;
  t.f_ = std::fopen(path.c_str(), "a");
  if (!t.f_) throw IoError(path + ": cannot append to the trajectory");
  return t;
}

void Trajectory::write(const System& sys, double time, std::int64_t step, const StateInfo& info) {
  StateInfo header = info;
  header["Time"] = exact_number(time);
  header["step"] = std::to_string(step);
  write_frame(f_, path_, sys, header);
  if (std::fflush(f_) != 0 || std::ferror(f_)) throw IoError(path_ + ": write failed (disk full?)");
}

void Trajectory::close() {
  if (!f_) return;
  const bool bad = std::fflush(f_) != 0 || std::ferror(f_);
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (bad || !closed) throw IoError(path_ + ": write failed (disk full?)");
}

}  // namespace imd
