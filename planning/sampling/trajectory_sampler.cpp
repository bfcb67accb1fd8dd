#include "planning/sampling/trajectory_sampler.hpp"

#include "core/math/fast_trig.hpp"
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

namespace {

// Position along a circle of curvature k after arc length s from the origin, heading 0:
// (sin(k s) / k, (1 - cos(k s)) / k), by series where k s is small (no cancellation).
void circlePoint(double k, double s, double& x, double& y) {
  const double phi = k * s;
  if (std::abs(phi) < 1e-3) {
    const double p2 = phi * phi;
    x = s * (1.0 - p2 / 6.0);
    y = s * phi * (0.5 - p2 / 24.0);
    return;
  }
  double sn, cs;
  fastSinCos(phi, sn, cs);
  x = sn / k;
  y = (1.0 - cs) / k;
}

}  // namespace

void appendCurvatureProfileCandidate(double v0, double accel, double kappa0, double rate, int steps, double dt,
                                     CandidateSet& out) {
  if (steps > 64) throw std::invalid_argument("at most 64 steps");
  // Arc length and speed at each output time; the vehicle stops rather than reverses.
  const double v_start = std::max(0.0, v0);
  const double t_stop = accel < 0 ? v_start / -accel : std::numeric_limits<double>::infinity();
  std::array<double, 64> s;  // no zero fill: only steps entries are used, all written
  const std::size_t first = out.x.size();
  out.x.resize(first + steps);
  out.y.resize(first + steps);
  out.yaw.resize(first + steps);
  out.v.resize(first + steps);
  float* ox = out.x.data() + first;
  float* oy = out.y.data() + first;
  for (int k = 0; k < steps; ++k) {
    const double t = std::min((k + 1) * dt, t_stop);
    s[k] = v_start * t + 0.5 * accel * t * t;
    out.v[first + k] = static_cast<float>(std::max(0.0, v_start + accel * (k + 1) * dt));
    out.yaw[first + k] = static_cast<float>(kappa0 * s[k] + 0.5 * rate * s[k] * s[k]);
  }
  out.initial_speed.push_back(static_cast<float>(v_start));
  if (rate == 0.0) {  // a line or a circle: closed form
    for (int k = 0; k < steps; ++k) {
      double px, py;
      circlePoint(kappa0, s[k], px, py);
      ox[k] = static_cast<float>(px);
      oy[k] = static_cast<float>(py);
    }
    return;
  }
  // A clothoid: heading(s) = kappa0 s + rate s^2 / 2. Integrate (cos, sin) over a uniform grid, the
  // heading at the segment midpoints advanced by complex multiplication (no trigonometry per node),
  // each segment's integral taken exactly for the curvature at its midpoint (the midpoint value
  // times sinc(kappa h / 2)). 24 nodes this way beat 32 plain midpoint nodes (ST-P3's ranges, vs a
  // 20000-node reference: mean error 4.3 vs 6.6 mm, worst 0.07 vs 0.39 m on the sharpest spirals).
  constexpr int kNodes = 24;
  const double s_end = s[steps - 1];
  const double h = s_end / kNodes;
  if (!(h > 0)) {
    for (int k = 0; k < steps; ++k) ox[k] = oy[k] = 0.f;
    return;
  }
  // sinc by its Taylor polynomial to x^6: exact to 1e-4 relative for |x| < 1.4 (|kappa| h < 2.8,
  // far beyond the sampled ranges except on the sharpest spirals' last metres).
  const auto sinc = [](double x) {
    const double x2 = x * x;
    return 1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0)));
  };
  std::array<double, kNodes + 1> nx, ny;  // every entry written below (no zero fill)
  std::array<double, kNodes> dre, dim;     // direction of segment m (heading at its midpoint)
  nx[0] = ny[0] = 0.0;
  const double theta0 = kappa0 * 0.5 * h + 0.5 * rate * 0.25 * h * h;  // heading at the first midpoint
  const double c0 = kappa0 * h + rate * h * h;                        // first increment
  const double c1 = rate * h * h;                                     // increment growth
  double er, ei, rr, ri, dr, di;
  fastSinCos(theta0, ei, er);
  fastSinCos(c0, ri, rr);
  fastSinCos(c1, di, dr);
  const double x_mid = 0.5 * h * (kappa0 + 0.5 * rate * h), x_step = 0.5 * rate * h * h;  // kappa h / 2 at midpoints
  for (int m = 0; m < kNodes; ++m) {
    dre[m] = er;
    dim[m] = ei;
    const double len = h * sinc(x_mid + m * x_step);
    nx[m + 1] = nx[m] + len * er;
    ny[m + 1] = ny[m] + len * ei;
    const double er2 = er * rr - ei * ri, ei2 = er * ri + ei * rr;
    const double rr2 = rr * dr - ri * di, ri2 = rr * di + ri * dr;
    er = er2;
    ei = ei2;
    rr = rr2;
    ri = ri2;
  }
  for (int k = 0; k < steps; ++k) {
    const double f = std::clamp(s[k] / h, 0.0, double(kNodes));
    const int m = std::min(static_cast<int>(f), kNodes - 1);
    const double w = f - m;
    // A partial segment of length w h heads along the heading at its own midpoint, which differs
    // from segment m's by delta = (w - 1) h / 2 times the mean curvature between the two midpoints.
    const double kappa_between = kappa0 + rate * (m * h + 0.25 * (w + 1.0) * h);
    const double delta = (w - 1.0) * 0.5 * h * kappa_between;
    double sd, cd;
    if (std::abs(delta) < 1.0) {  // Taylor to the 9th / 10th power: error below 3e-8
      const double d2 = delta * delta;
      sd = delta * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0) * (1.0 - d2 * (1.0 / 72.0)))));
      cd = 1.0 - 0.5 * d2 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0) * (1.0 - d2 * (1.0 / 90.0)))));
    } else {
      fastSinCos(delta, sd, cd);
    }
    const double len = sinc(0.5 * w * h * (kappa0 + rate * (m * h + 0.5 * w * h)));
    const double d_re = len * (dre[m] * cd - dim[m] * sd), d_im = len * (dim[m] * cd + dre[m] * sd);
    ox[k] = static_cast<float>(nx[m] + w * h * d_re);
    oy[k] = static_cast<float>(ny[m] + w * h * d_im);
  }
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
  // Thirds by (final y, index): two selections, not a sort; each third is returned in index order.
  const auto before = [&](int a, int b) {
    const float ya = c.y[c.index(a, last)], yb = c.y[c.index(b, last)];
    return ya < yb || (ya == yb && a < b);
  };
  const int third = n / 3;
  auto lo = order.begin() + third, hi = order.begin() + (n - third);
  std::nth_element(order.begin(), lo, order.end(), before);
  std::nth_element(lo, hi, order.end(), before);
  std::vector<int> out;
  switch (command) {
    case Command::Right:
      out.assign(order.begin(), lo);
      break;
    case Command::Forward:
      out.assign(lo, hi);
      break;
    case Command::Left:
      out.assign(hi, order.end());
      break;
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace occloop
