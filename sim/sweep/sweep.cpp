#include "sim/sweep/sweep.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/config/config_paths.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/image_io.hpp"
#include "core/formats/json_io.hpp"
#include "core/viz/charts.hpp"
#include "planning/planners/planner_config.hpp"
#include "sim/closedloop/closed_loop_experiment.hpp"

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


namespace {

// The experiment's rows the sweep names (all when it names none).
std::vector<RowConfig> sweptRows(const std::vector<RowConfig>& all, const SweepConfig& cfg, const fs::path& experiment) {
  std::vector<RowConfig> rows;
  for (const auto& row : all) {
    if (cfg.rows.empty() || std::find(cfg.rows.begin(), cfg.rows.end(), rowLabel(row)) != cfg.rows.end()) {
      rows.push_back(row);
    }
  }
  for (const auto& want : cfg.rows) {
    const bool found = std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return rowLabel(r) == want; });
    if (!found) throw ConfigError(experiment.string() + ": the sweep names no row '" + want + "' of this experiment");
  }
  if (rows.empty()) throw ConfigError(experiment.string() + ": no rows to sweep");
  return rows;
}

// The grid's combinations, then the list.
std::vector<SweepVariant> expandVariants(const SweepConfig& cfg) {
  std::vector<SweepVariant> variants;
  std::vector<std::pair<std::string, std::vector<std::string>>> axes(cfg.grid.begin(), cfg.grid.end());
  checkSweepSize(cfg, "sweep");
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
  return variants;
}

// The variant's planner for each row (<dir>/planner_<row>.yaml), the rows pointing at them.
std::vector<RowConfig> variantRows(const std::vector<RowConfig>& rows, const SweepVariant& v, const fs::path& config_dir) {
  std::vector<RowConfig> out;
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
    out.push_back(r);
  }
  return out;
}

// A closed-loop experiment's paths made absolute, so that its copy in a variant's folder finds them.
ClosedLoopExperimentConfig anchored(ClosedLoopExperimentConfig exp, const fs::path& dir) {
  const auto abs = [&](const std::string& p) { return fs::absolute(besideConfigOrGiven(dir, p)).string(); };
  for (auto& s : exp.scenarios) s = abs(s);
  exp.scoring = abs(exp.scoring);
  if (exp.params.visibility.any()) exp.params.visibility.sensor_rig = fs::absolute(resolveConfigPath(exp.params.visibility.sensor_rig, dir)).string();
  exp.open_loop_summary.clear();  // a variant's rows are not the open-loop run's
  return exp;
}

// The experiment's pairs whose rows a variant keeps (a variant may hold a few of the rows).
std::vector<RowPair> pairsOfRows(const std::vector<RowPair>& pairs, const std::vector<RowConfig>& rows) {
  std::vector<std::string> labels;
  for (const auto& r : rows) labels.push_back(rowLabel(r));
  return pairsAmong(pairs, labels);
}

fs::path experimentPath(const SweepConfig& cfg, const fs::path& config_dir) {
  fs::path p = cfg.experiment;
  if (!p.is_absolute() && !fs::exists(p)) p = config_dir / p;
  return p;
}

}  // namespace

bool isClosedLoopExperiment(const fs::path& experiment) {
  const YAML::Node root = parseYamlFile(experiment);
  return root.IsMap() && root["scenarios"];
}

std::vector<SweepVariant> prepareSweep(const SweepConfig& cfg, const fs::path& config_dir, const fs::path& out) {
  const fs::path experiment_path = experimentPath(cfg, config_dir);
  const bool closed = isClosedLoopExperiment(experiment_path);
  if (closed && cfg.max_samples > 0) throw ConfigError(experiment_path.string() + ": max_samples is for open-loop experiments");
  if (!closed && cfg.scenario_seed) throw ConfigError(experiment_path.string() + ": scenario_seed (--seed) is for closed-loop experiments");
  std::optional<OpenLoopConfig> open_base;
  std::optional<ClosedLoopExperimentConfig> closed_base;
  if (closed) closed_base = anchored(loadYamlFile<ClosedLoopExperimentConfig>(experiment_path), experiment_path.parent_path());
  else open_base = loadYamlFile<OpenLoopConfig>(experiment_path);
  const std::vector<RowConfig> rows = sweptRows(closed ? closed_base->rows : open_base->rows, cfg, experiment_path);

  std::vector<SweepVariant> variants = expandVariants(cfg);
  for (std::size_t i = 0; i < variants.size(); ++i) {
    SweepVariant& v = variants[i];
    v.slug = fmt::format("{:02d}_{}", i, slugOf(v.name)).substr(0, 80);
    v.dir = out / v.slug;
    v.closed_loop = closed;
    v.experiment_file = v.dir / "experiment.yaml";
    fs::create_directories(v.dir);
    if (closed) {
      ClosedLoopExperimentConfig exp = *closed_base;
      exp.rows = variantRows(rows, v, config_dir);
      exp.paired = pairsOfRows(exp.paired, exp.rows);
      saveYamlFile(toYaml(exp), v.experiment_file);
      continue;
    }
    OpenLoopConfig exp = *open_base;
    if (cfg.max_samples > 0) exp.max_samples = cfg.max_samples;
    exp.export_dir.clear();
    exp.report.compare.clear();
    exp.report.snapshots = 0;
    exp.rows = variantRows(rows, v, config_dir);
    exp.paired = pairsOfRows(exp.paired, exp.rows);
    exp.sections.clear();  // captions of the full experiment's rows; a variant holds a few of them
    saveYamlFile(toYaml(exp), v.experiment_file);
  }
  return variants;
}

