#include "sim/closedloop/episode_plots.hpp"

#include <cmath>
#include <fstream>

#include "core/formats/file_io.hpp"
#include "core/formats/image_io.hpp"
#include "core/formats/npy.hpp"
#include "core/image/canvas.hpp"
#include "core/log/log.hpp"
#include "core/viz/charts.hpp"
#include "sim/closedloop/episode_bev.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

LineSeries seriesOf(const std::vector<nlohmann::json>& lines, const char* key, const std::string& name, Rgb color) {
  LineSeries s{name, color, {}, {}, {}};
  for (const auto& j : lines) {
    s.x.push_back(j.value("t", std::nan("")));
    s.y.push_back(j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan(""));
    if (j.contains("collisions")) s.markers.push_back(s.x.back());
  }
  return s;
}

EpisodeRoads loadRoads(const fs::path& file) {
  const auto j = nlohmann::json::parse(readFileText(file), nullptr, false);
  if (j.is_discarded()) throw FormatError(file.string() + ": not JSON");
  try {
    return roadsFromJson(j);
  } catch (const std::invalid_argument& e) {
    throw FormatError(file.string() + ": " + e.what());
  }
}

}  // namespace

void writeEpisodePlots(const std::vector<nlohmann::json>& series, const std::string& title, const fs::path& png) {
  const int width = 900, height = 300;
  const std::vector<ImageRGB> panels = {
      lineChart(title + ": speed (red: collisions)", "t (s)", "m/s", {seriesOf(series, "speed", "speed", {40, 90, 200})}, width, height),
      lineChart("longitudinal acceleration", "t (s)", "m/s^2", {seriesOf(series, "acceleration", "acceleration", {220, 120, 50})},
                width, height),
      lineChart("distance to the nearest actor", "t (s)", "m", {seriesOf(series, "nearest_actor_m", "nearest actor", {40, 150, 80})},
                width, height)};
  Canvas all(width, height * static_cast<int>(panels.size()));
  for (std::size_t k = 0; k < panels.size(); ++k) all.blit(panels[k], 0, static_cast<double>(k * height));
  writePng(png, all.toImage());
}

void writeEpisodePictures(const std::vector<nlohmann::json>& series, const std::string& title, const fs::path& series_file) {
  const fs::path stem = series_file.parent_path() / series_file.stem();
  const fs::path roads_file = series_file.parent_path() / "roads.json";
  const EpisodeRoads roads = fs::is_regular_file(roads_file) ? loadRoads(roads_file) : EpisodeRoads{};
  writeEpisodePlots(series, title, fs::path(stem).concat(".png"));
  writeEpisodeStrip(series, title, fs::path(stem).concat(".bev.png"), roads);
  if (!writeEpisodeVideo(series, title, fs::path(stem).concat(".mp4"), roads)) {
    static bool warned = false;
    if (!warned) log().warn("episode pictures: ffmpeg is not on PATH, so no episode videos (install the ffmpeg package)");
    warned = true;
  }
}

int renderEpisodes(const fs::path& dir) {
  int drawn = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().extension() != ".jsonl" || e.path().parent_path().parent_path().filename() != "episodes") {
      continue;
    }
    std::ifstream in(e.path());
    std::vector<nlohmann::json> lines;
    std::string text;
    for (int n = 1; std::getline(in, text); ++n) {
      if (text.empty()) continue;
      auto j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_discarded()) throw FormatError(e.path().string() + ":" + std::to_string(n) + ": not a JSON line");
      lines.push_back(std::move(j));
    }
    const std::string title = e.path().parent_path().filename().string() + " / " + e.path().stem().string();
    writeEpisodePictures(lines, title, e.path());
    ++drawn;
  }
  return drawn;
}

}  // namespace occloop
