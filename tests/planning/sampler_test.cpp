#include "planning/sampling/trajectory_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "core/geometry/polyline.hpp"

namespace occloop {
namespace {

PlanningInput inputAt(double speed) {
  PlanningInput in;
  in.ego.speed = speed;
  in.bev = BevLayers::empty();
  return in;
}

TEST(Stp3Sampler, StatisticsMatchTheConfiguredDistributions) {
  Stp3SamplerParams p;
  p.seed = 11;
  const CandidateSet c = makeStp3Sampler(p)->sample(inputAt(6.0));
  ASSERT_EQ(c.size(), 1800);
  int straight = 0, kept_speed = 0, mirrored = 0, curves = 0;
  double speed_sum = 0;
  int speed_n = 0;
  for (int i = 0; i < c.size(); ++i) {
    const float y_end = c.y[c.index(i, 5)];
    if (std::abs(c.yaw[c.index(i, 5)]) < 1e-6f && std::abs(y_end) < 1e-4f) ++straight;
    if (std::abs(c.initial_speed[i] - 6.0f) < 1e-6f) {
      ++kept_speed;
    } else {
      speed_sum += c.initial_speed[i];
      ++speed_n;
    }
    if (i >= 360) {
      ++curves;
      mirrored += c.yaw[c.index(i, 5)] < 0;
    }
  }
  // 20% straight lines (the first 360), plus curves of (near) zero length.
  EXPECT_GE(straight, 360);
  EXPECT_LE(straight, 400);
  EXPECT_NEAR(kept_speed / 1800.0, 0.2, 0.03);
  EXPECT_NEAR(speed_sum / speed_n, 7.5, 0.4);  // U(0, 15)
  EXPECT_NEAR(double(mirrored) / curves, 0.5, 0.05);
  // Acceleration U(-3, 7): estimate from speeds at t = 0.5 of the candidates that did not stop.
  double accel_sum = 0;
  int accel_n = 0;
  for (int i = 0; i < c.size(); ++i) {
    const double a = (c.v[c.index(i, 0)] - c.initial_speed[i]) / 0.5;
    if (c.v[c.index(i, 0)] > 0) {
      accel_sum += a;
      ++accel_n;
    }
  }
  EXPECT_NEAR(accel_sum / accel_n, 2.0, 0.5);
}

// A candidate that ramps its acceleration from the ego's: at jerk j from a0 to a (reached at
// T = |a - a0| / j), v(t) = v0 + a0 t + (a - a0) t^2 / (2 T) before T and linear after; the
// others are ST-P3's, the same candidates as without ramps.
TEST(Stp3Sampler, RampedCandidatesStartFromTheEgosAcceleration) {
  CandidateSet c;
  appendCurvatureProfileCandidates({{10.0, -3.0, 0.0, 0.0, 1.0, 2.0}}, 6, 0.5, c);  // a0 1, jerk 2: T = 2 s
  const auto speedAt = [](double t) {
    const double T = 2.0;
    return t <= T ? 10.0 + t - 4.0 * t * t / (2 * T) : 10.0 + T - 4.0 * T / 2 - 3.0 * (t - T);
  };
  const auto distanceAt = [](double t) {  // the integral of speedAt
    const double T = 2.0;
    const double sT = 10.0 * T + T * T / 2 - 4.0 * T * T / 6;
    return t <= T ? 10.0 * t + t * t / 2 - 4.0 * t * t * t / (6 * T) : sT + 8.0 * (t - T) - 1.5 * (t - T) * (t - T);
  };
  for (int k = 0; k < 6; ++k) {
    const double t = 0.5 * (k + 1);
    EXPECT_NEAR(c.v[k], speedAt(t), 1e-5) << t;
    EXPECT_NEAR(c.x[k], distanceAt(t), 1e-4) << t;
  }
  // Braking to a stop: from 2 m/s, 0 to -4 m/s^2 in T = 0.5 s, it is at 1 m/s after
  // 2 T - 4 T^2 / 6 = 0.83 m, then stops 1 / 8 m further at 0.75 s (an instant -4 m/s^2 stop
  // takes 0.5 m) and stands.
  CandidateSet stop;
  appendCurvatureProfileCandidates({{2.0, -4.0, 0.0, 0.0, 0.0, 8.0}}, 6, 0.5, stop);
  EXPECT_NEAR(stop.v[0], 1.f, 1e-4);
  EXPECT_NEAR(stop.x[0], 2.0 * 0.5 - 4.0 * 0.25 / 6, 1e-4);
  EXPECT_EQ(stop.v[5], 0.f);
  EXPECT_NEAR(stop.x[5], 2.0 * 0.5 - 4.0 * 0.25 / 6 + 0.125, 1e-3);
  EXPECT_NEAR(stop.x[5], stop.x[1], 1e-6);

  Stp3SamplerParams p;
  p.seed = 5;
  p.current_speed_fraction = 1.0;
  PlanningInput in = inputAt(8.0);
  in.ego.acceleration = 1.5;
  const CandidateSet plain = makeStp3Sampler(p)->sample(in);
  p.ramped_fraction = 0.5;
  p.acceleration_jerk = 3.0;
  const CandidateSet ramped = makeStp3Sampler(p)->sample(in);
  int ramps = 0;
  for (int i = 0; i < plain.size(); ++i) {
    const bool same = plain.v[plain.index(i, 0)] == ramped.v[ramped.index(i, 0)];
    if (same) continue;
    ++ramps;
    // Its first half second: the acceleration moved from 1.5 by at most 3 m/s^3 x 0.5 s.
    const double mean_accel = (ramped.v[ramped.index(i, 0)] - 8.0) / 0.5;
    EXPECT_NEAR(mean_accel, 1.5, 0.75 + 1e-4) << i;
  }
  EXPECT_NEAR(ramps, 900, 60);  // half of them (those whose drawn acceleration is not 1.5 already)
  // At rest nothing ramps.
  in.ego.speed = 0.0;
  p.ramped_fraction = 0.5;
  const CandidateSet at_rest = makeStp3Sampler(p)->sample(in);
  p.ramped_fraction = 0.0;
  EXPECT_EQ(at_rest.v, makeStp3Sampler(p)->sample(in).v);
}

// Route candidates follow the route's lane through a turn: a route that runs straight to x = 10
// and then turns left by 90 degrees; the ego 0.6 m right of it. Each candidate's poses lie on the
// line shifted by an offset between the ego's and its target, its last heading is the route's
// after the turn, and the other candidates are those without route candidates.
// The ramped profile equals, bit for bit, the integration that evaluates the acceleration at both
// ends of every sub-step with its divisions (the form the speed-up replaced), on random profiles
// that ramp up and down, settle within or past the horizon and stop on the way.
TEST(Stp3Sampler, RampedProfilesEqualTheSubStepIntegrationTheyReplace) {
  const auto reference = [](const CurveProfile& p, int steps, double dt, std::vector<double>& s_out, std::vector<float>& v_out) {
    constexpr int kSub = 20;
    const double h = dt / kSub, ramp_s = std::abs(p.accel - p.a0) / p.jerk;
    double t = 0.0, v = std::max(0.0, p.v0), s = 0.0;
    const auto accelAt = [&](double time) { return time >= ramp_s ? p.accel : p.a0 + (p.accel - p.a0) * time / ramp_s; };
    for (int k = 0; k < steps; ++k) {
      for (int m = 0; m < kSub; ++m, t += h) {
        const double a0 = accelAt(t), a1 = accelAt(t + h);
        const double v1 = v + 0.5 * (a0 + a1) * h;
        if (v1 <= 0.0) {
          const double a = 0.5 * (a0 + a1);
          s += a < 0 ? v * v / (-2.0 * a) : 0.0;
          v = 0.0;
          continue;
        }
        s += h * (v + h * (a0 / 3.0 + a1 / 6.0));
        v = v1;
      }
      s_out.push_back(s);
      v_out.push_back(static_cast<float>(v));
    }
  };
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> speed(0.0, 15.0), accel(-6.0, 3.0), jerk(0.5, 8.0);
  int stopped = 0;
  for (int k = 0; k < 500; ++k) {
    const CurveProfile p{speed(rng), accel(rng), 0.0, 0.0, k % 7 ? accel(rng) : -0.0, k % 11 ? jerk(rng) : 1.0};
    std::vector<double> s_ref, s(6);
    std::vector<float> v_ref, v(6);
    reference(p, 6, 0.5, s_ref, v_ref);
    rampedSpeedProfile(p, 6, 0.5, s.data(), v.data());
    for (int i = 0; i < 6; ++i) {
      ASSERT_EQ(s[i], s_ref[i]) << "profile " << k << " step " << i;
      ASSERT_EQ(v[i], v_ref[i]) << "profile " << k << " step " << i;
    }
    stopped += v.back() == 0.0f;
  }
  EXPECT_GT(stopped, 50);  // the stop within a sub-step is exercised
}

TEST(Stp3Sampler, RouteCandidatesFollowTheRouteThroughATurn) {
  Stp3SamplerParams p;
  p.seed = 2;
  p.num_samples = 100;
  p.current_speed_fraction = 1.0;
  p.acceleration = {0.0, 0.5};
  PlanningInput in = inputAt(6.0);
  const CandidateSet plain = makeStp3Sampler(p)->sample(in);
  p.route_fraction = 0.3;
  p.route_lateral_offset_m = 0.5;
  EXPECT_EQ(makeStp3Sampler(p)->sample(in).size(), 100);  // no route: none added
  in.route_centreline = {{-5, 0.6}, {10, 0.6}, {10, 40.6}};
  const CandidateSet c = makeStp3Sampler(p)->sample(in);
  ASSERT_EQ(c.size(), 130);
  EXPECT_TRUE(std::equal(plain.x.begin(), plain.x.end(), c.x.begin()));
  for (int i = 100; i < 130; ++i) {
    for (int k = 0; k < c.steps; ++k) {
      const int q = c.index(i, k);
      const Eigen::Vector2d pose(c.x[q], c.y[q]);
      const PolylinePoint on = projectOntoPolyline(in.route_centreline, pose);
      EXPECT_LE(std::abs(on.lateral), 0.6 + 1e-3) << i << " " << k;  // from 0.6 m right to within 0.5 m
      EXPECT_NEAR(c.v[q], 6.0 + 0.25 * (k + 1) * 0.5, 0.25 * (k + 1) * 0.5 + 1e-3);  // 0 .. 0.5 m/s^2
    }
    // 6 m/s or more for 3 s: 18 m or more along the route from x = 0, 8 m or more past the turn,
    // heading +y.
    EXPECT_NEAR(c.yaw[c.index(i, c.steps - 1)], M_PI / 2, 0.15) << i;
    EXPECT_GT(c.y[c.index(i, c.steps - 1)], 0.6 + 8.0 - 0.5 - 1e-3) << i;
  }
  // Route candidates count towards the most a plan may have.
  p.num_samples = static_cast<int>(kMaxCandidates) - 10;
  EXPECT_THROW(makeStp3Sampler(p), std::invalid_argument);
}

TEST(Stp3Sampler, IsAPureFunctionOfSeedAndInput) {
  Stp3SamplerParams p;
  p.seed = 3;
  const auto s = makeStp3Sampler(p);
  const CandidateSet a = s->sample(inputAt(5)), b = s->sample(inputAt(5));
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  p.seed = 4;
  EXPECT_NE(makeStp3Sampler(p)->sample(inputAt(5)).x, a.x);
}

TEST(Sampler, CirclesLieOnTheirCircle) {
  CandidateSet c;
  const double kappa = 0.1;
  appendCurvatureProfileCandidate(5.0, 0.0, kappa, 0.0, 6, 0.5, c);
  for (int k = 0; k < 6; ++k) {
    const double s = 5.0 * (k + 1) * 0.5;
    EXPECT_NEAR(c.x[k], std::sin(kappa * s) / kappa, 2e-3);
    EXPECT_NEAR(c.y[k], (1 - std::cos(kappa * s)) / kappa, 2e-3);
    EXPECT_NEAR(c.yaw[k], kappa * s, 1e-6);
  }
  // Braking stops the vehicle rather than reversing it.
  CandidateSet stop;
  appendCurvatureProfileCandidate(2.0, -3.0, 0.0, 0.0, 6, 0.5, stop);
  EXPECT_NEAR(stop.x[5], 2.0 * 2.0 / (2 * 3.0), 1e-4);
  EXPECT_EQ(stop.v[5], 0.f);
}

// Clothoids over ST-P3's ranges against a 20000-node midpoint reference: the 24-node integration
// with per-segment curvature (sinc) is within millimetres on average, centimetres at worst for the
// clothoid scales A >= 20 m, and a few decimetres at most on the sharpest spirals (A = 6 m, whose
// heading turns by tens of radians in 3 s).
TEST(Sampler, ClothoidsMatchAFineReference) {
  const auto reference = [](double k0, double r, double s) {
    const int n = 20000;
    const double h = s / n;
    double x = 0, y = 0;
    for (int m = 0; m < n; ++m) {
      const double sm = (m + 0.5) * h, th = k0 * sm + 0.5 * r * sm * sm;
      x += h * std::cos(th);
      y += h * std::sin(th);
    }
    return Eigen::Vector2d(x, y);
  };
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0, worst_gentle = 0, total = 0;
  int n = 0;
  for (int t = 0; t < 300; ++t) {
    const double v = 15 * u(rng), a = -3 + 10 * u(rng), scale = 6 + 74 * u(rng);
    const double rate = (u(rng) < 0.5 ? -1 : 1) / (scale * scale), k0 = 0.02 * (u(rng) - 0.5);
    CandidateSet c;
    appendCurvatureProfileCandidate(v, a, k0, rate, 6, 0.5, c);
    const double t_stop = a < 0 ? v / -a : 1e9;
    for (int k = 0; k < 6; ++k) {
      const double tk = std::min((k + 1) * 0.5, t_stop), s = v * tk + 0.5 * a * tk * tk;
      const double e = (reference(k0, rate, s) - Eigen::Vector2d(c.x[k], c.y[k])).norm();
      worst = std::max(worst, e);
      if (scale >= 20) worst_gentle = std::max(worst_gentle, e);
      total += e;
      ++n;
    }
  }
  EXPECT_LT(total / n, 0.005);
  EXPECT_LT(worst_gentle, 0.05);
  EXPECT_LT(worst, 0.3);
}

// The batch (clothoids four at a time where the CPU has AVX2) gives the same bits as the portable
// path, for lines, circles, clothoids, stopping profiles and standing starts.
TEST(Sampler, BatchedCandidatesEqualThePortablePath) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<CurveProfile> profiles;
  for (int i = 0; i < 203; ++i) {
    const double kind = u(rng);
    const double rate = kind < 0.6 ? (u(rng) - 0.5) / 18.0 : 0.0;  // down to A = 4.2 m: sharp spirals too
    profiles.push_back({i % 17 == 0 ? 0.0 : 15 * u(rng), -3 + 10 * u(rng), kind < 0.8 ? 0.4 * (u(rng) - 0.5) : 0.0, rate});
    if (i % 3 != 0) {  // two in three ramp from an acceleration of their own, some until they stop
      profiles.back().accel = -6 + 7.5 * u(rng);
      profiles.back().a0 = i % 7 == 0 ? profiles.back().accel : -2 + 3 * u(rng);
      profiles.back().jerk = 0.5 + 5 * u(rng);
    }
  }
  CandidateSet fast, portable;
  appendCurvatureProfileCandidates(profiles, 6, 0.5, fast, true);
  appendCurvatureProfileCandidates(profiles, 6, 0.5, portable, false);
  EXPECT_EQ(fast.x, portable.x);
  EXPECT_EQ(fast.y, portable.y);
  EXPECT_EQ(fast.yaw, portable.yaw);
  EXPECT_EQ(fast.v, portable.v);
  EXPECT_EQ(fast.size(), 203);
  for (float v : fast.x) EXPECT_TRUE(std::isfinite(v));
}

TEST(Sampler, CommandsTakeThirdsByFinalLateralOffset) {
  Stp3SamplerParams p;
  const CandidateSet c = makeStp3Sampler(p)->sample(inputAt(8));
  const auto left = candidatesForCommand(c, Command::Left), right = candidatesForCommand(c, Command::Right),
             fwd = candidatesForCommand(c, Command::Forward);
  EXPECT_EQ(left.size(), 600u);
  EXPECT_EQ(right.size(), 600u);
  EXPECT_EQ(fwd.size(), 600u);
  float min_left = 1e9, max_right = -1e9;
  for (int i : left) min_left = std::min(min_left, c.y[c.index(i, 5)]);
  for (int i : right) max_right = std::max(max_right, c.y[c.index(i, 5)]);
  EXPECT_GE(min_left, max_right);
  EXPECT_EQ(commandFromFinalOffset(2.0), Command::Left);
  EXPECT_EQ(commandFromFinalOffset(-2.5), Command::Right);
  EXPECT_EQ(commandFromFinalOffset(1.9), Command::Forward);
}

// At rest every braking candidate ends where the ego stands: the thirds then split equal offsets
// by index and FORWARD loses the straight candidates that move; the final-offset rule keeps them.
TEST(Sampler, AtRestTheFinalOffsetRuleKeepsMovingStraightCandidates) {
  Stp3SamplerParams p;
  p.current_speed_fraction = 1.0;
  p.acceleration = {-6.0, 4.0};
  const CandidateSet c = makeStp3Sampler(p)->sample(inputAt(0));
  const auto moves = [&](const std::vector<int>& ids) {
    return std::count_if(ids.begin(), ids.end(), [&](int i) { return c.x[c.index(i, 5)] > 1.0f && std::abs(c.y[c.index(i, 5)]) < 0.01f; });
  };
  const auto fwd = candidatesByFinalOffset(c, Command::Forward);
  std::vector<int> all(c.size());
  std::iota(all.begin(), all.end(), 0);
  EXPECT_GT(moves(all), 100);
  EXPECT_EQ(moves(fwd), moves(all));
  EXPECT_LT(moves(candidatesForCommand(c, Command::Forward)), moves(all) / 4);  // ST-P3's rule loses most
  for (int i : fwd) EXPECT_LT(std::abs(c.y[c.index(i, 5)]), 2.0f);
  for (int i : candidatesByFinalOffset(c, Command::Left)) EXPECT_GE(c.y[c.index(i, 5)], 2.0f);
}

TEST(LatticeSampler, IsTheFullGrid) {
  LatticeSamplerParams p;
  p.include_current_speed = false;
  const CandidateSet c = makeLatticeSampler(p)->sample(inputAt(3));
  EXPECT_EQ(c.size(), static_cast<int>(p.speeds.size() * p.accelerations.size() * p.curvatures.size() *
                                       p.curvature_rates.size()));
}

TEST(OmplCurvesSampler, FollowsCurvesToDrivableGoalsOnly) {
  OmplCurvesSamplerParams p;
  PlanningInput in = inputAt(5);
  const auto sampler = makeOmplCurvesSampler(p);
  // 6 distances x 7 offsets x 3 headings goals, each with 6 speeds (5 + the current) x 2 accelerations.
  EXPECT_EQ(sampler->sample(in).size(), 6 * 7 * 3 * 6 * 2);
  const BevGridSpec& g = in.bev.grid;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      if (g.centerOf(i, j).y() > 2.0) in.bev.drivable[g.flatIndex(i, j)] = 0.f;  // nothing drivable left of y = 2
    }
  }
  const CandidateSet c = sampler->sample(in);
  EXPECT_EQ(c.size(), 6 * 5 * 3 * 6 * 2);  // goals at y = 3.5 and 5.25 rejected
  // A Dubins path leaves the origin tangent to +x: the first pose of a slow candidate is almost straight ahead.
  for (int i = 0; i < c.size(); ++i) {
    const float x0 = c.x[c.index(i, 0)], y0 = c.y[c.index(i, 0)];
    if (x0 > 0.1f && x0 < 2.0f) {
      EXPECT_LT(std::abs(y0), 0.5f * x0) << i;
    }
  }
}

}  // namespace
}  // namespace occloop
