#include "sim/report/html.hpp"

#include <fmt/format.h>

#include <cmath>

namespace occloop::report {
namespace {

nlohmann::json seriesJson(const ChartSeries& s) {
  nlohmann::json values = nlohmann::json::array();
  for (const auto& v : s.values) values.push_back(v ? nlohmann::json(*v) : nlohmann::json());
  nlohmann::json j = {{"label", s.label}, {"data", values}};
  if (!s.intervals.empty()) {
    nlohmann::json iv = nlohmann::json::array();
    for (const auto& i : s.intervals) iv.push_back(i ? nlohmann::json({(*i)[0], (*i)[1]}) : nlohmann::json());
    j["intervals"] = iv;
  }
  return j;
}

nlohmann::json axes(std::string_view x_label, std::string_view y_label, bool stacked, bool linear_x) {
  nlohmann::json x = {{"title", {{"display", !x_label.empty()}, {"text", x_label}}}, {"stacked", stacked}};
  if (linear_x) x["type"] = "linear";
  return {{"x", x}, {"y", {{"title", {{"display", !y_label.empty()}, {"text", y_label}}}, {"stacked", stacked}}}};
}

std::string canvas(std::string_view title, const nlohmann::json& config, bool wide) {
  nlohmann::json c = config;
  c["options"]["plugins"]["title"] = {{"display", true}, {"text", title}};
  return fmt::format("<div class=\"chart{}\"><canvas data-chart=\"{}\" aria-label=\"{}\"></canvas></div>",
                     wide ? " wide" : "", escapeHtml(c.dump()), escapeHtml(title));
}

nlohmann::json xyData(const std::vector<double>& x, const ChartSeries& s) {
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < x.size() && i < s.values.size(); ++i) {
    if (s.values[i]) points.push_back({{"x", x[i]}, {"y", *s.values[i]}});
  }
  return points;
}

}  // namespace

std::string escapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string link(std::string_view href, std::string_view text) {
  return fmt::format("<a href=\"{}\">{}</a>", escapeHtml(href), escapeHtml(text));
}

std::optional<double> numberOf(const nlohmann::json& value) {
  if (!value.is_number()) return std::nullopt;
  const double v = value.get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

std::string textOf(const nlohmann::json& j, const char* key) {
  if (!j.is_object()) return "";
  const auto it = j.find(key);
  if (it == j.end()) return "";
  if (it->is_string()) return it->get<std::string>();
  return it->is_number() ? it->dump() : "";
}

double numberIn(const nlohmann::json& j, const char* key, double fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(key);
  return it == j.end() ? fallback : numberOf(*it).value_or(fallback);
}

std::optional<std::array<double, 2>> intervalOf(const nlohmann::json& ci) {
  if (!ci.is_array() || ci.size() != 2) return std::nullopt;
  const auto lo = numberOf(ci[0]), hi = numberOf(ci[1]);
  if (!lo || !hi) return std::nullopt;
  return std::array<double, 2>{*lo, *hi};
}

std::string number(const nlohmann::json& value, int digits) {
  if (value.is_boolean()) return value.get<bool>() ? "yes" : "no";
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  const auto v = numberOf(value);
  return v ? fmt::format("{:.{}f}", *v, digits) : "–";
}

std::string interval(const nlohmann::json& ci, int digits) {
  const auto iv = intervalOf(ci);
  return iv ? fmt::format("[{:.{}f}, {:.{}f}]", (*iv)[0], digits, (*iv)[1], digits) : "";
}

std::string tableHtml(const Table& table) {
  std::string html = table.css_class.empty() ? "<table>\n" : fmt::format("<table class=\"{}\">\n", table.css_class);
  html += "<thead><tr>";
  for (const auto& h : table.head) html += "<th>" + h + "</th>";
  html += "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const bool classed = r < table.row_classes.size() && !table.row_classes[r].empty();
    html += classed ? fmt::format("<tr class=\"{}\">", table.row_classes[r]) : std::string("<tr>");
    for (const auto& cell : table.rows[r]) html += "<td>" + cell + "</td>";
    html += "</tr>\n";
  }
  return html + "</tbody>\n</table>\n";
}

std::string pageHtml(std::string_view title, std::string_view root, std::string_view crumbs, std::string_view body) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{0}</title>\n"
      "<link rel=\"stylesheet\" href=\"{1}assets/site.css\">\n"
      "<script src=\"{1}assets/chart.umd.min.js\"></script>\n<script src=\"{1}assets/site.js\"></script>\n"
      "</head>\n<body>\n<header class=\"site\"><a href=\"{1}index.html\">OccLoop results</a>"
      "<span class=\"crumbs\">{2}</span></header>\n<main>\n<h1>{0}</h1>\n{3}</main>\n</body>\n</html>\n",
      escapeHtml(title), root, crumbs, body);
}

std::string barChart(std::string_view title, const std::vector<std::string>& categories,
                     const std::vector<ChartSeries>& series, std::string_view y_label, bool wide) {
  nlohmann::json datasets = nlohmann::json::array();
  for (const auto& s : series) datasets.push_back(seriesJson(s));
  const nlohmann::json config = {{"type", "bar"},
                                 {"data", {{"labels", categories}, {"datasets", datasets}}},
                                 {"options", {{"scales", axes("", y_label, false, false)}}}};
  return canvas(title, config, wide);
}

std::string lineChart(std::string_view title, const std::vector<double>& x, const std::vector<ChartSeries>& series,
                      std::string_view x_label, std::string_view y_label, bool wide) {
  nlohmann::json datasets = nlohmann::json::array();
  for (const auto& s : series) {
    datasets.push_back({{"label", s.label}, {"data", xyData(x, s)}, {"pointRadius", 0}, {"borderWidth", 1.5}});
  }
  const nlohmann::json config = {{"type", "line"},
                                 {"data", {{"datasets", datasets}}},
                                 {"options", {{"scales", axes(x_label, y_label, false, true)}}}};
  return canvas(title, config, wide);
}

std::string stackedBarChart(std::string_view title, const std::vector<double>& x, const std::vector<ChartSeries>& series,
                            std::string_view x_label, std::string_view y_label, bool wide) {
  nlohmann::json datasets = nlohmann::json::array();
  for (const auto& s : series) datasets.push_back({{"label", s.label}, {"data", xyData(x, s)}, {"barThickness", "flex"}});
  const nlohmann::json config = {{"type", "bar"},
                                 {"data", {{"datasets", datasets}}},
                                 {"options", {{"scales", axes(x_label, y_label, true, true)}}}};
  return canvas(title, config, wide);
}

}  // namespace occloop::report
