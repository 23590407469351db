#include "intrudermd/io/run_directory.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/output_file.hpp"

namespace fs = std::filesystem;

namespace imd {

namespace {

// True when `dir` is `p` or one of its ancestors (both absolute and normalised).
bool contains(const fs::path& dir, const fs::path& p) {
  auto d = dir.begin(), q = p.begin();
  for (; d != dir.end(); ++d, ++q) {
    if (d->empty()) continue;  // a trailing separator
    if (q == p.end() || *d != *q) return false;
  }
  return true;
}

fs::path resolved(const std::string& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

}  // namespace

void check_run_name(const std::string& name, const std::string& where) {
  auto fail = [&](const std::string& why) {
    throw InputError(
        where + " = \"" + name + "\" " + why +
        "; a name becomes the directory runs/<name>: not empty, without '/', '..', quotes, backslashes or "
        "control characters");
  };
  if (name.empty()) fail("is empty");
  if (name.find('/') != std::string::npos) fail("contains '/'");
  if (name.find("..") != std::string::npos) fail("contains '..'");
  if (name == ".") fail("is '.'");
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f || c == '"' || c == '\\' || c == '\'')
      fail("contains a quote, a backslash or a control character");
}

std::string default_run_directory(const std::string& name, const std::string& where) {
  check_run_name(name, where);
  return (fs::path("runs") / name).string();
}

void mark_run_directory(const std::string& dir) {
  write_file_atomically((fs::path(dir) / kRunMarker).string(),
                        "A run directory of IntruderMD: `intrudermd run --force` may replace it.\n");
}

bool is_run_directory(const std::string& dir) {
  std::error_code ec;
  const fs::path d(dir);
  if (fs::is_regular_file(d / kRunMarker, ec)) return true;
  return fs::is_regular_file(d / "scene.toml", ec) && fs::is_regular_file(d / "run.json", ec);
}

void check_replaceable(const std::string& out, const std::vector<std::string>& kept) {
  auto refuse = [&](const std::string& why) {
    throw InputError(out + ": --force refuses to replace it: " + why + "; choose another --out");
  };
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (fs::is_symlink(st)) refuse("it is a symbolic link (--force replaces only a run directory itself)");
  if (fs::is_regular_file(st)) refuse("it is a file, not a run directory");
  if (!fs::is_directory(st)) refuse("it is not a directory");
  const fs::path dir = resolved(out);
  if (dir == dir.root_path()) refuse("it is the root directory");
  if (const char* home = std::getenv("HOME"); home && *home && contains(dir, resolved(home)))
    refuse(dir == resolved(home) ? "it is $HOME" : "it holds $HOME");
  const fs::path cwd = resolved(".");
  if (contains(dir, cwd))
    refuse(dir == cwd ? "it is the working directory" : "it holds the working directory");
  for (const std::string& k : kept)
    if (!k.empty() && contains(dir, resolved(k)))
      refuse("it holds " + k + ", which this run reads or writes");
  if (!is_run_directory(out))
    refuse("intrudermd did not create it (no " + std::string(kRunMarker) +
           " marker, and not an older run with scene.toml and run.json)");
}

std::string staging_directory(const std::string& out) {
  char host[256] = "host";
  ::gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = '\0';
  fs::path p = fs::path(out).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.string() + ".new." + host + "." + std::to_string(::getpid());
}

void replace_directory(const std::string& out, const std::string& staged) {
  fs::path p = fs::path(out).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  const std::string aside = p.string() + ".old." + std::to_string(::getpid());
  if (::rename(p.c_str(), aside.c_str()) != 0)
    throw IoError(out + ": moving the old run aside to " + aside + " failed: " + std::strerror(errno) +
                  "; the new run is in " + staged);
  if (::rename(staged.c_str(), p.c_str()) != 0) {
    const int err = errno;
    ::rename(aside.c_str(), p.c_str());
    throw IoError(out + ": moving the new run into place failed: " + std::string(std::strerror(err)) +
                  "; the old run is kept, the new one is in " + staged);
  }
  std::error_code ec;
  fs::remove_all(aside, ec);
  if (ec)
    throw IoError(aside + ": removing the replaced run failed: " + ec.message() +
                  "; the new run is complete in " + out);
}

}  // namespace imd
