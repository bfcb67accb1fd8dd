// Child processes, a bounded number at a time, each with its own log.

#include "sim/pipeline/process_pool.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(ProcessPool, RunsEveryJobReportsFailuresAndKeepsLogs) {
  testing::TempDir dir;
  std::vector<ChildJob> jobs;
  for (int i = 0; i < 5; ++i) {
    const std::string script = i == 3 ? "echo failing >&2; exit 3" : "echo job " + std::to_string(i);
    jobs.push_back({{"/bin/sh", "-c", script}, dir / ("job" + std::to_string(i) + ".log")});
  }
  std::vector<int> seen(jobs.size(), 0), ok(jobs.size(), -1);
  const std::size_t failed = runChildProcesses(jobs, 2, [&](std::size_t i, bool succeeded) {
    ++seen[i];
    ok[i] = succeeded;
  });
  EXPECT_EQ(failed, 1u);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(seen[i], 1) << i;
    EXPECT_EQ(ok[i], i == 3 ? 0 : 1) << i;
  }
  EXPECT_EQ(testing::readText(dir / "job1.log"), "job 1\n");
  EXPECT_EQ(testing::readText(dir / "job3.log"), "failing\n");
}

TEST(ProcessPool, AProgramThatCannotRunFails) {
  testing::TempDir dir;
  const std::size_t failed = runChildProcesses({{{"/no/such/program"}, dir / "x.log"}}, 1, nullptr);
  EXPECT_EQ(failed, 1u);
  EXPECT_TRUE(currentExecutable().is_absolute());
}

}  // namespace
}  // namespace occloop
