#pragma once
// An advisory lock on a file (flock): processes that share a resource beside it (a cache entry
// several child processes may create) take turns. The kernel releases it when the holder exits,
// however it exits, so a crashed holder never leaves it stuck.

#include <filesystem>

namespace occloop {

class ExclusiveFileLock {
 public:
  // Creates `path` if needed and waits until this process holds its lock. Throws
  // std::runtime_error naming the path when it cannot be opened or locked.
  explicit ExclusiveFileLock(const std::filesystem::path& path);
  ~ExclusiveFileLock();
  ExclusiveFileLock(const ExclusiveFileLock&) = delete;
  ExclusiveFileLock& operator=(const ExclusiveFileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace occloop
