#include "sim/openloop/openloop_experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "core/formats/npy.hpp"
#include "core/log/log.hpp"
#include "core/math/hash.hpp"
#include "core/math/random.hpp"
#include "planning/metrics/open_loop_metrics.hpp"
#include "planning/planners/planner_config.hpp"
#include "planning/raster/rasterizer.hpp"
#include "planning/viz/plan_render.hpp"
#include "core/formats/image_io.hpp"
#include "core/image/canvas.hpp"
#include "core/viz/charts.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {


std::vector<float> layerOf(const BevLayers& b, int k) {
  return std::vector<float>(b.obstacleLayer(k), b.obstacleLayer(k) + b.cells());
}

// Metric GT: vehicle + pedestrian (or vehicle) boxes of every future step, in the ego and in the
// LiDAR frame.
void boxObstacles(const OpenLoopSample& s, const std::string& classes, OpenLoopMetricInput& in) {
  const auto raster = makeRasterizer("boxes", RasterizerParams{1, 0.5, classes, 0.1, 2.0});
  const SE3 lidar_from_ego = s.observation.ego_from_lidar.inverse();
  for (const auto& boxes : s.future_boxes) {
    SceneEstimate e, l;
    for (const auto& b : boxes) {
      Box3D still = b;
      still.velocity = Eigen::Vector3d::Zero();
      e.boxes.push_back(still);
      l.boxes.push_back(still.transformed(lidar_from_ego));
    }
    in.obstacles.push_back(layerOf(raster->rasterize(e, in.grid), 0));
    in.obstacles_lidar.push_back(layerOf(raster->rasterize(l, in.grid), 0));
  }
}

// What the metrics consumed, for scoring with other toolkits: <dir>/<row>/<sample>.npz with
// plan and gt (6 x 3: x, y, yaw in the ego frame of the key frame), plan_lidar and gt_lidar
// (6 x 2: LiDAR-origin tracks in the LiDAR frame), obstacles (6 x 200 x 200, the GT box occupancy
// of each future step in the LiDAR frame, [step][j][i] with i along x), and command (0 left,
// 1 forward, 2 right).
void exportSample(const fs::path& dir, const std::string& row, const OpenLoopSample& s, const OpenLoopMetricInput& m) {
  std::string safe;
  for (char c : row) safe.push_back(std::isalnum(static_cast<unsigned char>(c)) ? c : '_');
  const fs::path folder = dir / safe;
  fs::create_directories(folder);
  auto poses = [](const Trajectory& t) {
    std::vector<double> v;
    for (const auto& p : t.points) v.insert(v.end(), {p.x, p.y, p.yaw});
    return v;
  };
  auto track = [](const std::vector<Eigen::Vector2d>& t) {
    std::vector<double> v;
    for (const auto& p : t) v.insert(v.end(), {p.x(), p.y()});
    return v;
  };
  const std::size_t n = m.plan.size();
  NpzArchive npz;
  npz["plan"] = NpyArray::from<double>({n, 3}, poses(m.plan));
  npz["gt"] = NpyArray::from<double>({n, 3}, poses(m.gt));
  npz["plan_lidar"] = NpyArray::from<double>({n, 2}, track(lidarOriginTrack(m.plan, m.ego_from_lidar)));
  npz["gt_lidar"] = NpyArray::from<double>({n, 2}, track(lidarOriginTrack(m.gt, m.ego_from_lidar)));
  std::vector<std::uint8_t> occ;
  for (const auto& layer : m.obstacles_lidar) {
    for (float v : layer) occ.push_back(v > 0.5f ? 1 : 0);
  }
  npz["obstacles"] = NpyArray::from<std::uint8_t>(
      {m.obstacles_lidar.size(), std::size_t(m.grid.ny), std::size_t(m.grid.nx)}, occ);
  npz["command"] = NpyArray::from<std::int32_t>({}, std::vector<std::int32_t>{static_cast<std::int32_t>(s.command)});
  writeNpz(folder / (s.observation.sample_token + ".npz"), npz);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

// Mean and 95% interval by resampling scenes.
std::pair<double, std::array<double, 2>> bootstrap(const std::map<std::string, std::vector<double>>& by_scene, int n,
                                                   std::uint64_t seed) {
  std::vector<const std::vector<double>*> scenes;
  std::vector<double> all;
  for (const auto& [k, v] : by_scene) {
    scenes.push_back(&v);
    all.insert(all.end(), v.begin(), v.end());
  }
  if (all.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, {nan, nan}};  // no value (e.g. results written before the metric existed)
  }
  const double m = mean(all);
  if (scenes.size() < 2 || n <= 0) return {m, {m, m}};
  Random rng(seed);
  std::vector<double> means;
  for (int b = 0; b < n; ++b) {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      const auto* sc = scenes[rng.next() % scenes.size()];
      for (double x : *sc) sum += x;
      count += sc->size();
    }
    means.push_back(count ? sum / count : 0.0);
  }
  std::sort(means.begin(), means.end());
  return {m, {means[static_cast<std::size_t>(0.025 * (n - 1))], means[static_cast<std::size_t>(0.975 * (n - 1))]}};
}

