#include "core/config/yaml_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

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

struct BoundedParams {
  double dt = 0.5;
  int steps = 6;
  double fraction = 0.2;
  std::array<double, 2> speed = {0, 15};
  std::vector<double> weights = {1, 2};
  std::optional<double> limit;
  std::map<std::string, double> mix = {{"car", 1.0}};
  template <class A>
  void visit(A& a) {
    a("dt", dt, Domain::positive());
    a("steps", steps, Domain::closed(1, 100));
    a("fraction", fraction, Domain::fraction());
    a("speed", speed, Domain::nonNegative().ordered());
    a("weights", weights, Domain::nonNegative());
    a("limit", limit, Domain::halfOpen(0, 10));
    a("mix", mix, Domain::nonNegative());
  }
};

// A value outside its declared domain names the file, the line, the key, the value and the domain.
TEST(YamlConfig, ValuesOutsideTheirDomainNameFileLineKeyValueAndDomain) {
  const auto ok = loadYamlString<BoundedParams>("dt: 0.1\nsteps: 100\nfraction: 1\nspeed: [2, 2]\nlimit: 0\n");
  EXPECT_EQ(ok.steps, 100);
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("steps: 3\ndt: 0\n", "a.yaml"), ConfigError, "a.yaml:2:",
                            "key 'dt': 0, allowed > 0");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("steps: 0\n", "b.yaml"), ConfigError, "b.yaml:1:",
                            "key 'steps': 0, allowed 1 .. 100");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("fraction: 7\n", "c.yaml"), ConfigError, "c.yaml:1:",
                            "key 'fraction': 7, allowed 0 .. 1");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("speed: [9, 3]\n", "d.yaml"), ConfigError, "d.yaml:1:",
                            "key 'speed': [9, 3], allowed [min, max] with min <= max");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("speed: [-1, 3]\n", "e.yaml"), ConfigError,
                            "key 'speed[0]': -1, allowed [min, max] with each >= 0");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("weights: [1, -2]\n", "f.yaml"), ConfigError,
                            "key 'weights[1]': -2");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("limit: 10\n", "g.yaml"), ConfigError,
                            "key 'limit': 10, allowed [0, 10)");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("mix: {car: 1, bus: -0.5}\n", "h.yaml"), ConfigError,
                            "key 'mix.bus': -0.5");
}

struct NamedOutput {
  std::string channel = "CAM_FRONT";
  std::string version;
  template <class A>
  void visit(A& a) {
    a.fileName("channel", channel);
    a.fileName("version", version, true);
  }
};

// A name that becomes a file or folder under the output may not leave it.
TEST(YamlConfig, FileNamesThatLeaveTheOutputFolderAreErrors) {
  EXPECT_EQ(loadYamlString<NamedOutput>("version: v1.0-x\n").channel, "CAM_FRONT");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<NamedOutput>("version: v1\nchannel: ../../etc\n", "r.yaml"), ConfigError,
                            "r.yaml:2:", "key 'channel': '../../etc' is not a file name");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<NamedOutput>("channel: X\n", "s.yaml"), ConfigError,
                            "missing required key 'version'");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<NamedOutput>("version: ..\n", "t.yaml"), ConfigError, "'..' is not a file name");
}

TEST(YamlConfig, NonFiniteNumbersDuplicateKeysAndSecondDocumentsAreErrors) {
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<BoundedParams>("dt: .nan\n", "a.yaml"), ConfigError, "a.yaml:1:",
                            "'dt'", "a finite number");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\nhorizons: [1, .inf]\n", "b.yaml"), ConfigError,
                            "'horizons[1]'", "a finite number");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\nseed: 1\nseed: 2\n", "c.yaml"), ConfigError,
                            "c.yaml:3:", "key 'seed' is given twice (first at line 2)");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\nsafety:\n  weight: 1\n  weight: 2\n", "d.yaml"),
                            ConfigError, "d.yaml:4:", "'weight' is given twice");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\n---\nname: y\n", "e.yaml"), ConfigError, "e.yaml:",
                            "a second YAML document");
  EXPECT_EQ(loadYamlString<ExperimentParams>("---\nname: x\n", "f.yaml").name, "x");  // one document, marked
  EXPECT_EQ(loadYamlString<BoundedParams>("", "g.yaml").steps, 6);  // an empty file keeps the defaults
  // yaml-cpp's own LoadAll never ends on this text (a fuzzer's find): an error, at once.
  EXPECT_THROW(loadYamlString<BoundedParams>(",'", "h.yaml"), ConfigError);
}

