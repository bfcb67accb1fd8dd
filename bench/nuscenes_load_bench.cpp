// Loading a trainval-sized nuScenes table set: time and peak memory.
//
// The first run writes a synthetic table set with v1.0-trainval's row counts (about 1.3 GB of
// JSON, written by the project's nuScenes writer, streamed row by row) into
// $OCCLOOP_BENCH_DATA (default: ./bench-data/trainval-synthetic); later runs reuse it.
// Counters: rows loaded, peak resident memory during the load (VmHWM, reset before each load).
// OCCLOOP_BENCH_SCALE=0.1 makes a tenth of the rows.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/formats/nuscenes/dataset.hpp"
#include "core/log/log.hpp"

namespace {
namespace fs = std::filesystem;
using namespace occloop;
using namespace occloop::nuscenes;

// v1.0-trainval row counts.
struct Counts {
  std::size_t scenes = 850, samples = 34149, sample_data = 2631083, annotations = 1166187, instances = 64386,
              logs = 68, calibrated = 10200;
};

double scale() {
  const char* s = std::getenv("OCCLOOP_BENCH_SCALE");
  return s ? std::atof(s) : 1.0;
}

fs::path dataDir() {
  const char* d = std::getenv("OCCLOOP_BENCH_DATA");
  return d ? fs::path(d) : fs::path("bench-data") / "trainval-synthetic";
}

std::size_t peakRssKb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoul(line.substr(6));
  }
  return 0;
}

void resetPeakRss() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}

void generate(const fs::path& root) {
  const double f = scale();
  Counts c;
  auto scaled = [f](std::size_t n) { return std::max<std::size_t>(1, static_cast<std::size_t>(n * f)); };
  c.scenes = scaled(c.scenes);
  c.samples = scaled(c.samples);
  c.sample_data = scaled(c.sample_data);
  c.annotations = scaled(c.annotations);
  c.instances = scaled(c.instances);
  const fs::path dir = root / "v1.0-trainval";
  fs::create_directories(dir);
  log().info("writing a trainval-sized table set to {} (once)", dir.string());
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto tok = [](const char* kind, std::size_t i) { return Token::fromName(std::string(kind) + std::to_string(i)); };

  Tables small;
  const char* channels[] = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_BACK_RIGHT", "CAM_BACK", "CAM_BACK_LEFT",
                            "CAM_FRONT_LEFT", "LIDAR_TOP", "RADAR_FRONT", "RADAR_FRONT_LEFT", "RADAR_FRONT_RIGHT",
                            "RADAR_BACK_LEFT", "RADAR_BACK_RIGHT"};
  for (std::size_t i = 0; i < 12; ++i) {
    small.sensor.push_back({tok("sensor", i), channels[i], i < 6 ? "camera" : (i == 6 ? "lidar" : "radar")});
  }
  for (std::size_t i = 0; i < c.calibrated; ++i) {
    std::vector<double> k;
    if (i % 12 < 6) k = {1266.4, 0, 816.3, 0, 1266.4, 491.5, 0, 0, 1};
    small.calibrated_sensor.push_back({tok("calib", i), tok("sensor", i % 12), {u(rng), u(rng), 1.5}, {1, 0, 0, 0}, k});
  }
  for (std::size_t i = 0; i < c.logs; ++i) {
    small.log.push_back({tok("log", i), "n015-2018-07-24-11-22-45+0800", "n015", "2018-07-24", "singapore-onenorth"});
  }
  for (std::size_t i = 0; i < 4; ++i) {
    small.map.push_back({tok("map", i), {tok("log", i)}, "semantic_prior", "maps/" + tok("map", i).str() + ".png"});
  }
  for (std::size_t i = 0; i < 23; ++i) {
    small.category.push_back({tok("category", i), "vehicle.car", "Vehicle designed primarily for personal use.",
                              static_cast<int>(i)});
  }
  for (std::size_t i = 0; i < 8; ++i) small.attribute.push_back({tok("attribute", i), "vehicle.moving", "moving"});
  for (int i = 1; i <= 4; ++i) {
    small.visibility.push_back({Token::fromString(std::to_string(i)), "v80-100", "visibility between 80 and 100%"});
  }
  const std::size_t samples_per_scene = c.samples / c.scenes;
  for (std::size_t s = 0; s < c.scenes; ++s) {
    const std::size_t first = s * samples_per_scene;
    const std::size_t last = s + 1 == c.scenes ? c.samples - 1 : first + samples_per_scene - 1;
    small.scene.push_back({tok("scene", s), tok("log", s % c.logs), static_cast<int>(last - first + 1),
                           tok("sample", first), tok("sample", last), "scene-" + std::to_string(s),
                           "Wait at intersection, peds, bicycle, parked cars"});
  }
  writeTables(small, dir);  // small tables; the large ones are streamed below and overwrite nothing
  {
    TableWriter<Sample> w(dir / "sample.json");
    for (std::size_t i = 0; i < c.samples; ++i) {
      const std::size_t scene = std::min(i / samples_per_scene, c.scenes - 1);
      const bool first = i == scene * samples_per_scene, last = i == c.samples - 1 || (i + 1) % samples_per_scene == 0;
      w.write({tok("sample", i), 1532402927647951 + 500000 * std::int64_t(i), first ? Token{} : tok("sample", i - 1),
               last && scene + 1 < c.scenes ? Token{} : (i + 1 < c.samples ? tok("sample", i + 1) : Token{}),
               tok("scene", scene)});
    }
    w.close();
  }
  {
    TableWriter<SampleData> sd(dir / "sample_data.json");
    TableWriter<EgoPose> ep(dir / "ego_pose.json");
    for (std::size_t i = 0; i < c.sample_data; ++i) {
      const std::size_t ch = i % 12;
      const std::int64_t ts = 1532402927647951 + 50000 * std::int64_t(i / 12);
      const bool key = (i / 12) % 10 == 0;
      sd.write({tok("sd", i), tok("sample", std::min(i / 120, c.samples - 1)), tok("ego", i), tok("calib", ch), ts,
                ch == 6 ? "pcd" : "jpg", key, ch < 6 ? 900 : 0, ch < 6 ? 1600 : 0,
                std::string(key ? "samples/" : "sweeps/") + channels[ch] + "/n015-2018-07-24-11-22-45+0800__" +
                    channels[ch] + "__" + std::to_string(ts) + (ch == 6 ? ".pcd.bin" : ".jpg"),
                i >= 12 ? tok("sd", i - 12) : Token{}, i + 12 < c.sample_data ? tok("sd", i + 12) : Token{}});
      ep.write({tok("ego", i), ts, {400 + 100 * u(rng), 1100 + 100 * u(rng), 0.0}, {0.57, -0.0017, 0.0118, -0.82}});
    }
    sd.close();
    ep.close();
  }
  {
    TableWriter<SampleAnnotation> sa(dir / "sample_annotation.json");
    TableWriter<Instance> in(dir / "instance.json");
    const std::size_t per_instance = c.annotations / c.instances;
    for (std::size_t i = 0; i < c.annotations; ++i) {
      const std::size_t inst = std::min(i / per_instance, c.instances - 1);
      const bool first = i % per_instance == 0 && inst * per_instance == i;
      const bool last = i + 1 == c.annotations || (inst + 1 < c.instances && (i + 1) % per_instance == 0);
      sa.write({tok("ann", i), tok("sample", i % c.samples), tok("instance", inst), Token::fromString("4"),
                {tok("attribute", i % 8)}, {400 + 50 * u(rng), 1100 + 50 * u(rng), 1.0 + 0.1 * u(rng)},
                {1.9, 4.6, 1.7}, {0.98, 0.01, 0.004, -0.18}, first ? Token{} : tok("ann", i - 1),
                last ? Token{} : tok("ann", i + 1), static_cast<int>(i % 500), static_cast<int>(i % 7)});
    }
    for (std::size_t k = 0; k < c.instances; ++k) {
      const std::size_t a0 = k * per_instance;
      const std::size_t a1 = k + 1 == c.instances ? c.annotations - 1 : a0 + per_instance - 1;
      in.write({tok("instance", k), tok("category", k % 23), static_cast<int>(a1 - a0 + 1), tok("ann", a0),
                tok("ann", a1)});
    }
    sa.close();
    in.close();
  }
  std::ofstream(root / "COMPLETE") << "ok\n";
}

