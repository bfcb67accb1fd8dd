#include "sim/closedloop/traffic_signals.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/polyline.hpp"

namespace occloop {
namespace {

constexpr double kWallDepthM = 4.0;      // along the route from the stop line (thick enough that no
                                         // 0.5 s pose spacing below 8 m/s jumps it)
constexpr double kWallBeforeLineM = 1.0;  // the wall starts this far before the stop line: the BEV cells
                                          // (0.5 m) of the wall and of a footprint each round inwards
constexpr double kWallHalfWidthM = 8.0;  // across the whole road, so that no planner swerves round it
                                         // into the next or the oncoming lane

bool isRed(char state) { return state == 'r' || state == 'R'; }
bool isYellow(char state) { return state == 'y' || state == 'Y'; }

}  // namespace

void applySignalProgrammes(TrafficSim& sim, const BuiltScenario& s, double t) {
  for (const auto& tl : s.config.traffic_lights) {
    const SumoTrafficLight* light = s.net.trafficLight(tl.id);
    if (light) sim.setTrafficLightState(tl.id, tl.stateAt(t, light->links));
  }
}

bool mustStopFor(const TrafficSim::SignalAhead& signal, double speed, double stop_decel) {
  if (isRed(signal.state)) return true;
  return isYellow(signal.state) && signal.distance >= speed * speed / (2.0 * stop_decel);
}

std::vector<std::vector<Eigen::Vector2d>> stopWalls(const std::vector<TrafficSim::SignalAhead>& signals,
                                                    const std::vector<Eigen::Vector2d>& centreline, double front_arc_m,
                                                    double speed, double stop_decel) {
  for (const auto& sig : signals) {
    if (!mustStopFor(sig, speed, stop_decel)) continue;
    std::vector<Eigen::Vector2d> left, right;
    for (double d = -kWallBeforeLineM; d <= kWallDepthM + 1e-9; d += 1.0) {
      const PolylinePoint p = pointAtArcLength(centreline, front_arc_m + sig.distance + d);
      const Eigen::Vector2d n(-std::sin(p.heading), std::cos(p.heading));
      left.push_back(p.xy + kWallHalfWidthM * n);
      right.push_back(p.xy - kWallHalfWidthM * n);
    }
    std::vector<Eigen::Vector2d> ring(left.begin(), left.end());
    ring.insert(ring.end(), right.rbegin(), right.rend());
    return {ring};
  }
  return {};
}

bool RedLightMonitor::update(const std::vector<TrafficSim::SignalAhead>& ahead, double front_arc_m,
                             const StateOf& state_now) {
  for (const auto& sig : ahead) {
    auto known = std::find_if(lines_.begin(), lines_.end(),
                              [&](const StopLine& l) { return !l.passed && l.tls == sig.tls && l.link == sig.link; });
    if (known == lines_.end()) {
      lines_.push_back({sig.tls, sig.link, front_arc_m + sig.distance, false});
    } else {
      known->arc_m = front_arc_m + sig.distance;
    }
  }
  bool violated = false;
  for (auto& l : lines_) {
    if (l.passed || front_arc_m < l.arc_m) continue;
    l.passed = true;
    if (isRed(state_now(l.tls, l.link))) {
      ++violations_;
      violated = true;
    }
  }
  return violated;
}

}  // namespace occloop
