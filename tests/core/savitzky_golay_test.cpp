// The Savitzky-Golay filter against scipy.signal.savgol_filter (scipy 1.10.1, mode "interp") on one
// sequence, for the four settings nuPlan's comfort metrics use: even and odd windows, smoothing and
// first and second derivatives.

#include "core/math/savitzky_golay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace occloop {
namespace {

// y_k = sin(0.3 k) + 0.01 k^2 + 0.05 ((7 k) mod 5), k = 0 .. 19.
std::vector<double> sequence() {
  std::vector<double> y;
  for (int k = 0; k < 20; ++k) y.push_back(std::sin(0.3 * k) + 0.01 * k * k + ((k * 7) % 5) * 0.05);
  return y;
}

void expectNear(const std::vector<double>& got, const std::vector<double>& want, double tol) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], tol * std::max(1.0, std::abs(want[i]))) << i;
}

TEST(SavitzkyGolay, EqualsScipysSavgolFilter) {
  const std::vector<double> y = sequence();
  // savgol_filter(y, 8, 2): an even window, centred half a sample after its output.
  expectNear(savitzkyGolay(y, 8, 2),
             {0.037394192577677385, 0.40019894573554299, 0.71215359229948982, 0.97325813226951774, 1.2708323060992344,
              1.3746601854781946, 1.4646605091678482, 1.437487822222006, 1.3768523546969755, 1.2866982423274362,
              1.1753929739130644, 1.1395217137497153, 1.0959154427744697, 1.1386850563365187, 1.2714705244182205,
              1.4916575092424957, 1.6521242923037618, 2.0581263624329109, 2.5775531045708844, 3.2104045187176822},
             1e-10);
  // savgol_filter(y, 15, 2, deriv=1, delta=0.1)
  expectNear(savitzkyGolay(y, 15, 2, 1, 0.1),
             {2.9284769976722962, 2.5883770924064122, 2.2482771871405283, 1.9081772818746445, 1.5680773766087608,
              1.227977471342877, 0.88787756607699297, 0.54777766081108292, 0.28930814355225909, 0.19909756674917239,
              0.30306957690763947, 0.48065887310126937, 0.8654032201023939, 1.336782949988718, 1.808162679875019,
              2.2795424097613202, 2.7509221396476211, 3.2223018695339234, 3.6936815994202243, 4.1650613293065248},
             1e-9);
  // savgol_filter(y, 5, 3, deriv=2, delta=0.1)
  expectNear(savitzkyGolay(y, 5, 3, 2, 0.1),
             {-27.12905216270007, -16.807768160953174, -6.4864841592063183, -8.3900713155205935, -2.5417122802790146,
              -3.1114876785831207, -6.4770725996080998, -9.0854258721618102, -7.4511475729840484, 1.8512056561795909,
              4.3430181757468489, 3.3731323660170176, 2.2805887315640501, 4.415384435138499, 13.158253105926548,
              14.080556193660108, 10.671335681790794, 6.487530578883117, 17.989747204270902, 29.491963829658602},
             1e-8);
  // savgol_filter(y, 5, 2, deriv=1, delta=0.1)
  expectNear(savitzkyGolay(y, 5, 2, 1, 0.1),
             {4.299181706741857, 3.650533290821226, 3.0018848749005991, 2.1213461724576241, 1.5825783919428953,
              1.4515734589537543, 0.55256256921267344, 0.21138533693251094, -0.75128473205169577, -1.026253294075524,
              -0.5710928220690803, -0.61393253019032312, 0.094587974012367848, 0.2813758238375702, 1.1529477104369039,
              2.6493141172902357, 3.4493380050525704, 4.7270892714147781, 5.3758423293030884, 6.0245953871914066},
             1e-9);
}

TEST(SavitzkyGolay, AQuadraticPassesUnchangedAndBadSettingsThrow) {
  std::vector<double> q;
  for (int k = 0; k < 12; ++k) q.push_back(2.0 + 0.5 * k - 0.25 * k * k);
  expectNear(savitzkyGolay(q, 7, 2), q, 1e-12);
  const auto slope = savitzkyGolay(q, 7, 2, 1, 0.5);  // d/dt with t = 0.5 k: (0.5 - 0.5 k) / 0.5
  for (int k = 0; k < 12; ++k) EXPECT_NEAR(slope[k], (0.5 - 0.5 * k) / 0.5, 1e-10);
  EXPECT_THROW(savitzkyGolay(q, 13, 2), std::invalid_argument);  // longer than the data
  EXPECT_THROW(savitzkyGolay(q, 3, 3), std::invalid_argument);   // degree not below the window
}

}  // namespace
}  // namespace occloop
