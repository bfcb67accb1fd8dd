#include "perception/annotation/box_track.hpp"

#include <algorithm>

namespace occloop {

void BoxTrack::add(std::int64_t timestamp_us, const Box3D& box) {
  const auto pos = std::upper_bound(keys_.begin(), keys_.end(), timestamp_us,
                                    [](std::int64_t t, const Key& k) { return t < k.t_us; });
  keys_.insert(pos, Key{timestamp_us, box});
}

std::optional<Box3D> BoxTrack::at(std::int64_t t_us, std::int64_t hold_us) const {
  if (keys_.empty()) return std::nullopt;
  if (t_us <= keys_.front().t_us) {
    if (keys_.front().t_us - t_us > hold_us) return std::nullopt;
    return keys_.front().box;
  }
  if (t_us >= keys_.back().t_us) {
    if (t_us - keys_.back().t_us > hold_us) return std::nullopt;
    return keys_.back().box;
  }
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), t_us,
                                     [](std::int64_t t, const Key& k) { return t < k.t_us; });
  const Key& b = *next;
  const Key& a = *(next - 1);
  const double w = double(t_us - a.t_us) / double(b.t_us - a.t_us);
  Box3D box = a.box;
  box.center = (1 - w) * a.box.center + w * b.box.center;
  box.rotation = a.box.rotation.slerp(w, b.box.rotation);
  if (a.box.hasVelocity() && b.box.hasVelocity()) box.velocity = (1 - w) * a.box.velocity + w * b.box.velocity;
  return box;
}

}  // namespace occloop
