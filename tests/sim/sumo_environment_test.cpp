#include "sim/traffic/sumo_environment.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(SumoEnvironment, SetsSumoHomeAndFindsTheTools) {
  unsetenv("SUMO_HOME");
  const auto home = ensureSumoHome();
  ASSERT_NE(std::getenv("SUMO_HOME"), nullptr);
  EXPECT_EQ(home, std::filesystem::path(std::getenv("SUMO_HOME")));
  EXPECT_TRUE(std::filesystem::exists(sumoTool("randomTrips.py")));
  EXPECT_THROW(sumoTool("no_such_tool.py"), std::runtime_error);
  EXPECT_NE(libsumoVersion().find("1."), std::string::npos) << libsumoVersion();
}

TEST(SumoEnvironment, NetgenerateMakesAGridNet) {
  testing::TempDir dir;
  const auto net = dir / "grid.net.xml";
  const std::string cmd = sumoBinary("netgenerate").string() + " --grid --grid.number 3 --grid.length 100 --seed 1 -o " +
                          net.string() + " > " + (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << testing::readText(dir / "log.txt");
  const std::string text = testing::readText(net);
  EXPECT_NE(text.find("<net "), std::string::npos);
  EXPECT_NE(text.find("<junction "), std::string::npos);
}

}  // namespace
}  // namespace occloop
