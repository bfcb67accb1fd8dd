#pragma once
// The results browser's HTML: escaping, tables, pages and Chart.js charts (drawn by the site's
// assets/site.js from the JSON configuration each canvas carries). Cells and bodies are HTML.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace occloop::report {

std::string escapeHtml(std::string_view text);
std::string link(std::string_view href, std::string_view text);  // text is escaped
// A number with `digits` decimals; "–" for a missing or non-finite one.
std::string number(const nlohmann::json& value, int digits = 3);
// "[low, high]" of a two-number JSON array, or "".
std::string interval(const nlohmann::json& ci, int digits = 3);

struct Table {
  std::vector<std::string> head;               // HTML
  std::vector<std::vector<std::string>> rows;  // HTML cells
  std::vector<std::string> row_classes;        // per row, may be shorter
  std::string css_class;
};
std::string tableHtml(const Table& table);

// A whole page: `root` is the relative path from the page to the site's root ("", "../", ...), so
// the site can be moved; `crumbs` is HTML after the site's name.
std::string pageHtml(std::string_view title, std::string_view root, std::string_view crumbs, std::string_view body);

struct ChartSeries {
  std::string label;
  std::vector<std::optional<double>> values;
  std::vector<std::optional<std::array<double, 2>>> intervals;  // empty: none drawn
};

// Bars per category, one colour per series, with 95% interval whiskers where a series has them.
std::string barChart(std::string_view title, const std::vector<std::string>& categories,
                     const std::vector<ChartSeries>& series, std::string_view y_label, bool wide = false);
// Lines over x (time), one per series.
std::string lineChart(std::string_view title, const std::vector<double>& x, const std::vector<ChartSeries>& series,
                      std::string_view x_label, std::string_view y_label, bool wide = false);
// Bars stacked per x value (a cost's terms per replan).
std::string stackedBarChart(std::string_view title, const std::vector<double>& x, const std::vector<ChartSeries>& series,
                            std::string_view x_label, std::string_view y_label, bool wide = false);

// The [low, high] of a JSON two-number array, if it is one.
std::optional<std::array<double, 2>> intervalOf(const nlohmann::json& ci);
std::optional<double> numberOf(const nlohmann::json& value);
// A field of an object as text: a string as it is, a number as JSON writes it, else "" (also when
// `j` is no object), so that an odd results line shows as blank instead of stopping the report.
std::string textOf(const nlohmann::json& j, const char* key);
// A field of an object as a number, or `fallback`.
double numberIn(const nlohmann::json& j, const char* key, double fallback = 0.0);

}  // namespace occloop::report
