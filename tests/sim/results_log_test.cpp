// results.jsonl: appended and flushed line by line, resumed by fingerprint, stale lines set aside.

#include "sim/pipeline/results_log.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

nlohmann::json line(const std::string& row, const std::string& sample, double value) {
  return {{"row", row}, {"sample", sample}, {"value", value}};
}

std::size_t lineCount(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

TEST(ResultsLog, AppendsResumesAndSetsStaleLinesAside) {
  testing::TempDir dir;
  const auto path = dir / "results.jsonl";
  {
    ResultsLog log(path, {{"A", "fa"}, {"B", "fb"}}, "sample");
    EXPECT_TRUE(log.lines().empty());
    log.append(line("A", "s1", 1.0));
    log.append(line("B", "s1", 2.0));
    EXPECT_TRUE(log.done("A", "s1"));
    EXPECT_FALSE(log.done("A", "s2"));
    // Written at once: another reader sees both lines while the log is still open.
    EXPECT_EQ(lineCount(testing::readText(path)), 2u);
    OCCLOOP_EXPECT_THROW_WITH(log.append(line("C", "s1", 0)), std::invalid_argument, "'C'");
  }
  // An interruption cut the last line in half: it is set aside, the rest is kept, and the next line
  // appended starts on a line of its own.
  testing::writeText(path, testing::readText(path) + "{\"row\": \"A\", \"sam");
  {
    ResultsLog log(path, {{"A", "fa"}, {"B", "fb"}}, "sample");
    ASSERT_EQ(log.lines().size(), 2u);
    EXPECT_EQ(lineCount(testing::readText(path)), 2u);
    log.append(line("A", "s2", 3.0));
    EXPECT_EQ(log.lines()[0]["fp"], "fa");
    EXPECT_DOUBLE_EQ(log.lines()[1]["value"].get<double>(), 2.0);
    EXPECT_TRUE(log.done("B", "s1"));
  }
  // Row B was edited: its line moves to results.jsonl.stale and is no longer done.
  ResultsLog log(path, {{"A", "fa"}, {"B", "fb2"}}, "sample");
  EXPECT_TRUE(log.done("A", "s1"));
  EXPECT_TRUE(log.done("A", "s2"));
  EXPECT_FALSE(log.done("B", "s1"));
  EXPECT_EQ(lineCount(testing::readText(path)), 2u);
  const std::string stale = testing::readText(dir / "results.jsonl.stale");
  EXPECT_EQ(lineCount(stale), 2u);  // B's line and the half line
  EXPECT_NE(stale.find("\"fb\""), std::string::npos);
}

TEST(ResultsLog, KeyFieldNamesTheItem) {
  testing::TempDir dir;
  ResultsLog log(dir / "r.jsonl", {{"A", "f"}}, "scenario");
  log.append({{"row", "A"}, {"scenario", "cut_in"}});
  EXPECT_TRUE(log.done("A", "cut_in"));
  ResultsLog again(dir / "r.jsonl", {{"A", "f"}}, "scenario");
  EXPECT_TRUE(again.done("A", "cut_in"));
}

}  // namespace
}  // namespace occloop
