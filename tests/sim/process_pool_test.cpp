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
  const std::size_t failed =
      runChildProcesses({{{"/no/such/program"}, dir / "x.log"}}, 1, std::function<void(std::size_t, bool)>());
  EXPECT_EQ(failed, 1u);
  EXPECT_TRUE(currentExecutable().is_absolute());
}

// A job past its time-out is killed with what it started (its process group); one that dies of a
// signal says which; the others finish.
TEST(ProcessPool, TimeOutsAndSignalsAreReportedAndTheOthersFinish) {
  testing::TempDir dir;
  std::vector<ChildJob> jobs = {
      {{"/bin/sh", "-c", "sleep 30 & wait"}, dir / "hung.log", 0.5},
      {{"/bin/sh", "-c", "kill -SEGV $$"}, dir / "crash.log", 10},
      {{"/bin/sh", "-c", "echo done"}, dir / "fine.log", 10},
  };
  std::vector<ChildOutcome> outcomes(jobs.size());
  const std::size_t failed =
      runChildProcesses(jobs, 3, [&](std::size_t i, const ChildOutcome& o) { outcomes[i] = o; });
  EXPECT_EQ(failed, 2u);
  EXPECT_TRUE(outcomes[0].timed_out);
  EXPECT_NE(outcomes[0].describe().find("timed out after"), std::string::npos);
  EXPECT_LT(outcomes[0].wall_s, 10.0);  // the background sleep died with its group
  EXPECT_EQ(outcomes[1].signal, 11);
  EXPECT_NE(outcomes[1].describe().find("signal 11"), std::string::npos) << outcomes[1].describe();
  EXPECT_TRUE(outcomes[2].ok);
  EXPECT_EQ(testing::readText(dir / "fine.log"), "done\n");
}

}  // namespace
}  // namespace occloop
