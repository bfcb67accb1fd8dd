#include "sim/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/classes/class_tables.hpp"
#include "core/geometry/polyline.hpp"
#include "core/math/random.hpp"
#include "sim/world/actor_shapes.hpp"

namespace occloop {

GroundMap::GroundMap(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double resolution, std::uint8_t fill)
    : min_(min), res_(resolution), cell_x_(min.x(), resolution), cell_y_(min.y(), resolution) {
  nx_ = static_cast<int>(std::ceil((max.x() - min.x()) / resolution));
  ny_ = static_cast<int>(std::ceil((max.y() - min.y()) / resolution));
  labels_.assign(static_cast<std::size_t>(nx_) * ny_, fill);
}

std::uint8_t GroundMap::at(double x, double y) const {
  const int i = cell_x_(x), j = cell_y_(y);
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return openocc::kTerrain;
  return labels_[static_cast<std::size_t>(j) * nx_ + i];
}

bool GroundMap::isDrivable(double x, double y) const { return at(x, y) == openocc::kDriveableSurface; }

void GroundMap::fillPolygon(const std::vector<Eigen::Vector2d>& poly, std::uint8_t label) {
  if (poly.size() < 3) return;
  double ymin = 1e30, ymax = -1e30;
  for (const auto& p : poly) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  const int j0 = std::max(0, static_cast<int>(std::floor((ymin - min_.y()) / res_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((ymax - min_.y()) / res_)));
  std::vector<double> xs;
  for (int j = j0; j <= j1; ++j) {
    const double y = min_.y() + (j + 0.5) * res_;
    xs.clear();
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Eigen::Vector2d& a = poly[k];
      const Eigen::Vector2d& b = poly[(k + 1) % poly.size()];
      if ((a.y() <= y) != (b.y() <= y)) xs.push_back(a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int i0 = std::max(0, static_cast<int>(std::ceil((xs[k] - min_.x()) / res_ - 0.5)));
      const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((xs[k + 1] - min_.x()) / res_ - 0.5)));
      for (int i = i0; i <= i1; ++i) labels_[static_cast<std::size_t>(j) * nx_ + i] = label;
    }
  }
}

void GroundMap::fillStrip(const std::vector<Eigen::Vector2d>& line, double width, std::uint8_t label) {
  for (std::size_t k = 1; k < line.size(); ++k) {
    const Eigen::Vector2d a = line[k - 1], b = line[k];
    const Eigen::Vector2d d = b - a;
    if (d.norm() < 1e-6) continue;
    const Eigen::Vector2d n = Eigen::Vector2d(-d.y(), d.x()).normalized() * (0.5 * width);
    // Extend each segment by half a width so consecutive segments leave no gap at bends.
    const Eigen::Vector2d e = d.normalized() * std::min(0.5 * width, 0.5 * d.norm());
    fillPolygon({a - e + n, b + e + n, b + e - n, a - e - n}, label);
  }
}

void Walker::poseAt(double t, Eigen::Vector2d& position, double& yaw, Eigen::Vector2d& velocity) const {
  const Eigen::Vector2d d = end - start;
  const double len = std::max(d.norm(), 1e-6);
  if (once) {
    const double along = std::clamp((t - start_time) * speed, 0.0, len);
    const Eigen::Vector2d u = d / len;
    position = start + u * along;
    velocity = t >= start_time && along < len ? Eigen::Vector2d(u * speed) : Eigen::Vector2d::Zero();
    yaw = std::atan2(u.y(), u.x());
    return;
  }
  const double period = 2.0 * len / speed;
  double s = std::fmod(t + phase, period);
  if (s < 0) s += period;
  const double along = s * speed;
  const bool back = along > len;
  const double pos = back ? 2 * len - along : along;
  const Eigen::Vector2d u = d / len;
  position = start + u * pos;
  velocity = (back ? -u : u) * speed;
  yaw = std::atan2(velocity.y(), velocity.x());
}