// Bar charts of the summary: collision per horizon (box metric and occupancy metric, with their
// intervals) and L2 per horizon.
std::vector<std::string> writeCharts(const std::vector<OpenLoopSummaryRow>& summary, const fs::path& dir) {
  std::vector<std::string> cats;
  std::vector<const OpenLoopSummaryRow*> rows;
  for (const auto& r : summary) {
    if (r.samples == 0) continue;
    cats.push_back(r.name);
    rows.push_back(&r);
  }
  std::vector<std::string> files;
  if (rows.empty()) return files;
  for (int h = 0; h < 3; ++h) {
    BarSeries box{"Col (stp3: box GT)", {90, 130, 200}, {}, {}, {}}, occ{"Col-occ (exact occupancy)", {220, 120, 50}, {}, {}, {}};
    for (const auto* r : rows) {
      box.value.push_back(100 * r->col[h]);
      box.lo.push_back(100 * r->col_ci[h][0]);
      box.hi.push_back(100 * r->col_ci[h][1]);
      const double nan = std::nan("");
      occ.value.push_back(r->has_occ_metric ? 100 * r->col_occ[h] : nan);
      occ.lo.push_back(r->has_occ_metric ? 100 * r->col_occ_ci[h][0] : nan);
      occ.hi.push_back(r->has_occ_metric ? 100 * r->col_occ_ci[h][1] : nan);
    }
    const std::string file = fmt::format("collision_{}s.png", h + 1);
    writePng(dir / file, barChart(fmt::format("Collision rate at {} s (mean of the steps up to {} s, 95% CI over scenes)", h + 1, h + 1),
                                  "collision rate (%)", cats, {box, occ}));
    files.push_back(file);
  }
  std::vector<BarSeries> l2;
  const Rgb colors[3] = {{150, 200, 150}, {80, 160, 90}, {30, 100, 40}};
  for (int h = 0; h < 3; ++h) {
    BarSeries s{fmt::format("L2 {} s", h + 1), colors[h], {}, {}, {}};
    for (const auto* r : rows) {
      s.value.push_back(r->l2[h]);
      s.lo.push_back(r->l2_ci[h][0]);
      s.hi.push_back(r->l2_ci[h][1]);
    }
    l2.push_back(s);
  }
  writePng(dir / "l2.png", barChart("L2 to the GT trajectory (stp3 convention, 95% CI over scenes)", "L2 (m)", cats, l2));
  files.push_back("l2.png");
  return files;
}

// Bumped whenever the evaluation itself changes (what an observation holds, how a metric is
// computed), so that a resumed run does not mix lines computed by an older evaluation.
constexpr int kEvaluationVersion = 5;  // 2: the map expansion in every observation; 3: box-invisible hits; 4: occupancy with the rotated box; 5: CAN-bus ego state

