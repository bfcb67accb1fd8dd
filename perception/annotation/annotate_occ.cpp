#include "perception/annotation/annotate_occ.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <functional>
#include <map>
#include <mutex>
#include <set>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/file_lock.hpp"
#include "core/formats/json_io.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/log/log.hpp"
#include "perception/annotation/key_frame_annotator.hpp"

namespace occloop {
namespace {
namespace fs = std::filesystem;
namespace ns = nuscenes;

// What one finished scene left: its counts and its OpenOcc v1 index entries (paths relative to
// openocc_v1/), as stored in scenes/<scene>.json.
struct SceneRecord {
  std::string scene;
  std::int64_t key_frames = 0, points = 0, occupied_voxels = 0;
  double seconds = 0;
  double mb = 0;  // the size of its points (coordinates, label, object); the annotator's copies double it
  std::vector<OpenOccIndexEntry> entries;
  std::vector<std::string> warnings;
};

nlohmann::ordered_json toJson(const SceneRecord& r) {
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (const auto& e : r.entries) {
    entries.push_back({{"sample_token", e.sample_token}, {"occ", e.occ.string()}, {"flow", e.flow.string()},
                       {"invalid", e.invalid.string()}});
  }
  return {{"scene", r.scene},       {"key_frames", r.key_frames}, {"points", r.points},
          {"occupied_voxels", r.occupied_voxels}, {"seconds", r.seconds}, {"point_data_mb", r.mb},
          {"warnings", r.warnings}, {"entries", entries}};
}

SceneRecord recordFromJson(const nlohmann::json& j, const fs::path& file) {
  try {
    SceneRecord r;
    r.scene = j.at("scene").get<std::string>();
    r.key_frames = j.at("key_frames").get<std::int64_t>();
    r.points = j.at("points").get<std::int64_t>();
    r.occupied_voxels = j.at("occupied_voxels").get<std::int64_t>();
    r.seconds = j.at("seconds").get<double>();
    r.mb = j.at("point_data_mb").get<double>();
    r.warnings = j.at("warnings").get<std::vector<std::string>>();
    for (const auto& e : j.at("entries")) {
      r.entries.push_back({r.scene, e.at("sample_token").get<std::string>(), e.at("occ").get<std::string>(),
                           e.at("flow").get<std::string>(), e.at("invalid").get<std::string>()});
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file.string() + ": not a finished scene's record (" + e.what() + "); delete it to redo the scene");
  }
}

// The inputs of a key frame besides the sweeps: its boxes and cameras.
KeyFrameInput keyFrameInput(const ns::Dataset& ds, const ns::Sample& sample, std::size_t sweep) {
  KeyFrameInput in;
  in.sweep = sweep;
  for (const ns::SampleAnnotation* ann : ds.annotationsOf(sample)) in.boxes.push_back(ds.box(*ann));
  for (const ns::SampleData* sd : ds.sampleDataOf(sample)) {
    if (ds.sensorOf(*sd).modality != "camera") continue;
    in.cameras.push_back({ds.camera(*sd), ds.globalFromEgo(*sd)});
  }
  return in;
}

std::size_t sweepIndexOf(const SceneSweeps& sweeps, const ns::SampleData& key, const ns::Scene& scene) {
  for (std::size_t i = 0; i < sweeps.sweeps.size(); ++i) {
    if (sweeps.sweeps[i].token == key.token.str()) return i;
  }
  throw ns::DatasetError(fmt::format("scene {}: key frame LIDAR_TOP {} is not in the scene's sweep chain", scene.name,
                                     key.token.str()));
}

// A grid that does not hold the ego's box (in the key frame's LiDAR frame) is a ConfigError naming
// the scene and the LiDAR token.
void requireGridHoldsTheEgo(const VoxelGridSpec& spec, const ns::Dataset& ds, const ns::Scene& scene,
                            const ns::SampleData& lidar) {
  const auto corners = egoBoxInEgoFrame(0.0).transformed(ds.egoFromSensor(lidar).inverse()).corners();
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c = corners.col(k);
    if ((c.array() < spec.min.array()).any() || (c.array() > spec.max().array()).any()) {
      throw ConfigError(fmt::format("scene {}, LIDAR_TOP {}: the grid {} does not hold the ego's box (corner {:.2f}, "
                                    "{:.2f}, {:.2f} m in the LiDAR frame)",
                                    scene.name, lidar.token.str(), spec.describe(), c.x(), c.y(), c.z()));
    }
  }
}

// The labels of every key frame of a scene, written under `part` in the output layout.
SceneRecord annotateScene(const ns::Dataset& ds, const ns::Scene& scene, const AnnotationConfig& cfg, const fs::path& part,
                          const std::function<void()>& key_frame_done) {
  Stopwatch watch;
  SceneRecord rec;
  rec.scene = scene.name;
  const SceneSweeps sweeps = loadSceneSweeps(ds, scene, cfg);
  rec.points = sweeps.points();
  rec.warnings = sweeps.warnings;
  rec.mb = double(rec.points) * (3 * sizeof(float) + 1 + sizeof(std::int32_t)) / 1e6;
  const KeyFrameAnnotator annotator(sweeps, cfg);
  const bool v1 = std::count(cfg.outputs.begin(), cfg.outputs.end(), "openocc_v1") > 0;
  const bool occ3d = std::count(cfg.outputs.begin(), cfg.outputs.end(), "occ3d") > 0;
  const auto samples = ds.samplesOf(scene);
  for (std::size_t f = 0; f < samples.size(); ++f) {
    const ns::SampleData* lidar = ds.sampleDataOf(*samples[f], "LIDAR_TOP");
    if (lidar != nullptr && v1) requireGridHoldsTheEgo(annotationGrid(cfg), ds, scene, *lidar);
    if (lidar == nullptr) {
      rec.warnings.push_back(fmt::format("scene {}: sample {} has no LIDAR_TOP: skipped", scene.name, samples[f]->token.str()));
      key_frame_done();
      continue;
    }
    const KeyFrameInput in = keyFrameInput(ds, *samples[f], sweepIndexOf(sweeps, *lidar, scene));
    const std::string token = samples[f]->token.str();
    if (v1) {
      const AnnotationTarget target{annotationGrid(cfg), VolumeFrame::Lidar, ds.globalFromSensor(*lidar)};
      const OccupancyVolume volume = annotator.annotate(in, target);
      rec.occupied_voxels += volume.numOccupied();
      const fs::path rel = fs::path(scene.name) / fmt::format("{:03d}", f);
      const OpenOccV1Files files = writeOpenOccV1(part / "openocc_v1" / rel, volume);
      auto relative = [&](const fs::path& p) { return fs::exists(p) ? fs::relative(p, part / "openocc_v1") : fs::path(); };
      rec.entries.push_back({scene.name, token, relative(files.occ), relative(files.flow), relative(files.invalid)});
    }
    if (occ3d) {
      const AnnotationTarget target{VoxelGridSpec::preset("occ3d"), VolumeFrame::Ego, ds.globalFromEgo(*lidar)};
      const OccupancyVolume volume = annotator.annotate(in, target).withScheme(ClassScheme::Occ3D);
      if (!v1) rec.occupied_voxels += volume.numOccupied();
      const fs::path dir = part / "occ3d" / "gts" / scene.name / token;
      fs::create_directories(dir);
      writeOcc3d(dir / "labels.npz", volume);
    }
    ++rec.key_frames;
    key_frame_done();
  }
  rec.seconds = watch.seconds();
  return rec;
}

// Moves a finished scene's folders from its part into the output folder.
void moveIntoPlace(const fs::path& part, const fs::path& out, const std::string& scene) {
  for (const fs::path& rel : {fs::path("openocc_v1") / scene, fs::path("occ3d") / "gts" / scene}) {
    if (!fs::exists(part / rel)) continue;
    fs::create_directories((out / rel).parent_path());
    fs::remove_all(out / rel);
    fs::rename(part / rel, out / rel);
  }
  fs::remove_all(part);
}

std::vector<const ns::Scene*> requestedScenes(const ns::Dataset& ds, const std::vector<std::string>& names) {
  std::vector<const ns::Scene*> out;
  if (names.empty()) {
    for (const ns::Scene& s : ds.tables().scene) out.push_back(&s);
    return out;
  }
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (!seen.insert(name).second) continue;  // a scene named twice is annotated once
    const auto& rows = ds.tables().scene;
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const ns::Scene& s) { return s.name == name; });
    if (it == rows.end()) throw ns::DatasetError("scene: no scene named '" + name + "' in " + ds.version());
    out.push_back(&*it);
  }
  return out;
}

}  // namespace