std::vector<std::int64_t> GroundMap::classCounts() const {
  std::vector<std::int64_t> c(openocc::kNumLabels, 0);
  for (auto l : labels_) ++c[l];
  return c;
}

namespace {

// A point and direction along a polyline at arc length s.
struct Station {
  Eigen::Vector2d point, dir;
};
Station stationAt(const std::vector<Eigen::Vector2d>& line, double s) {
  for (std::size_t k = 1; k < line.size(); ++k) {
    const Eigen::Vector2d d = line[k] - line[k - 1];
    const double len = d.norm();
    if (s <= len || k + 1 == line.size()) {
      const Eigen::Vector2d u = len > 0 ? Eigen::Vector2d(d / len) : Eigen::Vector2d(1, 0);
      return {line[k - 1] + u * std::min(s, len), u};
    }
    s -= len;
  }
  return {line.front(), {1, 0}};
}

Box3D makeBox(const Eigen::Vector2d& centre, double z0, const Eigen::Vector2d& dir, double length, double width,
              double height) {
  Box3D b;
  b.center = Eigen::Vector3d(centre.x(), centre.y(), z0 + 0.5 * height);
  b.size = Eigen::Vector3d(length, width, height);
  b.rotation = quaternionFromYaw(std::atan2(dir.y(), dir.x()));
  return b;
}

WorldPart part(const Box3D& b, std::uint8_t label, std::uint8_t lidarseg, float intensity) {
  return WorldPart{b, label, lidarseg, intensity};
}

// Footprint corners (and centre) of a box lie on terrain, away from what was placed before.
class Placement {
 public:
  Placement(const GroundMap& g) : ground_(g) {}
  bool free(const Box3D& b, double clearance) const {
    Box3D grown = b;
    grown.size.head<2>() += Eigen::Vector2d::Constant(2 * clearance);
    const auto c = grown.bevCorners();
    for (int k = 0; k < 4; ++k) {
      if (ground_.at(c(0, k), c(1, k)) != openocc::kTerrain) return false;
    }
    if (ground_.at(b.center.x(), b.center.y()) != openocc::kTerrain) return false;
    for (const auto& o : placed_) {
      if ((o.center.head<2>() - b.center.head<2>()).norm() <
          0.5 * (o.size.head<2>().norm() + grown.size.head<2>().norm())) {
        if (overlaps(o, grown)) return false;
      }
    }
    return true;
  }
  void add(const Box3D& b) { placed_.push_back(b); }

 private:
  // Separating-axis test of two footprints.
  static bool overlaps(const Box3D& a, const Box3D& b) {
    const auto ca = a.bevCorners(), cb = b.bevCorners();
    for (const auto* poly : {&ca, &cb}) {
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d e = poly->col((k + 1) % 4) - poly->col(k);
        const Eigen::Vector2d n(-e.y(), e.x());
        double amin = 1e30, amax = -1e30, bmin = 1e30, bmax = -1e30;
        for (int m = 0; m < 4; ++m) {
          amin = std::min(amin, n.dot(ca.col(m)));
          amax = std::max(amax, n.dot(ca.col(m)));
          bmin = std::min(bmin, n.dot(cb.col(m)));
          bmax = std::max(bmax, n.dot(cb.col(m)));
        }
        if (amax < bmin || bmax < amin) return false;
      }
    }
    return true;
  }
  const GroundMap& ground_;
  std::vector<Box3D> placed_;
};

}  // namespace

