#include "sim/regress/regression.hpp"
#include "sim/regress/regression_baseline.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "core/config/yaml_config.hpp"
#include "sim/closedloop/closed_loop_experiment.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

nlohmann::json episode(double score, int at_fault, double completion) {
  return {{"score", score}, {"collisions_at_fault", at_fault}, {"route_completion", completion}, {"progress_ratio", 1.0},
          {"min_lon_accel", -3.0}, {"red_light_violations", 0}, {"drivable_compliant", true}};
}

TEST(Regress, EachCriterionFailsByNameAndAZeroBoundIsNotChecked) {
  ScenarioCriteria c;  // defaults: no at-fault collision, no red-light violation
  EXPECT_TRUE(failedCriteria(c, episode(0.9, 0, 0.1)).empty());
  EXPECT_EQ(failedCriteria(c, episode(0.0, 1, 1.0)), std::vector<std::string>{"no_at_fault_collision"});
  c.min_score = 0.5;
  c.min_route_completion = 0.5;
  c.max_deceleration = 2.5;
  EXPECT_EQ(failedCriteria(c, episode(0.4, 0, 0.2)),
            (std::vector<std::string>{"min_score", "min_route_completion", "max_deceleration"}));
  c.min_ttc_s = 1.0;
  nlohmann::json e = episode(0.9, 0, 1.0);
  EXPECT_EQ(failedCriteria(c, e), std::vector<std::string>{"max_deceleration"});  // no TTC recorded: nothing came close
  e["min_ttc_s"] = 0.4;
  e["min_lon_accel"] = -1.0;
  e["red_light_violations"] = 1;
  EXPECT_EQ(failedCriteria(c, e), (std::vector<std::string>{"no_red_light_violation", "min_ttc_s"}));
  // Traffic that never comes near the ego fails a traffic scenario by name.
  ScenarioCriteria traffic;
  traffic.min_actor_share = 0.3;
  nlohmann::json lonely = episode(0.9, 0, 1.0);
  lonely["actor_share"] = 0.1;
  EXPECT_EQ(failedCriteria(traffic, lonely), std::vector<std::string>{"min_actor_share"});
  lonely["actor_share"] = 0.45;
  EXPECT_TRUE(failedCriteria(traffic, lonely).empty());
}

TEST(Regress, StatusesFollowTheExpectedFailures) {
  ExpectedFailure boxes{"Bbox GT", {"no_at_fault_collision", "min_route_completion"}, "pipes outside the box"};
  EXPECT_EQ(caseStatus({}, nullptr), "pass");
  EXPECT_EQ(caseStatus({"min_score"}, nullptr), "fail");
  EXPECT_EQ(caseStatus({"no_at_fault_collision"}, &boxes), "xfail");  // a subset of the expected ones
  EXPECT_EQ(caseStatus({"no_at_fault_collision", "min_score"}, &boxes), "fail");  // and something else
  EXPECT_EQ(caseStatus({}, &boxes), "xpass");
}

std::vector<LibraryScenario> named(const std::vector<std::string>& names) {
  std::vector<LibraryScenario> out;
  for (const auto& n : names) {
    LibraryScenario s;
    s.config.name = n;
    out.push_back(s);
  }
  return out;
}

TEST(Regress, ShardsAreDisjointCoverTheLibraryAndIgnoreTheInputOrder) {
  const auto library = named({"e", "a", "d", "c", "b", "g", "f"});
  std::vector<std::string> seen;
  for (int i = 1; i <= 3; ++i) {
    const auto shard = shardOf(library, i, 3);
    auto reversed = library;
    std::reverse(reversed.begin(), reversed.end());
    const auto again = shardOf(reversed, i, 3);
    ASSERT_EQ(shard.size(), again.size());
    for (std::size_t k = 0; k < shard.size(); ++k) {
      EXPECT_EQ(shard[k].config.name, again[k].config.name);
      seen.push_back(shard[k].config.name);
    }
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<std::string>{"a", "b", "c", "d", "e", "f", "g"}));
  EXPECT_THROW(shardOf(library, 0, 3), ConfigError);
  EXPECT_THROW(shardOf(library, 4, 3), ConfigError);
}

