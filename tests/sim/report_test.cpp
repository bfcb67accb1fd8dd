// The results browser (sim/report/) on small results folders written here: which kind of run a
// folder is, the pages and what they show, the diff, and the bad input it refuses.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/format_error.hpp"
#include "sim/report/html.hpp"
#include "sim/report/report_site.hpp"
#include "sim/report/results_run.hpp"
#include "tests/support/test_support.hpp"

namespace occloop::report {
namespace {
namespace fs = std::filesystem;

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string read(const fs::path& file) { return readFileText(file); }

// A closed-loop folder: two rows on one scenario, the first with its per-step lines.
fs::path closedLoopRun(const fs::path& dir, double second_score) {
  write(dir / "summary.json",
        R"([{"row": "Bbox GT", "episodes": 1, "score": 0.2, "score_ci": [0.1, 0.3]},
            {"row": "Occupancy GT", "episodes": 1, "score": )" + std::to_string(second_score) + "}]");
  write(dir / "results.jsonl",
        "{\"row\": \"Bbox GT\", \"scenario\": \"cut_in\", \"episode\": \"cut_in#1\", \"seed\": 1, \"score\": 0.2, \"end_reason\": \"collision\", "
        "\"collisions_at_fault\": 1}\n"
        "{\"row\": \"Occupancy GT\", \"scenario\": \"cut_in\", \"episode\": \"cut_in#1\", \"seed\": 1, \"score\": " +
            std::to_string(second_score) + ", \"end_reason\": \"time_out\"}\n");
  write(dir / "config.resolved.yaml", "rows: 2\n");
  write(dir / "episodes" / "cut_in" / "Bbox_GT.jsonl",
        "{\"t\": 0.1, \"speed\": 3.0, \"command\": \"forward\", \"cost\": 1.5, \"cost_terms\": {\"safety\": 1.0, \"comfort\": 0.5}}\n"
        "{\"t\": 0.2, \"speed\": 3.2, \"command\": \"forward\", \"cost\": 1.0, \"cost_terms\": {\"safety\": 0.5, \"comfort\": 0.5}}\n");
  write(dir / "episodes" / "cut_in" / "Bbox_GT.mp4", "not really a video");
  return dir;
}

fs::path openLoopRun(const fs::path& dir) {
  write(dir / "summary.json",
        R"([{"row": "Bbox GT", "samples": 2, "l2_m": [0.5, 1.0, 2.0], "l2_ci": [[0.4, 0.6], [0.9, 1.1], [1.5, 2.5]],
             "collision_stp3": [0.0, 0.01, 0.02], "collision_occupancy": [0.0, 0.0, 0.03]}])");
  write(dir / "results.jsonl", "{\"row\": \"Bbox GT\", \"sample\": \"s1\", \"l2\": [1, 2]}\n{\"row\": \"Bbox GT\", \"sample\": \"s2\"}\n{cut");
  write(dir / "report" / "snapshot_1.png", "png bytes");
  return dir;
}

TEST(ReportRun, TellsTheKindOfEachResultsFolderFromItsFiles) {
  testing::TempDir tmp;
  EXPECT_EQ(loadResultsRun(closedLoopRun(tmp.path() / "cl", 0.9)).kind, RunKind::ClosedLoop);
  const ResultsRun open = loadResultsRun(openLoopRun(tmp.path() / "ol"));
  EXPECT_EQ(open.kind, RunKind::OpenLoop);
  EXPECT_EQ(open.lines.size(), 2u);
  EXPECT_EQ(open.skipped_lines, 1);  // the line an interruption cut
  write(tmp.path() / "rg" / "summary.json", R"({"cases": 0, "rows": []})");
  EXPECT_EQ(loadResultsRun(tmp.path() / "rg").kind, RunKind::Regression);
  write(tmp.path() / "sw" / "sweep.json", R"([{"variant": "w=1", "row": "Bbox GT", "l2_3s_m": 1.0, "dir": "/x/00_w_1"}])");
  openLoopRun(tmp.path() / "sw" / "00_w_1");
  const ResultsRun sweep = loadResultsRun(tmp.path() / "sw");
  EXPECT_EQ(sweep.kind, RunKind::Sweep);
  ASSERT_EQ(sweep.children.size(), 1u);
  EXPECT_EQ(sweep.children[0].title, "sw / 00_w_1");
}

