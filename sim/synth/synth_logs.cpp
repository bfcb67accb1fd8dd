#include "sim/synth/synth_logs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/formats/file_lock.hpp"
#include "core/classes/class_tables.hpp"
#include "core/config/yaml_config.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/image_io.hpp"
#include "core/formats/json_io.hpp"
#include "core/config/config_paths.hpp"
#include "core/formats/lidar_io.hpp"
#include "core/formats/nuscenes/can_bus.hpp"
#include "core/formats/nuscenes/map_expansion.hpp"
#include "core/formats/npy.hpp"
#include "core/formats/nuscenes/table_io.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/log/log.hpp"
#include "core/math/random.hpp"
#include "sim/sensors/camera_render.hpp"
#include "core/grid/camera_visibility.hpp"
#include "sim/sensors/lidar_sim.hpp"
#include "sim/sensors/sensor_rig.hpp"
#include "sim/world/actor_shapes.hpp"
#include "sim/world/observe.hpp"
#include "sim/world/voxelizer.hpp"
#include "sim/world/world_map.hpp"

namespace occloop {
namespace fs = std::filesystem;
using nuscenes::Token;

namespace {

constexpr std::int64_t kEpochUs = 1'700'000'000'000'000;

const std::vector<std::string> kAttributes = {"vehicle.moving",      "vehicle.stopped",
                                              "vehicle.parked",      "cycle.with_rider",
                                              "cycle.without_rider", "pedestrian.sitting_lying_down",
                                              "pedestrian.standing", "pedestrian.moving"};

Token tok(const std::string& name) { return Token::fromName(name); }

// A part's occupancy index of one grid (openocc_v1's keeps the name it always had).
std::string partIndexFile(const std::string& grid) {
  return grid == "openocc_v1" ? "occupancy_index.json" : "occupancy_index_" + grid + ".json";
}

// The grids the exact occupancy may be written on, all in the LiDAR frame.
const std::vector<std::string> kOccupancyGrids = {"openocc_v1", "openocc_v1_0.25"};

std::array<double, 3> arr3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Tables shared by every scene (identical rows; deduplicated at assembly).
void addSharedTables(nuscenes::Tables& t, const SensorRig& rig) {
  for (int i = 0; i < lidarseg::kNumCategories; ++i) {
    const std::string name(lidarseg::kCategoryNames[i]);
    t.category.push_back({tok("category/" + name), name, "synthetic " + name, i});
  }
  for (const auto& a : kAttributes) t.attribute.push_back({tok("attribute/" + a), a, a});
  const char* levels[] = {"v0-40", "v40-60", "v60-80", "v80-100"};
  const char* descr[] = {"visibility of whole object is between 0 and 40%", "visibility of whole object is between 40 and 60%",
                         "visibility of whole object is between 60 and 80%", "visibility of whole object is between 80 and 100%"};
  for (int i = 0; i < 4; ++i) t.visibility.push_back({Token::fromString(std::to_string(i + 1)), levels[i], descr[i]});
  t.sensor.push_back({tok("sensor/" + rig.lidar.channel), rig.lidar.channel, "lidar"});
  for (const auto& c : rig.cameras) t.sensor.push_back({tok("sensor/" + c.channel), c.channel, "camera"});
}

std::string attributeOf(const ActorShape& s, double speed) {
  if (s.category.rfind("human.pedestrian", 0) == 0) return speed > 0.3 ? "pedestrian.moving" : "pedestrian.standing";
  if (s.category == "vehicle.bicycle" || s.category == "vehicle.motorcycle") return "cycle.with_rider";
  return speed > 0.5 ? "vehicle.moving" : "vehicle.stopped";
}

// The semantic prior PNG of the map table: drivable area at 0.1 m per pixel (255 drivable).
void writeSemanticPrior(const World& world, const fs::path& file) {
  const double res = 0.1;
  const GroundMap& g = world.ground;
  ImageGray img;
  img.width = static_cast<int>(g.nx() * g.resolution() / res);
  img.height = static_cast<int>(g.ny() * g.resolution() / res);
  img.pixels.resize(static_cast<std::size_t>(img.width) * img.height);
  for (int r = 0; r < img.height; ++r) {
    // Image rows go north to south.
    const double y = g.min().y() + (img.height - 1 - r + 0.5) * res;
    for (int c = 0; c < img.width; ++c) {
      const double x = g.min().x() + (c + 0.5) * res;
      img.pixels[static_cast<std::size_t>(r) * img.width + c] = g.isDrivable(x, y) ? 255 : 0;
    }
  }
  writePngGray(file, img);
}

struct SceneResult {
  std::int64_t key_frames = 0, annotations = 0, points = 0;
  std::int64_t irregular_frames = 0, obstacle_frames = 0;  // key frames with one within 30 m
};

class SceneGenerator {
 public:
  SceneGenerator(const SynthConfig& cfg, const SensorRig& rig, const fs::path& out, int index)
      : cfg_(cfg), rig_(rig), out_(out), index_(index), name_(fmt::format("synth-{:04d}", index)),
        seed_(cfg.seed * 1000003ULL + static_cast<std::uint64_t>(index)) {}

