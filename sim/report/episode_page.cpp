#include "sim/report/episode_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "sim/report/html.hpp"

namespace occloop::report {
namespace fs = std::filesystem;
namespace {

// The per-step series of an episode's lines, and its cost terms by name.
struct EpisodeSeries {
  std::vector<double> t;
  std::map<std::string, ChartSeries> state;  // speed, acceleration, ...
  std::map<std::string, ChartSeries> terms;  // the planner's cost terms per replan
  std::vector<std::vector<std::string>> replans;  // t, command, cost, then the terms in `terms` order
};

const char* const kStateFields[] = {"speed", "acceleration", "steering", "lateral_m", "nearest_actor_m", "progress_m", "cost"};

// A step's cost terms: an object, or none (a step between replans, or an odd line).
nlohmann::json termsOf(const nlohmann::json& step) {
  const auto it = step.find("cost_terms");
  return it != step.end() && it->is_object() ? *it : nlohmann::json::object();
}

EpisodeSeries readSeries(const fs::path& jsonl) {
  EpisodeSeries s;
  if (!fs::is_regular_file(jsonl)) return s;
  std::vector<nlohmann::json> steps = readJsonLines(jsonl);
  steps.erase(std::remove_if(steps.begin(), steps.end(), [](const nlohmann::json& j) { return !j.is_object(); }), steps.end());
  for (const auto& step : steps) {
    const nlohmann::json terms = termsOf(step);  // a local: items() does not own what it iterates
    for (const auto& [name, _] : terms.items()) s.terms[name].label = name;
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const nlohmann::json& step = steps[i];
    s.t.push_back(numberIn(step, "t", static_cast<double>(i)));
    for (const char* f : kStateFields) {
      s.state[f].label = f;
      s.state[f].values.push_back(numberOf(step.value(f, nlohmann::json())));
    }
    const nlohmann::json terms = termsOf(step);
    for (auto& [name, series] : s.terms) series.values.push_back(numberOf(terms.value(name, nlohmann::json())));
    if (terms.empty()) continue;  // no replan at this step: no row in the table
    std::vector<std::string> row = {number(s.t.back(), 1), escapeHtml(textOf(step, "command")), number(step.value("cost", nlohmann::json()))};
    for (const auto& [name, _] : s.terms) row.push_back(number(terms.value(name, nlohmann::json())));
    s.replans.push_back(std::move(row));
  }
  return s;
}

std::string metricsTable(const nlohmann::json& line) {
  Table t;
  t.head = {"metric", "value"};
  const auto add = [&](const std::string& name, const nlohmann::json& v) {
    t.rows.push_back({escapeHtml(name), v.is_string() ? escapeHtml(v.get<std::string>()) : number(v)});
  };
  for (const char* key : {"score", "end_reason", "steps", "progress_ratio", "route_completion", "collisions_at_fault",
                          "collisions_not_at_fault", "min_ttc_s", "comfortable", "max_abs_jerk", "max_wrong_way_m",
                          "red_light_violations", "actor_share", "status"}) {
    if (line.contains(key)) add(key, line[key]);
  }
  for (const char* group : {"multipliers", "subscores"}) {
    const nlohmann::json values = line.value(group, nlohmann::json::object());
    for (const auto& [k, v] : values.items()) add(std::string(group) + "." + k, v);
  }
  return tableHtml(t);
}

std::string collisionsHtml(const nlohmann::json& line) {
  const nlohmann::json collisions = line.value("collisions", nlohmann::json::array());
  if (!collisions.is_array() || collisions.empty()) return "";
  std::string html = "<h2>Collisions</h2>\n<ul>\n";
  for (const auto& c : collisions) html += "<li><code>" + escapeHtml(c.dump()) + "</code></li>\n";
  return html + "</ul>\n";
}

std::string mediaHtml(SiteWriter& site, const EpisodeRef& e) {
  const std::string dir = e.page.substr(0, e.page.rfind('/') + 1);
  const std::string stem = e.files.filename().string();
  std::string html;
  const auto copied = [&](const std::string& ext) {
    const std::string rel = site.copy(fs::path(e.files).concat(ext), dir + stem + ext);
    return rel.empty() ? rel : SiteWriter::href(e.page, rel);
  };
  if (const std::string video = copied(".mp4"); !video.empty()) {
    html += fmt::format("<h2>Video</h2>\n<video controls preload=\"metadata\" src=\"{}\"></video>\n", escapeHtml(video));
  }
  if (const std::string bev = copied(".bev.png"); !bev.empty()) {
    html += fmt::format("<h2>BEV key moments</h2>\n<img class=\"wide\" src=\"{}\" alt=\"BEV key moments\">\n", escapeHtml(bev));
  }
  if (const std::string plots = copied(".png"); !plots.empty()) {
    html += fmt::format("<h2>Episode plots</h2>\n<img class=\"wide\" src=\"{}\" alt=\"episode plots\">\n", escapeHtml(plots));
  }
  return html;
}

std::string seriesHtml(const EpisodeSeries& s) {
  if (s.t.empty()) return "<p class=\"note\">No per-step lines for this episode.</p>\n";
  const auto pick = [&](std::initializer_list<const char*> names) {
    std::vector<ChartSeries> out;
    for (const char* n : names) out.push_back(s.state.at(n));
    return out;
  };
  std::string html = "<h2>Time series</h2>\n<div class=\"charts\">\n";
  html += lineChart("Speed and acceleration", s.t, pick({"speed", "acceleration"}), "t [s]", "m/s, m/s²");
  html += lineChart("Lateral offset and nearest actor", s.t, pick({"lateral_m", "nearest_actor_m"}), "t [s]", "m");
  html += lineChart("Steering", s.t, pick({"steering"}), "t [s]", "rad");
  html += lineChart("Progress", s.t, pick({"progress_m"}), "t [s]", "m");
  html += "</div>\n";
  if (s.terms.empty()) return html + "<p class=\"note\">This planner reports no cost terms.</p>\n";
  std::vector<ChartSeries> terms;
  Table t;
  t.head = {"t [s]", "command", "cost"};
  for (const auto& [name, series] : s.terms) {
    terms.push_back(series);
    t.head.push_back(escapeHtml(name));
  }
  t.rows = s.replans;
  html += "<h2>Cost breakdown of each replan</h2>\n<div class=\"charts\">\n";
  html += stackedBarChart("The chosen plan's cost terms per replan", s.t, terms, "t [s]", "cost", true);
  html += "</div>\n<details><summary>Every replan's terms (" + std::to_string(s.replans.size()) + ")</summary>\n" + tableHtml(t) +
          "</details>\n";
  return html;
}

}  // namespace

fs::path episodeFolder(const fs::path& run_dir, const nlohmann::json& line) {
  // <scenario>@<seed>: a scenario the run drove with several seeds
  const std::string seeded = textOf(line, "scenario").empty() ? "" : textOf(line, "scenario") + "@" + textOf(line, "seed");
  for (const std::string& name : {seeded, textOf(line, "scenario"), textOf(line, "episode")}) {
    if (name.empty()) continue;
    const fs::path dir = run_dir / "episodes" / fileFolderName(name);
    if (fs::is_directory(dir)) return dir;
  }
  return {};
}

void writeEpisodePage(SiteWriter& site, const EpisodeRef& e) {
  std::string body = fmt::format("<p class=\"note\">{} · {}</p>\n", link(SiteWriter::href(e.page, e.run_page), "back to the run"),
                                 escapeHtml(textOf(e.line, "episode")));
  if (!e.siblings.empty()) {
    body += "<p>Other rows on this episode: ";
    for (const auto& [row, page] : e.siblings) body += link(SiteWriter::href(e.page, page), row) + " ";
    body += "</p>\n";
  }
  body += "<h2>Metrics</h2>\n" + metricsTable(e.line) + collisionsHtml(e.line);
  body += mediaHtml(site, e);
  body += seriesHtml(readSeries(fs::path(e.files).concat(".jsonl")));
  site.page(e.page, pageHtml(e.title, SiteWriter::rootFrom(e.page), link(SiteWriter::href(e.page, e.run_page), "run"), body));
}

}  // namespace occloop::report