TEST(ReportRun, RefusesAFolderThatIsNoResultsFolderAndNamesTheMalformedFile) {
  testing::TempDir tmp;
  fs::create_directories(tmp.path() / "empty");
  try {
    loadResultsRun(tmp.path() / "empty");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("empty: not a results folder"), std::string::npos) << e.what();
  }
  write(tmp.path() / "bad" / "summary.json", "[{\"row\": ");
  try {
    loadResultsRun(tmp.path() / "bad");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find((tmp.path() / "bad" / "summary.json").string()), std::string::npos) << e.what();
  }
}

TEST(ReportSite, WritesTheOverviewRunPagesEpisodesAndItsAssets) {
  testing::TempDir tmp;
  const fs::path cl = closedLoopRun(tmp.path() / "cl", 0.9), ol = openLoopRun(tmp.path() / "ol");
  EXPECT_EQ(writeReportSite({{cl}, tmp.path() / "site"}).episodes, 1);  // only Bbox GT has per-step lines
  write(cl / "episodes" / "cut_in" / "Occupancy_GT.jsonl", "{\"t\": 0.1, \"speed\": 2.0}\n");
  const ReportSummary s = writeReportSite({{cl, ol}, tmp.path() / "site"});
  EXPECT_EQ(s.runs, 2);
  EXPECT_EQ(s.episodes, 2);
  const std::string index = read(tmp.path() / "site" / "index.html");
  EXPECT_NE(index.find("runs/cl/episodes/cut_in/Bbox_GT.html"), std::string::npos);
  EXPECT_NE(index.find("0.20 ✗"), std::string::npos);  // the matrix cell with its at-fault mark
  const std::string run = read(tmp.path() / "site" / "runs" / "cl" / "index.html");
  EXPECT_NE(run.find("[0.100, 0.300]"), std::string::npos);  // the score's interval
  EXPECT_NE(run.find("rows: 2"), std::string::npos);         // the resolved config
  const std::string episode = read(tmp.path() / "site" / "runs" / "cl" / "episodes" / "cut_in" / "Bbox_GT.html");
  EXPECT_NE(episode.find("Cost breakdown of each replan"), std::string::npos);
  EXPECT_NE(episode.find("comfort"), std::string::npos);
  EXPECT_NE(episode.find("Occupancy GT"), std::string::npos);  // the other row of the episode
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "site" / "runs" / "cl" / "episodes" / "cut_in" / "Bbox_GT.mp4"));
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "site" / "runs" / "ol" / "files" / "report_snapshot_1.png"));
  EXPECT_NE(read(tmp.path() / "site" / "runs" / "ol" / "index.html").find("results.jsonl: 1 lines left out"), std::string::npos);
  EXPECT_EQ(read(tmp.path() / "site" / "assets" / "chart.umd.min.js"),
            read(fs::path(OCCLOOP_SOURCE_DIR) / "third_party" / "chartjs" / "chart.umd.min.js"));
  EXPECT_FALSE(fs::exists(tmp.path() / "site.partial"));
  writeReportSite({{ol}, tmp.path() / "site"});  // an earlier site is replaced whole
  EXPECT_FALSE(fs::exists(tmp.path() / "site" / "runs" / "cl"));
}

TEST(ReportSite, TheDiffListsTheRowsAndOnlyTheCasesThatChanged) {
  testing::TempDir tmp;
  const fs::path a = closedLoopRun(tmp.path() / "a", 0.9), b = closedLoopRun(tmp.path() / "b", 0.4);
  writeReportSite({{a, b}, tmp.path() / "site", true});
  const std::string diff = read(tmp.path() / "site" / "diff.html");
  EXPECT_NE(diff.find("1 of 2 cases changed"), std::string::npos);
  EXPECT_NE(diff.find("Occupancy GT · cut_in#1"), std::string::npos);
  EXPECT_EQ(diff.find("Bbox GT · cut_in#1"), std::string::npos);
  EXPECT_NE(diff.find("-0.5000"), std::string::npos);  // 0.4 - 0.9
  EXPECT_NE(diff.find("delta-worse"), std::string::npos);
  EXPECT_NE(diff.find("The resolved configs are identical"), std::string::npos);
}

