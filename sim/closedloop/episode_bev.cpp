#include "sim/closedloop/episode_bev.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/classes/class_tables.hpp"
#include "core/formats/image_io.hpp"
#include "core/geometry/box.hpp"
#include "core/image/canvas.hpp"
#include "core/process/external_tool.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "core/viz/bev_render.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

constexpr int kVideoEvery = 2;  // steps per video frame (0.2 s: 5 frames a second)

// World -> the ego frame of a series line (rear axle, +x along the heading).
struct EgoFrame {
  Eigen::Vector2d origin;
  double yaw = 0.0;
  explicit EgoFrame(const nlohmann::json& line) : origin(line.value("x", 0.0), line.value("y", 0.0)), yaw(line.value("yaw", 0.0)) {}
  Eigen::Vector2d operator()(const Eigen::Vector2d& world) const {
    const Eigen::Vector2d d = world - origin;
    return {std::cos(yaw) * d.x() + std::sin(yaw) * d.y(), -std::sin(yaw) * d.x() + std::cos(yaw) * d.y()};
  }
};

// A rectangle [x, y, yaw, length, width] of the series (world frame) as pixel corners.
std::vector<Eigen::Vector2d> rectPixels(const nlohmann::json& r, const EgoFrame& ego, const BevView& view) {
  Box3D b;
  b.center = {r[0].get<double>(), r[1].get<double>(), 0.0};
  b.rotation = quaternionFromYaw(r[2].get<double>());
  b.size = {r[3].get<double>(), r[4].get<double>(), 1.0};
  const auto c = b.bevCorners();
  std::vector<Eigen::Vector2d> px;
  for (int i = 0; i < 4; ++i) px.push_back(view.toPixel(ego(c.col(i))));
  return px;
}

void drawRoads(Canvas& canvas, const EpisodeRoads& roads, const EgoFrame& ego, const BevView& view) {
  const Rgb road = {200, 200, 200};
  for (const auto& j : roads.junctions) {
    std::vector<Eigen::Vector2d> px;
    for (const auto& p : j) px.push_back(view.toPixel(ego(p)));
    if (px.size() >= 3) canvas.fillPolygon(px, road);
  }
  for (const auto& l : roads.lanes) {
    std::vector<Eigen::Vector2d> px;
    for (const auto& p : l.centre) px.push_back(view.toPixel(ego(p)));
    canvas.polyline(px, road, l.width * view.pixels_per_m);
    canvas.polyline(px, {255, 255, 255}, 1.0, false, 0.6);  // the lane's centre, faint
  }
}

// The static objects near the ego, translucent in their class colours (a canopy over a road
// shows the road beneath).
void drawStatics(Canvas& canvas, const EpisodeRoads& roads, const EgoFrame& ego, const BevView& view) {
  const double reach = 1.5 * view.half_range_m;
  for (const auto& f : roads.statics) {
    const Eigen::Vector2d at = ego({f.rect[0], f.rect[1]});
    if (at.cwiseAbs().maxCoeff() > reach + 0.5 * std::hypot(f.rect[3], f.rect[4])) continue;
    const auto& c = openocc::kColors[std::min<std::size_t>(f.label, openocc::kColors.size() - 1)];
    const auto px = rectPixels(nlohmann::json(f.rect), ego, view);
    canvas.fillPolygon(px, {c[0], c[1], c[2]}, 0.45);
    canvas.polyline(px, {90, 90, 90}, 1.0, true, 0.7);
  }
}

void drawActors(Canvas& canvas, const nlohmann::json& line, const EgoFrame& ego, const BevView& view) {
  if (!line.contains("actors")) return;
  for (const auto& a : line["actors"]) {
    const auto body = rectPixels(a["body"], ego, view);
    canvas.fillPolygon(body, colorOfCategory(a.value("category", "")), 0.75);
    canvas.polyline(body, {40, 40, 40}, 1.0, true);
    if (!a.contains("parts")) continue;
    for (const auto& part : a["parts"]) canvas.polyline(rectPixels(part, ego, view), {200, 60, 0}, 1.5, true);
  }
}

