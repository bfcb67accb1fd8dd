#pragma once
// Candidate trajectories for the sampling planner.
//
//  - "stp3": the ST-P3 sampler (reference.md section 5): straight lines, circles and clothoids with
//    random speed, acceleration and curvature; every range and proportion is a parameter.
//  - "lattice": a deterministic grid over speed x acceleration x curvature (reproducible ablations).
//  - "ompl_curves": Dubins / Reeds-Shepp curves to goals sampled along the drivable area.
//
// Candidates start at the origin heading +x (the ego frame of the current key frame). Samplers
// are pure functions of their parameters and the input: the generator is seeded from `seed` on
// every call, so the same input gives the same candidates in any order or thread.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config/horizon.hpp"
#include "core/config/domain.hpp"
#include "core/registry/registry.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"

namespace occloop {

// The most candidates a sampler may give one plan (stp3's num_samples bound too). A grid sampler
// whose axes multiply past it is refused when it is built, before anything is allocated.
inline constexpr std::size_t kMaxCandidates = 200000;

// Throws std::invalid_argument naming the sampler, each axis (key and size) and their product when
// the product exceeds kMaxCandidates (computed without overflow).
void checkCandidateCount(const std::string& sampler,
                         const std::vector<std::pair<std::string, std::size_t>>& axes);

struct Stp3SamplerParams {
  int num_samples = 1800;
  int steps = Horizon::kStp3Steps;
  double dt = Horizon::kStp3Dt;
  double straight_fraction = 0.2;  // of all samples
  double circle_fraction = 0.2;    // of the curves; the rest are clothoids
  double mirror_fraction = 0.5;    // of the curves, mirrored to the right
  std::array<double, 2> clothoid_scale = {6.0, 80.0};  // A in kappa(s) = kappa0 + s / A^2
  std::array<double, 2> acceleration = {-3.0, 7.0};    // m/s^2
  std::array<double, 2> speed = {0.0, 15.0};           // m/s
  double current_speed_fraction = 0.2;                 // samples that keep the current speed
  double max_steering = 0.5;                           // rad, for circle curvatures
  double steering_to_curvature = 2.0 / 2.588;          // kappa = this * steering (reference.md)
  // Candidates whose acceleration starts at the ego's current one and moves to their sampled
  // acceleration at `acceleration_jerk` (m/s^3) instead of jumping to it at t = 0 (ST-P3: none):
  // a plan a controller can follow without a jerk.
  double ramped_fraction = 0.0;
  double acceleration_jerk = 3.0;
  // Below this ego speed (m/s) no candidate ramps: from rest a ramp's first speeds stay under a
  // controller's stopping threshold (lqr_pid's 0.2 m/s), and the ego would never set off.
  double ramp_min_speed = 0.5;
  // Candidates along PlanningInput::route_centreline (none without a route; ST-P3: none), added
  // after the others, `route_fraction` x num_samples of them: each keeps the current speed with a
  // sampled acceleration (ramped as above) and moves from the ego's lateral offset to the route to
  // a sampled offset within +-route_lateral_offset_m over a sampled blend length (m, smoothstep),
  // so that a plan can follow a lane through a junction's turn, which a clothoid from the current
  // curvature cannot.
  double route_fraction = 0.0;
  double route_lateral_offset_m = 1.0;
  std::array<double, 2> route_blend_m = {5.0, 30.0};
  std::uint64_t seed = 0;

  template <class A>
  void visit(A& a) {
    a("num_samples", num_samples, Domain::closed(1, static_cast<double>(kMaxCandidates)));
    a("steps", steps, Domain::closed(1, 100));
    a("dt", dt, Domain::openClosed(0, 10));
    a("straight_fraction", straight_fraction, Domain::fraction());
    a("circle_fraction", circle_fraction, Domain::fraction());
    a("mirror_fraction", mirror_fraction, Domain::fraction());
    a("clothoid_scale", clothoid_scale, Domain::positive().ordered());
    a("acceleration", acceleration, Domain::closed(-30, 30).ordered());
    a("speed", speed, Domain::closed(0, 100).ordered());
    a("current_speed_fraction", current_speed_fraction, Domain::fraction());
    a("max_steering", max_steering, Domain::openClosed(0, 1.6));
    a("steering_to_curvature", steering_to_curvature, Domain::positive());
    a("ramped_fraction", ramped_fraction, Domain::fraction());
    a("acceleration_jerk", acceleration_jerk, Domain::openClosed(0, 1000));
    a("ramp_min_speed", ramp_min_speed, Domain::closed(0, 100));
    a("route_fraction", route_fraction, Domain::fraction());
    a("route_lateral_offset_m", route_lateral_offset_m, Domain::closed(0, 20));
    a("route_blend_m", route_blend_m, Domain::positive().ordered());
    a("seed", seed);
  }
};

struct LatticeSamplerParams {
  int steps = Horizon::kStp3Steps;
  double dt = Horizon::kStp3Dt;
  std::vector<double> speeds = {0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0};
  std::vector<double> accelerations = {-3.0, -1.5, 0.0, 1.5, 3.0};
  std::vector<double> curvatures = {-0.2, -0.12, -0.06, -0.03, -0.01, 0.0, 0.01, 0.03, 0.06, 0.12, 0.2};
  std::vector<double> curvature_rates = {-0.004, 0.0, 0.004};  // 1/m^2, clothoid sharpness
  bool include_current_speed = true;

