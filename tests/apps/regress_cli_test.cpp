// occloop regress end to end on a tiny suite: statuses, an erring case that does not stop the
// others, resumption, shards, the time-out, JUnit XML.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/apps/cli_run.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

using CommandRun = testing::CliRun;
using testing::occloop;

const char* kNet = "net: {generate: {kind: grid, grid_number: 2, grid_length: 200, lanes: 1, sidewalks: false, crossings: false}}\n"
                   "world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, building_probability: 0,"
                   " tree_probability: 0}\n";

void writeSuite(const testing::TempDir& dir) {
  const std::string root = testing::projectRoot().string();
  std::filesystem::create_directories(dir / "suite");
  testing::writeText(dir / "suite/open_road.yaml", std::string("name: open_road\nduration: 4\ntags: [smoke]\n") + kNet +
                                                       "ego: {route: [A0B0], position: 20, speed: 5}\n"
                                                       "description: an empty road\n");
  testing::writeText(dir / "suite/blocked.yaml",
                     std::string("name: blocked\nduration: 5\ntags: [smoke]\n") + kNet +
                         "actors: [{id: wall, type: truck, edge: A0B0, position: 40, speed: 0, stop_at: 0}]\n"
                         "ego: {route: [A0B0], position: 20, speed: 8}\n"
                         "expect: [{row: \"Constant velocity\", fails: [no_at_fault_collision], reason: it never brakes}]\n");
  testing::writeText(dir / "suite/broken_net.yaml", "name: broken_net\nduration: 4\ntags: [broken]\nnet: {file: broken.net.xml}\n"
                                                    "ego: {route: [A0B0], position: 20, speed: 5}\n");
  testing::writeText(dir / "suite/broken.net.xml", "<net><edge id=");
  testing::writeText(dir / "rows.yaml", "rows:\n  - {name: \"Constant velocity\", source: gt_boxes, rasterizer: boxes, planner: " +
                                            root + "/configs/planners/constant_velocity.yaml}\n"
                                            "  - {name: Stop, source: gt_boxes, rasterizer: boxes, planner: " +
                                            root + "/configs/planners/stop.yaml}\n"
                                            "params: {replan_rate_hz: 2}\nscoring: " +
                                            root + "/configs/scoring/nuplan_closedloop.yaml\n");
}

std::map<std::string, std::string> statuses(const std::filesystem::path& results) {
  std::map<std::string, std::string> out;
  std::ifstream in(results);
  for (std::string l; std::getline(in, l);) {
    const auto j = nlohmann::json::parse(l);
    out[j["scenario"].get<std::string>() + "/" + j["row"].get<std::string>()] = j["status"].get<std::string>();
  }
  return out;
}