namespace {

using namespace openocc;
constexpr std::uint8_t kSegManmade = 28, kSegVegetation = 30, kSegBarrier = 9, kSegCone = 12;

// Ground: junctions and vehicle lanes are driveable, pedestrian lanes and walking areas sidewalk,
// crossings driveable (painted on the road); later fills win.
void paintGround(const SumoNet& net, GroundMap& g) {
  for (const auto& j : net.junctions) g.fillPolygon(j.shape, kDriveableSurface);
  for (const auto& e : net.edges) {
    for (const auto& l : e.lanes) {
      if (e.function == "walkingarea") {
        g.fillPolygon(l.shape, kSidewalk);
      } else if (e.function == "crossing") {
        continue;
      } else {
        g.fillStrip(l.shape, l.width, l.pedestrian_only ? kSidewalk : kDriveableSurface);
      }
    }
  }
  for (const auto& e : net.edges) {
    if (e.function != "crossing") continue;
    for (const auto& l : e.lanes) g.fillStrip(l.shape, l.width, kDriveableSurface);
  }
}

Eigen::Vector2d rightOf(const Station& st) { return Eigen::Vector2d(st.dir.y(), -st.dir.x()); }

// One normal edge of the net as the static world sees it: its outer lane (lane 0, the rightmost: a
// sidewalk where the net has them) and its rightmost vehicle lane.
struct EdgeSide {
  const SumoEdge& edge;
  const SumoLane& outer;
  const SumoLane& road;
  double length = 0.0;      // of the outer lane
  double outer_edge = 0.0;  // from the outer lane's centre to its right border
};

// Places the static world along the edges, drawing from one seeded generator in a fixed order
// (edge by edge: dividers and border, verge walkers, parking lots, buildings, trees, street
// lights, a sign, construction zones), so that the same net and parameters give the same world.
class WorldBuilder {
 public:
  WorldBuilder(const WorldParams& p, World& world) : p_(p), world_(world), rng_(p.seed), placement_(world.ground) {}

  void edge(const EdgeSide& e) {
    dividersAndBorder(e);
    vergeWalkers(e);
    parkingLots(e);
    buildings(e);
    roadsideFurniture(e);
    constructionZones(e);
  }

 private:
  std::string newId(const char* kind) { return std::string(kind) + "-" + std::to_string(next_id_++); }

  // Dividers between the edge's vehicle lanes; the carriageway's right border.
  void dividersAndBorder(const EdgeSide& e) {
    const auto& lanes = e.edge.lanes;
    for (std::size_t k = 1; k < lanes.size(); ++k) {
      if (lanes[k - 1].pedestrian_only || lanes[k].pedestrian_only) continue;
      std::vector<Eigen::Vector2d> div;
      for (std::size_t m = 0; m < lanes[k].shape.size() && m < lanes[k - 1].shape.size(); ++m) {
        div.push_back(0.5 * (lanes[k].shape[m] + lanes[k - 1].shape[m]));
      }
      world_.lane_dividers.push_back(div);
    }
    std::vector<Eigen::Vector2d> border;
    for (double s = 0; s <= polylineLength(e.road.shape); s += 5) {
      const Station st = stationAt(e.road.shape, s);
      border.push_back(st.point + rightOf(st) * (0.5 * e.road.width));
    }
    world_.road_edges.push_back(border);
  }

  // No sidewalk: walkers on the verge, 1 m beyond the road's border.
  void vergeWalkers(const EdgeSide& e) {
    if (e.outer.pedestrian_only) return;
    const double n_walkers = e.length / 1000.0 * p_.walkers_per_km;
    for (double w = rng_.uniform(0, 1); w < n_walkers; w += 1.0) {
      const double s0 = rng_.uniform(0, std::max(1.0, e.length - 20)), span = rng_.uniform(8, 20);
      const Station a = stationAt(e.outer.shape, s0), b = stationAt(e.outer.shape, std::min(e.length, s0 + span));
      const Eigen::Vector2d off = rightOf(a);
      world_.walkers.push_back({newId("walker"), a.point + off * (e.outer_edge + 1.0), b.point + off * (e.outer_edge + 1.0),
                                rng_.uniform(0.9, 1.6), rng_.uniform(0, 30)});
    }
  }

