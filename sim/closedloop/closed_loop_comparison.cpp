#include "sim/closedloop/closed_loop_comparison.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

namespace occloop {
namespace {

// Mean score per scenario of one row.
std::map<std::string, double> scoresByScenario(const std::vector<nlohmann::json>& lines, const std::string& row,
                                               const std::set<std::string>& wanted) {
  std::map<std::string, std::pair<double, int>> sum;
  for (const auto& j : lines) {
    if (j.value("row", "") != row || !wanted.count(j.value("episode", ""))) continue;
    auto& s = sum[j["scenario"].get<std::string>()];
    s.first += j["score"].get<double>();
    ++s.second;
  }
  std::map<std::string, double> out;
  for (const auto& [sc, s] : sum) out[sc] = s.first / s.second;
  return out;
}

std::vector<double> averageRanks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = 0.5 * (i + j) + 1.0;
    i = j + 1;
  }
  return rank;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : NAN;
}

// A metric of a summary row as one number: itself, or the mean over its horizons.
std::optional<double> metricValue(const nlohmann::json& row, const std::string& key) {
  if (!row.contains(key)) return std::nullopt;
  const auto& v = row[key];
  if (v.is_number()) return v.get<double>();
  if (!v.is_array() || v.empty()) return std::nullopt;
  double s = 0;
  for (const auto& x : v) {
    if (!x.is_number()) return std::nullopt;
    s += x.get<double>();
  }
  return s / v.size();
}

}  // namespace

std::vector<ScorePairedDifference> pairedDifferences(const std::vector<nlohmann::json>& lines,
                                                const std::vector<RowPair>& pairs,
                                                const std::set<std::string>& wanted, int bootstrap, std::uint64_t seed) {
  std::vector<ScorePairedDifference> out;
  for (const RowPair& pair : pairs) {
    const auto base = scoresByScenario(lines, pair.versus, wanted);
    std::map<std::string, std::vector<double>> diff;
    for (const auto& [sc, score] : scoresByScenario(lines, pair.row, wanted)) {
      const auto b = base.find(sc);
      if (b != base.end()) diff[sc].push_back(score - b->second);
    }
    out.push_back({pair.row, pair.versus, static_cast<int>(diff.size()), bootstrapMean(diff, bootstrap, seed)});
  }
  return out;
}

double spearmanRho(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return NAN;
  return pearson(averageRanks(a), averageRanks(b));
}

double kendallTauB(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return NAN;
  double concordant = 0, discordant = 0, ties_a = 0, ties_b = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      const double da = a[i] - a[j], db = b[i] - b[j];
      if (da == 0 && db == 0) continue;
      if (da == 0) {
        ++ties_a;
      } else if (db == 0) {
        ++ties_b;
      } else {
        (da * db > 0 ? concordant : discordant) += 1;
      }
    }
  }
  const double n0 = concordant + discordant;
  const double denom = std::sqrt((n0 + ties_a) * (n0 + ties_b));
  return denom > 0 ? (concordant - discordant) / denom : NAN;
}

std::vector<RankAgreement> openClosedAgreement(const nlohmann::json& open_summary,
                                               const std::vector<std::pair<std::string, double>>& closed_scores) {
  std::vector<RankAgreement> out;
  if (!open_summary.is_array()) return out;
  for (const char* metric : {"l2_m", "collision_stp3", "collision_occupancy"}) {
    RankAgreement r;
    r.open_metric = metric;
    std::vector<double> open, closed;
    for (const auto& [name, score] : closed_scores) {
      for (const auto& row : open_summary) {
        if (row.value("row", "") != name || !std::isfinite(score)) continue;
        const auto v = metricValue(row, metric);
        if (!v || !std::isfinite(*v)) continue;
        r.rows.push_back(name);
        open.push_back(-*v);  // lower is better in the open loop: negate so that both rank "better" high
        closed.push_back(score);
      }
    }
    r.spearman = spearmanRho(open, closed);
    r.kendall = kendallTauB(open, closed);
    out.push_back(r);
  }
  return out;
}