// `levels` anchors, each a list of ten aliases of the one before: 10^levels nodes once expanded.
std::string nestedAnchors(const std::string& indent, int levels) {
  std::string text = indent + "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k < levels; ++k) {
    const std::string prev = "*a" + std::to_string(k - 1);
    text += indent + "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int j = 0; j < 10; ++j) text += (j ? ", " : "") + prev;
    text += "]\n";
  }
  return text;
}

// `n` uses of *a4 (111111 nodes each) in a flow list of `{name: *a4}` mappings or in one mapping.
std::string usesOfA4(int n, bool mappings) {
  std::string text = mappings ? "[" : "{";
  for (int k = 0; k < n; ++k) {
    if (k > 0) text += ", ";
    if (mappings) {
      text += "{name: *a4}";
    } else {
      text += "m";
      text += std::to_string(k);
      text += ": *a4";
    }
  }
  text += mappings ? "]" : "}";
  return text;
}

TEST(YamlConfig, AliasesThatExpandPastTheBoundAreRefusedWhileReading) {
  // Ten levels under an unknown top-level key; five levels (123455 nodes, under the bound) used
  // twelve times as a list of cost mappings or as a mapping's values (a vehicle mix): refused by
  // the parse (before any reader walks it), naming the file, the line of the top-level key under
  // which the bound was crossed, and the bound.
  const std::string more = "more than " + std::to_string(kMaxYamlExpandedNodes);
  const char* bound = more.c_str();
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: x\nbomb:\n" + nestedAnchors("  ", 10), "a.yaml"),
                            ConfigError, "a.yaml:2:", bound, "aliases");
  const std::string anchors = "anchors:\n" + nestedAnchors("  ", 5);
  EXPECT_NO_THROW(parseYamlText(anchors, "ok.yaml"));  // the anchors alone stay under the bound
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>(anchors + "costs: " + usesOfA4(12, true) + "\n", "b.yaml"),
                            ConfigError, "b.yaml:7:", bound);
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>(anchors + "mix: " + usesOfA4(12, false) + "\n", "c.yaml"),
                            ConfigError, "c.yaml:7:", bound);
  // Aliases that stay small are YAML as usual (then the reader's own checks apply).
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ExperimentParams>("name: &n x\nother: *n\n", "d.yaml"), ConfigError,
                            "d.yaml:2:", "unknown key 'other'");
}

// An anchor that holds its own alias is a cycle, and a long chain of anchors is deep: both are
// refused by the depth bound instead of overflowing the stack.
TEST(YamlConfig, AnAnchorHoldingItsOwnAliasIsRefused) {
  const std::string deeper = "deeper than " + std::to_string(kMaxYamlDepth);
  OCCLOOP_EXPECT_THROW_WITH(parseYamlText("name: x\nloop: &a [*a]\n", "e.yaml"), ConfigError, "e.yaml:2:",
                            deeper.c_str());
  OCCLOOP_EXPECT_THROW_WITH(parseYamlText("loop: &a {b: *a}\n", "f.yaml"), ConfigError, "f.yaml:1:", deeper.c_str());
  std::string chain = "c0: &c0 [x]\n";
  for (int k = 1; k < 5000; ++k) {
    const std::string name = std::to_string(k), prev = std::to_string(k - 1);
    chain.append("c").append(name).append(": &c").append(name).append(" [*c").append(prev).append("]\n");
  }
  OCCLOOP_EXPECT_THROW_WITH(parseYamlText(chain, "g.yaml"), ConfigError, "g.yaml:", deeper.c_str());
}

TEST(YamlConfig, AConfigThatIsNotARegularFileIsRefused) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "folder.yaml");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlFile<BoundedParams>(dir / "folder.yaml"), ConfigError, "folder.yaml",
                            "not a regular file");
}

TEST(Domain, DescribesItselfAndChecksBothEnds) {
  EXPECT_EQ(Domain::positive().describe(), "> 0");
  EXPECT_EQ(Domain::closed(1, 5).describe(), "1 .. 5");
  EXPECT_EQ(Domain::halfOpen(0, 1).describe(), "[0, 1)");
  EXPECT_EQ(Domain::atLeast(2).describe(), ">= 2");
  EXPECT_FALSE(Domain::positive().contains(0));
  EXPECT_TRUE(Domain::nonNegative().contains(0));
  EXPECT_FALSE(Domain::any().contains(std::nan("")));
  EXPECT_FALSE(Domain::halfOpen(0, 1).contains(1));
  EXPECT_TRUE(Domain::openClosed(0, 1).contains(1));
}

}  // namespace
}  // namespace occloop
