#include "intrudermd/ensemble/task_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "intrudermd/base/errors.hpp"

namespace imd {

TaskLock::TaskLock(const std::string& path, const std::string& what, const std::string& advice,
                   bool name_holder) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path + ": cannot open the lock file (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char holder[128] = {0};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      std::string who =
          n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : std::string("another process");
      while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
      throw IoError(path + ": " + what + " is being run by " + who + "; " + advice);
    }
    throw IoError(path + ": cannot lock " + what + " (" + std::strerror(err) + ")");
  }
  if (!name_holder) return;
  char host[64] = {0};
  ::gethostname(host, sizeof host - 1);
  const std::string me = "pid " + std::to_string(::getpid()) + " on " + host + "\n";
  // Best effort: the lock itself is what excludes, the text only names the holder.
  if (::ftruncate(fd_, 0) == 0) { [[maybe_unused]] const ssize_t w = ::pwrite(fd_, me.data(), me.size(), 0); }
}

TaskLock::~TaskLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace imd