// The ego's past positions and the latest plan at or before step k.
void drawTrailAndPlan(Canvas& canvas, const std::vector<nlohmann::json>& series, std::size_t k, const EgoFrame& ego,
                      const BevView& view) {
  std::vector<Eigen::Vector2d> trail;
  for (std::size_t i = 0; i <= k; ++i) trail.push_back(view.toPixel(ego({series[i].value("x", 0.0), series[i].value("y", 0.0)})));
  canvas.polyline(trail, {120, 120, 120}, 2.0, false, 0.8);
  for (std::size_t i = k + 1; i-- > 0;) {
    if (!series[i].contains("plan")) continue;
    std::vector<Eigen::Vector2d> plan = {view.toPixel({0.0, 0.0})};
    for (const auto& p : series[i]["plan"]) plan.push_back(view.toPixel(ego({p[0].get<double>(), p[1].get<double>()})));
    canvas.polyline(plan, {30, 90, 230}, 2.5);
    return;
  }
}

std::string stepCaption(const nlohmann::json& line) {
  std::string s = fmt::format("t {:.1f} s  v {:.1f} m/s", line.value("t", 0.0), line.value("speed", 0.0));
  if (line.contains("signal")) s += fmt::format("  light {} in {:.0f} m", line["signal"].value("state", "?"), line["signal"].value("distance", 0.0));
  return s;
}

}  // namespace

std::vector<KeyMoment> keyMoments(const std::vector<nlohmann::json>& series) {
  if (series.empty()) return {};
  std::vector<KeyMoment> out = {{0, "start"}};
  std::size_t closest = 0;
  double nearest = INFINITY;
  std::optional<std::size_t> hit;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const double d = series[k].value("nearest_actor_m", INFINITY);
    if (d < nearest) nearest = d, closest = k;
    if (!hit && series[k].contains("collisions")) hit = k;
  }
  const auto add = [&](std::size_t k, const std::string& label) {
    for (auto& m : out) {
      if (m.step == k) return;
    }
    out.push_back({k, label});
  };
  if (hit) add(*hit, "collision with " + series[*hit]["collisions"][0].value("object", "?"));
  if (std::isfinite(nearest)) add(closest, fmt::format("closest approach {:.1f} m", nearest));
  add(series.size() - 1, "end");
  std::sort(out.begin(), out.end(), [](const KeyMoment& a, const KeyMoment& b) { return a.step < b.step; });
  return out;
}

EpisodeRoads roadsOf(const SumoNet& net) {
  EpisodeRoads r;
  for (const auto& e : net.edges) {
    for (const auto& l : e.lanes) {
      if (!l.pedestrian_only && l.shape.size() >= 2) r.lanes.push_back({l.shape, l.width});
    }
  }
  for (const auto& j : net.junctions) r.junctions.push_back(j.shape);
  return r;
}

EpisodeRoads roadsOf(const SumoNet& net, const World& world) {
  EpisodeRoads r = roadsOf(net);
  for (const auto& o : world.objects) {
    for (const auto& p : o.parts) {
      const Box3D& b = p.box;
      r.statics.push_back({{b.center.x(), b.center.y(), b.yaw(), b.length(), b.width()}, p.label});
    }
  }
  return r;
}

nlohmann::ordered_json roadsJson(const EpisodeRoads& roads) {
  const auto points = [](const std::vector<Eigen::Vector2d>& ps) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& p : ps) a.push_back({p.x(), p.y()});
    return a;
  };
  nlohmann::ordered_json j = {{"lanes", nlohmann::ordered_json::array()}, {"junctions", nlohmann::ordered_json::array()}};
  for (const auto& l : roads.lanes) j["lanes"].push_back({{"centre", points(l.centre)}, {"width", l.width}});
  for (const auto& p : roads.junctions) j["junctions"].push_back(points(p));
  j["statics"] = nlohmann::ordered_json::array();
  for (const auto& f : roads.statics) j["statics"].push_back({{"rect", f.rect}, {"label", f.label}});
  return j;
}