// What a row's results depend on: the row, the planner file's content, the sample parameters and
// the evaluation version. Lines of results.jsonl with another fingerprint are recomputed.
std::string rowFingerprint(const OpenLoopConfig& cfg, const OpenLoopRowConfig& row, const std::string& dataset) {
  std::string text = emitYaml(toYaml(row)) + "\n" + emitYaml(toYaml(cfg.samples)) + "\n" + cfg.version + "\n" +
                     std::to_string(kEvaluationVersion) + "\n" + dataset + "\n" + cfg.metric_classes + "\n";
  if (fs::exists(row.planner)) text += readFileText(row.planner);
  // A predictions file rewritten in place gives other results.
  if (!row.source_options.path.empty() && fs::is_regular_file(row.source_options.path)) {
    text += fmt::format("\n{} {}", fs::file_size(row.source_options.path),
                        fs::last_write_time(row.source_options.path).time_since_epoch().count());
  }
  return fmt::format("{:016x}", fnv1a64(text));
}

// The mean of the first `steps` values (summed in order), and 1 if any of them is set, else 0.
template <class T>
double meanOfFirst(const std::vector<T>& v, int steps) {
  double sum = 0;
  for (int k = 0; k < steps; ++k) sum += v[k];
  return sum / steps;
}
double anyOfFirst(const std::vector<int>& v, int steps) {
  for (int k = 0; k < steps; ++k) {
    if (v[k]) return 1.0;
  }
  return 0.0;
}

bool anyOcc(const nlohmann::json& j) {
  if (!j.contains("col_occ")) return false;
  for (int c : j["col_occ"].get<std::vector<int>>()) {
    if (c) return true;
  }
  return false;
}

}  // namespace

std::string rowLabel(const OpenLoopRowConfig& row) {
  std::string label = row.name;
  if (row.noise.active() && label.find("noisy GT") == std::string::npos) label += " - noisy GT (" + row.noise.label() + ")";
  if (row.target == "gt_endpoint" && label.find("GT end point") == std::string::npos) label += " - target: GT end point";
  return label;
}

