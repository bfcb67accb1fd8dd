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

std::vector<PairedDifference> pairedDifferences(const std::vector<nlohmann::json>& lines,
                                                const std::vector<std::string>& rows, const std::string& reference,
                                                const std::set<std::string>& wanted, int bootstrap, std::uint64_t seed) {
  const auto base = scoresByScenario(lines, reference, wanted);
  std::vector<PairedDifference> out;
  for (const auto& row : rows) {
    if (row == reference) continue;
    std::map<std::string, std::vector<double>> diff;
    for (const auto& [sc, score] : scoresByScenario(lines, row, wanted)) {
      const auto b = base.find(sc);
      if (b != base.end()) diff[sc].push_back(score - b->second);
    }
    PairedDifference d{row, reference, static_cast<int>(diff.size()), bootstrapMean(diff, bootstrap, seed)};
    out.push_back(d);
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

std::string comparisonMarkdown(const std::vector<PairedDifference>& paired, const std::vector<RankAgreement>& ranks) {
  std::string md;
  if (!paired.empty()) {
    md += fmt::format("## Paired differences (score, row - {}, same scenarios)\n\n| row | scenarios | score difference |\n|---|---|---|\n",
                      paired.front().versus);
    for (const auto& p : paired) {
      md += p.scenarios == 0 ? fmt::format("| {} | 0 | - |\n", p.row)
                             : fmt::format("| {} | {} | {:+.3f} [{:+.3f}, {:+.3f}] |\n", p.row, p.scenarios, p.score.mean,
                                           p.score.ci[0], p.score.ci[1]);
    }
    md += "\n";
  }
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
