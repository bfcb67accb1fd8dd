#include "sim/openloop/sweep.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/image_io.hpp"
#include "core/formats/json_io.hpp"
#include "core/viz/charts.hpp"
#include "planning/planners/planner_config.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

std::string slugOf(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-';
    if (ok) out.push_back(c);
    else if (!out.empty() && out.back() != '_') out.push_back('_');
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "variant" : out;
}


}  // namespace


std::vector<SweepVariant> prepareSweep(const SweepConfig& cfg, const fs::path& config_dir, const fs::path& out) {
  fs::path experiment_path = cfg.experiment;
  if (!experiment_path.is_absolute() && !fs::exists(experiment_path)) experiment_path = config_dir / experiment_path;
  const auto base = loadYamlFile<OpenLoopConfig>(experiment_path);
  std::vector<RowConfig> rows;
  for (const auto& row : base.rows) {
    if (cfg.rows.empty() || std::find(cfg.rows.begin(), cfg.rows.end(), rowLabel(row)) != cfg.rows.end()) {
      rows.push_back(row);
    }
  }
  for (const auto& want : cfg.rows) {
    const bool found = std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return rowLabel(r) == want; });
    if (!found) throw ConfigError(experiment_path.string() + ": the sweep names no row '" + want + "' of this experiment");
  }
  if (rows.empty()) throw ConfigError(experiment_path.string() + ": no rows to sweep");

  // The grid's combinations, then the list.
  std::vector<SweepVariant> variants;
  std::vector<std::pair<std::string, std::vector<std::string>>> axes(cfg.grid.begin(), cfg.grid.end());
  if (!axes.empty()) {
    std::vector<std::size_t> idx(axes.size(), 0);
    while (true) {
      SweepVariant v;
      std::vector<std::string> parts;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        if (axes[a].second.empty()) throw ConfigError("sweep: grid key '" + axes[a].first + "' has no values");
        v.set[axes[a].first] = axes[a].second[idx[a]];
        parts.push_back(axes[a].first + "=" + axes[a].second[idx[a]]);
      }
      v.name = fmt::format("{}", fmt::join(parts, ", "));
      variants.push_back(v);
      std::size_t a = 0;
      for (; a < axes.size(); ++a) {
        if (++idx[a] < axes[a].second.size()) break;
        idx[a] = 0;
      }
      if (a == axes.size()) break;
    }
  }
  for (const auto& l : cfg.list) {
    SweepVariant v;
    v.set = l.set;
    std::vector<std::string> parts;
    for (const auto& [k, val] : l.set) parts.push_back(k + "=" + val);
    v.name = l.name.empty() ? fmt::format("{}", fmt::join(parts, ", ")) : l.name;
    variants.push_back(v);
  }
  if (variants.empty()) throw ConfigError("sweep: neither grid nor list gives a variant");

  for (std::size_t i = 0; i < variants.size(); ++i) {
    SweepVariant& v = variants[i];
    v.slug = fmt::format("{:02d}_{}", i, slugOf(v.name)).substr(0, 80);
    v.dir = out / v.slug;
    fs::create_directories(v.dir);
    OpenLoopConfig exp = base;
    exp.rows.clear();
    if (cfg.max_samples > 0) exp.max_samples = cfg.max_samples;
    exp.export_dir.clear();
    exp.report.compare.clear();
    exp.report.snapshots = 0;
    for (const auto& row : rows) {
      fs::path planner_path = row.pipeline.planner;
      if (!planner_path.is_absolute() && !fs::exists(planner_path)) planner_path = config_dir / planner_path;
      YAML::Node planner = YAML::Clone(loadPlannerYaml(planner_path));
      if (!planner["params"]) planner["params"] = YAML::Node(YAML::NodeType::Map);
      YAML::Node params = planner["params"];
      for (const auto& [key, value] : v.set) applyPlannerOverride(params, key, value, planner_path.string());
      const fs::path file = v.dir / ("planner_" + slugOf(rowLabel(row)) + ".yaml");
      saveYamlFile(planner, file);
      makePlanner(loadPlannerConfig(file));  // fails here, naming the file, if an override broke the schema
      RowConfig r = row;
      r.pipeline.planner = fs::absolute(file).string();
      exp.rows.push_back(r);
    }
    exp.sections.clear();  // captions of the full experiment's rows; a variant holds a few of them
    v.experiment_file = v.dir / "experiment.yaml";
    saveYamlFile(toYaml(exp), v.experiment_file);
  }
  return variants;
}

std::string summarizeSweep(const std::vector<SweepVariant>& variants, const fs::path& out) {
  std::string md =
      "| variant | row | samples | L2 3s (m) | Col 3s % | Col-occ 3s % |\n|---|---|---|---|---|---|\n";
  nlohmann::ordered_json js = nlohmann::ordered_json::array();
  std::vector<ScatterPoint> points;
  std::map<std::string, Rgb> colors;
  const std::array<Rgb, 6> palette = {Rgb{40, 90, 200}, Rgb{220, 110, 40}, Rgb{40, 160, 80},
                                      Rgb{180, 50, 160}, Rgb{120, 120, 120}, Rgb{200, 40, 40}};
  for (const auto& v : variants) {
    const fs::path summary = v.dir / "summary.json";
    if (!fs::exists(summary)) {
      md += fmt::format("| {} | missing: no {} (the variant did not finish) |||||\n", v.name, summary.string());
      continue;
    }
    const nlohmann::json rows = readJsonFile(summary);
    for (const auto& r : rows) {
      const std::string row = r["row"];
      const int n = r["samples"];
      if (n == 0) {
        md += fmt::format("| {} | {} | missing: {} ||||\n", v.name, row, r.value("missing", std::string()));
        continue;
      }
      auto at = [&](const char* key, int h) {
        const auto& x = r[key][h];
        return x.is_number() ? x.get<double>() : std::nan("");
      };
      auto ci = [&](const char* key, int h) {
        const auto& x = r[key][h];
        return x.is_array() && x[0].is_number() ? fmt::format(" [{:.2f}, {:.2f}]", 100 * x[0].get<double>(), 100 * x[1].get<double>())
                                               : std::string();
      };
      const double l2 = at("l2_m", 2), col = at("collision_stp3", 2), col_occ = at("collision_occupancy", 2);
      md += fmt::format("| {} | {} | {} | {:.2f} | {:.2f}{} | {:.2f}{} |\n", v.name, row, n, l2, 100 * col,
                        ci("collision_stp3_ci", 2), 100 * col_occ, ci("collision_occupancy_ci", 2));
      js.push_back({{"variant", v.name}, {"set", v.set}, {"row", row}, {"samples", n}, {"l2_3s_m", l2},
                    {"collision_stp3_3s", col}, {"collision_occupancy_3s", col_occ}, {"dir", v.dir.string()}});
      if (!colors.count(row)) colors[row] = palette[colors.size() % palette.size()];
      points.push_back({v.name, l2, 100 * (std::isnan(col_occ) ? col : col_occ), colors[row], row});
    }
  }
  writeFileAtomically(out / "sweep.md", md);
  writeJsonFile(out / "sweep.json", js, 1);
  writePng(out / "sweep.png", scatterPlot("Sweep: occupancy-based collision vs L2 at 3 s (a point per variant and row)",
                                          "L2 at 3 s (m)", "collision at 3 s (%)", points));
  return md;
}

}  // namespace occloop
