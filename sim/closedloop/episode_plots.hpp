#pragma once
// The pictures of an episode from its stored time series (episodes/<scenario>/<row>.jsonl): speed,
// longitudinal acceleration and the distance to the nearest actor over time, collisions marked, in
// one PNG beside the series, and the top-down strip and video of sim/closedloop/episode_bev.
// `occloop render-episode DIR` redraws them for every series in DIR.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace occloop {

// Writes `png` from the episode's lines (one per step, as the runner writes them).
void writeEpisodePlots(const std::vector<nlohmann::json>& series, const std::string& title, const std::filesystem::path& png);

// Every picture of an episode beside its series file <row>.jsonl: <row>.png (the plots),
// <row>.bev.png (the key moments from above) and <row>.mp4 (the video, where ffmpeg is on PATH;
// a warning once per process where it is not).
void writeEpisodePictures(const std::vector<nlohmann::json>& series, const std::string& title,
                          const std::filesystem::path& series_file);

// Redraws the pictures of every episodes/**/*.jsonl under `dir`; returns how many were drawn.
// Throws FormatError naming the file and line for a line that is not JSON.
int renderEpisodes(const std::filesystem::path& dir);

}  // namespace occloop
