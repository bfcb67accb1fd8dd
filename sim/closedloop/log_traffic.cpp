#include "sim/closedloop/log_traffic.hpp"

#include <algorithm>
#include <map>

#include "core/classes/class_tables.hpp"
#include "sim/closedloop/traffic_backend.hpp"

namespace occloop {

namespace {

constexpr double kSingleAnnotationReach = 0.25;  // s: half of nuScenes' 0.5 s key-frame interval

Box3D between(const Box3D& a, const Box3D& b, double f) {
  Box3D out = a;
  out.center = (1.0 - f) * a.center + f * b.center;
  out.size = (1.0 - f) * a.size + f * b.size;
  out.rotation = a.rotation.slerp(f, b.rotation);
  return out;
}

ActorShape shapeOf(const LoggedTrack& track, const Box3D& box) {
  ActorShape s;
  s.id = track.id;
  s.category = track.category;
  s.body = s.full_extent = box;
  s.velocity = box.velocity;
  WorldPart part;
  part.box = box;
  part.label = openOccLabelOfCategory(track.category).value_or(part.label);
  s.parts = {part};
  return s;
}

}  // namespace

LoggedTracks::LoggedTracks(const nuscenes::Dataset& ds, const nuscenes::Scene& scene) {
  const auto samples = ds.samplesOf(scene);
  if (samples.empty()) return;
  const std::int64_t t0 = samples.front()->timestamp;
  std::map<std::string, std::size_t> by_instance;
  for (const nuscenes::Sample* sample : samples) {
    const double t = 1e-6 * static_cast<double>(sample->timestamp - t0);
    for (const nuscenes::SampleAnnotation* ann : ds.annotationsOf(*sample)) {
      const Box3D box = ds.box(*ann);
      const auto [it, fresh] = by_instance.emplace(box.instance, tracks_.size());
      if (fresh) tracks_.push_back({box.instance, box.category, {}});
      tracks_[it->second].poses.push_back({t, box});
    }
  }
  for (auto& track : tracks_) {
    std::stable_sort(track.poses.begin(), track.poses.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  }
}

std::optional<Box3D> LoggedTracks::boxAt(const LoggedTrack& track, double t) {
  const auto& p = track.poses;
  if (p.empty()) return std::nullopt;
  if (p.size() == 1) {
    if (std::abs(t - p[0].t) > kSingleAnnotationReach + 1e-9) return std::nullopt;
    Box3D b = p[0].box;
    b.velocity = Eigen::Vector3d::Zero();
    return b;
  }
  if (t < p.front().t - 1e-9 || t > p.back().t + 1e-9) return std::nullopt;
  std::size_t i = 1;
  while (i + 1 < p.size() && p[i].t < t) ++i;  // the segment [i - 1, i] holding t
  const double span = p[i].t - p[i - 1].t;
  const double f = span > 0 ? std::clamp((t - p[i - 1].t) / span, 0.0, 1.0) : 0.0;
  Box3D b = between(p[i - 1].box, p[i].box, f);
  b.velocity = span > 0 ? ((p[i].box.center - p[i - 1].box.center) / span).eval() : Eigen::Vector3d::Zero();
  return b;
}

std::vector<ActorShape> LoggedTracks::shapesAt(double t) const {
  std::vector<ActorShape> out;
  for (const auto& track : tracks_) {
    if (const auto box = boxAt(track, t)) out.push_back(shapeOf(track, *box));
  }
  return out;
}

namespace {

class LogTraffic : public TrafficBackend {
 public:
  LogTraffic(const LoggedTracks& tracks, double start_s, BicycleState ego) : tracks_(tracks), start_s_(start_s), ego_(ego) {}
  std::string name() const override { return "log_replay"; }
  BicycleState start() override {
    shapes_ = tracks_.shapesAt(start_s_);
    return ego_;
  }
  void beginStep(int) override {}
  void finishStep(int k, const BicycleState&) override { shapes_ = tracks_.shapesAt(start_s_ + (k + 1) * kSimulationStep); }
  const std::vector<ActorShape>& shapes() const override { return shapes_; }
  void startWalker(std::size_t, double) override {}  // a log has no scripted walkers

 private:
  const LoggedTracks& tracks_;
  double start_s_;
  BicycleState ego_;
  std::vector<ActorShape> shapes_;
};

}  // namespace

void registerLogTraffic() {
  trafficRegistry().add("log_replay", [](const TrafficContext& c) -> std::unique_ptr<TrafficBackend> {
    if (!c.tracks || !c.ego_start) {
      throw std::invalid_argument("traffic backend 'log_replay' needs a logged scene (its tracks and the ego's logged start)");
    }
    return std::make_unique<LogTraffic>(*c.tracks, c.log_start_s, *c.ego_start);
  });
}

}  // namespace occloop
