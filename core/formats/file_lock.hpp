#pragma once
// An advisory lock on a file (flock): processes that share a resource beside it (a cache entry
// several child processes may create) take turns. The kernel releases it when the holder exits,
// however it exits, so a crashed holder never leaves it stuck.

#include <filesystem>
#include <string>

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

// The lock of a results folder (<dir>/.occloop.lock): one run writes into a folder at a time. A
// second run fails at once, naming the holder's pid and command; the lock of a process that died
// is free again (the kernel dropped it), so the next run takes it over.
class OutputFolderLock {
 public:
  // Creates `dir` if needed. Throws std::runtime_error when another process holds the lock.
  OutputFolderLock(const std::filesystem::path& dir, const std::string& command);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace occloop
