#pragma once
// Closed-loop metrics per step and per episode, and a score with nuPlan's closed-loop structure
// (multipliers x weighted mean of sub-scores; reference.md section 6). The constants are in
// configs/scoring/*.yaml.
//
// Collisions are the ego's box against every actor's exact shape (loads and cranes included) and
// every static object's parts, once per object, with nuPlan's at-fault rule: the ego standing still
// is not at fault, nor when it is hit from behind; hitting a stopped object or hitting with its
// front is; a lateral contact is when the ego is off its lane (> 1 m from the route centreline).
// Each is split by what was hit (vehicle / VRU / static) and by whether the contact lies inside the
// object's annotated box or only on what sticks out of it (a load, a boom, a cone, background).

#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "planning/control/kinematic_bicycle.hpp"
#include "sim/world/actor_shapes.hpp"
#include "sim/world/sumo_net.hpp"
#include "sim/world/world.hpp"

namespace occloop {

struct ScoringConfig {
  // Multipliers.
  double static_collision_multiplier = 0.5;  // an at-fault collision with a static object only
  double drivable_tolerance_m = 0.3;
  double min_progress_ratio = 0.2;           // "ego making progress"
  double red_light_multiplier = 0.7;         // CARLA's penalty, per violation
  // nuPlan's driving-direction compliance: metres driven against the lane's direction within any
  // window of this length; up to `ok` m scores 1, up to `max` m 0.5, more 0.
  double wrong_way_window_s = 1.0, wrong_way_ok_m = 2.0, wrong_way_max_m = 6.0;
  // Weighted sub-scores.
  double weight_progress = 5, weight_ttc = 5, weight_speed_limit = 4, weight_comfort = 2;
  double min_ttc_s = 0.95, ttc_horizon_s = 3.0;
  double speed_limit_tolerance = 2.23;       // m/s over the limit for a zero sub-score
  // Comfort bounds (nuPlan), and how the states are turned into the values checked against them:
  // `nuplan`, nuPlan's Savitzky-Golay extraction (closed_loop_metrics.cpp, comfortNuplan); `raw`,
  // every step's own value and one-step differences (stricter: a replan's step shows in full).
  double min_lon_accel = -4.05, max_lon_accel = 2.40, max_abs_lat_accel = 4.89, max_abs_yaw_rate = 0.95,
         max_abs_yaw_accel = 1.93, max_abs_lon_jerk = 4.13, max_abs_jerk = 8.37;
  std::string comfort_convention = "nuplan";
  // Reported, not scored: the share of steps with an actor within this distance of the ego's box
  // (does a traffic scenario's traffic reach the ego at all?).
  double actor_near_m = 30.0;
  template <class A>
  void visit(A& a) {
    a("static_collision_multiplier", static_collision_multiplier, Domain::fraction());
    a("drivable_tolerance_m", drivable_tolerance_m, Domain::nonNegative());
    a("min_progress_ratio", min_progress_ratio, Domain::nonNegative());
    a("red_light_multiplier", red_light_multiplier, Domain::fraction());
    a("wrong_way_window_s", wrong_way_window_s, Domain::positive());
    a("wrong_way_ok_m", wrong_way_ok_m, Domain::nonNegative());
    a("wrong_way_max_m", wrong_way_max_m, Domain::nonNegative());
    a("weight_progress", weight_progress, Domain::nonNegative());
    a("weight_ttc", weight_ttc, Domain::nonNegative());
    a("weight_speed_limit", weight_speed_limit, Domain::nonNegative());
    a("weight_comfort", weight_comfort, Domain::nonNegative());
    a("min_ttc_s", min_ttc_s, Domain::nonNegative());
    a("ttc_horizon_s", ttc_horizon_s, Domain::positive());
    a("speed_limit_tolerance", speed_limit_tolerance, Domain::positive());
    a("min_lon_accel", min_lon_accel);
    a("max_lon_accel", max_lon_accel);
    a("max_abs_lat_accel", max_abs_lat_accel);
    a("max_abs_yaw_rate", max_abs_yaw_rate);
    a("max_abs_yaw_accel", max_abs_yaw_accel);
    a("max_abs_lon_jerk", max_abs_lon_jerk);
    a("max_abs_jerk", max_abs_jerk);
    a.oneOf("comfort_convention", comfort_convention, {"nuplan", "raw"});
    a("actor_near_m", actor_near_m, Domain::nonNegative());
  }
};

enum class HitKind { Vehicle, Vru, Static };
std::string toString(HitKind k);

struct Collision {
  double t = 0.0;
  std::string object;
  HitKind kind = HitKind::Vehicle;
  bool at_fault = true;
  bool inside_box = true;  // the ego's box overlaps the object's annotated box (else only a protrusion)
  double ego_speed = 0.0;
};

// What the metrics need of one simulation step.
struct StepState {
  double t = 0.0;
  BicycleState ego;
  double progress_m = 0.0;        // along the route from the start
  double lateral_offset_m = 0.0;  // from the route centreline
  double speed_limit = 0.0;       // m/s
};

// The ego's box at a rear-axle state, and whether it overlaps a part (2-D overlap of the oriented
// rectangles and of the height bands [0, ego height] and the part's).
Box3D egoBox(const BicycleState& ego);
bool overlaps(const Box3D& a, const Box3D& b);

// New collisions of this step: objects not hit before (`hit` collects their ids).
std::vector<Collision> detectCollisions(const StepState& step, const std::vector<ActorShape>& actors, const World& world,
                                        std::map<std::string, bool>& hit);

// Time until the ego's box, driven at constant speed and heading, meets an actor moving at constant
// velocity (its full extent), within the horizon; infinity when none.
double timeToCollision(const BicycleState& ego, const std::vector<ActorShape>& actors, double horizon_s, double dt = 0.1);

// The distance from the ego's box to the nearest actor's full extent (0 when they overlap).
double nearestActorDistance(const BicycleState& ego, const std::vector<ActorShape>& actors);

struct EpisodeMetrics {
  int collisions_at_fault = 0, collisions_not_at_fault = 0;
  std::map<std::string, int> at_fault_by_kind;  // vehicle / vru / static
  int at_fault_outside_box = 0;                 // contacts only with what sticks out of a box
  bool drivable_compliant = true;
  double progress_m = 0.0, expert_progress_m = 0.0, progress_ratio = 0.0, route_completion = 0.0;
  double min_ttc_s = std::numeric_limits<double>::infinity();
  double speed_limit_score = 1.0;
  bool comfortable = true;
  double max_lon_accel = 0, min_lon_accel = 0, max_abs_lat_accel = 0, max_abs_yaw_rate = 0, max_abs_jerk = 0;
  int red_light_violations = 0;
  double max_wrong_way_m = 0.0;  // the most driven against the lane's direction in one window
  double actor_share = 0.0;      // share of steps with an actor within ScoringConfig::actor_near_m
  std::map<std::string, double> multipliers, subscores;
  double score = 0.0;
};

// What an episode records per step for its metrics (all vectors one entry per step).
struct EpisodeTrace {
  std::vector<StepState> steps;
  std::vector<Collision> collisions;
  std::vector<bool> on_drivable;
  std::vector<double> ttc;          // s, infinity when none within the horizon
  std::vector<double> wrong_way_m;  // m driven against the direction of the lane the ego is on
  std::vector<double> nearest_actor_m;  // m from the ego's box to the nearest actor, infinity when none
  int red_light_violations = 0;     // stop lines passed at red
};

// nuPlan's comfort values of a state sequence 0.1 s apart (the `nuplan` convention: Savitzky-Golay
// smoothed, rounded to 8 decimals; see comfortNuplan in the .cpp): longitudinal and lateral
// acceleration and the acceleration's magnitude (window 8, degree 2), their jerks (window 15), yaw
// rate and yaw acceleration of the unwrapped heading (window 5; degree 2, and `yaw_accel_degree`).
// A series is empty where the sequence is too short for its fit.
struct ComfortSeries {
  std::vector<double> lon, lat, magnitude, lon_jerk, jerk, yaw_rate, yaw_accel;
};
ComfortSeries nuplanComfortSeries(const std::vector<StepState>& steps, double wheelbase, int yaw_accel_degree = 3);
// Whether the sequence meets nuPlan's comfort bounds (`scoring`'s) by nuPlan's extraction.
bool nuplanComfortable(const std::vector<StepState>& steps, const ScoringConfig& scoring, double wheelbase);

// Aggregates an episode's trace and scores it.
EpisodeMetrics episodeMetrics(const EpisodeTrace& trace, double expert_progress_m, double route_length_m,
                              const ScoringConfig& scoring, double wheelbase);

// The most metres driven against traffic within any window of `window_steps` steps.
double maxWrongWayInWindow(const std::vector<double>& wrong_way_m, int window_steps);

// The metres of a displacement at `position` driven against traffic. Without `route_lanes`: its
// length when every vehicle lane holding the point points the other way (0 on a lane that points
// along it, and off every lane). With the route's lanes (SumoNet::routeLaneIds; nuPlan's rule, which
// reads the route's lanes and lane connectors): on a lane of the route, the route's lanes there
// decide; elsewhere the other edges' lanes as above, while the junctions' internal lanes of other
// movements do not count (crossing them inside a junction is not driving against traffic).
double wrongWayDistance(const SumoNet& net, const Eigen::Vector2d& position, const Eigen::Vector2d& displacement,
                        const std::set<std::string>* route_lanes = nullptr);

// Whether the ego's box, shrunk by the tolerance, lies on drivable ground: every corner where
// `drivable_at` says so (a world's ground, a map's drivable area).
bool onDrivable(const BicycleState& ego, double tolerance_m, const std::function<bool(const Eigen::Vector2d&)>& drivable_at);
bool onDrivable(const BicycleState& ego, const World& world, double tolerance_m);

}  // namespace occloop
