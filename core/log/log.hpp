#pragma once
// Logging (spdlog) and progress output for long loops.
//
// The project logs through one named logger that writes to stderr, so stdout stays for results.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <string>

namespace occloop {

spdlog::logger& log();
// "trace", "debug", "info", "warn", "error", "off"; throws std::invalid_argument otherwise.
void setLogLevel(const std::string& level);

// Progress of a loop of known length. On a terminal it redraws one bar line on stderr; elsewhere
// (CI, pipes, OCCLOOP_PROGRESS=lines) it prints a plain line every `line_interval` of progress or
// every 10 seconds. OCCLOOP_PROGRESS=off silences it.
class Progress {
 public:
  Progress(std::string label, std::int64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::int64_t n = 1);
  void set(std::int64_t done);
  // The loop goes on from `done` (a resumed run): counted as done, left out of the rate and the
  // time still to go. Call before the first advance.
  void resumeAt(std::int64_t done);
  void finish();
  std::int64_t done() const { return done_; }

 private:
  void draw(bool final);

  std::string label_;
  std::int64_t total_;
  std::int64_t done_ = 0;
  std::int64_t resumed_ = 0;  // done before this run (resumeAt)
  bool tty_ = false;
  bool enabled_ = true;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::int64_t last_line_done_ = -1;
};

// Wall-clock stopwatch.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace occloop
