#include "tests/support/test_support.hpp"

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace occloop::testing {
namespace fs = std::filesystem;

fs::path projectRoot() {
  if (const char* root = std::getenv("OCCLOOP_SOURCE_DIR")) return root;
  return fs::current_path();
}

std::optional<fs::path> fixture(const std::string& name) {
  const fs::path p = projectRoot() / ".." / "shared" / "fixtures" / name;
  if (!fs::exists(p)) return std::nullopt;
  return fs::canonical(p);
}

std::string fixtureMissingMessage(const std::string& name) {
  return "fixture ../shared/fixtures/" + name + " is absent (a clone outside the workspace): skipped";
}

TempDir::TempDir() {
  std::random_device rd;
  path_ = fs::temp_directory_path() / ("occloop-test-" + std::to_string(rd()) + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void copyTree(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  for (const auto& e : fs::recursive_directory_iterator(to)) {
    fs::permissions(e.path(), fs::perms::owner_write, fs::perm_options::add);
  }
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

}  // namespace occloop::testing
