// occloop info DATAROOT: what a nuScenes-layout dataset holds, and what is wrong with it.

#include <algorithm>
#include <ctime>
#include <iostream>
#include <map>
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "core/classes/class_tables.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/log/log.hpp"

namespace occloop::apps {
namespace {

struct InfoArgs {
  std::string dataroot;
  std::string version = "v1.0-mini";
  bool check_files = false;
  bool json = false;
  bool strict = false;
};

// A row's channel and category for the counts, whatever its references (a dangling one is listed
// among the problems; the counts go on).
std::string channelOf(const nuscenes::Dataset& ds, const nuscenes::SampleData& sd) {
  try {
    return ds.sensorOf(sd).channel;
  } catch (const nuscenes::DatasetError&) {
    return "(unknown sensor)";
  }
}

std::string categoryOf(const nuscenes::Dataset& ds, const nuscenes::SampleAnnotation& a) {
  try {
    return ds.category(ds.instance(a.instance_token).category_token).name;
  } catch (const nuscenes::DatasetError&) {
    return "(unknown category)";
  }
}

std::string utcTime(std::int64_t t_us) {
  const std::time_t s = static_cast<std::time_t>(t_us / 1000000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

// What `info` reports of a loaded dataset, counted once for the text and the JSON output.
struct InfoCounts {
  double load_s = 0;
  std::size_t key_frames = 0, sweeps = 0, not_evaluated = 0;
  std::map<std::string, std::pair<std::size_t, std::size_t>> per_channel;  // key frames, sweeps
  std::map<std::string, std::size_t> per_category, per_detection;
  std::int64_t t_min = 0, t_max = 0;
  double scene_seconds = 0;
};

InfoCounts countDataset(const nuscenes::Dataset& ds) {
  const auto& t = ds.tables();
  InfoCounts c;
  for (const auto& sd : t.sample_data) {
    auto& pc = c.per_channel[channelOf(ds, sd)];
    ++(sd.is_key_frame ? c.key_frames : c.sweeps);
    ++(sd.is_key_frame ? pc.first : pc.second);
  }
  for (const auto& a : t.sample_annotation) {
    const std::string cat = categoryOf(ds, a);
    ++c.per_category[cat];
    if (auto d = detectionClassOfCategory(cat)) {
      ++c.per_detection[std::string(toString(*d))];
    } else {
      ++c.not_evaluated;
    }
  }
  if (!t.sample.empty()) {
    const auto [lo, hi] = std::minmax_element(t.sample.begin(), t.sample.end(),
                                              [](const auto& a, const auto& b) { return a.timestamp < b.timestamp; });
    c.t_min = lo->timestamp;
    c.t_max = hi->timestamp;
  }
  for (const auto& sc : t.scene) {
    try {
      const auto samples = ds.samplesOf(sc);
      if (samples.size() > 1) c.scene_seconds += 1e-6 * double(samples.back()->timestamp - samples.front()->timestamp);
    } catch (const nuscenes::DatasetError&) {  // a broken chain: among the problems, left out of the time
    }
  }
  return c;
}

void printJson(const InfoArgs& args, const nuscenes::Dataset& ds, const InfoCounts& c) {
  const auto& t = ds.tables();
  nlohmann::ordered_json j;
  j["dataroot"] = args.dataroot;
  j["version"] = args.version;
  j["load_seconds"] = c.load_s;
  j["scenes"] = t.scene.size();
  j["samples"] = t.sample.size();
  j["sample_data"] = t.sample_data.size();
  j["key_frame_sample_data"] = c.key_frames;
  j["sweeps"] = c.sweeps;
  j["annotations"] = t.sample_annotation.size();
  j["instances"] = t.instance.size();
  j["lidarseg"] = t.lidarseg.size();
  j["annotations_per_category"] = c.per_category;
  j["annotations_per_detection_class"] = c.per_detection;
  j["first_sample_utc"] = utcTime(c.t_min);
  j["last_sample_utc"] = utcTime(c.t_max);
  j["scene_seconds"] = c.scene_seconds;
  j["problems"] = ds.problems();
  j["problem_count"] = ds.problemCount();
  std::cout << j.dump(2) << "\n";
}

void printText(const InfoArgs& args, const nuscenes::Dataset& ds, InfoCounts& c) {
  const auto& t = ds.tables();
  std::cout << "dataset   " << args.dataroot << " (" << args.version << "), loaded in "
            << fmt::format("{:.2f}", c.load_s) << " s\n";
  std::cout << "scenes    " << t.scene.size() << "   samples " << t.sample.size() << "   logs " << t.log.size()
            << "   maps " << t.map.size() << "\n";
  std::cout << "sample_data " << t.sample_data.size() << " (" << c.key_frames << " at key frames, " << c.sweeps
            << " sweeps)   ego poses " << t.ego_pose.size() << "\n";
  std::cout << "annotations " << t.sample_annotation.size() << " of " << t.instance.size() << " instances   lidarseg "
            << t.lidarseg.size() << "\n";
  std::cout << "time span " << utcTime(c.t_min) << " .. " << utcTime(c.t_max) << " UTC, "
            << fmt::format("{:.1f}", c.scene_seconds) << " s of scenes\n";
  std::cout << "\nsensors\n";
  for (const auto& s : t.sensor) {
    const auto& pc = c.per_channel[s.channel];
    std::cout << fmt::format("  {:<18} {:<7} key frames {:>8}  sweeps {:>8}\n", s.channel, s.modality, pc.first,
                             pc.second);
  }
  if (const auto unknown = c.per_channel.find("(unknown sensor)"); unknown != c.per_channel.end()) {
    std::cout << fmt::format("  {:<26} key frames {:>8}  sweeps {:>8}\n", unknown->first, unknown->second.first,
                             unknown->second.second);
  }
  std::cout << "\nannotations per detection class\n";
  for (const auto& [name, n] : c.per_detection) std::cout << fmt::format("  {:<22} {:>8}\n", name, n);
  if (c.not_evaluated) std::cout << fmt::format("  {:<22} {:>8}\n", "(not evaluated)", c.not_evaluated);
  std::cout << "\nannotations per category\n";
  for (const auto& [name, n] : c.per_category) std::cout << fmt::format("  {:<38} {:>8}\n", name, n);
  std::cout << "\nproblems: " << (ds.problemCount() == 0 ? "none" : std::to_string(ds.problemCount())) << "\n";
  for (const auto& p : ds.problems()) std::cout << "  " << p << "\n";
  if (!args.check_files) std::cout << "(sensor files not checked; pass --check-files)\n";
}

int runInfo(const InfoArgs& args) {
  Stopwatch watch;
  nuscenes::DatasetOptions opts;
  opts.check_files = args.check_files;
  opts.warn_problems = false;  // listed below
  const auto ds = nuscenes::Dataset::load(args.dataroot, args.version, opts);
  const double load_s = watch.seconds();
  InfoCounts counts = countDataset(ds);
  counts.load_s = load_s;
  if (args.json) {
    printJson(args, ds, counts);
  } else {
    printText(args, ds, counts);
  }
  return args.strict && ds.problemCount() > 0 ? 2 : 0;
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* sub = app.add_subcommand("info", "Counts and problems of a nuScenes-layout dataset");
  sub->add_option("dataroot", args->dataroot, "Dataset root (holds the version folder, samples/, sweeps/)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--version", args->version, "Table version folder, e.g. v1.0-mini or v1.0-trainval")
      ->capture_default_str();
  sub->add_flag("--check-files", args->check_files, "Also check that every sample_data file exists");
  sub->add_flag("--json", args->json, "Print JSON instead of text");
  sub->add_flag("--strict", args->strict, "Exit with code 2 when the dataset has any problem");
  return {sub, [args] { return runInfo(*args); }};
}

}  // namespace occloop::apps
