#pragma once
// results.jsonl of a run: one JSON line per (row, item), appended and flushed as each finishes, so
// an interrupted run keeps what it finished and a rerun computes only what is missing. Each line
// carries its row's fingerprint ("fp": what the row's results depend on); lines of an edited row
// or an older evaluation move to results.jsonl.stale and are recomputed, and so do lines cut by an
// interruption.

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace occloop {

// An open file descriptor, closed with its owner (movable, not copyable).
class AppendFile {
 public:
  AppendFile() = default;
  explicit AppendFile(int fd) : fd_(fd) {}
  AppendFile(AppendFile&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  AppendFile& operator=(AppendFile&& o) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

class ResultsLog {
 public:
  // Opens (or creates) `path`. `fingerprints` maps each row label to its fingerprint; `key` names
  // the field that identifies an item within a row ("sample" in the open loop, "scenario" in the
  // closed loop). Lines cut by an interruption are dropped.
  ResultsLog(const std::filesystem::path& path, std::map<std::string, std::string> fingerprints, std::string key);

  bool done(const std::string& row, const std::string& item) const { return done_.count({row, item}) > 0; }
  // Adds the row's fingerprint to `line` (which names its row and item), writes and flushes it;
  // throws std::runtime_error naming the file when it cannot (a full disk), the file cut back to
  // its last whole line.
  void append(nlohmann::json line);
  // Every line of this run's rows: those kept from earlier runs, then those appended.
  const std::vector<nlohmann::json>& lines() const { return lines_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void load();

  std::filesystem::path path_;
  std::map<std::string, std::string> fingerprints_;
  std::string key_;
  std::set<std::pair<std::string, std::string>> done_;
  std::vector<nlohmann::json> lines_;
  AppendFile out_;            // unbuffered: a line is written whole or cut back, never left half
  std::uintmax_t bytes_ = 0;  // the file's size after the last whole line
};

}  // namespace occloop
