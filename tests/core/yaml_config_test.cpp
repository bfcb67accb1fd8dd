#include "core/config/yaml_config.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

struct CostParams {
  double weight = 1.0;
  std::optional<double> clamp;
  template <class A>
  void visit(A& a) {
    a("weight", weight);
    a("clamp", clamp);
  }
};

struct ExperimentParams {
  std::string name;
  int seed = 7;
  bool verbose = false;
  std::string mode = "stp3";
  std::vector<double> horizons = {1, 2, 3};
  std::array<double, 3> origin = {0, 0, 0};
  std::map<std::string, CostParams> costs;
  CostParams safety;
  template <class A>
  void visit(A& a) {
    a.required("name", name);
    a("seed", seed);
    a("verbose", verbose);
    a.oneOf("mode", mode, {"stp3", "uniad", "any"});
    a("horizons", horizons);
    a("origin", origin);
    a("costs", costs);
    a("safety", safety);
  }
};

TEST(YamlConfig, FillsFieldsAndKeepsDefaults) {
  const auto p = loadYamlString<ExperimentParams>(
      "name: box_vs_occ\nverbose: true\nmode: uniad\nhorizons: [0.5, 1]\n"
      "costs:\n  comfort: {weight: 0.1}\n  progress: {weight: 0.5, clamp: 10}\nsafety:\n  weight: 3\n");
  EXPECT_EQ(p.name, "box_vs_occ");
  EXPECT_EQ(p.seed, 7);
  EXPECT_TRUE(p.verbose);
  EXPECT_EQ(p.mode, "uniad");
  EXPECT_EQ(p.horizons, (std::vector<double>{0.5, 1}));
  EXPECT_DOUBLE_EQ(p.costs.at("progress").weight, 0.5);
  EXPECT_DOUBLE_EQ(*p.costs.at("progress").clamp, 10);
  EXPECT_FALSE(p.costs.at("comfort").clamp);
  EXPECT_DOUBLE_EQ(p.safety.weight, 3);
}

TEST(YamlConfig, UnknownKeyNamesFileLineAndKey) {
  testing::TempDir dir;
  const auto path = dir / "exp.yaml";
  testing::writeText(path, "name: x\nseed: 3\nsafety:\n  weight: 2\n  wieght: 3\n");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlFile<ExperimentParams>(path), ConfigError, "exp.yaml:5:",
                            "unknown key 'safety.wieght'", "weight");
}

TEST(YamlConfig, WrongTypeMissingKeyAndBadChoiceAreErrors) {
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\nseed: three\n", "a.yaml"), ConfigError,
                            "a.yaml:2:", "'seed'", "expected an integer", "three");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("seed: 1\n", "b.yaml"), ConfigError, "b.yaml:1:",
                            "missing required key 'name'");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\nmode: ego\n", "c.yaml"), ConfigError,
                            "c.yaml:2:", "'mode'", "'ego' is not one of: stp3, uniad, any");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\norigin: [1, 2]\n", "d.yaml"), ConfigError,
                            "d.yaml:2:", "'origin'", "a list of 3 values");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\nhorizons: [1, a]\n", "e.yaml"), ConfigError,
                            "'horizons[1]'", "expected a number");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: [x\n", "f.yaml"), ConfigError, "f.yaml:",
                            "YAML syntax error");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlFile<ExperimentParams>("/nonexistent/x.yaml"), ConfigError,
                            "/nonexistent/x.yaml", "cannot open");
}

TEST(YamlConfig, ResolvedConfigRoundTrips) {
  auto p = loadYamlString<ExperimentParams>("name: rt\ncosts:\n  a: {weight: 2, clamp: 5}\n");
  p.seed = 42;
  const std::string text = emitYaml(toYaml(p));
  EXPECT_NE(text.find("seed: 42"), std::string::npos) << text;
  const auto back = loadYamlString<ExperimentParams>(text, "resolved");
  EXPECT_EQ(back.seed, 42);
  EXPECT_EQ(back.name, "rt");
  EXPECT_EQ(back.horizons, p.horizons);
  EXPECT_DOUBLE_EQ(*back.costs.at("a").clamp, 5);
  EXPECT_FALSE(back.safety.clamp);
}

}  // namespace
}  // namespace occloop