namespace {

const std::array<Rgb, 6> kPalette = {Rgb{40, 90, 200}, Rgb{220, 110, 40}, Rgb{40, 160, 80},
                                     Rgb{180, 50, 160}, Rgb{120, 120, 120}, Rgb{200, 40, 40}};

std::string ciText(const nlohmann::json& ci) {
  return ci.is_array() && ci.size() == 2 && ci[0].is_number() ? fmt::format(" [{:.3f}, {:.3f}]", ci[0].get<double>(), ci[1].get<double>())
                                                               : std::string();
}

// Closed-loop variants: per (variant, row) the score, progress and at-fault collisions over the
// scenarios; the plot puts the share of episodes with an at-fault collision against the score.
std::string summarizeClosedLoopSweep(const std::vector<SweepVariant>& variants, const fs::path& out) {
  std::string md = "| variant | row | episodes | score | progress vs expert | route completion | at-fault episodes |\n"
                   "|---|---|---|---|---|---|---|\n";
  nlohmann::ordered_json js = nlohmann::ordered_json::array();
  std::vector<ScatterPoint> points;
  std::map<std::string, Rgb> colors;
  for (const auto& v : variants) {
    const fs::path summary = v.dir / "summary.json";
    if (!fs::exists(summary)) {
      md += fmt::format("| {} | missing: no {} (the variant did not finish) ||||||\n", v.name, summary.string());
      continue;
    }
    for (const auto& r : readJsonFile(summary)) {
      const std::string row = r["row"];
      const int n = r["episodes"];
      if (n == 0) {
        md += fmt::format("| {} | {} | missing: {} |||||\n", v.name, row, r.value("missing", std::string()));
        continue;
      }
      const double score = r["score"], progress = r["progress_ratio"], completion = r["route_completion"];
      const int at_fault = r["at_fault_episodes"];
      md += fmt::format("| {} | {} | {} | {:.3f}{} | {:.3f}{} | {:.3f} | {} |\n", v.name, row, n, score, ciText(r["score_ci"]),
                        progress, ciText(r["progress_ratio_ci"]), completion, at_fault);
      js.push_back({{"variant", v.name}, {"set", v.set}, {"row", row}, {"episodes", n}, {"score", score},
                    {"progress_ratio", progress}, {"route_completion", completion}, {"at_fault_episodes", at_fault},
                    {"failed", r["failed"]}, {"dir", v.dir.string()}});
      if (!colors.count(row)) colors[row] = kPalette[colors.size() % kPalette.size()];
      points.push_back({v.name, score, 100.0 * at_fault / n, colors[row], row});
    }
  }
  writeFileAtomically(out / "sweep.md", md);
  writeJsonFile(out / "sweep.json", js, 1);
  writePng(out / "sweep.png", scatterPlot("Sweep: episodes with an at-fault collision vs score (a point per variant and row)",
                                          "closed-loop score", "at-fault episodes (%)", points));
  return md;
}

}  // namespace

std::string summarizeSweep(const std::vector<SweepVariant>& variants, const fs::path& out) {
  if (!variants.empty() && variants.front().closed_loop) return summarizeClosedLoopSweep(variants, out);
  std::string md =
      "| variant | row | samples | L2 3s (m) | Col 3s % | Col-occ 3s % |\n|---|---|---|---|---|---|\n";
  nlohmann::ordered_json js = nlohmann::ordered_json::array();
  std::vector<ScatterPoint> points;
  std::map<std::string, Rgb> colors;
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
      if (!colors.count(row)) colors[row] = kPalette[colors.size() % kPalette.size()];
      points.push_back({v.name, l2, 100 * (std::isnan(col_occ) ? col : col_occ), colors[row], row});
    }
  }
  writeFileAtomically(out / "sweep.md", md);
  writeJsonFile(out / "sweep.json", js, 1);
  writePng(out / "sweep.png", scatterPlot("Sweep: occupancy-based collision vs L2 at 3 s (a point per variant and row)",
                                          "L2 at 3 s (m)", "collision at 3 s (%)", points));
  return md;
}

void checkSweepSize(const SweepConfig& cfg, const std::string& source) {
  std::size_t product = cfg.grid.empty() ? 0 : 1;
  std::vector<std::string> parts;
  for (const auto& [key, values] : cfg.grid) {
    parts.push_back(fmt::format("{} ({} values)", key, values.size()));
    const std::size_t n = values.size();
    product = (n != 0 && product > kMaxSweepVariants / n) ? kMaxSweepVariants + 1 : product * n;
  }
  const std::size_t listed = cfg.list.size();
  if (product + listed <= kMaxSweepVariants) return;
  const std::string total = product > kMaxSweepVariants ? fmt::format("more than {}", kMaxSweepVariants)
                                                        : std::to_string(product + listed);
  throw ConfigError(fmt::format("{}: grid {}{} = {} variants; at most {} (fewer values in those keys)",
                                source, fmt::join(parts, " x "),
                                listed ? fmt::format(" + list ({})", listed) : "", total, kMaxSweepVariants));
}

}  // namespace occloop
