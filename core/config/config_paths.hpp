#pragma once
// Where a file that a config names lives: configs name project files (configs/sensors/...,
// ../scoring/...) that may be relative to the working directory, to the config's own folder, or
// to one of that folder's parents (the project root, from anywhere below it).

#include <filesystem>
#include <string>

namespace occloop {

// `p` as given when absolute or present relative to the working directory, else the first of
// config_dir, its parent, ... that holds it. Throws std::runtime_error naming `p` and
// `config_dir` when none does.
std::filesystem::path resolveConfigPath(const std::string& p, const std::filesystem::path& config_dir);

// `p` beside the config (config_dir / p) where that exists, else as given: how an experiment
// names its scenarios and scoring file.
std::filesystem::path besideConfigOrGiven(const std::filesystem::path& config_dir, const std::string& p);
// besideConfigOrGiven(config_file's folder, p) for the file a config's `key` names, which must be a
// regular file: otherwise a ConfigError "<config_file>: key '<key>': no such file '<p>' ...".
std::filesystem::path referencedFile(const std::filesystem::path& config_file, const std::string& key,
                                     const std::string& p);

}  // namespace occloop
