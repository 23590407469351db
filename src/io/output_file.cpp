#include "intrudermd/io/output_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

#include "intrudermd/base/errors.hpp"

namespace fs = std::filesystem;

namespace imd {

namespace {

std::string host_name() {
  char host[256] = "host";
  ::gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = '\0';
  return host;
}

[[noreturn]] void io_fail(const std::string& path, const std::string& what, int err) {
  if (err == 0) err = EIO;
  throw IoError(path + ": " + what + " failed: " + std::strerror(err));
}

std::string vformat(const char* fmt, va_list ap) {
  va_list copy;
  va_copy(copy, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  if (n <= 0) return {};
  std::string s(static_cast<std::size_t>(n) + 1, '\0');
  std::vsnprintf(s.data(), s.size(), fmt, ap);
  s.resize(static_cast<std::size_t>(n));
  return s;
}

}  // namespace

std::string private_temporary(const std::string& path) {
  std::ostringstream o;
  o << path << ".tmp." << host_name() << "." << ::getpid() << "." << std::this_thread::get_id();
  return o.str();
}

void write_file_atomically(const std::string& path, std::string_view text) {
  const std::string tmp = private_temporary(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) io_fail(path, "creating " + tmp, errno);
  auto give_up = [&](const std::string& what, int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    io_fail(path, what, err);
  };
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) give_up("writing", n < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) give_up("fsync", errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    io_fail(path, "closing", err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    io_fail(path, "renaming " + tmp + " to it", err);
  }
  // The rename itself must reach the disk before the file counts as written.
  const fs::path dir = fs::path(path).parent_path();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::size_t remove_stale_temporaries(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  const std::string mark = ".tmp." + host_name() + ".";
  std::size_t removed = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const std::size_t at = name.rfind(mark);
    if (at == std::string::npos || at == 0) continue;
    // <pid>.<thread>: digits, a dot, digits, and nothing else.
    const std::string rest = name.substr(at + mark.size());
    const std::size_t dot = rest.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size()) continue;
    if (rest.find_first_not_of("0123456789.") != std::string::npos ||
        rest.find('.', dot + 1) != std::string::npos)
      continue;
    const long pid = std::strtol(rest.substr(0, dot).c_str(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    if (fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

std::string format_text(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::string s = vformat(fmt, ap);
  va_end(ap);
  return s;
}

OutputStream::OutputStream(const std::string& path, bool append) : path_(path) {
  f_ = std::fopen(path.c_str(), append ? "a" : "w");
  if (!f_) io_fail(path_, "opening", errno);
}

OutputStream::~OutputStream() {
  if (f_) std::fclose(f_);
}

void OutputStream::fail(const char* what) {
  const int err = errno ? errno : EIO;
  if (f_) std::fclose(f_);
  f_ = nullptr;
  io_fail(path_, what, err);
}

void OutputStream::print(const char* fmt, ...) {
  if (!f_) fail("writing (closed)");
  errno = 0;
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vfprintf(f_, fmt, ap);
  va_end(ap);
  if (n < 0 || std::ferror(f_)) fail("writing");
}

void OutputStream::flush() {
  if (!f_) fail("flushing (closed)");
  errno = 0;
  if (std::fflush(f_) != 0 || std::ferror(f_)) fail("writing");
}

long OutputStream::tell() {
  flush();
  const long at = std::ftell(f_);
  if (at < 0) fail("ftell");
  return at;
}

void OutputStream::close() {
  if (!f_) return;
  errno = 0;
  const bool ok = std::fflush(f_) == 0 && !std::ferror(f_) && ::fsync(fileno(f_)) == 0;
  const int err = errno;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) io_fail(path_, "writing", err ? err : errno);
}

}  // namespace imd