EpisodeRoads roadsFromJson(const nlohmann::json& j) {
  const auto points = [](const nlohmann::json& a, const std::string& what) {
    std::vector<Eigen::Vector2d> out;
    if (!a.is_array()) throw std::invalid_argument(what + ": not a list of points");
    for (const auto& p : a) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        throw std::invalid_argument(what + ": a point is not [x, y]");
      }
      out.emplace_back(p[0].get<double>(), p[1].get<double>());
    }
    return out;
  };
  EpisodeRoads r;
  for (const auto& l : j.value("lanes", nlohmann::json::array())) {
    if (!l.is_object() || !l.contains("width") || !l["width"].is_number()) throw std::invalid_argument("lanes: an entry without a width");
    r.lanes.push_back({points(l.value("centre", nlohmann::json()), "lanes[].centre"), l["width"].get<double>()});
  }
  for (const auto& p : j.value("junctions", nlohmann::json::array())) r.junctions.push_back(points(p, "junctions[]"));
  for (const auto& f : j.value("statics", nlohmann::json::array())) {  // absent in files of older runs
    const auto& rect = f.is_object() ? f.value("rect", nlohmann::json()) : nlohmann::json();
    const bool numbers = rect.is_array() && rect.size() == 5 &&
                         std::all_of(rect.begin(), rect.end(), [](const nlohmann::json& v) { return v.is_number(); });
    if (!numbers || !f.contains("label") || !f["label"].is_number_unsigned() || f["label"].get<unsigned>() > 255) {
      throw std::invalid_argument("statics: an entry is not {rect: [x, y, yaw, length, width], label: 0-255}");
    }
    r.statics.push_back({rect.get<std::array<double, 5>>(), static_cast<std::uint8_t>(f["label"].get<unsigned>())});
  }
  return r;
}

ImageRGB renderEpisodeFrame(const std::vector<nlohmann::json>& series, std::size_t k, const std::string& caption,
                            const EpisodeRoads& roads) {
  BevView view;
  view.half_range_m = 40.0;
  view.pixels_per_m = 6.0;
  Canvas canvas(view.size(), view.size(), {235, 235, 235});
  const EgoFrame ego(series.at(k));
  drawRoads(canvas, roads, ego, view);
  drawStatics(canvas, roads, ego, view);
  drawActors(canvas, series[k], ego, view);
  drawTrailAndPlan(canvas, series, k, ego, view);
  drawBevDecorations(canvas, view, caption);
  if (series[k].contains("collisions")) canvas.circle(view.toPixel({egoVehicle().center_ahead_of_rear_axle, 0.0}), 22, {220, 30, 30}, false);
  canvas.text(14, 44, stepCaption(series[k]), {0, 0, 0}, 12);
  return canvas.toImage();
}

void writeEpisodeStrip(const std::vector<nlohmann::json>& series, const std::string& title, const fs::path& png,
                       const EpisodeRoads& roads) {
  const auto moments = keyMoments(series);
  if (moments.empty()) return;
  std::vector<ImageRGB> frames;
  for (const auto& m : moments) frames.push_back(renderEpisodeFrame(series, m.step, m.label, roads));
  const int w = frames[0].width, h = frames[0].height;
  Canvas strip(w * static_cast<int>(frames.size()), h + 28);
  strip.text(10, 20, title, {0, 0, 0}, 15, true);
  for (std::size_t i = 0; i < frames.size(); ++i) strip.blit(frames[i], static_cast<double>(i * w), 28);
  writePng(png, strip.toImage());
}

bool writeEpisodeVideo(const std::vector<nlohmann::json>& series, const std::string& title, const fs::path& mp4,
                       const EpisodeRoads& roads) {
  const fs::path ffmpeg = findOnPath("ffmpeg");
  if (ffmpeg.empty() || series.empty()) return false;
  const ImageRGB first = renderEpisodeFrame(series, 0, title, roads);
  const std::string cmd =
      fmt::format("{} -y -loglevel error -f rawvideo -pix_fmt rgb24 -s {}x{} -framerate {} -i - -c:v libx264 -pix_fmt yuv420p {}",
                  shellQuote(ffmpeg.string()), first.width, first.height, 10 / kVideoEvery, shellQuote(mp4.string()));
  const fs::path log = fs::path(mp4).concat(".log");
  runExternalTool(cmd, log, "ffmpeg", [&](std::FILE* in) {
    for (std::size_t k = 0; k < series.size(); k += kVideoEvery) {
      const ImageRGB frame = k == 0 ? first : renderEpisodeFrame(series, k, title, roads);
      if (std::fwrite(frame.pixels.data(), 1, frame.pixels.size(), in) != frame.pixels.size()) {
        throw std::runtime_error("ffmpeg: the pipe closed while writing frames to " + mp4.string() + " (see " + log.string() + ")");
      }
    }
  });
  fs::remove(log);
  return true;
}

}  // namespace occloop
