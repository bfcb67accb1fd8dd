#include "sim/pipeline/results_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/formats/file_io.hpp"
#include "core/log/log.hpp"

namespace occloop {
namespace {
// A line as JSON; invalid UTF-8 in a text (a child's log cut mid-character) becomes U+FFFD instead
// of throwing.
std::string dumpLine(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }
}  // namespace

ResultsLog::ResultsLog(const std::filesystem::path& path, std::map<std::string, std::string> fingerprints, std::string key)
    : path_(path), fingerprints_(std::move(fingerprints)), key_(std::move(key)) {
  load();
  out_ = AppendFile(::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644));
  if (out_.fd() < 0) throw std::runtime_error(path_.string() + ": cannot open for appending: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(out_.fd(), &st) != 0) throw std::runtime_error(path_.string() + ": cannot stat: " + std::strerror(errno));
  bytes_ = static_cast<std::uintmax_t>(st.st_size);  // of the file opened, not of the name
}

AppendFile& AppendFile::operator=(AppendFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
  }
  return *this;
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsLog::load() {
  if (!std::filesystem::exists(path_)) return;
  requireRegularFileIfPresent(path_);
  std::ifstream in(path_);
  std::string line, stale;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    // A line cut by an interruption, an edited row's or an older evaluation's: set aside (the file is
    // rewritten without them, so the next line appended starts on a line of its own).
    const bool parsed = !j.is_discarded() && j.is_object();
    const auto fp = parsed ? fingerprints_.find(j.value("row", "")) : fingerprints_.end();
    if (!parsed || fp == fingerprints_.end() || j.value("fp", "") != fp->second || !j.contains(key_) ||
        !j[key_].is_string()) {
      stale += line + "\n";
      continue;
    }
    done_.insert({j["row"].get<std::string>(), j[key_].get<std::string>()});
    lines_.push_back(j);
  }
  in.close();
  if (stale.empty()) return;
  log().warn("{}: {} lines cut by an interruption or from another row definition or evaluation version moved to {}.stale; recomputing",
             path_.string(), std::count(stale.begin(), stale.end(), '\n'), path_.filename().string());
  std::ofstream(std::filesystem::path(path_.string() + ".stale"), std::ios::app) << stale;
  std::string kept;
  for (const auto& j : lines_) kept += dumpLine(j) + "\n";
  writeFileAtomically(path_, kept);
}

void ResultsLog::append(nlohmann::json line) {
  const std::string row = line.at("row").get<std::string>();
  const auto fp = fingerprints_.find(row);
  if (fp == fingerprints_.end()) throw std::invalid_argument("results log: no fingerprint for row '" + row + "'");
  line["fp"] = fp->second;
  const std::string item = line.at(key_).get<std::string>();  // before writing: a line without its key is refused whole
  const std::string text = dumpLine(line) + "\n";
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(out_.fd(), text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // A full disk: the part of the line that was written is cut off again, so that the file
      // holds whole lines only, and the run stops naming the file.
      const int err = n < 0 ? errno : ENOSPC;
      if (::ftruncate(out_.fd(), static_cast<off_t>(bytes_)) != 0) log().warn("{}: cannot cut a half line", path_.string());
      throw std::runtime_error(path_.string() + ": cannot append a result line: " + std::strerror(err));
    }
    written += static_cast<std::size_t>(n);
  }
  bytes_ += text.size();
  done_.insert({row, item});
  lines_.push_back(std::move(line));
}

}  // namespace occloop