TEST(Regress, TagsSelectScenarios) {
  auto library = named({"a", "b", "c"});
  library[0].config.tags = {"vru"};
  library[2].config.tags = {"junction", "vru"};
  const auto vru = withTags(library, {"vru"});
  ASSERT_EQ(vru.size(), 2u);
  EXPECT_EQ(vru[1].config.name, "c");
  EXPECT_EQ(withTags(library, {}).size(), 3u);
  EXPECT_TRUE(withTags(library, {"motorway"}).empty());
}

const char* kScenario = R"(name: NAME
net: {generate: {kind: grid, grid_number: 2, grid_length: 200, lanes: 1, sidewalks: false, crossings: false}}
ego: {route: [A0B0], position: 20, speed: 5}
)";

std::string scenarioText(const std::string& name, const std::string& extra = "") {
  std::string s = kScenario;
  s.replace(s.find("NAME"), 4, name);
  return s + extra;
}

TEST(Regress, EveryMalformedScenarioIsListedWithFileKeyAndValue) {
  testing::TempDir dir;
  testing::writeText(dir / "good.yaml", scenarioText("good"));
  testing::writeText(dir / "typo.yaml", scenarioText("typo", "critera: {min_score: 0.5}\n"));
  testing::writeText(dir / "criterion.yaml",
                     scenarioText("criterion", "expect: [{row: \"Bbox GT\", fails: [no_collision]}]\n"));
  testing::writeText(dir / "bound.yaml", scenarioText("bound", "criteria: {min_score: -1}\n"));
  testing::writeText(dir / "seeds.yaml", scenarioText("seeds", "seeds: [1, 1]\n"));
  testing::writeText(dir / "twice.yaml", scenarioText("good"));
  testing::writeText(dir / "notes.txt", "not a scenario");
  const auto files = scenarioFiles({dir.path()});
  EXPECT_EQ(files.size(), 6u);  // *.yaml only
  OCCLOOP_EXPECT_THROW_WITH(loadLibrary(files), ConfigError, "5 of 6 scenario files are malformed", "typo.yaml",
                            "critera", "criterion.yaml", "expect[0].fails", "unknown criterion 'no_collision'",
                            "bound.yaml", "criteria.min_score", "seeds.yaml", "seed 1 is listed twice", "twice.yaml",
                            "'good' is taken");
  OCCLOOP_EXPECT_THROW_WITH(scenarioFiles({dir / "absent"}), ConfigError, "absent");
  testing::writeText(dir / "nets.yaml", scenarioText("nets", "").replace(
                                            scenarioText("nets").find("net: {"), 6, "net: {file: x.net.xml, "));
  OCCLOOP_EXPECT_THROW_WITH(loadScenario(dir / "nets.yaml"), ConfigError, "net", "give one of");
}

std::vector<nlohmann::json> someLines() {
  const auto line = [](const std::string& scenario, int seed, const std::string& row, const std::string& status,
                       std::vector<std::string> failed, double score) {
    nlohmann::json l = {{"scenario", scenario}, {"seed", seed}, {"row", row}, {"status", status}, {"failed", failed},
                        {"metrics", {{"score", score}, {"collisions_at_fault", failed.empty() ? 0 : 1}}},
                        {"log", "cases/x/log.txt"}, {"wall_s", 3.5}, {"tags", {"t"}}};
    if (status == "error") l["message"] = "killed by signal 11 (Segmentation fault); the log ends:\n...";
    if (status == "xfail") l["expected"] = {{"fails", failed}, {"reason", "pipes <outside> & \"box\""}};
    return l;
  };
  return {line("b_load", 1, "Bbox GT", "xfail", {"no_at_fault_collision"}, 0.0),
          line("b_load", 1, "Occupancy", "pass", {}, 0.9),
          line("a_stop", 1, "Bbox GT", "fail", {"no_at_fault_collision"}, 0.0),
          line("a_stop", 2, "Bbox GT", "pass", {}, 0.8),
          line("a_stop", 1, "Occupancy", "error", {}, 0.0)};
}