  SceneResult run(const fs::path& part_dir) {
    const fs::path work = part_dir / "work";
    fs::create_directories(work);
    NetGenerationParams np = cfg_.net;
    np.seed = seed_;
    generateNet(np, work / "town.net.xml");
    TripGenerationParams tp = cfg_.trips;
    tp.seed = seed_;
    tp.end = cfg_.warmup_seconds + cfg_.scene_seconds + 30;
    const auto routes = generateRoutes(work / "town.net.xml", tp, work / "town");
    net_ = SumoNet::load(work / "town.net.xml");
    WorldParams wp = cfg_.world;
    wp.seed = seed_;
    world_ = buildWorld(net_, wp);
    for (std::size_t o = 0; o < world_.objects.size(); ++o) {
      for (const auto& p : world_.objects[o].parts) {
        static_parts_.push_back(p);
        static_owner_.push_back("static/" + world_.objects[o].id);
      }
    }
    TrafficSimParams trp = cfg_.traffic;
    trp.seed = seed_;
    trp.step_length = cfg_.sweeps ? 0.05 : 0.1;
    auto sim = TrafficSim::open({"", work / "town.net.xml", routes, {}}, trp);
    sim->stepUntil(cfg_.warmup_seconds);
    addEgo(*sim);
    writeStaticFiles();
    record(*sim);
    nuscenes::writeTables(tables_, part_dir / "tables");
    for (const std::string& grid : cfg_.occupancy_grids) {
      writeJsonFile(part_dir / partIndexFile(grid), occ_index_.count(grid) ? occ_index_.at(grid) : nlohmann::ordered_json::object());
    }
    std::error_code ec;
    fs::remove_all(work, ec);
    return result_;
  }

 private:
  // The ego on the longest of up to 60 random routes. Where it cannot depart within 30 s (a queue
  // fills its first edge), it is taken out and tried from another start edge, up to
  // kEgoDepartureTries times; a scene whose first try departs draws what it always drew.
  void addEgo(TrafficSim& sim) {
    constexpr int kEgoDepartureTries = 5;
    constexpr double kDepartureWaitS = 30.0;
    Random rng(seed_ ^ 0xe90ULL);
    std::vector<std::string> edges = egoEdges(sim);
    for (int attempt = 1;; ++attempt) {
      const TrafficSim::Route route = egoRoute(sim, edges, rng);
      sim.addEgo("ego", route.edges, "ego", /*external=*/false);
      const double give_up = sim.time() + kDepartureWaitS;
      while (!sim.actor("ego") && sim.time() < give_up) sim.step();
      if (sim.actor("ego")) return;
      if (attempt == kEgoDepartureTries) {
        throw std::runtime_error(fmt::format("{}: the ego could not depart within {:.0f} s from any of {} start edges", name_,
                                             kDepartureWaitS, kEgoDepartureTries));
      }
      log().warn("{}: the ego could not depart from edge '{}' within {:.0f} s; trying another start edge", name_,
                 route.edges.front(), kDepartureWaitS);
      sim.removeVehicle("ego");
      edges.erase(std::remove(edges.begin(), edges.end(), route.edges.front()), edges.end());
    }
  }

  // The edges an ego route may use: those with a lane for vehicles.
  std::vector<std::string> egoEdges(const TrafficSim& sim) const {
    std::vector<std::string> edges;
    for (const auto& id : sim.edgeIds()) {
      const SumoEdge* e = net_.edge(id);
      if (e && std::any_of(e->lanes.begin(), e->lanes.end(), [](const SumoLane& l) { return !l.pedestrian_only; })) {
        edges.push_back(id);
      }
    }
    return edges;
  }

  // The longest of up to 60 random routes between the edges (the first long enough for the scene).
  TrafficSim::Route egoRoute(const TrafficSim& sim, const std::vector<std::string>& edges, Random& rng) const {
    if (edges.size() < 2) throw std::runtime_error(name_ + ": the town has too few roads for an ego route");
    TrafficSim::Route best;
    for (int attempt = 0; attempt < 60; ++attempt) {
      const std::string& a = edges[rng.next() % edges.size()];
      const std::string& b = edges[rng.next() % edges.size()];
      if (a == b) continue;
      const auto r = sim.findRoute(a, b, "ego");
      if (r.length > best.length) best = r;
      if (best.length >= cfg_.scene_seconds * 10.0) break;
    }
    if (best.edges.empty()) throw std::runtime_error(name_ + ": no route for the ego");
    return best;
  }

