#include "planning/sampling/trajectory_sampler.hpp"

#include "core/math/random.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>

namespace occloop {

double initialCurvature(const EgoState& ego, double steering_to_curvature) {
  if (ego.steering_angle) return steering_to_curvature * *ego.steering_angle;
  if (std::abs(ego.speed) < 0.5) return 0.0;
  return ego.yaw_rate / ego.speed;
}

void appendCurvatureProfileCandidate(double v0, double accel, double kappa0, double rate, int steps, double dt,
                                     CandidateSet& out) {
  // Arc length and speed at each output time; the vehicle stops rather than reverses.
  const double v_start = std::max(0.0, v0);
  const double t_stop = accel < 0 ? v_start / -accel : std::numeric_limits<double>::infinity();
  std::array<double, 64> s{}, v{};
  if (steps > 64) throw std::invalid_argument("at most 64 steps");
  for (int k = 0; k < steps; ++k) {
    const double t = std::min((k + 1) * dt, t_stop);
    s[k] = v_start * t + 0.5 * accel * t * t;
    v[k] = std::max(0.0, v_start + accel * (k + 1) * dt);
  }
  const double s_end = s[steps - 1];
  // heading(s) = kappa0 s + rate s^2 / 2; integrate (cos, sin) with the midpoint rule on a uniform
  // grid, the heading increments advanced by complex multiplication (no trigonometry per step).
  constexpr int kNodes = 32;
  const double h = s_end / kNodes;
  std::array<double, kNodes + 1> nx{}, ny{};
  std::array<std::complex<double>, kNodes> dir{};  // direction of segment m (heading at its midpoint)
  if (h > 0) {
    const double theta0 = kappa0 * 0.5 * h + 0.5 * rate * 0.25 * h * h;  // heading at the first midpoint
    const double c0 = kappa0 * h + rate * h * h;                        // first increment
    const double c1 = rate * h * h;                                     // increment growth
    std::complex<double> e = std::polar(1.0, theta0), r = std::polar(1.0, c0);
    const std::complex<double> dr = std::polar(1.0, c1);
    for (int m = 0; m < kNodes; ++m) {
      dir[m] = e;
      nx[m + 1] = nx[m] + h * e.real();
      ny[m + 1] = ny[m] + h * e.imag();
      e *= r;
      r *= dr;
    }
  }
  for (int k = 0; k < steps; ++k) {
    double px = 0, py = 0;
    if (h > 0) {
      const double f = std::clamp(s[k] / h, 0.0, double(kNodes));
      const int m = std::min(static_cast<int>(f), kNodes - 1);
      const double w = f - m;
      // A partial segment of length w h heads along the heading at its own midpoint, which differs
      // from segment m's by (w - 1) h / 2 * kappa: rotate by that small angle (first order).
      const double kappa_mid = kappa0 + rate * (m + 0.5) * h;
      const double delta = (w - 1.0) * 0.5 * h * kappa_mid;
      const std::complex<double> d = dir[m] * std::complex<double>(1.0, delta);
      px = nx[m] + w * h * d.real();
      py = ny[m] + w * h * d.imag();
    }
    out.x.push_back(static_cast<float>(px));
    out.y.push_back(static_cast<float>(py));
    out.yaw.push_back(static_cast<float>(kappa0 * s[k] + 0.5 * rate * s[k] * s[k]));
    out.v.push_back(static_cast<float>(v[k]));
  }
  out.initial_speed.push_back(static_cast<float>(v_start));
}

namespace {

class Stp3Sampler : public TrajectorySampler {
 public:
  explicit Stp3Sampler(Stp3SamplerParams p) : p_(std::move(p)) {
    if (p_.num_samples < 3) throw std::invalid_argument("stp3 sampler: num_samples must be at least 3");
    if (p_.clothoid_scale[0] <= 0 || p_.clothoid_scale[1] < p_.clothoid_scale[0]) {
      throw std::invalid_argument("stp3 sampler: clothoid_scale must be 0 < min <= max");
    }
  }
  std::string name() const override { return "stp3"; }