std::vector<OpenLoopSummaryRow> runOpenLoop(const OpenLoopConfig& cfg, const fs::path& dataroot, const fs::path& out) {
  if (cfg.rows.empty()) throw ConfigError("open-loop config: no rows");
  fs::create_directories(out);
  saveYamlFile(toYaml(cfg), out / "config.resolved.yaml");
  const auto ds = nuscenes::Dataset::load(dataroot, cfg.version);
  SampleBuilderParams sp = cfg.samples;
  if (sp.scenes.empty()) sp.scenes = splitScenes(dataroot, cfg.split);
  const SampleBuilder builder(ds, sp);
  std::vector<nuscenes::Token> tokens = builder.tokens();
  if (cfg.max_samples > 0 && static_cast<int>(tokens.size()) > cfg.max_samples) tokens.resize(cfg.max_samples);

  std::vector<std::unique_ptr<Planner>> planners;
  std::vector<std::unique_ptr<PerceptionSource>> sources;
  std::vector<std::unique_ptr<Rasterizer>> rasterizers;
  std::vector<std::string> missing(cfg.rows.size()), labels;
  for (const auto& row : cfg.rows) {
    labels.push_back(rowLabel(row));
    if (std::count(labels.begin(), labels.end(), labels.back()) > 1) {
      throw ConfigError("open-loop config: two rows are labelled '" + labels.back() + "'");
    }
  }
  for (std::size_t r = 0; r < cfg.rows.size(); ++r) {
    const auto& row = cfg.rows[r];
    try {
      planners.push_back(makePlanner(loadPlannerConfig(row.planner)));
    } catch (const ConfigError&) {
      throw;  // a malformed planner file is the user's error: stop and name it
    } catch (const std::exception& e) {
      planners.push_back(nullptr);  // e.g. a refiner whose checkpoint has not been trained yet
      missing[r] = std::string("planner: ") + e.what();
    }
    RasterizerParams rp;
    rp.classes = row.classes;
    rasterizers.push_back(makeRasterizer(row.rasterizer, rp));
    registerBuiltinPerceptionSources();
    if (perceptionSourceRegistry().contains(row.source)) {
      try {
        auto source = makePerceptionSource(row.source, row.source_options);
        if (row.noise.active()) source = makeNoisySource(std::move(source), row.noise);
        sources.push_back(std::move(source));
      } catch (const std::invalid_argument& e) {  // e.g. a predictions file that is not there (yet)
        sources.push_back(nullptr);
        if (missing[r].empty()) missing[r] = e.what();
      }
    } else {
      sources.push_back(nullptr);
      if (missing[r].empty()) missing[r] = "perception source '" + row.source + "' is not available (known: " +
                   fmt::format("{}", fmt::join(perceptionSourceRegistry().names(), ", ")) + ")";
    }
  }
  // Results already in results.jsonl (a resumed run) are kept and skipped when they were computed
  // for the same row definition; others (an edited row or planner, a newer evaluation) are moved to
  // results.jsonl.stale and recomputed.
  const fs::path results = out / "results.jsonl";
  // The dataset's identity: where it is and the sizes of its tables (a set regenerated elsewhere or
  // in place with other content has other results).
  std::string dataset = fs::weakly_canonical(dataroot).string();
  for (const char* table : {"scene.json", "sample.json", "sample_annotation.json", "ego_pose.json"}) {
    const fs::path f = dataroot / cfg.version / table;
    dataset += fmt::format(" {}:{}", table, fs::exists(f) ? static_cast<long long>(fs::file_size(f)) : -1LL);
  }
  std::map<std::string, std::string> fingerprint;  // label -> fingerprint
  for (std::size_t r = 0; r < cfg.rows.size(); ++r) fingerprint[labels[r]] = rowFingerprint(cfg, cfg.rows[r], dataset);
  std::set<std::pair<std::string, std::string>> done;
  std::vector<nlohmann::json> lines;
  if (fs::exists(results)) {
    std::ifstream in(results);
    std::string line, stale;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded()) continue;  // a line cut by an interruption
      const auto fp = fingerprint.find(j.value("row", ""));
      if (fp == fingerprint.end() || j.value("fp", "") != fp->second) {
        stale += line + "\n";
        continue;
      }
      done.insert({j["row"].get<std::string>(), j["sample"].get<std::string>()});
      lines.push_back(j);
    }
    in.close();
    if (!stale.empty()) {
      log().warn("{}: {} lines from another row definition or evaluation version moved to {}.stale; recomputing",
                 results.string(), std::count(stale.begin(), stale.end(), '\n'), results.filename().string());
      std::ofstream(fs::path(results.string() + ".stale"), std::ios::app) << stale;
      std::string kept;
      for (const auto& j : lines) kept += j.dump() + "\n";
      writeFileAtomically(results, kept);
    }
  }
  std::ofstream append(results, std::ios::app);
  const auto occ_metric_raster = makeRasterizer("occupancy", RasterizerParams{7, 0.5, "full", 0.1, 2.0});
  Progress progress("openloop", static_cast<std::int64_t>(tokens.size()));
  for (const auto& token : tokens) {
    progress.advance();
    bool all_done = true;
    for (const auto& label : labels) all_done = all_done && done.count({label, token.str()});
    if (all_done) continue;
    const OpenLoopSample s = builder.build(token);
    OpenLoopMetricInput metric;
    metric.gt = s.gt_future;
    metric.ego_from_lidar = s.observation.ego_from_lidar;
    boxObstacles(s, cfg.metric_classes, metric);
    // The occupancy-based collision GT: the exact volume's obstacles (full classes) moved by flow.
    std::vector<std::vector<float>> occ_layers;
    if (s.observation.gt_occupancy) {
      SceneEstimate e;
      e.occupancy = s.observation.gt_occupancy;
      e.ego_from_occupancy = s.observation.ego_from_occupancy;
      const BevLayers b = occ_metric_raster->rasterize(e, metric.grid);
      for (int k = 1; k <= static_cast<int>(s.gt_future.size()); ++k) occ_layers.push_back(layerOf(b, std::min(k, b.steps - 1)));
    }
    // Obstacles that vehicle + pedestrian boxes leave out: the occupancy metric's obstacle cells more
    // than a cell away from every GT box cell of the same step (protruding loads, cones, barriers,
    // background). Whether the expert's path passes within 2 m of any is the sample's exposure.
    OpenLoopMetricInput invisible;
    bool exposed = false;
    if (!occ_layers.empty()) {
      invisible = metric;
      invisible.obstacles_lidar.clear();
      invisible.obstacles.clear();
      const BevGridSpec& g = metric.grid;
      for (std::size_t k = 0; k < occ_layers.size(); ++k) {
        std::vector<float> layer = occ_layers[k];
        const std::vector<float>& boxes = metric.obstacles[std::min(k, metric.obstacles.size() - 1)];
        for (int j = 0; j < g.ny; ++j) {
          for (int i = 0; i < g.nx; ++i) {
            float& c = layer[g.flatIndex(i, j)];
            if (c < 0.5f) continue;
            for (int dj = -1; dj <= 1 && c > 0.f; ++dj) {
              for (int di = -1; di <= 1; ++di) {
                const int ii = i + di, jj = j + dj;
                if (ii >= 0 && jj >= 0 && ii < g.nx && jj < g.ny && boxes[g.flatIndex(ii, jj)] > 0.5f) {
                  c = 0.f;
                  break;
                }
              }
            }
          }
        }
        invisible.obstacles.push_back(std::move(layer));
      }
      OpenLoopMetricInput gt_path = invisible;
      gt_path.plan = s.gt_future;
      EgoFootprint near;
      near.length += 4.0;
      near.width += 4.0;
      for (bool c : stepMetrics(gt_path, "any", near).gt_collides) exposed = exposed || c;
    }
    for (std::size_t r = 0; r < cfg.rows.size(); ++r) {
      if (!sources[r] || !planners[r] || done.count({labels[r], token.str()})) continue;
      SceneEstimate estimate;
      try {
        estimate = sources[r]->estimate(s.observation);
      } catch (const std::invalid_argument& e) {
        missing[r] = e.what();
        continue;
      }
      const PlanningInput input = planningInputOf(s, estimate, *rasterizers[r], cfg.rows[r].target == "gt_endpoint");
      const Plan plan = planners[r]->plan(input);
      metric.plan = plan.trajectory;
      const StepMetrics stp3 = stepMetrics(metric, "stp3");
      nlohmann::json j = {{"row", labels[r]}, {"fp", fingerprint[labels[r]]}, {"sample", token.str()}, {"scene", s.observation.scene},
                          {"command", std::string(toString(s.command))}, {"l2", stp3.l2}};
      std::vector<int> col, col_any;
      for (bool c : stp3.collision) col.push_back(c);
      for (bool c : stepMetrics(metric, "any").collision) col_any.push_back(c);
      j["col_stp3"] = col;
      j["col_any"] = col_any;
      if (!occ_layers.empty()) {
        OpenLoopMetricInput occ = metric;
        occ.obstacles = occ_layers;
        occ.obstacles_lidar.clear();
        std::vector<int> c2;
        for (bool c : stepMetrics(occ, "stp3").collision) c2.push_back(c);
        j["col_occ"] = c2;
        invisible.plan = plan.trajectory;
        std::vector<int> c3;
        for (bool c : stepMetrics(invisible, "stp3").collision) c3.push_back(c);
        j["col_invisible"] = c3;
        std::vector<int> c4;  // the rotated ego box (any convention) against the exact occupancy
        for (bool c : stepMetrics(occ, "any").collision) c4.push_back(c);
        j["col_occ_any"] = c4;
        j["exposed"] = exposed;
      }
      if (!cfg.export_dir.empty()) exportSample(cfg.export_dir, labels[r], s, metric);
      append << j.dump() << "\n";
      append.flush();
      lines.push_back(j);
    }
  }
  progress.finish();

  // Summary per row, over this run's samples only (a resumed file may hold more, e.g. from a run
  // with a larger max_samples).
  std::set<std::string> wanted;
  for (const auto& t : tokens) wanted.insert(t.str());
  std::vector<OpenLoopSummaryRow> summary;
  for (std::size_t r = 0; r < cfg.rows.size(); ++r) {
    OpenLoopSummaryRow row;
    row.name = labels[r];
    std::array<std::map<std::string, std::vector<double>>, 3> l2, col, col_occ, l2_u, col_u, col_a, col_inv, col_oa;
    int exposed = 0, with_exposure = 0;
    for (const auto& j : lines) {
      if (j["row"] != row.name || !wanted.count(j["sample"].get<std::string>())) continue;
      ++row.samples;
      const std::string scene = j["scene"];
      if (j.contains("exposed")) {
        ++with_exposure;
        exposed += j["exposed"].get<bool>() ? 1 : 0;
      }
      const auto l = j["l2"].get<std::vector<double>>();
      const auto c = j["col_stp3"].get<std::vector<int>>();
      // A per-step list of the line (when it has the key) as the mean, or as "any", of the steps up to h.
      const auto optional = [&](const char* key) {
        return j.contains(key) ? std::optional(j[key].get<std::vector<int>>()) : std::nullopt;
      };
      const auto c_any = optional("col_any"), c_occ_any = optional("col_occ_any"), c_inv = optional("col_invisible"),
                 c_occ = optional("col_occ");
      row.has_occ_metric = row.has_occ_metric || c_occ.has_value();
      for (int h = 0; h < 3; ++h) {
        const int steps = 2 * (h + 1);
        l2[h][scene].push_back(meanOfFirst(l, steps));
        col[h][scene].push_back(meanOfFirst(c, steps));
        l2_u[h][scene].push_back(l[steps - 1]);
        col_u[h][scene].push_back(c[steps - 1]);
        if (c_any) col_a[h][scene].push_back(anyOfFirst(*c_any, steps));
        if (c_occ_any) col_oa[h][scene].push_back(anyOfFirst(*c_occ_any, steps));
        if (c_inv) col_inv[h][scene].push_back(meanOfFirst(*c_inv, steps));
        if (c_occ) col_occ[h][scene].push_back(meanOfFirst(*c_occ, steps));
      }
    }
    if (with_exposure > 0) row.exposed = double(exposed) / with_exposure;
    if (row.samples == 0) {
      row.missing = missing[r].empty() ? "no sample" : missing[r];
    }
    for (int h = 0; h < 3; ++h) {
      std::tie(row.l2[h], row.l2_ci[h]) = bootstrap(l2[h], cfg.bootstrap, cfg.seed + h);
      std::tie(row.col[h], row.col_ci[h]) = bootstrap(col[h], cfg.bootstrap, cfg.seed + 10 + h);
      std::tie(row.col_occ[h], row.col_occ_ci[h]) = bootstrap(col_occ[h], cfg.bootstrap, cfg.seed + 20 + h);
      std::tie(row.l2_uniad[h], row.l2_uniad_ci[h]) = bootstrap(l2_u[h], cfg.bootstrap, cfg.seed + 30 + h);
      std::tie(row.col_uniad[h], row.col_uniad_ci[h]) = bootstrap(col_u[h], cfg.bootstrap, cfg.seed + 40 + h);
      std::tie(row.col_any[h], row.col_any_ci[h]) = bootstrap(col_a[h], cfg.bootstrap, cfg.seed + 50 + h);
      std::tie(row.col_invisible[h], row.col_invisible_ci[h]) = bootstrap(col_inv[h], cfg.bootstrap, cfg.seed + 60 + h);
      std::tie(row.col_occ_any[h], row.col_occ_any_ci[h]) = bootstrap(col_oa[h], cfg.bootstrap, cfg.seed + 70 + h);
    }
    summary.push_back(row);
  }
  nlohmann::ordered_json js = nlohmann::ordered_json::array();
  for (const auto& row : summary) {
    js.push_back({{"row", row.name}, {"samples", row.samples}, {"l2_m", row.l2}, {"l2_ci", row.l2_ci},
                  {"collision_stp3", row.col}, {"collision_stp3_ci", row.col_ci}, {"collision_occupancy", row.col_occ},
                  {"collision_occupancy_ci", row.col_occ_ci}, {"l2_uniad_m", row.l2_uniad},
                  {"collision_uniad", row.col_uniad}, {"collision_any", row.col_any},
                  {"collision_box_invisible", row.col_invisible}, {"collision_box_invisible_ci", row.col_invisible_ci},
                  {"collision_occupancy_any", row.col_occ_any}, {"collision_occupancy_any_ci", row.col_occ_any_ci},
                  {"exposed_fraction", row.exposed}, {"missing", row.missing}});
  }
  writeJsonFile(out / "summary.json", js, 1);
  writeFileAtomically(out / "summary.md", summaryMarkdown(summary));

  // The report: charts, and snapshots of samples where the two compared rows disagree.
  const fs::path report = out / "report";
  fs::create_directories(report);
  const std::vector<std::string> charts = writeCharts(summary, report);
  std::vector<std::string> compare = cfg.report.compare;
  if (compare.empty()) {
    for (std::size_t r = 0; r < labels.size() && compare.size() < 2; ++r) compare.push_back(labels[r]);
  }
  if (!cfg.report.compare.empty() && compare.size() != 2) {
    throw ConfigError("open-loop config: report.compare names two rows, not " + std::to_string(compare.size()));
  }
  if (compare.size() < 2) compare.assign(2, labels[0]);  // one row: nothing can disagree
  std::array<int, 2> idx{-1, -1};
  for (int k = 0; k < 2; ++k) {
    const auto it = std::find(labels.begin(), labels.end(), compare[k]);
    if (it == labels.end()) throw ConfigError("open-loop config: report.compare names no row '" + compare[k] + "'");
    idx[k] = static_cast<int>(it - labels.begin());
  }
  std::map<std::string, std::array<int, 2>> verdict;  // sample -> [row] 1 collides, 0 not, -1 unknown
  std::vector<std::string> order;
  for (const auto& j : lines) {
    for (int k = 0; k < 2; ++k) {
      if (j["row"] != compare[k] || !j.contains("col_occ")) continue;
      const std::string sample = j["sample"];
      if (!wanted.count(sample)) continue;
      if (!verdict.count(sample)) {
        verdict[sample] = {-1, -1};
        order.push_back(sample);
      }
      verdict[sample][k] = anyOcc(j) ? 1 : 0;
    }
  }
  std::vector<std::string> snapshots;
  for (const auto& sample : order) {
    if (static_cast<int>(snapshots.size()) >= cfg.report.snapshots) break;
    const auto v = verdict[sample];
    if (v[0] < 0 || v[1] < 0 || v[0] == v[1]) continue;
    const OpenLoopSample s = builder.build(nuscenes::Token::fromString(sample));
    std::vector<ImageRGB> panels;
    for (int k = 0; k < 2; ++k) {
      const int r = idx[k];
      if (!sources[r] || !planners[r]) break;
      // Planned on the row's own input, as it was scored; the picture then draws the GT boxes.
      PlanningInput input =
          planningInputOf(s, sources[r]->estimate(s.observation), *rasterizers[r], cfg.rows[r].target == "gt_endpoint");
      const Plan plan = planners[r]->plan(input);
      input.boxes = s.observation.gt_boxes;
      panels.push_back(renderPlan(input, plan,
                                  fmt::format("{}: {} (occupancy-based collision: {})", labels[r], sample.substr(0, 8),
                                              v[k] ? "yes" : "no"),
                                  PlanRenderOptions{30.0, 10.0, 300}));
    }
    if (panels.size() != 2) continue;
    Canvas both(panels[0].width + panels[1].width, std::max(panels[0].height, panels[1].height));
    both.blit(panels[0], 0, 0);
    both.blit(panels[1], panels[0].width, 0);
    const std::string file = "snapshot_" + sample.substr(0, 12) + ".png";
    writePng(report / file, both.toImage());
    snapshots.push_back(file);
  }
  std::string md = "# Open-loop comparison\n\n" + summaryMarkdown(summary) + "\n";
  for (const auto& f : charts) md += "![" + f + "](" + f + ")\n\n";
  md += fmt::format("## Samples where '{}' and '{}' disagree (occupancy-based collision)\n\n", compare[0], compare[1]);
  if (snapshots.empty()) md += "None among the samples run.\n";
  for (const auto& f : snapshots) md += "![" + f + "](" + f + ")\n\n";
  writeFileAtomically(report / "README.md", md);
  return summary;
}

