#pragma once
// An exclusive lock on one sweep task or one run directory, held for as long as the task or run
// goes on: two processes on the same (point, seed) (a resubmitted array element, a rerun by hand)
// or two `run --resume` on one directory would otherwise append to one series and checkpoint over
// each other. The lock is flock(2) on a file of its own, so the kernel releases it when its
// holder exits, however it exits; the file holds the holder's pid and host for the message the
// second process prints.
#include <string>

namespace imd {

class TaskLock {
 public:
  // Takes the lock on `path` (created if needed) without waiting; throws IoError naming the file
  // and the holder when another process holds it, or when the file cannot be opened. `what` and
  // `advice` make the refusal: "<path>: <what> is being run by <holder>; <advice>". A holder
  // that only keeps others out while it looks (`name_holder` false) leaves the file's bytes as
  // they are.
  explicit TaskLock(
      const std::string& path, const std::string& what = "this task",
      const std::string& advice = "one task runs once at a time (wait for it to end, or stop it, then rerun)",
      bool name_holder = true);
  ~TaskLock();
  TaskLock(const TaskLock&) = delete;
  TaskLock& operator=(const TaskLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace imd