namespace {

// A summary row's metric at its last horizon (a list) or itself (a number).
std::optional<double> lastHorizon(const nlohmann::json& row, const char* key) {
  if (!row.contains(key)) return std::nullopt;
  const auto& v = row[key];
  if (v.is_number()) return v.get<double>();
  if (v.is_array() && !v.empty() && v.back().is_number()) return v.back().get<double>();
  return std::nullopt;
}

const nlohmann::json* rowNamed(const nlohmann::json& summary, const std::string& name) {
  if (!summary.is_array()) return nullptr;
  for (const auto& r : summary) {
    if (r.is_object() && r.value("row", "") == name) return &r;
  }
  return nullptr;
}

std::string cell(const std::optional<double>& v, const char* format) {
  return v && std::isfinite(*v) ? fmt::format(fmt::runtime(format), *v) : std::string("-");
}

}  // namespace

std::vector<JoinedRow> joinMeasurements(const std::vector<std::pair<std::string, std::optional<IntervalEstimate>>>& scores,
                                        const nlohmann::json& open_summary, const nlohmann::json& other_summary) {
  std::vector<JoinedRow> out;
  for (const auto& [name, score] : scores) {
    JoinedRow j;
    j.row = name;
    j.score = score;
    if (const nlohmann::json* o = rowNamed(open_summary, name); o && o->value("samples", 0) > 0) {
      j.l2_m = lastHorizon(*o, "l2_m");
      j.collision = lastHorizon(*o, "collision_stp3");
      j.collision_occupancy = lastHorizon(*o, "collision_occupancy");
    }
    if (const nlohmann::json* o = rowNamed(other_summary, name); o && o->value("episodes", 0) > 0) {
      j.other_score = lastHorizon(*o, "score");
    }
    out.push_back(j);
  }
  return out;
}

void addScoresOnOpenSamples(std::vector<JoinedRow>& rows, const std::vector<nlohmann::json>& lines,
                            const std::set<std::string>& wanted, const std::vector<nlohmann::json>& open_lines) {
  std::map<std::string, std::set<std::string>> open_samples;  // row -> samples
  for (const auto& l : open_lines) {
    if (l.contains("row") && l.contains("sample") && l["sample"].is_string()) {
      open_samples[l["row"].get<std::string>()].insert(l["sample"].get<std::string>());
    }
  }
  for (auto& r : rows) {
    const auto samples = open_samples.find(r.row);
    if (samples == open_samples.end()) continue;
    double sum = 0.0;
    int n = 0;
    for (const auto& l : lines) {
      if (l.value("row", "") != r.row || !wanted.count(l.value("episode", "")) || !l.contains("sample") ||
          !l["sample"].is_string() || !samples->second.count(l["sample"].get<std::string>()) || !l["score"].is_number()) {
        continue;
      }
      sum += l["score"].get<double>();
      ++n;
    }
    if (n > 0) {
      r.score_on_open_samples = sum / n;
      r.open_samples_scored = n;
    }
  }
}

std::string joinedMarkdown(const std::vector<JoinedRow>& rows, const std::string& score_name,
                           const std::string& other_name, bool with_open, bool with_other) {
  std::string md = "## The loops side by side\n\n| row |";
  if (with_open) md += " L2 (m) | Col % | Col-occ % |";
  const bool same = std::any_of(rows.begin(), rows.end(), [](const JoinedRow& r) { return r.open_samples_scored > 0; });
  md += " " + score_name + " |";
  if (same) md += " " + score_name + " on the open loop's samples (n) |";
  if (with_other) md += " " + other_name + " |";
  md += "\n|---|";
  md += std::string(with_open ? "---|---|---|" : "") + "---|" + (same ? "---|" : "") + (with_other ? "---|" : "") + "\n";
  for (const auto& r : rows) {
    md += "| " + r.row + " |";
    if (with_open) {
      const auto pct = [](const std::optional<double>& v) { return v ? std::optional<double>(*v * 100) : v; };
      md += " " + cell(r.l2_m, "{:.2f}") + " | " + cell(pct(r.collision), "{:.2f}") + " | " +
            cell(pct(r.collision_occupancy), "{:.2f}") + " |";
    }
    md += r.score ? fmt::format(" {:.3f} [{:.3f}, {:.3f}] |", r.score->mean, r.score->ci[0], r.score->ci[1]) : " - |";
    if (same) {
      md += r.score_on_open_samples ? fmt::format(" {:.3f} ({}) |", *r.score_on_open_samples, r.open_samples_scored)
                                    : std::string(" - |");
    }
    if (with_other) md += " " + cell(r.other_score, "{:.3f}") + " |";
    md += "\n";
  }
  if (with_open) {
    md += "\nL2, Col and Col-occ: the open loop's summary at its last horizon (3 s by default), over every sample "
          "of its split; the scores: the episodes of each run. -: the summary has no such row.\n";
  }
  return md;
}