TEST(ReportSite, RefusesBadOptionsBeforeWritingAnything) {
  testing::TempDir tmp;
  const fs::path cl = closedLoopRun(tmp.path() / "cl", 0.9), ol = openLoopRun(tmp.path() / "ol");
  EXPECT_THROW(writeReportSite({{cl}, tmp.path() / "s1", true}), ConfigError);       // --diff needs two
  EXPECT_THROW(writeReportSite({{cl, ol}, tmp.path() / "s2", true}), ConfigError);   // of one kind
  EXPECT_THROW(writeReportSite({{cl}, cl / "site"}), ConfigError);                   // inside an input
  write(tmp.path() / "mine" / "notes.txt", "keep me");
  EXPECT_THROW(writeReportSite({{cl}, tmp.path() / "mine"}), ConfigError);           // someone else's folder
  EXPECT_EQ(read(tmp.path() / "mine" / "notes.txt"), "keep me");
  EXPECT_FALSE(fs::exists(tmp.path() / "s1"));
  EXPECT_FALSE(fs::exists(tmp.path() / "s2.partial"));
}

TEST(ReportSite, ARegressionCaseFolderThatLeavesTheRunIsRefused) {
  testing::TempDir tmp;
  write(tmp.path() / "rg" / "summary.json", R"({"cases": 1, "rows": [{"row": "Bbox GT", "cases": 1}]})");
  write(tmp.path() / "rg" / "results.jsonl",
        R"({"row": "Bbox GT", "scenario": "cut_in", "case": "cut_in@1", "dir": "../../etc", "status": "pass"})" "\n");
  EXPECT_THROW(writeReportSite({{tmp.path() / "rg"}, tmp.path() / "site"}), FormatError);
  EXPECT_FALSE(fs::exists(tmp.path() / "site"));
}

TEST(ReportSite, ARegressionShowsTheCasesOfItsLastRunAndWhatRegressedAgainstItsBaseline) {
  testing::TempDir tmp;
  const fs::path rg = tmp.path() / "rg";
  write(rg / "summary.json", R"({"cases": 1, "passed": 0, "failed": 1, "rows": [{"row": "Bbox GT", "cases": 1, "failed": 1}],
                               "case_results": [{"scenario": "cut_in", "seed": 1, "row": "Bbox GT", "status": "fail"}]})");
  write(rg / "results.jsonl",
        R"({"row": "Bbox GT", "scenario": "cut_in", "seed": 1, "case": "cut_in@1", "status": "pass", "metrics": {"score": 0.9}})" "\n"
        R"({"row": "Bbox GT", "scenario": "merge", "seed": 1, "case": "merge@1", "status": "pass", "metrics": {"score": 0.8}})" "\n"
        R"({"row": "Bbox GT", "scenario": "cut_in", "seed": 1, "case": "cut_in@1", "status": "fail", "metrics": {"score": 0.1}})" "\n");
  write(rg / "baseline_comparison.json",
        R"({"regressions": [{"scenario": "cut_in", "seed": 1, "row": "Bbox GT", "what": "pass -> fail"}], "improvements": []})");
  const ResultsRun run = loadResultsRun(rg);
  ASSERT_EQ(run.lines.size(), 1u);  // merge belongs to another filter's run; cut_in's rerun replaces its first line
  EXPECT_EQ(run.lines[0].value("status", ""), "fail");
  writeReportSite({{rg}, tmp.path() / "site"});
  const std::string page = read(tmp.path() / "site" / "runs" / "rg" / "index.html");
  EXPECT_EQ(page.find("merge"), std::string::npos);
  EXPECT_NE(page.find("status-fail"), std::string::npos);
  EXPECT_NE(page.find("1 regressions"), std::string::npos);
  EXPECT_NE(page.find("pass -&gt; fail"), std::string::npos);
}

