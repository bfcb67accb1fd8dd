#include "core/math/fast_trig.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace occloop {
namespace {

TEST(FastTrig, MatchesLibmAndTheBatchMatchesTheScalarFunction) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ang(-40.f, 40.f);
  std::vector<float> x(1003);
  for (auto& v : x) v = ang(rng);
  x[0] = 0.f;
  x[1] = static_cast<float>(M_PI / 2);
  x[2] = -static_cast<float>(M_PI);
  std::vector<float> s(x.size()), c(x.size());
  fastSinCosBatch(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    double sn, cs;
    fastSinCos(x[i], sn, cs);
    EXPECT_NEAR(sn, std::sin(static_cast<double>(x[i])), 1e-14) << x[i];
    EXPECT_NEAR(cs, std::cos(static_cast<double>(x[i])), 1e-14) << x[i];
    ASSERT_EQ(s[i], static_cast<float>(sn)) << "element " << i;
    ASSERT_EQ(c[i], static_cast<float>(cs)) << "element " << i;
  }
}

}  // namespace
}  // namespace occloop
