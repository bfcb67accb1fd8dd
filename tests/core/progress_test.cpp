#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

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

TEST(Progress, AResumedLoopCountsOnlyItsOwnWorkInTheRate) {
  setenv("OCCLOOP_PROGRESS", "lines", 1);
  ::testing::internal::CaptureStderr();
  {
    Progress p("steps", 1000);
    p.resumeAt(900);  // 900 done by an earlier run: not 900 in the first instant
    EXPECT_EQ(p.done(), 900);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    p.advance(100);
  }
  const std::string out = ::testing::internal::GetCapturedStderr();
  unsetenv("OCCLOOP_PROGRESS");
  EXPECT_NE(out.find("steps: 1000/1000 (100%)"), std::string::npos) << out;
  EXPECT_EQ(out.find("steps: 900/1000"), std::string::npos) << out;  // resuming draws nothing
  // The last line's rate is 100 items over at least 0.3 s, at most 333/s; counting the resumed 900
  // it would be 1000 over the same time (over 333/s unless the 0.3 s took 3 s).
  const auto at = out.rfind(") ");
  ASSERT_NE(at, std::string::npos) << out;
  const double rate = std::stod(out.substr(at + 2));
  EXPECT_GT(rate, 0.0) << out;
  EXPECT_LE(rate, 334.0) << out;
}

TEST(Log, RejectsUnknownLevels) {
  EXPECT_THROW(setLogLevel("loud"), std::invalid_argument);
  setLogLevel("warn");
  EXPECT_EQ(log().level(), spdlog::level::warn);
  setLogLevel("info");
}

}  // namespace
}  // namespace occloop