// The pairs' differences leave erred cases out, and summary.json keeps the pairing for a merge.
TEST(Regress, PairedDifferencesLeaveErrorsOutAndTheSummaryKeepsThePairing) {
  const auto lines = someLines();
  const std::vector<std::string> rows = {"Bbox GT", "Occupancy"};
  const RegressPairing pairing{{{"Occupancy", "Bbox GT"}}, 200, 9};
  const auto d = regressPairedDifferences(lines, rows, pairing);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].scenarios, 1);  // a_stop: Occupancy's only case erred
  EXPECT_NEAR(d[0].score.mean, 0.9, 1e-12);
  const auto summary = regressSummaryJson(lines, rows, pairing);
  ASSERT_EQ(summary["paired"].size(), 1u);
  EXPECT_EQ(summary["paired"][0]["versus"], "Bbox GT");
  const RegressPairing back = pairingOfSummary(nlohmann::json::parse(summary.dump()));
  ASSERT_EQ(back.pairs.size(), 1u);
  EXPECT_EQ(back.pairs[0].row, "Occupancy");
  EXPECT_EQ(back.bootstrap, 200);
  EXPECT_EQ(back.seed, 9u);
  EXPECT_NE(regressSummaryMarkdown(lines, rows, pairing).find("| Occupancy | 1 | +0.900"), std::string::npos);
  // A summary written before the pairing existed: the defaults (every row against the first).
  EXPECT_TRUE(pairingOfSummary(nlohmann::json::object()).pairs.empty());
}

