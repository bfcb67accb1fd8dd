#include <gtest/gtest.h>

#include <cstdlib>

#include "core/log/log.hpp"

namespace occloop {
namespace {

TEST(Progress, PrintsPlainLinesOffTerminal) {
  setenv("OCCLOOP_PROGRESS", "lines", 1);
  ::testing::internal::CaptureStderr();
  {
    Progress p("scenes", 20);
    for (int i = 0; i < 20; ++i) p.advance();
    EXPECT_EQ(p.done(), 20);
  }
  const std::string out = ::testing::internal::GetCapturedStderr();
  unsetenv("OCCLOOP_PROGRESS");
  EXPECT_NE(out.find("scenes: 2/20 (10%)"), std::string::npos) << out;
  EXPECT_NE(out.find("scenes: 20/20 (100%)"), std::string::npos) << out;
  // A line per tenth of the work, plus the final one: not one per step.
  EXPECT_LE(std::count(out.begin(), out.end(), '\n'), 12);
}

TEST(Log, RejectsUnknownLevels) {
  EXPECT_THROW(setLogLevel("loud"), std::invalid_argument);
  setLogLevel("warn");
  EXPECT_EQ(log().level(), spdlog::level::warn);
  setLogLevel("info");
}

}  // namespace
}  // namespace occloop