  template <class A>
  void visit(A& a) {
    a("steps", steps, Domain::closed(1, 100));
    a("dt", dt, Domain::openClosed(0, 10));
    a("speeds", speeds, Domain::closed(0, 100));
    a("accelerations", accelerations, Domain::closed(-30, 30));
    a("curvatures", curvatures, Domain::closed(-1, 1));
    a("curvature_rates", curvature_rates, Domain::closed(-1, 1));
    a("include_current_speed", include_current_speed);
  }
};

struct OmplCurvesSamplerParams {
  int steps = Horizon::kStp3Steps;
  double dt = Horizon::kStp3Dt;
  std::string curve = "dubins";  // or "reeds_shepp"
  double turning_radius = 6.0;   // m
  std::vector<double> goal_distances = {5, 10, 15, 20, 28, 36};
  std::vector<double> goal_lateral_offsets = {-5.25, -3.5, -1.75, 0, 1.75, 3.5, 5.25};
  std::vector<double> goal_headings = {-0.25, 0.0, 0.25};  // rad, relative to the ego heading
  std::vector<double> speeds = {0.0, 3.0, 6.0, 9.0, 12.0};   // plus the current speed
  std::vector<double> accelerations = {-2.0, 1.0};

  template <class A>
  void visit(A& a) {
    a("steps", steps, Domain::closed(1, 100));
    a("dt", dt, Domain::openClosed(0, 10));
    a.oneOf("curve", curve, {"dubins", "reeds_shepp"});
    a("turning_radius", turning_radius, Domain::positive());
    a("goal_distances", goal_distances, Domain::positive());
    a("goal_lateral_offsets", goal_lateral_offsets, Domain::closed(-50, 50));
    a("goal_headings", goal_headings, Domain::closed(-3.15, 3.15));
    a("speeds", speeds, Domain::closed(0, 100));
    a("accelerations", accelerations, Domain::closed(-30, 30));
  }
};

// The initial curvature of the ego: from the steering angle where known, else yaw_rate / speed
// (0 below 0.5 m/s).
double initialCurvature(const EgoState& ego, double steering_to_curvature);

// Poses along the path kappa(s) = kappa0 + rate * s (heading 0 at the origin) for a speed profile
// v(t) = max(0, v0 + a t), at t = dt .. steps * dt. Appends to `out`.
void appendCurvatureProfileCandidate(double v0, double accel, double kappa0, double rate, int steps, double dt,
                                     CandidateSet& out);

// The parameters of one such candidate. With a jerk > 0 the acceleration starts at a0 and moves
// to `accel` at that jerk (then stays), else it is `accel` from t = 0.
struct CurveProfile {
  double v0, accel, kappa0, rate;
  double a0 = 0.0, jerk = 0.0;
};
// Many at once: lines and circles in closed form, clothoids four at a time with AVX2 where the CPU
// has it (`vectorised`), giving the same numbers as one at a time.
void appendCurvatureProfileCandidates(const std::vector<CurveProfile>& profiles, int steps, double dt, CandidateSet& out,
                                      bool vectorised = true);
// A profile with a jerk > 0: arc length (s_out) and speed (v_out) at t = dt .. steps * dt, 20
// sub-steps per dt, stopping rather than reversing (exposed for tests).
void rampedSpeedProfile(const CurveProfile& p, int steps, double dt, double* s_out, float* v_out);

class TrajectorySampler {
 public:
  virtual ~TrajectorySampler() = default;
  virtual std::string name() const = 0;
  virtual CandidateSet sample(const PlanningInput& input) const = 0;
  virtual Horizon horizon() const = 0;  // the poses of its candidates (steps x dt)
};

std::unique_ptr<TrajectorySampler> makeStp3Sampler(const Stp3SamplerParams& params);
std::unique_ptr<TrajectorySampler> makeLatticeSampler(const LatticeSamplerParams& params);
// Dubins or Reeds-Shepp curves (OMPL state spaces) from the ego to goal poses on the drivable area,
// each followed with several speed profiles.
std::unique_ptr<TrajectorySampler> makeOmplCurvesSampler(const OmplCurvesSamplerParams& params);

// A planner file's `sampler:`: the sampler's name (the registry's) and each built-in's parameters.
struct SamplerSpec {
  std::string name = "stp3";
  Stp3SamplerParams stp3;
  LatticeSamplerParams lattice;
  OmplCurvesSamplerParams ompl_curves;
  template <class A>
  void visit(A& a);
};

// The samplers by name (stp3, lattice, ompl_curves); each factory reads its part of the spec.
using SamplerFactory = std::function<std::unique_ptr<TrajectorySampler>(const SamplerSpec& spec)>;
Registry<SamplerFactory>& samplerRegistry();
void registerBuiltinSamplers();
std::vector<std::string> samplerNames();  // built-ins included
// Throws std::invalid_argument listing the registry's names for a name it does not hold.
std::unique_ptr<TrajectorySampler> makeSampler(const SamplerSpec& spec);

template <class A>
void SamplerSpec::visit(A& a) {
  a.named("name", name, "sampler", samplerNames());
  a("stp3", stp3);
  a("lattice", lattice);
  a("ompl_curves", ompl_curves);
}

// Splits candidates into thirds by final lateral offset (ascending y: right to left; ties by index)
// and returns, in index order, those the command allows: RIGHT the lowest third, FORWARD the
// middle, LEFT the highest (ST-P3).
std::vector<int> candidatesForCommand(const CandidateSet& candidates, Command command);
// The closed loop's variant: the candidates whose own final lateral offset gives the command (the
// rule that derives commands from routes, commandFromFinalOffset); all of them when none does.
// Unlike the thirds, it stays sound when many candidates end at the same offset (an ego at rest,
// whose braking candidates all end where it stands).
std::vector<int> candidatesByFinalOffset(const CandidateSet& candidates, Command command);

}  // namespace occloop