std::string annotationConfigProblem(const AnnotationConfig& cfg) {
  const auto presets = VoxelGridSpec::presetNames();
  if (cfg.grid == "custom") {
    for (int a = 0; a < 3; ++a) {
      if (!(cfg.custom_grid.max[a] > cfg.custom_grid.min[a])) {
        return fmt::format("custom_grid: max[{}] ({}) is not above min[{}] ({})", a, cfg.custom_grid.max[a], a,
                           cfg.custom_grid.min[a]);
      }
    }
  } else if (std::find(presets.begin(), presets.end(), cfg.grid) == presets.end()) {
    return fmt::format("grid '{}' is neither custom nor a grid preset ({})", cfg.grid, fmt::join(presets, ", "));
  }
  if (cfg.outputs.empty()) return "outputs is empty (openocc_v1, occ3d)";
  for (const std::string& o : cfg.outputs) {
    if (o != "openocc_v1" && o != "occ3d") return fmt::format("outputs: unknown layout '{}' (openocc_v1, occ3d)", o);
  }
  return "";
}

VoxelGridSpec annotationGrid(const AnnotationConfig& cfg) {
  if (cfg.grid != "custom") return VoxelGridSpec::preset(cfg.grid);
  const auto v = [](const std::array<double, 3>& a) { return Eigen::Vector3d(a[0], a[1], a[2]); };
  return VoxelGridSpec::fromRange(v(cfg.custom_grid.min), v(cfg.custom_grid.max), v(cfg.custom_grid.voxel_size), "custom");
}

