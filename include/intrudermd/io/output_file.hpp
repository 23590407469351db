#pragma once
// Files the program writes, every step checked. A result file is written whole under a private
// temporary name in its own directory, flushed, fsync'ed, closed and renamed into place: a reader
// sees the old file or the complete new one, never a torn one, and a failure (disk full, no inodes,
// no permission) throws IoError naming the path and the system's reason, leaving no temporary.
// A stream (a seed's time series, written as the run goes) checks every write and flush.
#include <cstdio>
#include <string>
#include <string_view>

namespace imd {

// `text` as the file `path`, atomically (see above).
void write_file_atomically(const std::string& path, std::string_view text);

// A private temporary name next to `path`: <path>.tmp.<host>.<pid>.<thread>. Tasks on several
// nodes and threads may write the same file at once; each goes through a name of its own.
std::string private_temporary(const std::string& path);

// Removes the temporaries (private_temporary names) in `dir` left by processes of this host that
// no longer run (a kill -9, a crash). Returns how many it removed. Touches no other file.
std::size_t remove_stale_temporaries(const std::string& dir);

// printf into a string (the text of a result file before it is written).
std::string format_text(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// A text file written as the run goes (a seed's series): every write and flush checked.
class OutputStream {
 public:
  OutputStream(const std::string& path, bool append);  // throws IoError when it cannot be opened
  ~OutputStream();
  OutputStream(const OutputStream&) = delete;
  OutputStream& operator=(const OutputStream&) = delete;
  void print(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  void flush();
  long tell();   // bytes written so far (the file's length after a flush)
  void close();  // checked; the destructor closes unchecked only after an error elsewhere
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const char* what);
  std::string path_;
  std::FILE* f_ = nullptr;
};

}  // namespace imd
