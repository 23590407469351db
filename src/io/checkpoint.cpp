#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/io/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace imd {

namespace {

constexpr char kMagic[8] = {'I', 'M', 'D', 'C', 'K', 'P', 'T', '\n'};
// 2: StepParams::books, the list's thread imports; 3: crossing rows; 4: StepParams::prune_skin;
// 5: a step the guard takes up starts from its opening kick taken back wherever it follows (the
// same layout, but a version-4 state continues on other bits than the run that wrote it);
// 6: the books' guard ledger (EnergyBooks::guarded_turnover).
constexpr std::uint32_t kVersion = 6;

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string checkpoint_header(const std::string& kind, const std::string& payload) {
  ByteWriter head;
  head.put(kMagic);
  head.put(kVersion);
  head.put(kind);
  head.put<std::uint64_t>(payload.size());
  head.put(fnv1a(payload));
  return head.bytes();
}

void write_checkpoint(const std::string& path, const std::string& kind, const std::string& payload) {
  const std::string head = checkpoint_header(kind, payload);
  const std::string tmp = private_temporary(path);
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw IoError(path + ": cannot write the checkpoint: " + std::strerror(errno));
    errno = 0;
    bool ok = std::fwrite(head.data(), 1, head.size(), f) == head.size() &&
              std::fwrite(payload.data(), 1, payload.size(), f) == payload.size() && std::fflush(f) == 0 &&
              ::fsync(fileno(f)) == 0;
    const int err = errno;
    ok = std::fclose(f) == 0 && ok;
    if (!ok) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw IoError(path + ": writing the checkpoint failed: " + std::strerror(err ? err : errno) +
                    "; the previous one is kept");
    }
  }
  std::error_code ec;
  if (fs::exists(path)) fs::rename(path, path + ".prev", ec);
  fs::rename(tmp, path);
  const fs::path dir = fs::path(path).parent_path();
  fsync_path(dir.empty() ? "." : dir.string(), O_RDONLY | O_DIRECTORY);
}

ByteReader read_checkpoint(const std::string& path, const std::string& kind) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path + ": cannot read the checkpoint");
  std::ostringstream all;
  all << in.rdbuf();
  ByteReader r(all.str(), path);
  char magic[8];
  for (char& c : magic) c = r.get<char>();
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) r.fail("not an IntruderMD checkpoint");
  const auto version = r.get<std::uint32_t>();
  if (version != kVersion)
    r.fail("format version " + std::to_string(version) + ", this build reads " + std::to_string(kVersion));
  std::string got;
  r.get(got);
  if (got != kind) r.fail("a '" + got + "' checkpoint where a '" + kind + "' one was expected");
  const auto size = r.get<std::uint64_t>();
  const auto sum = r.get<std::uint64_t>();
  const std::size_t left = r.remaining();
  if (left < size)
    r.fail("truncated: " + std::to_string(left) + " of " + std::to_string(size) + " payload bytes");
  if (left > size) r.fail("longer than its header says");
  std::string payload = all.str().substr(all.str().size() - size);
  if (fnv1a(payload) != sum) r.fail("checksum mismatch: corrupted");
  return ByteReader(std::move(payload), path);
}

bool read_latest_checkpoint(const std::string& path, const std::string& kind, ByteReader& out,
                            std::string& note) {
  note.clear();
  const std::string prev = path + ".prev";
  const bool have = fs::exists(path), have_prev = fs::exists(prev);
  if (!have && !have_prev) return false;
  if (have) {
    try {
      out = read_checkpoint(path, kind);
      return true;
    } catch (const CheckpointError& e) {
      if (!have_prev) throw;
      note = std::string(e.what()) + "; using the previous one, " + prev;
    }
  }
  out = read_checkpoint(prev, kind);
  return true;
}

void remove_checkpoint(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
  fs::remove(path + ".prev", ec);
  const fs::path p(path);
  const std::string prefix = p.filename().string() + ".tmp.";
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::vector<fs::path> left;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) left.push_back(e.path());
  for (const auto& f : left) fs::remove(f, ec);
}

}  // namespace imd