  void writeStaticFiles() {
    const std::string location = "occloop-town-" + name_;
    log_token_ = tok(name_ + "/log");
    tables_.log.push_back({log_token_, "occloop-" + name_, "occloop-ego", "2026-12-12", location});
    const Token map_token = tok(name_ + "/map");
    const std::string map_file = "maps/" + map_token.str() + ".png";
    fs::create_directories(out_ / "maps" / "expansion");
    writeSemanticPrior(world_, out_ / map_file);
    tables_.map.push_back({map_token, {log_token_}, "semantic_prior", map_file});
    nuscenes::writeMapExpansion(out_ / "maps" / "expansion" / (location + ".json"), mapExpansionOf(net_, world_));
    lidar_calib_ = tok(name_ + "/calib/" + rig_.lidar.channel);
    tables_.calibrated_sensor.push_back(
        {lidar_calib_, tok("sensor/" + rig_.lidar.channel), rig_.lidar.translation, rig_.lidar.rotation, {}});
    for (const auto& c : rig_.cameras) {
      // Images are rendered at camera_scale: the intrinsics written are those of the images.
      const PinholeCamera image_cam = c.camera(sceneHasCameras(cfg_, index_) ? cfg_.camera_scale : 1.0);
      std::vector<double> k;
      for (int r = 0; r < 3; ++r) {
        for (int col = 0; col < 3; ++col) k.push_back(image_cam.intrinsic(r, col));
      }
      tables_.calibrated_sensor.push_back(
          {tok(name_ + "/calib/" + c.channel), tok("sensor/" + c.channel), c.translation, c.rotation, k});
      cameras_.push_back(c.camera());
      image_cameras_.push_back(image_cam);
    }
  }

  // The ego's rear-axle pose from its SUMO state.
  static SE3 egoPose(const ActorState& ego) {
    const Eigen::Vector2d dir(std::cos(ego.yaw), std::sin(ego.yaw));
    // The ego's rear axle lies behind its body centre by the vehicle file's offset.
    const Eigen::Vector2d rear = ego.center.head<2>() - egoVehicle().center_ahead_of_rear_axle * dir;
    return SE3(quaternionFromYaw(ego.yaw), Eigen::Vector3d(rear.x(), rear.y(), 0.0));
  }

  void record(TrafficSim& sim) {
    const double dt = sim.stepLength();
    const double t_start = sim.time();
    const int key_every = static_cast<int>(std::lround(cfg_.keyframe_interval / dt));
    const int lidar_every = cfg_.sweeps ? 1 : key_every;
    const int steps = static_cast<int>(std::lround(cfg_.scene_seconds / dt));
    const SE3 ego_from_lidar = rig_.lidar.egoFromLidar();
    std::vector<nuscenes::CanBusPose> can;
    double prev_speed = 0, prev_yaw = 0;
    Progress progress(name_, steps + 1);
    for (int k = 0; k <= steps; ++k, progress.advance()) {
      if (k > 0) sim.step();
      const auto ego = sim.actor("ego");
      if (!ego) break;  // arrived: the scene ends early
      const std::int64_t ts = kEpochUs + static_cast<std::int64_t>(index_) * 1'000'000'000 +
                              static_cast<std::int64_t>(std::llround((sim.time() - t_start) * 1e6));
      const SE3 world_from_ego = egoPose(*ego);
      // CAN bus pose at every simulation step.
      {
        nuscenes::CanBusPose p;
        p.utime = ts;
        p.pos = arr3(world_from_ego.translation());
        p.orientation = quaternionToWxyz(world_from_ego.rotation());
        p.vel = {ego->speed, 0, 0};
        p.accel = {k > 0 ? (ego->speed - prev_speed) / dt : 0.0, 0, 9.81};
        p.rotation_rate = {0, 0, k > 0 ? wrapAngle(ego->yaw - prev_yaw) / dt : 0.0};
        can.push_back(p);
        prev_speed = ego->speed;
        prev_yaw = ego->yaw;
      }
      if (k % lidar_every != 0) continue;
      const bool key = k % key_every == 0;
      frame(sim, world_from_ego, ego_from_lidar, ts, key);
    }
    progress.finish();
    fs::create_directories(out_ / "can_bus");
    nuscenes::writeCanBusPose(out_ / "can_bus" / (name_ + "_pose.json"), can);
    // Chains: samples, LiDAR sample_data, annotations per instance.
    for (std::size_t i = 0; i < tables_.sample.size(); ++i) {
      if (i > 0) tables_.sample[i].prev = tables_.sample[i - 1].token;
      if (i + 1 < tables_.sample.size()) tables_.sample[i].next = tables_.sample[i + 1].token;
    }
    {
      // prev/next per sensor channel, in time order.
      std::map<Token, std::vector<std::size_t>> by_sensor;
      for (std::size_t i = 0; i < tables_.sample_data.size(); ++i) {
        by_sensor[tables_.sample_data[i].calibrated_sensor_token].push_back(i);
      }
      for (auto& [calib, rows] : by_sensor) {
        for (std::size_t k = 0; k < rows.size(); ++k) {
          if (k > 0) tables_.sample_data[rows[k]].prev = tables_.sample_data[rows[k - 1]].token;
          if (k + 1 < rows.size()) tables_.sample_data[rows[k]].next = tables_.sample_data[rows[k + 1]].token;
        }
      }
    }
    // Sweeps belong to the next key frame's sample (the last ones to the last sample).
    Token next_sample = tables_.sample.empty() ? Token{} : tables_.sample.back().token;
    for (auto it = tables_.sample_data.rbegin(); it != tables_.sample_data.rend(); ++it) {
      if (it->is_key_frame) {
        next_sample = it->sample_token;
      } else if (it->sample_token.empty()) {
        it->sample_token = next_sample;
      }
    }
    for (auto& [instance, anns] : instance_annotations_) {
      for (std::size_t i = 0; i < anns.size(); ++i) {
        auto& a = tables_.sample_annotation[anns[i]];
        if (i > 0) a.prev = tables_.sample_annotation[anns[i - 1]].token;
        if (i + 1 < anns.size()) a.next = tables_.sample_annotation[anns[i + 1]].token;
      }
      tables_.instance.push_back({tok(name_ + "/instance/" + instance), instance_category_[instance],
                                  static_cast<int>(anns.size()), tables_.sample_annotation[anns.front()].token,
                                  tables_.sample_annotation[anns.back()].token});
    }
    if (tables_.sample.empty()) throw std::runtime_error(name_ + ": no key frame was recorded");
    tables_.scene.push_back({tok(name_ + "/scene"), log_token_, static_cast<int>(tables_.sample.size()),
                             tables_.sample.front().token, tables_.sample.back().token, name_,
                             fmt::format("synthetic town {}, seed {}", name_, seed_)});
    for (auto& s : tables_.sample) s.scene_token = tables_.scene.back().token;
  }