TEST(Regress, ASuiteReportsEveryCaseAndAnErrorDoesNotStopTheOthers) {
  testing::TempDir dir;
  writeSuite(dir);
  const std::string common = (dir / "suite").string() + " --config " + (dir / "rows.yaml").string() + " --jobs 2";
  const CommandRun r = occloop("regress " + common + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;  // a case erred
  const auto s = statuses(dir / "out/results.jsonl");
  EXPECT_EQ(s.size(), 6u) << r.out;
  EXPECT_EQ(s.at("open_road/Constant velocity"), "pass");
  EXPECT_EQ(s.at("blocked/Constant velocity"), "xfail");
  EXPECT_EQ(s.at("blocked/Stop"), "pass");
  EXPECT_EQ(s.at("broken_net/Stop"), "error");
  const std::string md = testing::readText(dir / "out/summary.md");
  EXPECT_NE(md.find("broken_net seed 1 / Stop: error: exit code 1"), std::string::npos) << md;
  EXPECT_NE(md.find("cases/broken_net/seed1/Stop/log.txt"), std::string::npos) << md;
  EXPECT_TRUE(std::filesystem::exists(dir / "out/scenarios/blocked.resolved.yaml"));
  // The rows of a scenario share one expert run: one case recorded it, the other read it.
  EXPECT_TRUE(std::filesystem::exists(dir / "out/cases/blocked/seed1/blocked@1.expert.json"));
  int recorded = 0, read = 0;
  for (const char* row : {"Constant_velocity", "Stop"}) {
    const std::string log = testing::readText(dir / "out/cases/blocked/seed1" / row / "log.txt");
    recorded += log.find("the expert's run recorded into") != std::string::npos;
    read += log.find("the expert's run read from") != std::string::npos;
  }
  EXPECT_EQ(recorded, 1);
  EXPECT_EQ(read, 1);
  if (std::system("command -v xmllint > /dev/null 2>&1") == 0) {
    const std::string schema = (testing::projectRoot() / "configs/schemas/junit.xsd").string();
    EXPECT_EQ(std::system(("xmllint --noout --schema " + schema + " " + (dir / "out/junit.xml").string()).c_str()), 0);
  }

  // A rerun runs only the erred cases again; the filter narrows the suite.
  const CommandRun again = occloop("regress " + common + " --out " + (dir / "out").string());
  EXPECT_NE(again.out.find("6 cases (2 to run"), std::string::npos) << again.out;
  const CommandRun smoke = occloop("regress " + common + " --filter smoke --out " + (dir / "out").string());
  EXPECT_EQ(smoke.code, 0) << smoke.out;
  EXPECT_NE(smoke.out.find("2 scenarios x 2 rows = 4 cases (0 to run"), std::string::npos) << smoke.out;

  // Shards: disjoint, and together the whole suite's cases with the same statuses.
  std::map<std::string, std::string> merged;
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string out = (dir / ("shard" + std::string(1, shard[0]))).string();
    occloop("regress " + common + " --filter smoke --shard " + shard + " --out " + out);
    for (const auto& [k, v] : statuses(out + "/results.jsonl")) EXPECT_TRUE(merged.emplace(k, v).second) << k;
  }
  std::map<std::string, std::string> smoke_statuses;
  for (const auto& [k, v] : s) {
    if (k.rfind("broken_net/", 0) != 0) smoke_statuses[k] = v;
  }
  EXPECT_EQ(merged, smoke_statuses);
  // occloop merge of the shards: the unsharded (smoke) run's summaries.
  const CommandRun merge = occloop("merge " + (dir / "shard1").string() + " " + (dir / "shard2").string() + " --out " +
                                   (dir / "merged").string());
  EXPECT_EQ(merge.code, 0) << merge.out;
  EXPECT_EQ(testing::readText(dir / "merged/summary.json"), testing::readText(dir / "out/summary.json"));
  EXPECT_EQ(testing::readText(dir / "merged/summary.md"), testing::readText(dir / "out/summary.md"));
  EXPECT_NE(occloop("merge " + (dir / "shard1").string() + " " + (dir / "shard1").string() + " --out " + (dir / "m2").string()).code, 0);

  // A baseline: the smoke run against itself has no regressions; against a deliberately better
  // one (blocked / Stop with a higher score) it exits non-zero and names the case.
  const CommandRun base = occloop("regress " + common + " --filter smoke --out " + (dir / "out").string() + " --update-baseline " +
                                  (dir / "base").string());
  EXPECT_EQ(base.code, 0) << base.out;
  const CommandRun same = occloop("regress " + common + " --filter smoke --out " + (dir / "out").string() + " --baseline " +
                                  (dir / "base").string());
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_NE(same.out.find("0 regressions against the baseline"), std::string::npos) << same.out;
  std::string better;
  {
    std::ifstream in(dir / "base/results.jsonl");
    for (std::string l; std::getline(in, l);) {
      auto j = nlohmann::json::parse(l);
      if (j["scenario"] == "blocked" && j["row"] == "Stop") j["metrics"]["score"] = j["metrics"]["score"].get<double>() + 0.5;
      better += j.dump() + "\n";
    }
  }
  testing::writeText(dir / "base/results.jsonl", better);
  const CommandRun worse = occloop("regress " + common + " --filter smoke --out " + (dir / "out").string() + " --baseline " +
                                   (dir / "base").string());
  EXPECT_EQ(worse.code, 2) << worse.out;
  EXPECT_NE(worse.out.find("1 regressions against the baseline"), std::string::npos) << worse.out;
  EXPECT_NE(testing::readText(dir / "out/summary.md").find("- blocked seed 1 / Stop: score "), std::string::npos);

  // A case past its time-out is killed and recorded as an error.
  const CommandRun slow = occloop("regress " + (dir / "suite/open_road.yaml").string() + " --config " + (dir / "rows.yaml").string() +
                           " --timeout 0.05 --out " + (dir / "slow").string());
  EXPECT_EQ(slow.code, 2) << slow.out;
  EXPECT_NE(testing::readText(dir / "slow/summary.md").find("timed out after"), std::string::npos);
}