  // Parking lots between the sidewalk and the buildings: parked cars nose-in to the road.
  void parkingLots(const EdgeSide& e) {
    for (double s = rng_.uniform(5, 30); s < e.length - 20; s += rng_.uniform(40, 90)) {
      if (!rng_.bernoulli(p_.parking_lot_probability)) continue;
      const int bays = static_cast<int>(rng_.uniform(p_.parked_cars[0], p_.parked_cars[1] + 1));
      const double bay = 2.7, lot_length = bays * bay;
      const Station mid = stationAt(e.outer.shape, s + 0.5 * lot_length);
      const Eigen::Vector2d lot_centre = mid.point + rightOf(mid) * (e.outer_edge + 1.0 + 2.6);
      const Box3D lot = makeBox(lot_centre, 0.0, mid.dir, lot_length + 1.0, 5.6, 2.0);
      if (!placement_.free(lot, 0.2)) continue;
      placement_.add(lot);
      const auto c = lot.bevCorners();
      world_.ground.fillPolygon({c.col(0), c.col(1), c.col(2), c.col(3)}, kOtherFlat);  // the lot is paved
      for (int k = 0; k < bays; ++k) {
        if (rng_.bernoulli(p_.parked_occupancy)) parkedCar(e, stationAt(e.outer.shape, s + (k + 0.5) * bay));
      }
    }
  }

  void parkedCar(const EdgeSide& e, const Station& st) {
    ActorState car;
    car.id = newId("parked");
    car.type_id = "car";
    car.vehicle_class = "passenger";
    car.length = rng_.uniform(4.2, 4.9);
    car.width = rng_.uniform(1.75, 1.95);
    car.height = 1.5;
    const Eigen::Vector2d c = st.point + rightOf(st) * (e.outer_edge + 1.0 + 0.5 * car.length + rng_.uniform(0.0, 0.4));
    car.center = Eigen::Vector3d(c.x(), c.y(), 0.0);
    // Nose towards the road, a little askew.
    const Eigen::Vector2d to_road = -rightOf(st);
    car.yaw = std::atan2(to_road.y(), to_road.x()) + rng_.uniform(-0.08, 0.08) + (rng_.bernoulli(0.3) ? M_PI : 0.0);
    const ActorShape shape = actorShape(car);
    WorldObject o{car.id, shape.category, shape.parts, shape.body, "vehicle.parked"};
    o.annotation->velocity = Eigen::Vector3d::Zero();
    world_.objects.push_back(std::move(o));
  }

  // Whether any part of an object that stands on the ground (its box starts there) covers a
  // driveable cell of any road, sampled at the ground's resolution: a tree placed beside one edge
  // may land on another that crosses it (a flat world has no overpass). What hangs above the
  // ground (a canopy, a light's arm) may reach over a road.
  bool standsOnRoad(const std::vector<WorldPart>& parts) const {
    const double step = 0.5 * world_.ground.resolution();
    for (const auto& p : parts) {
      if (p.box.center.z() - 0.5 * p.box.height() > 0.1) continue;
      const Eigen::Matrix3d r = p.box.rotation.toRotationMatrix();
      const int nu = static_cast<int>(std::ceil(p.box.length() / step)), nv = static_cast<int>(std::ceil(p.box.width() / step));
      for (int i = 0; i <= nu; ++i) {
        for (int j = 0; j <= nv; ++j) {
          const Eigen::Vector3d local((double(i) / nu - 0.5) * p.box.length(), (double(j) / nv - 0.5) * p.box.width(), 0.0);
          const Eigen::Vector3d w = p.box.center + r * local;
          if (world_.ground.isDrivable(w.x(), w.y())) return true;
        }
      }
    }
    return false;
  }

  // Adds a roadside object unless it would stand on a road.
  void addRoadside(WorldObject o) {
    if (!standsOnRoad(o.parts)) world_.objects.push_back(std::move(o));
  }

