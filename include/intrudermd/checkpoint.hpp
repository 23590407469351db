#pragma once
// Checkpoints: everything a run needs to continue bit-identically, in a versioned, checksummed
// binary file. Numbers are stored as their bytes (no decimal round trip). A file is written to a
// temporary name, fsync'ed and renamed over the old one, which is kept as `<path>.prev`: a
// checkpoint torn by a crash or a full disk is refused on reading and the previous one is used.
#include <atomic>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "intrudermd/aligned.hpp"
#include "intrudermd/errors.hpp"

namespace imd {

// A checkpoint that cannot be used: wrong magic, version, kind, length or checksum.
struct CheckpointError : IoError {
  using IoError::IoError;
};


class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.append(p, sizeof(T));
  }
  template <class T, class A>
  void put(const std::vector<T, A>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf_.append(s);
  }
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class ByteReader {
 public:
  ByteReader() = default;
  ByteReader(std::string bytes, std::string source) : buf_(std::move(bytes)), source_(std::move(source)) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  template <class T>
  void get(T& v) { v = get<T>(); }
  template <class T, class A>
  void get(std::vector<T, A>& v) {
    const auto n = get<std::uint64_t>();
    if (n > (buf_.size() - pos_) / sizeof(T)) fail("array longer than the file");
    v.resize(n);
    std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
  }
  void get(std::string& s) {
    const auto n = get<std::uint64_t>();
    s.assign(take(n), n);
  }
  bool done() const { return pos_ == buf_.size(); }
  std::size_t remaining() const { return buf_.size() - pos_; }
  const std::string& source() const { return source_; }
  [[noreturn]] void fail(const std::string& why) const;

 private:
  const char* take(std::size_t n) {
    if (n > buf_.size() - pos_) fail("truncated payload");
    const char* p = buf_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::string buf_, source_;
  std::size_t pos_ = 0;
};

// FNV-1a over 64 bits: detects torn and corrupted files (not tampering); also names cache files.
std::uint64_t fnv1a(const std::string& s);

// The header a checkpoint file of `kind` starts with (magic, format version, kind, the payload's
// length and checksum); the payload follows it. For files written whole by other writers (a
// seed's result file) that read_checkpoint reads back.
std::string checkpoint_header(const std::string& kind, const std::string& payload);

// Writes `payload` as a checkpoint of `kind` (e.g. "seed") atomically; the file it replaces
// becomes `<path>.prev`.
void write_checkpoint(const std::string& path, const std::string& kind, const std::string& payload);

// Reads and verifies a checkpoint of `kind`. Throws CheckpointError naming the file and the fault.
ByteReader read_checkpoint(const std::string& path, const std::string& kind);

// The newest usable checkpoint of `path` (itself, else `<path>.prev`); `note` says what was
// refused. Returns false when neither exists; throws CheckpointError when both are unusable.
bool read_latest_checkpoint(const std::string& path, const std::string& kind, ByteReader& out,
                            std::string& note);

// Removes `path`, `<path>.prev` and temporaries of `path` that a killed writer left (after the
// run they belong to has finished; its task lock keeps other writers away).
void remove_checkpoint(const std::string& path);

// Stop requests: SIGTERM and SIGINT set a flag that running seeds poll between steps.
void install_stop_handlers();
bool stop_requested();
int stop_signal();             // the signal that asked (0: none)
void request_stop(int signal);  // for tests and for the handlers

}  // namespace imd