nlohmann::ordered_json joinedJson(const std::vector<JoinedRow>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  const auto value = [](const std::optional<double>& v) { return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(); };
  for (const auto& r : rows) {
    out.push_back({{"row", r.row}, {"l2_3s_m", value(r.l2_m)}, {"collision_3s", value(r.collision)},
                   {"collision_occupancy_3s", value(r.collision_occupancy)},
                   {"score", r.score ? nlohmann::ordered_json(r.score->mean) : nlohmann::ordered_json()},
                   {"score_ci", r.score ? nlohmann::ordered_json(r.score->ci) : nlohmann::ordered_json()},
                   {"other_score", value(r.other_score)}, {"score_on_open_samples", value(r.score_on_open_samples)},
                   {"open_samples_scored", r.open_samples_scored}});
  }
  return out;
}

std::string pairedMarkdown(const std::vector<ScorePairedDifference>& paired) {
  const bool one_reference = std::all_of(paired.begin(), paired.end(), [&](const auto& p) { return p.versus == paired.front().versus; });
  std::string md = one_reference
                       ? fmt::format("## Paired differences (score, row - {}, same scenarios)\n\n| row | scenarios | score "
                                     "difference |\n|---|---|---|\n", paired.front().versus)
                       : "## Paired differences (score, row - versus, same scenarios)\n\n| row | versus | scenarios | score "
                         "difference |\n|---|---|---|---|\n";
  for (const auto& p : paired) {
    md += one_reference ? fmt::format("| {} |", p.row) : fmt::format("| {} | {} |", p.row, p.versus);
    md += p.scenarios == 0 ? " 0 | - |\n"
                           : fmt::format(" {} | {:+.3f} [{:+.3f}, {:+.3f}] |\n", p.scenarios, p.score.mean, p.score.ci[0], p.score.ci[1]);
  }
  return md + "\n";
}

std::string comparisonMarkdown(const std::vector<ScorePairedDifference>& paired, const std::vector<RankAgreement>& ranks) {
  std::string md;
  if (!paired.empty()) md += pairedMarkdown(paired);
  if (!ranks.empty()) {
    md += "## Does the open loop predict the closed loop?\n\nRank agreement of the rows found in both (open-loop "
          "metric: lower is better, mean over its horizons; closed loop: the score). 1: the same order, -1: reversed.\n\n"
          "| open-loop metric | rows | Spearman rho | Kendall tau-b |\n|---|---|---|---|\n";
    const bool scenes = std::any_of(ranks.begin(), ranks.end(), [](const RankAgreement& r) { return r.scenes > 0; });
    if (scenes) {  // the same scenes in both loops: the interval from resampling them
      md.replace(md.rfind("|---|---|---|---|\n"), 18, "|---|---|---|---|---|\n");
      md.insert(md.rfind(" |\n|---|"), " | Spearman over the scenes [95%]");
    }
    for (const auto& r : ranks) {
      md += fmt::format("| {} | {} | {:.2f} | {:.2f} |", r.open_metric, r.rows.size(), r.spearman, r.kendall);
      if (scenes) {
        md += r.scenes > 0 ? fmt::format(" {:.2f} [{:.2f}, {:.2f}] ({} scenes) |", r.spearman_over_scenes.mean,
                                         r.spearman_over_scenes.ci[0], r.spearman_over_scenes.ci[1], r.scenes)
                           : " - |";
      }
      md += "\n";
    }
    md += "\nWith a handful of rows and scenarios these are indications, not tests.\n";
  }
  return md;
}

}  // namespace occloop
