#pragma once
// The open loop's metrics per scene, from its results.jsonl lines (the summary's conventions:
// openloop_summary), for ranking rows against a closed loop that drove the same scenes.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace occloop {

// Per row of `rows` and per scene, the open-loop `metric` of that scene's samples by its
// summary.json key ("l2_m", "collision_stp3", "collision_occupancy": the mean over the horizons);
// NaN where the row has no such value there.
std::map<std::string, std::map<std::string, double>> openLoopMetricByScene(const std::vector<nlohmann::json>& lines,
                                                                           const std::vector<std::string>& rows,
                                                                           const std::string& metric);

}  // namespace occloop