TEST(ReportSite, ASweepLinksEachVariantToItsOwnRunPage) {
  testing::TempDir tmp;
  const fs::path sw = tmp.path() / "sw";
  write(sw / "sweep.json", R"([{"variant": "w=1", "row": "Bbox GT", "samples": 2, "l2_3s_m": 1.5, "dir": "/elsewhere/00_w_1"},
                              {"variant": "w=2", "row": "Bbox GT", "samples": 2, "l2_3s_m": 2.5, "dir": "/elsewhere/01_w_2"}])");
  openLoopRun(sw / "00_w_1");
  openLoopRun(sw / "01_w_2");
  const ReportSummary s = writeReportSite({{sw}, tmp.path() / "site"});
  EXPECT_EQ(s.runs, 3);
  const std::string page = read(tmp.path() / "site" / "runs" / "sw" / "index.html");
  EXPECT_NE(page.find("href=\"../../runs/sw__01_w_2/index.html\""), std::string::npos);
  EXPECT_NE(page.find("2.500"), std::string::npos);
  EXPECT_NE(page.find("l2_3s_m by variant"), std::string::npos);  // its chart
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "site" / "runs" / "sw__01_w_2" / "index.html"));
  EXPECT_NE(read(tmp.path() / "site" / "index.html").find("runs/sw__00_w_1/index.html"), std::string::npos);
}

TEST(ReportSite, OddButValidInputShowsAsBlankOrIsRefusedNamingTheFile) {
  testing::TempDir tmp;
  const fs::path cl = closedLoopRun(tmp.path() / "cl", 0.9);
  std::ofstream(cl / "results.jsonl", std::ios::app) << "null\n[1, 2]\n{\"row\": 3, \"scenario\": null, \"metrics\": null}\n";
  std::ofstream(cl / "episodes" / "cut_in" / "Bbox_GT.jsonl", std::ios::app) << "{\"t\": 0.3, \"cost_terms\": null}\n";
  write(cl / "report_dummy" / "x.txt", "");
  const ResultsRun run = loadResultsRun(cl);
  EXPECT_EQ(run.skipped_lines, 2);  // null and the list; the line with odd fields stays
  writeReportSite({{cl}, tmp.path() / "site/"});  // a trailing separator names the same folder
  const std::string episode = read(tmp.path() / "site" / "runs" / "cl" / "episodes" / "cut_in" / "Bbox_GT.html");
  EXPECT_NE(episode.find("Every replan's terms (2)"), std::string::npos);  // the step without terms is no replan
  writeReportSite({{cl}, tmp.path() / "site/"});                              // and is replaced, not emptied
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "site" / "index.html"));
  write(tmp.path() / "bad" / "summary.json", R"([{"row": "Bbox GT", "episodes": 1}, 7])");
  try {
    loadResultsRun(tmp.path() / "bad");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json: row 2 is not an object"), std::string::npos) << e.what();
  }
}

TEST(ReportSite, ARegressionCellMarksAnAtFaultCollisionFromTheCaseMetrics) {
  testing::TempDir tmp;
  const fs::path rg = tmp.path() / "rg";
  write(rg / "summary.json", R"({"cases": 1, "rows": [{"row": "Bbox GT", "cases": 1, "failed": 1, "mean_score": 0.0}]})");
  write(rg / "results.jsonl", R"({"row": "Bbox GT", "scenario": "cut_in", "seed": 1, "case": "cut_in@1", "status": "fail", )"
                              R"("metrics": {"score": 0.0, "collisions_at_fault": 1}})" "\n");
  writeReportSite({{rg}, tmp.path() / "site"});
  const std::string index = read(tmp.path() / "site" / "index.html");
  EXPECT_NE(index.find("fail 0.00 ✗"), std::string::npos);
  EXPECT_EQ(read(tmp.path() / "site" / "runs" / "rg" / "index.html").find("failed (scenarios)"), std::string::npos);  // a count here
}

TEST(ReportHtml, EscapesTextAndDrawsIntervalsOnlyWhereGiven) {
  EXPECT_EQ(escapeHtml("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  EXPECT_EQ(number(nlohmann::json(0.12345), 2), "0.12");
  EXPECT_EQ(number(nlohmann::json(7)), "7");
  EXPECT_EQ(number(nlohmann::json()), "–");
  EXPECT_EQ(interval(nlohmann::json::array({0.1, 0.2}), 1), "[0.1, 0.2]");
  const std::string chart = barChart("t", {"1 s"}, {{"row", {0.5}, {std::array<double, 2>{0.4, 0.6}}}}, "m");
  EXPECT_NE(chart.find("&quot;intervals&quot;:[[0.4,0.6]]"), std::string::npos) << chart;
  EXPECT_EQ(barChart("t", {"1 s"}, {{"row", {0.5}, {}}}, "m").find("intervals"), std::string::npos);
}

}  // namespace
}  // namespace occloop::report
