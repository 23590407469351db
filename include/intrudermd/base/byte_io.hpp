#pragma once
// Bytes in, bytes out: the buffers that checkpoints and cache entries are made of. Numbers are
// stored as their bytes, so a value read back is the same double (no decimal round trip). The
// file formats that frame these bytes live in io/checkpoint.hpp; the engine saves and restores
// its state through these buffers alone.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "intrudermd/base/errors.hpp"

namespace imd {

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
  void get(T& v) {
    v = get<T>();
  }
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

}  // namespace imd