  // One LiDAR frame of the scene at the simulation's time: a sweep, or a key frame with its
  // cameras, lidarseg, annotations and exact occupancy.
  void frame(TrafficSim& sim, const SE3& world_from_ego, const SE3& ego_from_lidar, std::int64_t ts, bool key) {
    const SE3 world_from_lidar = world_from_ego * ego_from_lidar;
    // The scene the sensors see: the static world and every actor but the ego.
    const std::vector<ActorShape> shapes = sceneShapes(world_, sim.actors(), sim.time(), "ego");
    std::vector<WorldPart> parts = static_parts_;
    std::vector<std::string> owner = static_owner_;  // per part: the actor's id or "static/<object>"
    for (const auto& s : shapes) {
      for (const auto& p : s.parts) {
        parts.push_back(p);
        owner.push_back(s.id);
      }
    }
    const RayScene scene(parts, &world_.ground);
    const LidarSweep sweep = simulateLidar(scene, rig_.lidar, world_from_lidar, seed_ * 7919ULL + static_cast<std::uint64_t>(ts));
    const Token sd_token = writeLidar(sweep, world_from_ego, ts, key);
    if (!key) return;

    const int frame_index = static_cast<int>(tables_.sample.size());
    const Token sample_token = tables_.sample_data.back().sample_token;
    tables_.sample.push_back({sample_token, ts, Token{}, Token{}, Token{}});
    if (sceneHasCameras(cfg_, index_)) writeCameras(scene, world_from_ego, ts, sample_token);
    ++result_.key_frames;
    // lidarseg of the key frame.
    const std::string seg_file = fmt::format("lidarseg/{}/{}_lidarseg.bin", cfg_.version, sd_token.str());
    fs::create_directories((out_ / seg_file).parent_path());
    writeLidarseg(out_ / seg_file, sweep.lidarseg);
    tables_.lidarseg.push_back({tok(lidarName(ts) + "/lidarseg"), sd_token, seg_file});
    annotateKeyFrame(scene, owner, shapes, world_from_lidar.transformPoints(sweep.cloud.xyz.cast<double>()), world_from_ego,
                     frame_index, sample_token);
    writeOccupancy(shapes, world_from_lidar, ego_from_lidar, frame_index, sample_token);
  }

  std::string lidarName(std::int64_t ts) const { return fmt::format("{}/lidar/{}", name_, ts); }

