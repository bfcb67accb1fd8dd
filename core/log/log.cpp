#include "core/log/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace occloop {

spdlog::logger& log() {
  static std::shared_ptr<spdlog::logger> logger = [] {
    auto l = spdlog::stderr_color_mt("occloop");
    l->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    if (const char* level = std::getenv("OCCLOOP_LOG_LEVEL")) l->set_level(spdlog::level::from_str(level));
    return l;
  }();
  return *logger;
}

void setLogLevel(const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw std::invalid_argument("unknown log level '" + level + "' (known: trace, debug, info, warn, error, off)");
  }
  log().set_level(parsed);
}

namespace {
std::string formatDuration(double s) {
  if (!(s >= 0) || s > 1e7) return "--";
  const int total = static_cast<int>(s + 0.5);
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof(buf), "%dh%02dm", total / 3600, (total / 60) % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%dm%02ds", total / 60, total % 60);
  }
  return buf;
}
}  // namespace

Progress::Progress(std::string label, std::int64_t total)
    : label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()), last_draw_(start_) {
  const char* mode = std::getenv("OCCLOOP_PROGRESS");
  const std::string m = mode ? mode : "";
  enabled_ = m != "off";
  tty_ = m != "lines" && isatty(fileno(stderr)) && std::getenv("CI") == nullptr;
}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::advance(std::int64_t n) { set(done_ + n); }

void Progress::set(std::int64_t done) {
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (tty_) {
    if (since >= 0.1 || done_ >= total_) draw(false);
  } else {
    const std::int64_t step = std::max<std::int64_t>(1, total_ / 10);
    if (done_ / step != last_line_done_ / step || since >= 10.0) draw(false);
  }
}

void Progress::resumeAt(std::int64_t done) {
  done_ = resumed_ = done;
  last_line_done_ = done;
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  draw(true);
}

void Progress::draw(bool final) {
  last_draw_ = std::chrono::steady_clock::now();
  last_line_done_ = done_;
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(last_draw_ - start_).count();
  const double frac = total_ > 0 ? std::min(1.0, double(done_) / double(total_)) : 1.0;
  const double rate = elapsed > 0 ? double(done_ - resumed_) / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - done_) / rate : -1.0;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %lld/%lld %5.1f%% %.1f/s eta %s   ", label_.c_str(), bar.c_str(),
                 static_cast<long long>(done_), static_cast<long long>(total_), frac * 100.0, rate,
                 formatDuration(eta).c_str());
    if (final) std::fprintf(stderr, "\n");
  } else {
    std::fprintf(stderr, "%s: %lld/%lld (%.0f%%) %.1f/s elapsed %s eta %s\n", label_.c_str(),
                 static_cast<long long>(done_), static_cast<long long>(total_), frac * 100.0, rate,
                 formatDuration(elapsed).c_str(), final ? "0m00s" : formatDuration(eta).c_str());
  }
  std::fflush(stderr);
}

}  // namespace occloop
