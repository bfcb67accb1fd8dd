#pragma once
// Helpers shared by the test targets: fixture paths, temporary folders, message assertions.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>

namespace occloop::testing {

// The project root (from OCCLOOP_SOURCE_DIR, set by ctest, else the working directory).
std::filesystem::path projectRoot();
// ../shared/fixtures/<name> relative to the project root, or nullopt when it is absent (a clone
// elsewhere): tests that need it call GTEST_SKIP with fixtureMissingMessage().
std::optional<std::filesystem::path> fixture(const std::string& name);
std::string fixtureMissingMessage(const std::string& name);

// A fresh folder under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Copies a folder tree (fixtures are read-only; tests that corrupt data work on a copy).
void copyTree(const std::filesystem::path& from, const std::filesystem::path& to);
std::string readText(const std::filesystem::path& path);
void writeText(const std::filesystem::path& path, const std::string& text);

}  // namespace occloop::testing

// Asserts that `statement` throws `Exception` whose what() contains every listed fragment.
#define OCCLOOP_EXPECT_THROW_WITH(statement, Exception, ...)                                    \
  do {                                                                                          \
    bool occloop_thrown = false;                                                                \
    try {                                                                                       \
      statement;                                                                                \
    } catch (const Exception& occloop_exception) {                                              \
      occloop_thrown = true;                                                                    \
      const std::string occloop_msg = occloop_exception.what();                                 \
      for (const char* fragment : {__VA_ARGS__}) {                                              \
        EXPECT_NE(occloop_msg.find(fragment), std::string::npos)                                \
            << "message '" << occloop_msg << "' lacks '" << fragment << "'";                    \
      }                                                                                         \
    }                                                                                           \
    EXPECT_TRUE(occloop_thrown) << #statement " did not throw " #Exception;                     \
  } while (0)

#define OCCLOOP_EXPECT_VEC_NEAR(a, b, tol) EXPECT_LE(((a) - (b)).norm(), (tol)) << (a).transpose() << " vs " << (b).transpose()