  // The sweep's points, its ego pose and its sample_data row (a key frame's with a new sample
  // token); returns the sample_data token.
  Token writeLidar(const LidarSweep& sweep, const SE3& world_from_ego, std::int64_t ts, bool key) {
    const std::string sd_name = lidarName(ts);
    const Token sd_token = tok(sd_name), ego_token = tok(sd_name + "/ego_pose");
    const std::string file = fmt::format("{}/{}/occloop-{}__{}__{}.pcd.bin", key ? "samples" : "sweeps",
                                         rig_.lidar.channel, name_, rig_.lidar.channel, ts);
    fs::create_directories((out_ / file).parent_path());
    writePcdBin(out_ / file, sweep.cloud);
    tables_.ego_pose.push_back({ego_token, ts, arr3(world_from_ego.translation()), quaternionToWxyz(world_from_ego.rotation())});
    Token sample_token;
    if (key) sample_token = tok(fmt::format("{}/sample/{}", name_, tables_.sample.size()));
    tables_.sample_data.push_back(
        {sd_token, sample_token, ego_token, lidar_calib_, ts, "pcd", key, 0, 0, file, Token{}, Token{}});
    result_.points += static_cast<std::int64_t>(sweep.cloud.size());
    return sd_token;
  }

  // Every camera's image of a key frame (with depth and semantics where configured).
  void writeCameras(const RayScene& scene, const SE3& world_from_ego, std::int64_t ts, const Token& sample_token) {
    for (std::size_t c = 0; c < image_cameras_.size(); ++c) {
      const std::string& channel = rig_.cameras[c].channel;
      const PinholeCamera& cam = image_cameras_[c];
      const CameraImages img = renderCamera(scene, cam, world_from_ego * cam.ego_from_camera);
      const std::string cam_name = fmt::format("{}/{}/{}", name_, channel, ts);
      const std::string cam_file = fmt::format("samples/{}/occloop-{}__{}__{}.jpg", channel, name_, channel, ts);
      fs::create_directories((out_ / cam_file).parent_path());
      writeJpeg(out_ / cam_file, img.rgb, 90);
      const std::string stem = fs::path(cam_file).stem().string();
      if (cfg_.camera_depth) {
        const fs::path f = out_ / "depth" / channel / (stem + ".npy");
        fs::create_directories(f.parent_path());
        writeNpy(f, NpyArray::from<float>({std::size_t(cam.height), std::size_t(cam.width)}, img.depth));
      }
      if (cfg_.camera_semantic) {
        const fs::path f = out_ / "semantic" / channel / (stem + ".png");
        fs::create_directories(f.parent_path());
        writePngGray(f, ImageGray{cam.width, cam.height, img.semantic});
      }
      const Token cam_ego = tok(cam_name + "/ego_pose");
      tables_.ego_pose.push_back({cam_ego, ts, arr3(world_from_ego.translation()), quaternionToWxyz(world_from_ego.rotation())});
      tables_.sample_data.push_back({tok(cam_name), sample_token, cam_ego, tok(name_ + "/calib/" + channel), ts, "jpg", true,
                                     cam.height, cam.width, cam_file, Token{}, Token{}});
    }
  }

  // Annotations of a key frame: the actors and the static detection-class objects near the ego,
  // with their LiDAR points and camera visibility; and the rates the planning comparison depends
  // on (irregular actors and static obstacles near the ego).
  void annotateKeyFrame(const RayScene& scene, const std::vector<std::string>& owner, const std::vector<ActorShape>& shapes,
                        const Eigen::Matrix3Xd& points_world, const SE3& world_from_ego, int frame_index,
                        const Token& sample_token) {
    const AnnotationPolicy policy = annotationPolicyFromString(cfg_.annotation_policy);
    auto annotate = [&](const std::string& instance, const std::string& category, const Box3D& box, const std::string& attribute,
                        const std::string& owner_id) {
      if ((box.center.head<2>() - world_from_ego.translation().head<2>()).norm() > cfg_.annotation_range_m) return;
      int n_points = 0;
      for (Eigen::Index i = 0; i < points_world.cols(); ++i) n_points += box.contains(points_world.col(i));
      const std::string vis = std::to_string(visibilityLevel(scene, owner, owner_id, world_from_ego, box));
      const Token ann = tok(fmt::format("{}/ann/{}/{}", name_, frame_index, instance));
      std::vector<Token> attrs;
      if (!attribute.empty()) attrs.push_back(tok("attribute/" + attribute));
      tables_.sample_annotation.push_back({ann, sample_token, tok(name_ + "/instance/" + instance), Token::fromString(vis),
                                           attrs, arr3(box.center), Box3D::sizeToNuScenes(box.size),
                                           quaternionToWxyz(box.rotation), Token{}, Token{}, n_points, 0});
      instance_annotations_[instance].push_back(tables_.sample_annotation.size() - 1);
      instance_category_[instance] = tok("category/" + category);
      ++result_.annotations;
    };
    for (const auto& s : shapes) annotate(s.id, s.category, s.annotation(policy), attributeOf(s, s.velocity.norm()), s.id);
    const Eigen::Vector2d ego_xy = world_from_ego.translation().head<2>();
    bool irregular = false, obstacle = false;
    for (const auto& sh : shapes) irregular = irregular || (sh.irregular && (sh.body.center.head<2>() - ego_xy).norm() < 30);
    for (const auto& o : world_.objects) {
      obstacle = obstacle || (o.annotation && o.attribute.empty() && (o.annotation->center.head<2>() - ego_xy).norm() < 30);
    }
    result_.irregular_frames += irregular;
    result_.obstacle_frames += obstacle;
    for (const auto& o : world_.objects) {
      if (o.annotation) annotate("static-" + o.id, o.category, *o.annotation, o.attribute, "static/" + o.id);
    }
  }