  // Buildings beyond the sidewalk.
  void buildings(const EdgeSide& e) {
    for (double s = rng_.uniform(0, 8); s < e.length;) {
      const double bl = rng_.uniform(p_.building_length[0], p_.building_length[1]);
      const double depth = rng_.uniform(p_.building_depth[0], p_.building_depth[1]);
      const double height = rng_.uniform(p_.building_height[0], p_.building_height[1]);
      const double setback = rng_.uniform(p_.building_setback[0], p_.building_setback[1]);
      const Station st = stationAt(e.outer.shape, s + 0.5 * bl);
      const Eigen::Vector2d c = st.point + rightOf(st) * (e.outer_edge + setback + 0.5 * depth);
      const Box3D b = makeBox(c, 0.0, st.dir, bl, depth, height);
      if (rng_.bernoulli(p_.building_probability) && placement_.free(b, 0.5)) {
        placement_.add(b);
        WorldPart walls = part(b, kManmade, kSegManmade, 40.f);
        walls.shell = 1.0f;  // the occupancy of a building is its walls and roof, not its inside
        addRoadside({newId("building"), "static.manmade", {walls}, {}, ""});
      }
      s += bl + rng_.uniform(p_.building_gap[0], p_.building_gap[1]);
    }
  }

  // Roadside furniture stands on the sidewalk where the edge has one; without one, on the verge
  // beyond the road's border (the outer lane is then a carriageway lane, not a place to stand).
  void roadsideFurniture(const EdgeSide& e) {
    const bool sidewalk = e.outer.pedestrian_only;
    const double oe = e.outer_edge;
    trees(e, sidewalk ? oe - 0.35 : oe + 1.0);
    streetLights(e, sidewalk ? -(oe - 0.3) : oe + 0.5);
    sign(e, sidewalk ? -(oe - 0.4) : oe + 0.6);
  }

  // Trees at the outer edge of the sidewalk, canopies over the kerb.
  void trees(const EdgeSide& e, double offset) {
    for (double s = rng_.uniform(2, 8); s < e.length - 2; s += rng_.uniform(p_.tree_spacing[0], p_.tree_spacing[1])) {
      if (!rng_.bernoulli(p_.tree_probability)) continue;
      const Station st = stationAt(e.outer.shape, s);
      const Eigen::Vector2d trunk_xy = st.point + rightOf(st) * offset;
      const double trunk_h = rng_.uniform(2.2, 3.2), canopy = rng_.uniform(p_.canopy_diameter[0], p_.canopy_diameter[1]);
      const Box3D trunk = makeBox(trunk_xy, 0.0, st.dir, 0.35, 0.35, trunk_h);
      const Box3D crown = makeBox(trunk_xy, trunk_h, st.dir, canopy, canopy, rng_.uniform(2.0, 4.0));
      addRoadside({newId("tree"), "static.vegetation",
                   {part(trunk, kVegetation, kSegVegetation, 25.f), part(crown, kVegetation, kSegVegetation, 15.f)},
                   {},
                   ""});
    }
  }

  // Street lights on the kerb side of the sidewalk, arms over the road.
  void streetLights(const EdgeSide& e, double offset) {
    for (double s = rng_.uniform(5, p_.pole_spacing); s < e.length - 5; s += p_.pole_spacing) {
      const Station st = stationAt(e.outer.shape, s);
      const Eigen::Vector2d base = st.point + rightOf(st) * offset;
      const Box3D pole = makeBox(base, 0.0, st.dir, 0.2, 0.2, 6.5);
      const Box3D arm = makeBox(base - rightOf(st) * 1.4, 6.2, st.dir, 0.15, 2.8, 0.15);
      addRoadside({newId("pole"), "static.manmade",
                   {part(pole, kManmade, kSegManmade, 60.f), part(arm, kManmade, kSegManmade, 60.f)}, {}, ""});
    }
  }

  // A sign before the junction the edge leads to.
  void sign(const EdgeSide& e, double offset) {
    if (!(e.length > 20 && rng_.bernoulli(p_.sign_probability))) return;
    const Station st = stationAt(e.outer.shape, e.length - 6);
    const Eigen::Vector2d base = st.point + rightOf(st) * offset;
    const Box3D post = makeBox(base, 0.0, st.dir, 0.08, 0.08, 2.2);
    const Box3D plate = makeBox(base, 2.2, st.dir, 0.05, 0.75, 0.75);
    addRoadside({newId("sign"), "static.manmade",
                 {part(post, kManmade, kSegManmade, 80.f), part(plate, kManmade, kSegManmade, 200.f)}, {}, ""});
  }