void BM_LoadTrainvalTables(benchmark::State& state) {
  const fs::path root = dataDir();
  if (!fs::exists(root / "COMPLETE")) generate(root);
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::directory_iterator(root / "v1.0-trainval")) bytes += fs::file_size(e.path());
  std::size_t rows = 0, peak_kb = 0, problems = 0;
  for (auto _ : state) {
    resetPeakRss();
    const Dataset ds = Dataset::load(root, "v1.0-trainval", {static_cast<int>(state.range(0)), false});
    peak_kb = peakRssKb();
    const auto& t = ds.tables();
    rows = t.sample_data.size() + t.ego_pose.size() + t.sample_annotation.size() + t.instance.size() + t.sample.size();
    problems = ds.problems().size();
    benchmark::DoNotOptimize(rows);
  }
  state.counters["json_GB"] = double(bytes) / 1e9;
  state.counters["rows_M"] = double(rows) / 1e6;
  state.counters["peak_rss_GB"] = double(peak_kb) / 1e6;
  state.counters["problems"] = double(problems);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
}
BENCHMARK(BM_LoadTrainvalTables)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_LoadFixture(benchmark::State& state) {
  const fs::path root = fs::path("..") / "shared" / "fixtures" / "nuscenes-1frame";
  if (!fs::exists(root)) {
    state.SkipWithError("../shared/fixtures/nuscenes-1frame is absent");
    return;
  }
  for (auto _ : state) {
    const Dataset ds = Dataset::load(root, "v1.0-mini", {1, false});
    benchmark::DoNotOptimize(ds.tables().sample_annotation.size());
  }
}
BENCHMARK(BM_LoadFixture)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
