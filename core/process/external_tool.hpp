#pragma once
// Running the external programs the project drives (SUMO's netgenerate and randomTrips.py, ffmpeg):
// shell quoting, finding a program on PATH, and a run whose output goes to a log that a failure
// quotes.

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

namespace occloop {

// Single-quotes a word for the shell.
std::string shellQuote(const std::string& word);

// The program's path on $PATH; empty when it is not there.
std::filesystem::path findOnPath(const std::string& program);

// Runs `command` through the shell with stdout and stderr into `log`. Throws std::runtime_error
// naming `what`, the exit code, the command and the log's last 2000 characters when it fails.
void runExternalTool(const std::string& command, const std::filesystem::path& log, const std::string& what);
// The same with `feed` writing the program's standard input (e.g. raw video frames to ffmpeg).
void runExternalTool(const std::string& command, const std::filesystem::path& log, const std::string& what,
                     const std::function<void(std::FILE*)>& feed);

}  // namespace occloop
