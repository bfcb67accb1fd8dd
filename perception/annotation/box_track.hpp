#pragma once
// An annotated object's boxes over a scene, and its box at any time between them: the pipeline
// places the points of every sweep (20 Hz) with boxes annotated at the key frames (2 Hz).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/box.hpp"

namespace occloop {

class BoxTrack {
 public:
  // Adds the box annotated at `timestamp_us` (global frame). Keys may come in any order.
  void add(std::int64_t timestamp_us, const Box3D& box);
  bool empty() const { return keys_.empty(); }
  std::int64_t firstTime() const { return keys_.front().t_us; }
  std::int64_t lastTime() const { return keys_.back().t_us; }

  // The box at `t_us`: between two keys the centre and velocity interpolate linearly and the
  // rotation spherically (slerp); up to `hold_us` before the first key or after the last one the
  // end box is held; beyond that nullopt (the object is not annotated then).
  std::optional<Box3D> at(std::int64_t t_us, std::int64_t hold_us) const;

 private:
  struct Key {
    std::int64_t t_us;
    Box3D box;
  };
  std::vector<Key> keys_;  // sorted by time
};

}  // namespace occloop
