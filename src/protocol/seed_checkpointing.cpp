#include "intrudermd/protocol/seed_checkpointing.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/base/stop_request.hpp"

namespace imd {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::int64_t SeedCheckpointing::until_poll(Phase phase, std::int64_t step, std::int64_t limit) {
  const auto now = std::chrono::steady_clock::now();
  if (chunk_steps > 0) {
    const double per_step = std::chrono::duration<double>(now - chunk_start).count() / chunk_steps;
    const double fit = per_step > 0.0 ? kPollSeconds / per_step : 2.0 * pace;
    // Grows at most twofold per chunk: one fast chunk (a cache-warm step) cannot make the next
    // one long.
    pace = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::min(fit, 2.0 * pace)), 1, kMaxChunk);
  }
  std::int64_t n = std::min(limit, pace);
  const std::int64_t stop = phase == Prep ? stop_prep : stop_run;
  if (stop > step) n = std::min(n, stop - step);
  n = std::max<std::int64_t>(1, n);
  chunk_start = now;
  chunk_steps = n;
  return n;
}

bool SeedCheckpointing::stop_now(Phase phase, std::int64_t step) {
  if (stop_requested()) {
    if (noticed_after < 0.0) noticed_after = seconds_since_stop_request();
    return true;
  }
  return step == (phase == Prep ? stop_prep : stop_run);
}

bool SeedCheckpointing::due(std::int64_t step) const {
  if (every_steps > 0 && step - last_step >= every_steps) return true;
  return every_wall > 0.0 && seconds_since(last) >= every_wall;
}

ByteWriter SeedCheckpointing::begin(Phase phase) const {
  ByteWriter w;
  w.put<std::uint32_t>(phase);
  w.put(fingerprint);
  return w;
}

void SeedCheckpointing::write(const ByteWriter& w, std::int64_t step) {
  const auto t0 = std::chrono::steady_clock::now();
  write_checkpoint(path, "seed", w.bytes());
  last = std::chrono::steady_clock::now();
  write_seconds = std::chrono::duration<double>(last - t0).count();
  last_step = step;
}

void SeedCheckpointing::interrupted(double t) const {
  const int sig = stop_signal();
  char timing[96] = "";
  if (sig && noticed_after >= 0.0)
    std::snprintf(timing, sizeof timing, " (seen %.3f s after the signal, checkpoint written in %.3f s)",
                  noticed_after, write_seconds);
  throw Interrupted("seed " + std::to_string(index) + " stopped " +
                    (sig ? "by signal " + std::to_string(sig) : std::string("as asked")) +
                    " at t = " + std::to_string(t) + timing + "; checkpoint " + path + " written");
}

int checkpoint_threads(const std::string& path) {
  try {
    ByteReader saved;
    std::string note;
    if (!read_latest_checkpoint(path, "seed", saved, note)) return 0;
    saved.get<std::uint32_t>();  // the phase
    std::string fingerprint;
    saved.get(fingerprint);
    // The fingerprint is the scene's TOML, then "\nindex=I threads=T init=PATH".
    const auto tail = fingerprint.rfind("\nindex=");
    const std::string key = " threads=";
    const auto at = tail == std::string::npos ? tail : fingerprint.find(key, tail);
    if (at == std::string::npos) return 0;
    return std::max(0, std::atoi(fingerprint.c_str() + at + key.size()));
  } catch (const std::exception&) { return 0; }
}

int first_checkpoint_threads(const std::vector<std::string>& paths) {
  for (const std::string& p : paths)
    if (const int t = checkpoint_threads(p); t > 0) return t;
  return 0;
}

}  // namespace imd