AnnotationSummary annotateDataset(const ns::Dataset& ds, const AnnotationConfig& cfg, const AnnotationRequest& req) {
  Stopwatch watch;
  if (const std::string problem = annotationConfigProblem(cfg); !problem.empty()) throw ConfigError("annotate-occ: " + problem);
  const auto scenes = requestedScenes(ds, req.scenes);
  const OutputFolderLock lock(req.out, "annotate-occ");
  const std::string resolved = emitYaml(toYaml(cfg));
  const fs::path resolved_file = req.out / "annotate.resolved.yaml";
  if (fs::exists(resolved_file) && readFileText(resolved_file) != resolved) {
    throw std::runtime_error(req.out.string() + " holds labels made with another config (see " + resolved_file.string() +
                             "); choose another --out or delete the folder");
  }
  fs::create_directories(req.out / "scenes");
  writeFileAtomically(resolved_file, resolved);

  std::vector<SceneRecord> records(scenes.size());
  std::vector<char> reused(scenes.size(), 0);
  std::int64_t todo = 0;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const fs::path marker = req.out / "scenes" / (scenes[i]->name + ".json");
    if (fs::exists(marker)) {
      records[i] = recordFromJson(readJsonFile(marker), marker);
      reused[i] = 1;
    } else {
      todo += scenes[i]->nbr_samples;
    }
  }
  Progress progress("annotate-occ", todo);
  std::mutex progress_mutex;
  auto key_frame_done = [&] {
    const std::lock_guard<std::mutex> guard(progress_mutex);
    progress.advance();
  };
  tbb::task_arena arena(cfg.threads > 0 ? cfg.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), scenes.size(), std::size_t(1), [&](std::size_t i) {
      if (reused[i]) return;
      const fs::path part = req.out / ".parts" / scenes[i]->name;
      fs::remove_all(part);
      records[i] = annotateScene(ds, *scenes[i], cfg, part, key_frame_done);
      moveIntoPlace(part, req.out, scenes[i]->name);
      writeJsonFile(req.out / "scenes" / (scenes[i]->name + ".json"), toJson(records[i]), 1);
    });
  });
  progress.finish();
  fs::remove_all(req.out / ".parts");

  AnnotationSummary summary;
  OpenOccIndex index;
  index.spec = annotationGrid(cfg);
  index.frame = VolumeFrame::Lidar;
  for (std::size_t i = 0; i < records.size(); ++i) {
    (reused[i] ? summary.scenes_reused : summary.scenes_done) += 1;
    summary.key_frames += records[i].key_frames;
    summary.points += records[i].points;
    summary.occupied_voxels += records[i].occupied_voxels;
    summary.largest_scene_point_mb = std::max(summary.largest_scene_point_mb, records[i].mb);
    for (const auto& w : records[i].warnings) summary.warnings.push_back(w);
    index.entries.insert(index.entries.end(), records[i].entries.begin(), records[i].entries.end());
  }
  if (std::count(cfg.outputs.begin(), cfg.outputs.end(), "openocc_v1") > 0) {
    writeOpenOccIndex(req.out / "openocc_v1" / fmt::format("occ_gt_{}.json", req.split_name), index);
  }
  summary.seconds = watch.seconds();
  return summary;
}

}  // namespace occloop
