#include "intrudermd/protocol/prepared_cache.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/output_file.hpp"

namespace imd {

namespace {

// The checksum covers the file with its own value replaced by this placeholder.
constexpr const char* kField = " checksum=";
constexpr const char* kPlaceholder = "0000000000000000";

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

}  // namespace

std::string cache_entry_path(const std::string& cache_dir, const std::string& key) {
  if (cache_dir.empty()) return {};
  return (std::filesystem::path(cache_dir) / ("prep-" + hex(fnv1a(key)) + ".xyz")).string();
}

void write_cache_entry(const std::string& path, const System& sys, StateInfo info) {
  info["checksum"] = kPlaceholder;
  std::string text = state_text(sys, info);
  const std::size_t at = text.find(kField);
  std::size_t value = at + std::string(kField).size();
  if (text[value] == '"') ++value;
  text.replace(value, 16, hex(fnv1a(text)));
  write_file_atomically(path, text);
}

bool read_cache_entry(const std::string& path, const std::string& key, std::size_t grain_count, System& sys,
                      StateInfo& info, std::string& why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = "cannot be read";
    return false;
  }
  std::ostringstream all;
  all << in.rdbuf();
  std::string text = all.str();
  const std::size_t line2 = text.find('\n');
  const std::size_t end2 = line2 == std::string::npos ? line2 : text.find('\n', line2 + 1);
  const std::size_t at = line2 == std::string::npos ? line2 : text.find(kField, line2);
  if (at == std::string::npos || at > end2 || at + std::string(kField).size() + 16 > text.size()) {
    why = "it has no checksum";
    return false;
  }
  std::size_t value = at + std::string(kField).size();
  if (text[value] == '"') ++value;
  const std::string stored = text.substr(value, 16);
  text.replace(value, 16, kPlaceholder);
  if (hex(fnv1a(text)) != stored) {
    why = "checksum mismatch: the file was edited, truncated or torn";
    return false;
  }
  try {
    info = read_state(path, sys, grain_count);
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
  const auto k = info.find("prep_key");
  if (k == info.end() || k->second != key) {
    why = "it holds the state of other parameters";
    return false;
  }
  if (!info.count("msd") || !info.count("fluid")) {
    why = "its header lacks msd or fluid";
    return false;
  }
  return true;
}

}  // namespace imd
