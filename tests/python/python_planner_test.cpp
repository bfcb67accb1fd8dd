// The `python` planner: a class written in Python plans through the registry like any planner (the
// planner contract, tests/planning/planner_contract_test.cpp, runs it in this binary too), sees the
// planning input as numpy, and its errors arrive with the class's name and Python's message.

#include "python/planner/python_planner.hpp"

#include <gtest/gtest.h>
#include <pybind11/embed.h>

#include <cstdlib>
#include <filesystem>

#include "core/config/yaml_config.hpp"
#include "planning/planners/planner_config.hpp"
#include "planning/raster/rasterizer.hpp"
#include "tests/planning/planning_scenes.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// Before the contract test's instantiation reads the registry's names.
const bool kRegistered = (registerPythonPlanner(), true);

using testing::straightRoad;

// A planner file of `params` (YAML) and the module `code` beside it.
std::unique_ptr<Planner> plannerOf(const testing::TempDir& dir, const std::string& code, const std::string& params) {
  testing::writeText(dir / "planner_module.py", code);
  testing::writeText(dir / "planner.yaml", "planner: python\nparams:\n  module: planner_module.py\n" + params);
  return makePlanner(loadPlannerConfig(dir / "planner.yaml"));
}

TEST(PythonPlanner, TheExampleFollowsTheRouteAndSlowsForWhatIsAhead) {
  ASSERT_TRUE(kRegistered);
  const auto planner = makePlanner(loadPlannerConfig(testing::projectRoot() / "configs/planners/python_route_follower.yaml"));
  EXPECT_EQ(planner->name(), "python");
  const Plan free = planner->plan(straightRoad({}, 6.0));
  const Plan blocked = planner->plan(straightRoad({testing::carBox(14, 0)}, 6.0));
  ASSERT_EQ(free.trajectory.size(), 6u);
  EXPECT_NEAR(free.trajectory.points.back().y, 0.0, 1e-9);              // on the centreline
  EXPECT_GT(free.trajectory.points.back().x, 6.0 * 3.0);                 // speeds up towards 8 m/s
  EXPECT_LT(blocked.trajectory.points.back().x, 14.0 - 2.0);             // stops short of the car
  EXPECT_LT(blocked.trajectory.points.back().v, free.trajectory.points.back().v);
}

TEST(PythonPlanner, OptionsReachTheClassAndTheInputIsNumpy) {
  testing::TempDir dir;
  const std::string code =
      "import numpy as np\n"
      "class Echo:\n"
      "    def __init__(self, step, label='x'):\n"
      "        self.step = step\n"
      "    def plan(self, p):\n"
      "        assert p.bev.obstacle.shape == (7, 200, 200) and p.bev.obstacle.dtype == np.float32\n"
      "        assert p.route_centreline.shape[1] == 2 and p.command == 'forward'\n"
      "        n = p.horizon.steps\n"
      "        return np.array([[self.step * (k + 1), 0.0, 0.0] for k in range(n)])\n";
  const auto planner = plannerOf(dir, code, "  class: Echo\n  options: {step: 2.5, label: 'y'}\n");
  const Plan plan = planner->plan(straightRoad({}, 5.0));
  ASSERT_EQ(plan.trajectory.size(), 6u);
  EXPECT_DOUBLE_EQ(plan.trajectory.points[3].x, 10.0);
  EXPECT_DOUBLE_EQ(plan.trajectory.points[3].t, 2.0);
  EXPECT_DOUBLE_EQ(plan.trajectory.points[3].v, 5.0);  // 2.5 m per 0.5 s
}

TEST(PythonPlanner, PythonErrorsAndBadOutputsNameTheClass) {
  testing::TempDir dir;
  const std::string code =
      "import numpy as np\n"
      "class Raises:\n"
      "    def plan(self, p):\n"
      "        raise RuntimeError('no plan today')\n"
      "class Short:\n"
      "    def plan(self, p):\n"
      "        return np.zeros((2, 3))\n"
      "class Nan:\n"
      "    def plan(self, p):\n"
      "        return np.full((6, 3), np.nan)\n";
  OCCLOOP_EXPECT_THROW_WITH(plannerOf(dir, code, "  class: Raises\n")->plan(straightRoad({}, 5.0)), std::runtime_error,
                            "python planner Raises", "no plan today");
  OCCLOOP_EXPECT_THROW_WITH(plannerOf(dir, code, "  class: Short\n")->plan(straightRoad({}, 5.0)), std::invalid_argument,
                            "python planner Short", "(6, 3) array");
  OCCLOOP_EXPECT_THROW_WITH(plannerOf(dir, code, "  class: Nan\n")->plan(straightRoad({}, 5.0)), std::invalid_argument,
                            "non-finite pose at step 1");
}

// A module named (not a file) that the process found on a sys.path entry added at run time: the
// entry is exported in PYTHONPATH, so child processes (regress, sweep) find the module too.
TEST(PythonPlanner, AModuleFoundOnSysPathIsFoundByChildProcesses) {
  testing::TempDir dir;
  testing::writeText(dir / "sys_path_planner.py", "class P:\n    def plan(self, p):\n        return [[1, 0, 0]] * 6\n");
  testing::writeText(dir / "planner.yaml", "planner: python\nparams: {module: sys_path_planner, class: P}\n");
  makePlanner(loadPlannerConfig(testing::projectRoot() / "configs/planners/python_route_follower.yaml"));  // the interpreter
  {
    pybind11::gil_scoped_acquire gil;
    pybind11::module_::import("sys").attr("path").attr("insert")(0, dir.path().string());
  }
  const auto planner = makePlanner(loadPlannerConfig(dir / "planner.yaml"));
  EXPECT_EQ(planner->plan(straightRoad({}, 3.0)).trajectory.size(), 6u);
  const char* exported = std::getenv("PYTHONPATH");
  ASSERT_NE(exported, nullptr);
  EXPECT_NE(std::string(exported).find(std::filesystem::absolute(dir.path()).string()), std::string::npos) << exported;
}

TEST(PythonPlanner, ABadPlannerFileIsAConfigErrorNamingIt) {
  testing::TempDir dir;
  OCCLOOP_EXPECT_THROW_WITH(plannerOf(dir, "class A:\n    pass\n", "  class: B\n"), ConfigError, "planner.yaml",
                            "params.class 'B'");
  OCCLOOP_EXPECT_THROW_WITH(plannerOf(dir, "class A:\n    def __init__(self):\n        pass\n",
                                      "  class: A\n  options: {speed: 3}\n"),
                            ConfigError, "python planner A", "speed");
  OCCLOOP_EXPECT_THROW_WITH(plannerOf(dir, "class A:\n  pass\n", "  class: A\n  options: [1, 2]\n"), ConfigError,
                            "params.options", "expected a mapping");
  OCCLOOP_EXPECT_THROW_WITH(plannerOf(dir, "def broken(:\n", "  class: A\n"), ConfigError, "SyntaxError");
  testing::writeText(dir / "nowhere.yaml", "planner: python\nparams: {module: nowhere.py, class: A}\n");
  OCCLOOP_EXPECT_THROW_WITH(makePlanner(loadPlannerConfig(dir / "nowhere.yaml")), ConfigError, "nowhere.py",
                            "no such file");
  testing::writeText(dir / "typo.yaml", "planner: python\nparams: {module: nowhere.py, clas: A}\n");
  OCCLOOP_EXPECT_THROW_WITH(makePlanner(loadPlannerConfig(dir / "typo.yaml")), ConfigError, "clas");
}

}  // namespace
}  // namespace occloop