// The shipped planners on the smoke suite (scenarios tagged `smoke`) against the committed
// baseline: a change that makes one newly collide, fail a criterion or lose score fails here.
// After a deliberate change, rewrite the baseline with the command in regress_smoke.yaml.
TEST(Regress, TheSmokeSuiteHasNoRegressionAgainstItsCommittedBaseline) {
  const std::filesystem::path root = testing::projectRoot();
  ASSERT_TRUE(std::filesystem::exists(root / "tests/baselines/regress_smoke/results.jsonl"));
  testing::TempDir dir;
  const CommandRun r = occloop("regress scenarios --filter smoke --config configs/experiments/regress_smoke.yaml --jobs 2 "
                               "--baseline tests/baselines/regress_smoke --out " + (dir / "smoke").string(),
                               root);
  EXPECT_EQ(r.code, 0) << r.out << testing::readText(dir / "smoke/summary.md");
  EXPECT_NE(r.out.find("6 cases"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 regressions against the baseline"), std::string::npos) << r.out;
}

// occloop sweep on a closed-loop experiment: a variant per planner override, each driving the
// scenarios in its own `occloop closedloop` process; the planner without its obstacle costs drives
// into the truck, the shipped one stops.
TEST(Sweep, AClosedLoopSweepDrivesEachVariantThroughTheScenarios) {
  testing::TempDir dir;
  writeSuite(dir);
  const std::string root = testing::projectRoot().string();
  testing::writeText(dir / "experiment.yaml",
                     "rows:\n  - {name: \"Bbox GT\", source: gt_boxes, rasterizer: boxes, planner: " + root +
                         "/configs/planners/stp3_closedloop.yaml}\n"
                         "scenarios: [suite/blocked.yaml]\nparams: {replan_rate_hz: 2}\nscoring: " + root +
                         "/configs/scoring/nuplan_closedloop.yaml\n");
  testing::writeText(dir / "sweep.yaml", "experiment: experiment.yaml\nlist:\n"
                                         "  - {name: \"no obstacle costs\", set: {costs.safety.weight: 0, costs.headway.weight: 0}}\n"
                                         "  - {name: \"as shipped\", set: {costs.safety.weight: 1}}\n");
  const CommandRun r = occloop("sweep --config " + (dir / "sweep.yaml").string() + " --jobs 2 --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| variant | row | episodes | score |"), std::string::npos) << r.out;
  const auto js = nlohmann::json::parse(testing::readText(dir / "out/sweep.json"));
  ASSERT_EQ(js.size(), 2u) << js.dump();
  EXPECT_EQ(js[0]["variant"], "no obstacle costs");
  EXPECT_EQ(js[0]["at_fault_episodes"], 1) << js.dump();
  EXPECT_EQ(js[1]["at_fault_episodes"], 0) << js.dump();
  EXPECT_TRUE(std::filesystem::exists(dir / "out/sweep.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/01_as_shipped/episodes/blocked/Bbox_GT.jsonl"));
  // --seed: every variant's scenarios run with that seed (recorded in the resolved sweep and in
  // each episode's id), so weights tuned on one seed can be reported on another.
  const CommandRun seeded =
      occloop("sweep --config " + (dir / "sweep.yaml").string() + " --jobs 2 --seed 7 --out " + (dir / "seeded").string());
  ASSERT_EQ(seeded.code, 0) << seeded.out;
  EXPECT_NE(testing::readText(dir / "seeded/sweep.resolved.yaml").find("scenario_seed: 7"), std::string::npos);
  EXPECT_NE(testing::readText(dir / "seeded/00_no_obstacle_costs/results.jsonl").find("@7"), std::string::npos);
  EXPECT_EQ(testing::readText(dir / "out/00_no_obstacle_costs/results.jsonl").find("@7"), std::string::npos);
}

}  // namespace
}  // namespace occloop