  // Construction zones: cones and barriers along the right border of the road, reaching up to
  // 0.6 m into the outer lane (SUMO's traffic keeps to the lane centre and passes them).
  void constructionZones(const EdgeSide& e) {
    const double road_length = polylineLength(e.road.shape);
    const double expected = road_length / 1000.0 * p_.construction_zones_per_km;
    // floor(expected) zones, plus one more with the fractional part's probability.
    const int zones = road_length > 40 ? static_cast<int>(expected) + (rng_.bernoulli(expected - std::floor(expected)) ? 1 : 0) : 0;
    for (int z = 0; z < zones; ++z) {
      const double zone = rng_.uniform(8, 16), s0 = rng_.uniform(10, std::max(10.0, road_length - zone - 10));
      const double intrude = rng_.uniform(0.2, 0.6);
      const double offset = 0.5 * e.road.width - intrude;  // from the lane centre to the right
      for (double s = s0; s < s0 + zone; s += 3.0) {
        const Station st = stationAt(e.road.shape, s);
        const bool cone = static_cast<int>((s - s0) / 3.0) % 2 == 0;
        const Eigen::Vector2d c = st.point + rightOf(st) * (offset + (cone ? 0.2 : 0.25));
        world_.objects.push_back(cone ? trafficCone(newId("cone"), c, st.dir) : constructionBarrier(newId("barrier"), c, st.dir));
      }
    }
  }

  const WorldParams& p_;
  World& world_;
  Random rng_;
  Placement placement_;
  int next_id_ = 0;
};

// The edge as EdgeSide, or none for internal edges and edges without a vehicle lane.
std::optional<EdgeSide> edgeSide(const SumoEdge& e) {
  if (!e.isNormal() || e.lanes.empty()) return std::nullopt;
  const auto road = std::find_if(e.lanes.begin(), e.lanes.end(), [](const SumoLane& l) { return !l.pedestrian_only; });
  if (road == e.lanes.end()) return std::nullopt;
  const SumoLane& outer = e.lanes.front();
  return EdgeSide{e, outer, *road, polylineLength(outer.shape), 0.5 * outer.width};
}

}  // namespace

WorldObject trafficCone(const std::string& id, const Eigen::Vector2d& base, const Eigen::Vector2d& dir) {
  const Box3D b = makeBox(base, 0.0, dir, 0.4, 0.4, 0.7);
  return {id, "movable_object.trafficcone", {part(b, kTrafficCone, kSegCone, 120.f)}, b, ""};
}

WorldObject constructionBarrier(const std::string& id, const Eigen::Vector2d& base, const Eigen::Vector2d& dir, double length) {
  const Box3D b = makeBox(base, 0.0, dir, length, 0.5, 1.0);
  return {id, "movable_object.barrier", {part(b, kBarrier, kSegBarrier, 90.f)}, b, ""};
}

World buildWorld(const SumoNet& net, const WorldParams& p) {
  World world;
  world.ground = GroundMap(net.min - Eigen::Vector2d::Constant(p.margin), net.max + Eigen::Vector2d::Constant(p.margin),
                           p.ground_resolution, openocc::kTerrain);
  paintGround(net, world.ground);
  WorldBuilder builder(p, world);
  for (const auto& e : net.edges) {
    if (const auto side = edgeSide(e)) builder.edge(*side);
  }
  for (auto& o : world.objects) {
    for (auto& pt : o.parts) pt.box.category = o.category;
    if (o.annotation) {
      o.annotation->category = o.category;
      o.annotation->token = o.id;
      o.annotation->velocity = Eigen::Vector3d::Zero();
    }
  }
  return world;
}

}  // namespace occloop
