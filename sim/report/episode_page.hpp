#pragma once
// One closed-loop episode's page: its metrics, video, BEV key moments and plots (copied into the
// site), time series of the ego's state and the cost breakdown of each replan from its per-step
// lines (episodes/<folder>/<row>.jsonl).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/report/site_writer.hpp"

namespace occloop::report {

struct EpisodeRef {
  std::filesystem::path files;  // the episode's files without extension: <run>/episodes/<folder>/<row>
  nlohmann::json line;          // its results line (score, multipliers, ...)
  std::string title;            // "scenario / row (seed s)"
  std::string page;             // where its page goes in the site
  std::string run_page;         // the page of its run, for the way back
  std::vector<std::pair<std::string, std::string>> siblings;  // (row, page) of the same episode's other rows
};

// The episode folder of a closed-loop results line in `run_dir`: episodes/<scenario>, or
// episodes/<the episode's folder name> (the closed loop on logs); "" when neither holds its files.
std::filesystem::path episodeFolder(const std::filesystem::path& run_dir, const nlohmann::json& line);

void writeEpisodePage(SiteWriter& site, const EpisodeRef& episode);

}  // namespace occloop::report