std::string summaryMarkdown(const std::vector<OpenLoopSummaryRow>& rows) {
  std::string md =
      "| row | samples | L2 1s | L2 2s | L2 3s | Col 1s % | Col 2s % | Col 3s % | Col-occ 1s % | Col-occ 2s % | Col-occ 3s % |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (r.samples == 0) {
      md += fmt::format("| {} | missing: {} |||||||||\n", r.name, r.missing);
      continue;
    }
    md += fmt::format("| {} | {} ", r.name, r.samples);
    for (int h = 0; h < 3; ++h) md += fmt::format("| {:.2f} [{:.2f}, {:.2f}] ", r.l2[h], r.l2_ci[h][0], r.l2_ci[h][1]);
    for (int h = 0; h < 3; ++h) {
      md += fmt::format("| {:.2f} [{:.2f}, {:.2f}] ", 100 * r.col[h], 100 * r.col_ci[h][0], 100 * r.col_ci[h][1]);
    }
    for (int h = 0; h < 3; ++h) {
      if (r.has_occ_metric) {
        md += fmt::format("| {:.2f} [{:.2f}, {:.2f}] ", 100 * r.col_occ[h], 100 * r.col_occ_ci[h][0],
                          100 * r.col_occ_ci[h][1]);
      } else {
        md += "| - ";
      }
    }
    md += "|\n";
  }
  md += "\n| row | L2 1s (uniad) | L2 2s | L2 3s | Col 1s % (uniad) | Col 2s % | Col 3s % | Col 1s % (any) | Col 2s % | Col 3s % |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (r.samples == 0) continue;
    md += "| " + r.name + " ";
    auto cell = [](double v, double scale) { return std::isnan(v) ? std::string("| - ") : fmt::format("| {:.2f} ", scale * v); };
    for (int h = 0; h < 3; ++h) md += cell(r.l2_uniad[h], 1.0);
    for (int h = 0; h < 3; ++h) md += cell(r.col_uniad[h], 100.0);
    for (int h = 0; h < 3; ++h) md += cell(r.col_any[h], 100.0);
    md += "|\n";
  }
  md += "\n| row | Col-invisible 1s % | Col-invisible 2s % | Col-invisible 3s % | Col-occ 3s % (any) | expert within 2 m of one % |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (r.samples == 0 || !r.has_occ_metric || std::isnan(r.col_invisible[0])) continue;
    md += "| " + r.name + " ";
    for (int h = 0; h < 3; ++h) {
      md += fmt::format("| {:.2f} [{:.2f}, {:.2f}] ", 100 * r.col_invisible[h], 100 * r.col_invisible_ci[h][0],
                        100 * r.col_invisible_ci[h][1]);
    }
    md += std::isnan(r.col_occ_any[2]) ? "| - " : fmt::format("| {:.2f} [{:.2f}, {:.2f}] ", 100 * r.col_occ_any[2],
                                                               100 * r.col_occ_any_ci[2][0], 100 * r.col_occ_any_ci[2][1]);
    md += std::isnan(r.exposed) ? "| - |\n" : fmt::format("| {:.1f} |\n", 100 * r.exposed);
  }
  md += "\nL2 and Col: the stp3 convention (LiDAR-origin tracks, unrotated ego box, box GT of the metric's classes); "
        "Col-occ: the same box against the exact occupancy (foreground, manmade, vegetation). "
        "[a, b]: 95% bootstrap interval over scenes. uniad: the value at step 2T; any: any collision up to T with "
        "the ego box rotated with the pose (box GT). Col-invisible: the stp3 box against the obstacles that "
        "vehicle + pedestrian boxes leave out (occupancy cells more than a cell from every GT box: loads past "
        "the body, cones, barriers, background); the last column: samples whose expert path passes within 2 m of "
        "such an obstacle. Col-occ (any): any collision up to 3 s of the rotated ego box with the exact occupancy.\n";
  return md;
}

}  // namespace occloop