  CandidateSet sample(const PlanningInput& input) const override {
    Random rng(p_.seed);
    auto unit = [&](Random& r) { return r.uniform(); };
    auto uniform = [&](const std::array<double, 2>& r) { return rng.uniform(r[0], r[1]); };
    const double kappa0 = initialCurvature(input.ego, p_.steering_to_curvature);
    CandidateSet out;
    out.steps = p_.steps;
    out.dt = p_.dt;
    const std::size_t reserve = static_cast<std::size_t>(p_.num_samples) * p_.steps;
    out.x.reserve(reserve);
    out.y.reserve(reserve);
    out.yaw.reserve(reserve);
    out.v.reserve(reserve);
    const int n_straight = static_cast<int>(std::lround(p_.num_samples * p_.straight_fraction));
    for (int i = 0; i < p_.num_samples; ++i) {
      const double v0 = unit(rng) < p_.current_speed_fraction ? input.ego.speed : uniform(p_.speed);
      const double accel = uniform(p_.acceleration);
      double k0 = 0.0, rate = 0.0;
      if (i >= n_straight) {
        const bool circle = unit(rng) < p_.circle_fraction;
        const double sign = unit(rng) < p_.mirror_fraction ? -1.0 : 1.0;
        if (circle) {
          k0 = sign * p_.steering_to_curvature * p_.max_steering * unit(rng);
        } else {
          const double a = uniform(p_.clothoid_scale);
          k0 = kappa0;
          rate = sign / (a * a);
        }
      }
      appendCurvatureProfileCandidate(v0, accel, k0, rate, p_.steps, p_.dt, out);
    }
    return out;
  }

 private:
  Stp3SamplerParams p_;
};

class LatticeSampler : public TrajectorySampler {
 public:
  explicit LatticeSampler(LatticeSamplerParams p) : p_(std::move(p)) {
    if (p_.speeds.empty() || p_.accelerations.empty() || p_.curvatures.empty() || p_.curvature_rates.empty()) {
      throw std::invalid_argument("lattice sampler: speeds, accelerations, curvatures and curvature_rates must be non-empty");
    }
  }
  std::string name() const override { return "lattice"; }

  CandidateSet sample(const PlanningInput& input) const override {
    std::vector<double> speeds = p_.speeds;
    if (p_.include_current_speed) speeds.push_back(std::max(0.0, input.ego.speed));
    CandidateSet out;
    out.steps = p_.steps;
    out.dt = p_.dt;
    for (double v : speeds) {
      for (double a : p_.accelerations) {
        for (double k : p_.curvatures) {
          for (double r : p_.curvature_rates) appendCurvatureProfileCandidate(v, a, k, r, p_.steps, p_.dt, out);
        }
      }
    }
    return out;
  }

 private:
  LatticeSamplerParams p_;
};

}  // namespace

std::unique_ptr<TrajectorySampler> makeStp3Sampler(const Stp3SamplerParams& params) {
  return std::make_unique<Stp3Sampler>(params);
}

std::unique_ptr<TrajectorySampler> makeLatticeSampler(const LatticeSamplerParams& params) {
  return std::make_unique<LatticeSampler>(params);
}

std::vector<int> candidatesForCommand(const CandidateSet& c, Command command) {
  const int n = c.size();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const int last = c.steps - 1;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return c.y[c.index(a, last)] < c.y[c.index(b, last)]; });
  const int third = n / 3;
  switch (command) {
    case Command::Right:
      return {order.begin(), order.begin() + third};
    case Command::Forward:
      return {order.begin() + third, order.begin() + (n - third)};
    case Command::Left:
      return {order.begin() + (n - third), order.end()};
  }
  return order;
}

}  // namespace occloop
