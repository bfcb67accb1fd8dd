#pragma once
// The pictures of an episode from its stored time series (episodes/<scenario>/<row>.jsonl): speed,
// longitudinal acceleration and the distance to the nearest actor over time, collisions marked, in
// one PNG beside the series. `occloop render-episode DIR` redraws them for every series in DIR.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace occloop {

// Writes `png` from the episode's lines (one per step, as the runner writes them).
void writeEpisodePlots(const std::vector<nlohmann::json>& series, const std::string& title, const std::filesystem::path& png);

// Redraws <series>.png for every episodes/**/*.jsonl under `dir`; returns how many were drawn.
// Throws FormatError naming the file and line for a line that is not JSON.
int renderEpisodes(const std::filesystem::path& dir);

}  // namespace occloop
