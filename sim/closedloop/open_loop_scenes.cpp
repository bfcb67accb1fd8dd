#include "sim/closedloop/open_loop_scenes.hpp"

#include <set>

#include "sim/openloop/openloop_summary.hpp"

namespace occloop {

std::map<std::string, std::map<std::string, double>> openLoopMetricByScene(const std::vector<nlohmann::json>& lines,
                                                                           const std::vector<std::string>& rows,
                                                                           const std::string& metric) {
  std::map<std::string, std::set<std::string>> samples_of_scene;
  for (const auto& j : lines) {
    if (j.is_object()) samples_of_scene[j.value("scene", "")].insert(j.value("sample", ""));
  }
  std::map<std::string, std::map<std::string, double>> out;
  for (const auto& row : rows) {
    for (const auto& [scene, samples] : samples_of_scene) {
      const OpenLoopSummaryRow r = summarizeRow(row, lines, samples, "", SummaryOptions{0, 0});
      const HorizonMetric& m = metric == "l2_m" ? r.l2 : metric == "collision_stp3" ? r.col : r.col_occ;
      const auto v = m.means();
      out[row][scene] = (v[0] + v[1] + v[2]) / 3.0;
    }
  }
  return out;
}

}  // namespace occloop
