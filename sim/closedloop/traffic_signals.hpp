#pragma once
// Traffic lights in the closed loop. A scenario may replace a light's programme (its phases);
// a red light on the ego's route, or a yellow one it can still stop for, reaches the planner as a
// "virtual wall": a polygon over the lane just past the stop line, drawn into the observation's
// map layers (MapRaster::stop_wall), so that a planner that knows nothing of lights stops at it.
// The wall is no obstacle for the collision metrics; passing a stop line at red is a violation.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "sim/closedloop/scenario.hpp"
#include "sim/traffic/traffic_sim.hpp"

namespace occloop {

// Sets the scenario's programmed lights to their states at time t (s since the episode's start).
void applySignalProgrammes(TrafficSim& sim, const BuiltScenario& scenario, double t);

// Whether a signal asks the ego to stop: red, or yellow while it can still stop before the line
// at `stop_decel` (m/s^2).
bool mustStopFor(const TrafficSim::SignalAhead& signal, double speed, double stop_decel);

// The wall (world frame, a closed ring) of the first signal ahead the ego must stop for, placed on
// the route centreline from 1 m before the stop line (`distance` m ahead of the ego's front, at
// arc length `front_arc_m`) to 4 m past it, 8 m to either side (the whole road: no planner swerves
// round it); none when no signal asks the ego to stop.
std::vector<std::vector<Eigen::Vector2d>> stopWalls(const std::vector<TrafficSim::SignalAhead>& signals,
                                                    const std::vector<Eigen::Vector2d>& route_centreline,
                                                    double front_arc_m, double speed, double stop_decel);

// Counts stop lines passed at red. The stop lines are learnt from SUMO's signals ahead (their arc
// length along the route: the ego's front + the distance); a line counts as passed when the ego's
// front reaches it along the route, whatever SUMO's route matching makes of the ego then (an ego
// that swerves round a wall into the oncoming lane loses its signals in SUMO but still passes the
// line), and the light's state at that moment decides.
class RedLightMonitor {
 public:
  using StateOf = std::function<char(const std::string& tls, int link)>;
  // After a step: the signals ahead, the arc length of the ego's front along the route, and the
  // lights' states now. True when the ego passed a stop line at red in the step.
  bool update(const std::vector<TrafficSim::SignalAhead>& ahead, double front_arc_m, const StateOf& state_now);
  int violations() const { return violations_; }

 private:
  struct StopLine {
    std::string tls;
    int link = 0;
    double arc_m = 0.0;
    bool passed = false;
  };
  std::vector<StopLine> lines_;
  int violations_ = 0;
};

}  // namespace occloop