  // The exact occupancy of a key frame in the LiDAR frame (OpenOcc v1) on each configured grid,
  // with flow and camera visibility, and its index entries (paths relative to the index files in
  // occupancy/<grid>/).
  void writeOccupancy(const std::vector<ActorShape>& shapes, const SE3& world_from_lidar, const SE3& ego_from_lidar,
                      int frame_index, const Token& sample_token) {
    for (const std::string& grid : cfg_.occupancy_grids) {
      VoxelizeRequest req;
      req.spec = VoxelGridSpec::preset(grid);
      req.frame = VolumeFrame::Lidar;
      req.world_from_volume = world_from_lidar;
      OccupancyVolume occ = voxelize(world_, shapes, req);
      if (sceneHasVisibilityMasks(cfg_, index_)) markCameraVisibility(occ, cameras_, ego_from_lidar.inverse(), cfg_.visibility_pixel_stride);
      const std::string occ_prefix = fmt::format("{}/{:03d}", name_, frame_index);
      writeOpenOccV1(out_ / "occupancy" / grid / occ_prefix, occ);
      auto& entry = occ_index_[grid][name_][sample_token.str()];
      entry = {{"occ_path", occ_prefix + "_occ.npy"}, {"flow_path", occ_prefix + "_flow.npy"}};
      if (sceneHasVisibilityMasks(cfg_, index_)) entry["invalid_path"] = occ_prefix + "_occ_invalid.npy";
    }
  }

  // Fraction of the box's centre and shrunken corners that some camera sees unoccluded -> token 1-4.
  int visibilityLevel(const RayScene& scene, const std::vector<std::string>& owner, const std::string& owner_id,
                      const SE3& world_from_ego, const Box3D& box) const {
    std::vector<Eigen::Vector3d> pts = {box.center};
    const auto corners = box.corners();
    for (int k = 0; k < 8; ++k) pts.push_back(box.center + 0.8 * (corners.col(k) - box.center));
    int seen = 0;
    for (const auto& p : pts) {
      bool visible = false;
      for (const auto& cam : cameras_) {
        const SE3 world_from_cam = world_from_ego * cam.ego_from_camera;
        const Eigen::Vector3d pc = world_from_cam.inverse() * p;
        const auto px = cam.project(pc);
        if (!px || !cam.inImage(px->pixel)) continue;
        const Eigen::Vector3d o = world_from_cam.translation();
        const double dist = (p - o).norm();
        const auto hit = scene.cast(o, (p - o) / dist, dist);
        if (!hit || hit->distance > dist - 0.3 || (hit->part >= 0 && owner[hit->part] == owner_id)) {
          visible = true;
          break;
        }
      }
      seen += visible;
    }
    const double f = seen / 9.0;
    return f < 0.4 ? 1 : f < 0.6 ? 2 : f < 0.8 ? 3 : 4;
  }

