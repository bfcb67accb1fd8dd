#include "core/process/external_tool.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace occloop {
namespace fs = std::filesystem;

namespace {

std::string tail(const fs::path& log, std::size_t max_chars = 2000) {
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  return text.size() > max_chars ? "..." + text.substr(text.size() - max_chars) : text;
}

void failUnlessZero(int status, const std::string& command, const fs::path& log, const std::string& what) {
  const int code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0) {
    throw std::runtime_error(what + " failed (exit " + std::to_string(code) + "): " + command + "\n" + tail(log));
  }
}

}  // namespace

std::string shellQuote(const std::string& s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('\'');
  for (char c : s) {
    if (c == '\'') {
      out.append("'\\''");
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

fs::path findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / program;
    if (fs::is_regular_file(candidate) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

void runExternalTool(const std::string& command, const fs::path& log, const std::string& what) {
  const std::string full = command + " > " + shellQuote(log.string()) + " 2>&1";
  failUnlessZero(std::system(full.c_str()), command, log, what);
}

void runExternalTool(const std::string& command, const fs::path& log, const std::string& what,
                     const std::function<void(std::FILE*)>& feed) {
  const std::string full = command + " > " + shellQuote(log.string()) + " 2>&1";
  std::FILE* in = ::popen(full.c_str(), "w");
  if (!in) throw std::runtime_error(what + ": cannot start: " + command);
  try {
    feed(in);
  } catch (...) {
    ::pclose(in);
    throw;
  }
  failUnlessZero(::pclose(in), command, log, what);
}

}  // namespace occloop
