#pragma once
// A rule-based anchor in the manner of PDM-Closed (reference.md section 6): proposals are the route
// centreline at a few lateral offsets x IDM target speeds (fractions of the speed limit), each
// rolled out with the kinematic bicycle (pure-pursuit steering onto the offset path, IDM
// acceleration behind the first obstacle on it), scored with nuPlan-like metrics on the planner's
// BEV layers (multipliers: no collision, drivable area; weighted: progress 5, time to collision 5,
// comfort 2), the best returned. When every proposal collides it brakes (PDM's emergency brake).
// Needs PlanningInput::route_centreline: a planner of the closed loop (log replay has no route).
//
// Differences from PDM-Closed: the horizon is the BEV stack's 3 s (PDM: 4 s); the leader is the
// first occupied cell on the path in the BEV layers (its speed from how far it moved between
// t = 0 and 1 s), not a tracked agent; the tracker is pure pursuit, not LQR.

#include <vector>

#include "core/config/horizon.hpp"
#include "core/config/domain.hpp"
#include "planning/control/kinematic_bicycle.hpp"
#include "planning/costs/footprint.hpp"
#include "planning/planners/planner.hpp"

namespace occloop {

struct IdmParams {
  double max_accel = 1.5;          // m/s^2
  double comfortable_decel = 3.0;  // m/s^2
  double headway_s = 1.5;
  double min_gap_m = 1.0;          // nuPlan's IDM agents: 1.0 m, 1.5 s
  template <class A>
  void visit(A& a) {
    a("max_accel", max_accel, Domain::positive());
    a("comfortable_decel", comfortable_decel, Domain::positive());
    a("headway_s", headway_s, Domain::nonNegative());
    a("min_gap_m", min_gap_m, Domain::nonNegative());
  }
};

struct PdmParams {
  std::vector<double> lateral_offsets_m = {-1.0, 0.0, 1.0};
  std::vector<double> speed_fractions = {0.2, 0.4, 0.6, 0.8, 1.0};
  double speed_limit_mps = 13.9;
  IdmParams idm;
  double rollout_dt = 0.1;        // s
  double output_dt = Horizon::kStp3Dt;       // s between the returned poses (the controller's reference)
  double lookahead_min_m = 4.0;   // pure pursuit: max(min, time x speed)
  double lookahead_time_s = 0.8;
  double leader_search_m = 60.0;  // how far along the path an obstacle is looked for
  double ttc_s = 0.95;            // nuPlan's TTC threshold
  double emergency_decel = 6.0;   // m/s^2
  EgoFootprint footprint;
  template <class A>
  void visit(A& a) {
    a("lateral_offsets_m", lateral_offsets_m, Domain::closed(-10, 10));
    a("speed_fractions", speed_fractions, Domain::closed(0, 2));
    a("speed_limit_mps", speed_limit_mps, Domain::positive());
    a("idm", idm);
    a("rollout_dt", rollout_dt, Domain::openClosed(0, 1));
    a("output_dt", output_dt, Domain::openClosed(0, 5));
    a("lookahead_min_m", lookahead_min_m, Domain::positive());
    a("lookahead_time_s", lookahead_time_s, Domain::nonNegative());
    a("leader_search_m", leader_search_m, Domain::positive());
    a("ttc_s", ttc_s, Domain::nonNegative());
    a("emergency_decel", emergency_decel, Domain::positive());
    a("footprint", footprint);
  }
};

// The IDM acceleration at speed v towards `target` with a leader `gap` m ahead moving at `lead_speed`.
double idmAcceleration(const IdmParams& p, double v, double target, double gap, double lead_speed);

class PdmPlanner : public Planner {
 public:
  explicit PdmPlanner(PdmParams params);  // throws std::invalid_argument for an empty proposal set
  std::string name() const override { return "pdm_closed"; }
  bool needsRouteCentreline() const override { return true; }
  void checkHorizon(const Horizon& horizon) const override;
  // Throws std::invalid_argument when the input has no route centreline.
  Plan plan(const PlanningInput& input) const override;

 private:
  PdmParams p_;
  KinematicBicycle bicycle_;
};

}  // namespace occloop