  const SynthConfig& cfg_;
  const SensorRig& rig_;
  fs::path out_;
  int index_;
  std::string name_;
  std::uint64_t seed_;
  SumoNet net_;
  World world_;
  std::vector<WorldPart> static_parts_;
  std::vector<std::string> static_owner_;
  std::vector<PinholeCamera> cameras_;        // full size, for visibility
  std::vector<PinholeCamera> image_cameras_;  // at camera_scale, for the images
  nuscenes::Tables tables_;
  Token log_token_, lidar_calib_;
  std::map<std::string, std::vector<std::size_t>> instance_annotations_;
  std::map<std::string, Token> instance_category_;
  std::map<std::string, nlohmann::ordered_json> occ_index_;  // per grid: scene -> token -> paths
  SceneResult result_;
};

// A finished part's DONE marker: "key_frames annotations points irregular obstacle", five
// non-negative integers and nothing else.
std::optional<SceneResult> parseDoneMarker(const std::string& text) {
  std::istringstream in(text);
  SceneResult r;
  if (!(in >> r.key_frames >> r.annotations >> r.points >> r.irregular_frames >> r.obstacle_frames)) return std::nullopt;
  in >> std::ws;
  if (!in.eof()) return std::nullopt;
  for (std::int64_t v : {r.key_frames, r.annotations, r.points, r.irregular_frames, r.obstacle_frames}) {
    if (v < 0) return std::nullopt;
  }
  return r;
}

// Whether a part whose DONE marker exists holds what the marker says: the marker parses, the
// part's tables read back with as many key frames and annotations, and its occupancy index is
// there. Empty when it does; otherwise why not (the part is then generated again).
std::string finishedPartProblem(const fs::path& part, const SynthConfig& cfg) {
  const auto marker = parseDoneMarker(readFileText(part / "DONE"));
  if (!marker) return "its DONE marker is not five non-negative counts";
  for (const std::string& grid : cfg.occupancy_grids) {
    if (!fs::is_regular_file(part / partIndexFile(grid))) return partIndexFile(grid) + " is missing";
  }
  try {
    const nuscenes::Tables t = nuscenes::readTables(part / "tables");
    if (static_cast<std::int64_t>(t.sample.size()) != marker->key_frames ||
        static_cast<std::int64_t>(t.sample_annotation.size()) != marker->annotations) {
      return fmt::format("its tables hold {} key frames and {} annotations, the marker says {} and {}", t.sample.size(),
                         t.sample_annotation.size(), marker->key_frames, marker->annotations);
    }
    for (const std::string& grid : cfg.occupancy_grids) readJsonFile(part / partIndexFile(grid));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

template <class Row>
void appendUnique(std::vector<Row>& into, const std::vector<Row>& rows, std::set<Token>& seen) {
  for (const auto& r : rows) {
    if (seen.insert(r.token).second) into.push_back(r);
  }
}

// Generates every scene's part under <out>/.parts/ that is not finished (a valid DONE marker),
// counting the parts written and reused in `summary`; returns the parts' names in scene order.
std::vector<std::string> generateParts(const SynthConfig& cfg, const SensorRig& rig, const fs::path& out,
                                       SynthSummary& summary) {
  std::vector<std::string> names;
  for (int i = 0; i < cfg.scenes; ++i) {
    const std::string name = fmt::format("synth-{:04d}", i);
    names.push_back(name);
    const fs::path part = out / ".parts" / name;
    if (fs::exists(part / "DONE")) {
      const std::string problem = finishedPartProblem(part, cfg);
      if (problem.empty()) {
        ++summary.scenes_reused;
        continue;
      }
      log().warn("synth: the finished part {} is not usable ({}); generating it again", part.string(), problem);
    }
    fs::remove_all(part);
    fs::create_directories(part);
    log().info("synth: scene {} ({}/{})", name, i + 1, cfg.scenes);
    const SceneResult r = SceneGenerator(cfg, rig, out, i).run(part);
    writeFileAtomically(part / "DONE", fmt::format("{} {} {} {} {}\n", r.key_frames, r.annotations, r.points,
                                                   r.irregular_frames, r.obstacle_frames));
    ++summary.scenes_written;
  }
  return names;
}

}  // namespace

bool isValScene(const SynthConfig& cfg, int index) {
  const int n_val = std::max(1, static_cast<int>(std::lround(cfg.scenes * cfg.val_fraction)));
  return index >= cfg.scenes - n_val;
}

namespace {

bool inCameraScenes(const SynthConfig& cfg, int index) {
  return cfg.camera_scenes == "all" || (cfg.camera_scenes == "val") == isValScene(cfg, index);
}

}  // namespace

bool sceneHasCameras(const SynthConfig& cfg, int index) { return cfg.cameras && inCameraScenes(cfg, index); }
bool sceneHasVisibilityMasks(const SynthConfig& cfg, int index) { return cfg.camera_visibility && inCameraScenes(cfg, index); }

std::string synthResolvedText(const SynthConfig& cfg) {
  // A set on the default grid alone keeps the text (and so the cache key) it had before the
  // option existed.
  YAML::Node node = toYaml(cfg);
  if (cfg.occupancy_grids == SynthConfig().occupancy_grids) node.remove("occupancy_grids");
  return "# generator version " + std::to_string(kSynthGeneratorVersion) + "\n" + emitYaml(node);
}

std::string synthGridsProblem(const SynthConfig& cfg) {
  for (const std::string& grid : cfg.occupancy_grids) {
    if (std::find(kOccupancyGrids.begin(), kOccupancyGrids.end(), grid) == kOccupancyGrids.end()) {
      return fmt::format("occupancy_grids: '{}' is not one of {}", grid, fmt::join(kOccupancyGrids, ", "));
    }
  }
  if (std::find(cfg.occupancy_grids.begin(), cfg.occupancy_grids.end(), "openocc_v1") == cfg.occupancy_grids.end()) {
    return "occupancy_grids must hold openocc_v1 (the grid every reader of the set uses)";
  }
  return "";
}

std::string synthVersionProblem(const SynthConfig& cfg) {
  if (isSafeFileName(cfg.version)) return "";
  return "version '" + cfg.version + "' must be a folder name (letters, digits, '_', '-', '.'); it names the tables' " +
         "folder inside --out";
}

namespace {

// occupancy/<grid>/occ_gt_{train,val}.json from the parts' indexes of that grid.
void writeOccupancyIndexes(const SynthConfig& cfg, const fs::path& out, const std::vector<std::string>& names,
                           const std::string& grid) {
  nlohmann::ordered_json occ_train = nlohmann::ordered_json::object(), occ_val = nlohmann::ordered_json::object();
  for (int i = 0; i < cfg.scenes; ++i) {
    const auto idx = readJsonFile(out / ".parts" / names[i] / partIndexFile(grid));
    for (const auto& [scene, samples] : idx.items()) (isValScene(cfg, i) ? occ_val : occ_train)[scene] = samples;
  }
  const VoxelGridSpec spec = VoxelGridSpec::preset(grid);
  const nlohmann::ordered_json grid_json = {{"name", grid},
                                            {"min", {spec.min.x(), spec.min.y(), spec.min.z()}},
                                            {"voxel_size", {spec.voxel_size.x(), spec.voxel_size.y(), spec.voxel_size.z()}},
                                            {"dims", {spec.dims.x(), spec.dims.y(), spec.dims.z()}}};
  for (const auto& [file, scenes] : {std::pair{"occ_gt_train.json", occ_train}, std::pair{"occ_gt_val.json", occ_val}}) {
    writeJsonFile(out / "occupancy" / grid / file,
                  {{"format", "openocc_v1"}, {"class_order", "openocc"}, {"frame", "lidar"}, {"grid", grid_json},
                   {"scenes", scenes}},
                  1);
  }
}

}  // namespace

SynthSummary generateSynthLogs(const SynthConfig& cfg, const fs::path& out, const fs::path& config_dir) {
  Stopwatch watch;
  if (cfg.scenes < 1) throw std::invalid_argument("synth: scenes must be at least 1");
  if (const std::string problem = synthVersionProblem(cfg); !problem.empty()) throw ConfigError("synth: " + problem);
  if (const std::string problem = synthGridsProblem(cfg); !problem.empty()) throw ConfigError("synth: " + problem);
  const SensorRig rig = SensorRig::load(resolveConfigPath(cfg.sensor_rig, config_dir));
  const OutputFolderLock lock(out, "synth");  // two runs into one folder would corrupt each other's parts
  fs::create_directories(out / ".parts");
  // A folder holds one set: resuming with another config would mix scenes of both.
  const std::string resolved = synthResolvedText(cfg);
  const fs::path resolved_file = out / "synth.resolved.yaml";
  if (fs::exists(resolved_file) && readFileText(resolved_file) != resolved) {
    throw std::runtime_error(out.string() + " holds a synthetic set made with another config or generator version (see " +
                             resolved_file.string() + "; this one is " + std::to_string(kSynthGeneratorVersion) +
                             "); choose another --out or delete the folder");
  }
  writeFileAtomically(resolved_file, resolved);
  SynthSummary summary;
  const std::vector<std::string> names = generateParts(cfg, rig, out, summary);
  // Assemble the version folder from the parts.
  nuscenes::Tables all;
  addSharedTables(all, rig);
  std::set<Token> seen;
  for (int i = 0; i < cfg.scenes; ++i) {
    const fs::path part = out / ".parts" / names[i];
    const nuscenes::Tables t = nuscenes::readTables(part / "tables");
    auto append = [&](auto& into, const auto& rows) { into.insert(into.end(), rows.begin(), rows.end()); };
    appendUnique(all.calibrated_sensor, t.calibrated_sensor, seen);
    append(all.ego_pose, t.ego_pose);
    append(all.instance, t.instance);
    append(all.log, t.log);
    append(all.map, t.map);
    append(all.sample, t.sample);
    append(all.sample_annotation, t.sample_annotation);
    append(all.sample_data, t.sample_data);
    append(all.scene, t.scene);
    append(all.lidarseg, t.lidarseg);
    summary.key_frames += static_cast<std::int64_t>(t.sample.size());
    summary.annotations += static_cast<std::int64_t>(t.sample_annotation.size());
    const bool val = isValScene(cfg, i);
    (val ? summary.val_scenes : summary.train_scenes).push_back(names[i]);
  }
  nuscenes::writeTables(all, out / cfg.version);
  for (const std::string& grid : cfg.occupancy_grids) writeOccupancyIndexes(cfg, out, names, grid);
  YAML::Node splits;
  splits["synth_train"] = summary.train_scenes;
  splits["synth_val"] = summary.val_scenes;
  saveYamlFile(splits, out / "splits.yaml");
  for (const auto& name : names) {
    const fs::path marker = out / ".parts" / name / "DONE";
    const auto r = parseDoneMarker(readFileText(marker));
    if (!r) throw FormatError(marker.string() + ": not five non-negative counts");
    summary.lidar_points += r->points;
    summary.irregular_frames += r->irregular_frames;
    summary.obstacle_frames += r->obstacle_frames;
  }
  summary.seconds = watch.seconds();
  writeFileAtomically(out / "COMPLETE", fmt::format("{} scenes, {} key frames\n", cfg.scenes, summary.key_frames));
  return summary;
}

}  // namespace occloop
