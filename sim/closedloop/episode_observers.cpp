#include "sim/closedloop/episode_observers.hpp"

#include <algorithm>
#include <cmath>

#include "core/formats/file_io.hpp"
#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/episode_plots.hpp"

namespace occloop {

MetricsObserver::MetricsObserver(const EpisodeSetting& setting, const ScoringConfig& scoring, EpisodeTrace& trace)
    : setting_(setting), scoring_(scoring), trace_(trace) {
  if (!setting.world && setting.map) map_drivable_.emplace(mapDrivableArea(*setting.map));
}

bool MetricsObserver::drivable(const BicycleState& ego) const {
  if (setting_.world) return onDrivable(ego, *setting_.world, scoring_.drivable_tolerance_m);
  if (!map_drivable_) return true;  // nothing to check against
  return onDrivable(ego, scoring_.drivable_tolerance_m, [&](const Eigen::Vector2d& p) { return map_drivable_->contains(p); });
}

double MetricsObserver::wrongWay(const Eigen::Vector2d& centre, const Eigen::Vector2d& moved) const {
  if (setting_.net) {
    return wrongWayDistance(*setting_.net, centre, moved, setting_.route_lane_ids.empty() ? nullptr : &setting_.route_lane_ids);
  }
  if (setting_.route_lanes && setting_.route_lanes->at(centre) == RouteLanes::Where::OffRoute) return moved.norm();
  return 0.0;
}

void MetricsObserver::onStep(const StepEvent& e) {
  trace_.steps.push_back(e.state);
  fresh_ = detectCollisions(e.state, e.shapes, setting_.world ? *setting_.world : no_world_, hit_);
  trace_.collisions.insert(trace_.collisions.end(), fresh_.begin(), fresh_.end());
  trace_.ttc.push_back(timeToCollision(e.ego, e.shapes, scoring_.ttc_horizon_s));
  trace_.on_drivable.push_back(drivable(e.ego));
  const Eigen::Vector2d moved = bodyCentre(e.ego) - bodyCentre(e.previous);
  trace_.wrong_way_m.push_back(wrongWay(bodyCentre(e.ego), moved));
  red_ = red_lights_.update(e.signals, e.front_arc_m,
                            [&](const std::string& tls, int link) { return e.traffic.signalState(tls, link); });
  trace_.red_light_violations = red_lights_.violations();
  trace_.nearest_actor_m.push_back(nearestActorDistance(e.ego, e.shapes));
}

bool MetricsObserver::atFault() const {
  return std::any_of(fresh_.begin(), fresh_.end(), [](const Collision& c) { return c.at_fault; });
}

namespace {

nlohmann::json actorsJson(const std::vector<ActorShape>& shapes, const BicycleState& ego, double range_m) {
  nlohmann::json out = nlohmann::json::array();
  const Eigen::Vector2d at(ego.x, ego.y);
  for (const auto& sh : shapes) {
    const Box3D& b = sh.annotation(AnnotationPolicy::FullExtent);
    if ((b.center.head<2>() - at).norm() > range_m) continue;
    const auto rect = [](const Box3D& r) { return nlohmann::json::array({r.center.x(), r.center.y(), r.yaw(), r.size.x(), r.size.y()}); };
    nlohmann::json a = {{"id", sh.id}, {"category", sh.category}, {"body", rect(sh.body)}};
    if (sh.irregular) {  // the parts outside the body too (loads, booms): what a picture must show
      for (const auto& part : sh.parts) a["parts"].push_back(rect(part.box));
    }
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace

void SeriesObserver::onReplan(const ReplanEvent& e) {
  nlohmann::json& line = line_;
  if (e.unseen) line["unseen"] = {{"boxes", e.unseen->boxes_dropped}, {"voxels", e.unseen->voxels_freed}};
  if (e.observed_t < e.t) line["observed_t"] = e.observed_t;
  line["plan"] = nlohmann::json::array();
  for (std::size_t p = 1; p < e.reference.size(); ++p) line["plan"].push_back({e.reference.points[p].x, e.reference.points[p].y});
  const Plan& plan = e.step.plan;
  if (plan.chosen >= 0) {
    const auto& c = plan.costs;
    line["cost"] = c.total[plan.chosen];
    for (std::size_t term = 0; term < c.terms.size(); ++term) line["cost_terms"][c.terms[term]] = c.values[term][plan.chosen];
  }
  line["command"] = std::string(toString(e.ego.route.command));
  if (!e.ego.stop_walls.empty()) line["stop_wall"] = true;
}

void SeriesObserver::onStep(const StepEvent& e) {
  nlohmann::json line = std::move(line_);
  line_ = nlohmann::json::object();
  line["t"] = e.t;
  for (const auto& id : e.stepped_out) line["steps_out"].push_back(id);
  const BicycleState& ego = e.ego;
  line.update({{"x", ego.x}, {"y", ego.y}, {"yaw", ego.yaw}, {"speed", ego.speed}, {"acceleration", ego.acceleration},
               {"steering", ego.steering}, {"progress_m", e.state.progress_m}, {"lateral_m", e.state.lateral_offset_m},
               {"on_drivable", trace_.on_drivable.back()}});
  if (std::isfinite(trace_.ttc.back())) line["ttc_s"] = trace_.ttc.back();
  if (std::isfinite(trace_.nearest_actor_m.back())) line["nearest_actor_m"] = trace_.nearest_actor_m.back();
  if (!e.signals.empty()) {
    line["signal"] = {{"tls", e.signals[0].tls}, {"distance", e.signals[0].distance}, {"state", std::string(1, e.signals[0].state)}};
  }
  if (metrics_.redLight()) line["red_light_violation"] = true;
  if (trace_.wrong_way_m.back() > 0) line["wrong_way_m"] = trace_.wrong_way_m.back();
  line["actors"] = actorsJson(e.shapes, ego, actor_range_m_);
  for (const auto& c : metrics_.fresh()) {
    line["collisions"].push_back({{"object", c.object}, {"kind", toString(c.kind)}, {"at_fault", c.at_fault}, {"inside_box", c.inside_box}});
  }
  series_.push_back(std::move(line));
}

void EpisodeFilesObserver::onEnd(const EpisodeResult& result) {
  std::filesystem::create_directories(file_.parent_path());
  std::string text;
  for (const auto& line : result.series) text += line.dump() + "\n";
  writeFileAtomically(file_, text);
  writeEpisodePictures(result.series, title_, file_);
}

}  // namespace occloop
