#pragma once
// The agents of a logged nuScenes-layout scene along their tracks, and the `log_replay` traffic
// backend that moves them whatever the ego does (nuPlan's non-reactive agents). Between two
// key-frame annotations of an instance its box moves linearly in position and size and turns
// along the shorter arc (a slerp of the rotations); its velocity is that segment's. An agent is
// there from its first annotation to its last; one annotated once, for half a key-frame interval
// (0.25 s) on either side of it. Times are seconds from the scene's first key frame.

#include <optional>
#include <string>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "sim/world/actor_shapes.hpp"

namespace occloop {

struct LoggedTrack {
  std::string id;        // the instance token
  std::string category;  // nuScenes category
  struct Pose {
    double t = 0.0;
    Box3D box;  // global frame
  };
  std::vector<Pose> poses;  // by time
};

class LoggedTracks {
 public:
  // Every instance annotated at a key frame of `scene`.
  LoggedTracks(const nuscenes::Dataset& dataset, const nuscenes::Scene& scene);
  explicit LoggedTracks(std::vector<LoggedTrack> tracks) : tracks_(std::move(tracks)) {}

  const std::vector<LoggedTrack>& tracks() const { return tracks_; }
  // The track's box at time t (velocity set), or none outside the track's time.
  static std::optional<Box3D> boxAt(const LoggedTrack& track, double t);
  // Every agent there at time t, as an exact shape: its annotated box (body = full extent).
  std::vector<ActorShape> shapesAt(double t) const;

 private:
  std::vector<LoggedTrack> tracks_;
};

// Adds log_replay to the traffic registry: TrafficContext::tracks moved along the log, the
// episode's clock from TrafficContext::log_start_s; the ego starts at TrafficContext::ego_start.
void registerLogTraffic();

}  // namespace occloop
