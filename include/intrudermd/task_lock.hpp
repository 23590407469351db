#pragma once
// An exclusive lock on one sweep task, held for as long as the task runs: two processes on the
// same (point, seed) (a resubmitted array element, a rerun by hand) would otherwise append to one
// series and checkpoint over each other. The lock is flock(2) on a file of its own, so the kernel
// releases it when its holder exits, however it exits; the file holds the holder's pid and host
// for the message the second process prints.
#include <string>

namespace imd {

class TaskLock {
 public:
  // Takes the lock on `path` (created if needed) without waiting; throws IoError naming the file
  // and the holder when another process holds it, or when the file cannot be opened.
  explicit TaskLock(const std::string& path);
  ~TaskLock();
  TaskLock(const TaskLock&) = delete;
  TaskLock& operator=(const TaskLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace imd