TEST(Regress, ReportsCountStatusesAndTheJunitXmlValidatesAgainstTheCommittedSchema) {
  const auto lines = someLines();
  const std::vector<std::string> rows = {"Bbox GT", "Occupancy"};
  const RegressReport r = regressCounts(lines);
  EXPECT_EQ(r.cases, 5);
  EXPECT_EQ(r.passed, 2);
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.expected_failures, 1);
  EXPECT_EQ(r.errors, 1);
  EXPECT_FALSE(r.ok());
  const std::string md = regressSummaryMarkdown(lines, rows);
  EXPECT_NE(md.find("| Bbox GT | 3 | 1 | 1 | 1 | 0 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| a_stop | t | 0.00 [0.00] | **fail** x1, pass x1 0.40 [0.00, 0.80] |"), std::string::npos) << md;
  EXPECT_NE(md.find("a_stop seed 1 / Occupancy: error: killed by signal 11"), std::string::npos) << md;
  // The same lines in another order give the same reports (shards merge to the unsharded run's).
  auto shuffled = lines;
  std::reverse(shuffled.begin(), shuffled.end());
  EXPECT_EQ(regressSummaryMarkdown(shuffled, rows), md);
  EXPECT_EQ(regressSummaryJson(shuffled, rows).dump(), regressSummaryJson(lines, rows).dump());

  const std::string xml = junitXml(lines, rows);
  EXPECT_NE(xml.find("<failure type=\"criteria\" message=\"failed criteria: no_at_fault_collision\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<skipped message=\"expected failure (no_at_fault_collision): pipes &lt;outside> &amp; &quot;box&quot;"), std::string::npos)
      << xml;
  testing::TempDir dir;
  testing::writeText(dir / "junit.xml", xml);
  if (std::system("command -v xmllint > /dev/null 2>&1") != 0) GTEST_SKIP() << "xmllint is not installed (libxml2-utils)";
  const std::string schema = (testing::projectRoot() / "configs" / "schemas" / "junit.xsd").string();
  EXPECT_EQ(std::system(("xmllint --noout --schema " + schema + " " + (dir / "junit.xml").string()).c_str()), 0) << xml;
  testing::writeText(dir / "bad.xml", "<testsuites><testsuite name=\"x\"><testcase name=\"y\"/></testsuite></testsuites>");
  EXPECT_NE(std::system(("xmllint --noout --schema " + schema + " " + (dir / "bad.xml").string() + " 2>/dev/null").c_str()),
            0);  // the schema can fail: a testsuite without `tests`, a testcase without `classname`
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// The shipped library: at least 20 scenarios, each with a one-line description and tags, every
// `expect` naming a row of the default or the smoke regression config.
TEST(Regress, TheShippedLibraryLoadsAndDescribesEveryScenario) {
  const auto library = loadLibrary(scenarioFiles({testing::projectRoot() / "scenarios"}));
  EXPECT_GE(library.size(), 20u);
  std::vector<std::string> rows;
  for (const char* name : {"regress_default.yaml", "regress_smoke.yaml"}) {
    const auto config = testing::projectRoot() / "configs/experiments" / name;
    for (const auto& l : rowLabels(loadYamlFile<ClosedLoopExperimentConfig>(config).rows, config.string())) rows.push_back(l);
  }
  for (const auto& s : library) {
    for (const auto& e : s.config.expect) EXPECT_NE(std::find(rows.begin(), rows.end(), e.row), rows.end()) << s.file;
    EXPECT_FALSE(s.config.description.empty()) << s.file;
    EXPECT_EQ(s.config.description.find('\n'), std::string::npos) << s.file;
    EXPECT_FALSE(s.config.tags.empty()) << s.file;
  }
  const auto real = withTags(library, {"real_net"});
  EXPECT_GE(real.size(), 3u);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

nlohmann::json caseLine(const std::string& scenario, const std::string& row, const std::string& status, double score,
                        int collisions = 0, double completion = 1.0) {
  return {{"scenario", scenario}, {"seed", 1}, {"row", row}, {"status", status},
          {"metrics", {{"score", score}, {"collisions_at_fault", collisions}, {"route_completion", completion}}}};
}

TEST(RegressBaseline, RegressionsAndImprovementsBeyondTheTolerances) {
  const std::vector<nlohmann::json> before = {caseLine("a", "boxes", "pass", 0.9), caseLine("b", "boxes", "pass", 0.9),
                                              caseLine("c", "boxes", "pass", 0.9), caseLine("d", "boxes", "fail", 0.0, 1),
                                              caseLine("gone", "boxes", "pass", 0.9)};
  const std::vector<nlohmann::json> now = {caseLine("a", "boxes", "fail", 0.0, 1), caseLine("b", "boxes", "pass", 0.85),
                                           caseLine("c", "boxes", "pass", 0.7, 0, 0.5), caseLine("d", "boxes", "pass", 0.9),
                                           caseLine("new", "boxes", "pass", 0.9)};
  const BaselineComparison cmp = compareWithBaseline(now, before, RegressTolerances{});
  ASSERT_EQ(cmp.regressions.size(), 2u);  // a (fails, collides), c (score and completion dropped); b within 0.1
  EXPECT_EQ(cmp.regressions[0].scenario, "a");
  EXPECT_EQ(cmp.regressions[0].what, (std::vector<std::string>{"pass -> fail", "a new at-fault collision", "score 0.90 -> 0.00"}));
  EXPECT_EQ(cmp.regressions[1].what, (std::vector<std::string>{"score 0.90 -> 0.70", "route completion 1.00 -> 0.50"}));
  ASSERT_EQ(cmp.improvements.size(), 1u);
  EXPECT_EQ(cmp.improvements[0].scenario, "d");
  EXPECT_EQ(cmp.only_now, std::vector<std::string>{"new seed 1 / boxes"});
  EXPECT_EQ(cmp.only_before, std::vector<std::string>{"gone seed 1 / boxes"});
  RegressTolerances loose;
  loose.score_drop = loose.route_completion_drop = 1.0;
  loose.new_collision = false;
  EXPECT_EQ(compareWithBaseline(now, before, loose).regressions.size(), 1u);  // a newly fails, whatever the tolerances
  EXPECT_NE(cmp.markdown().find("- c seed 1 / boxes: score 0.90 -> 0.70; route completion 1.00 -> 0.50"), std::string::npos);
}

}  // namespace
}  // namespace occloop
