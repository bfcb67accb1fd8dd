#include "core/config/config_paths.hpp"

#include <stdexcept>

#include "core/config/yaml_config.hpp"  // ConfigError

namespace occloop {

namespace fs = std::filesystem;

fs::path resolveConfigPath(const std::string& p, const fs::path& config_dir) {
  if (fs::path(p).is_absolute() || fs::exists(p)) return p;
  for (fs::path d = fs::absolute(config_dir); !d.empty(); d = d.parent_path()) {
    if (fs::exists(d / p)) return d / p;
    if (d == d.parent_path()) break;
  }
  throw std::runtime_error("file not found: " + p + " (relative to the working directory or " + config_dir.string() +
                           ")");
}

fs::path besideConfigOrGiven(const fs::path& config_dir, const std::string& p) {
  const fs::path q = p;
  if (q.is_absolute()) return q;
  return fs::exists(config_dir / q) ? config_dir / q : q;
}

fs::path referencedFile(const fs::path& config_file, const std::string& key, const std::string& p) {
  const fs::path dir = config_file.parent_path();
  const fs::path file = besideConfigOrGiven(dir, p);
  if (!fs::is_regular_file(file)) {
    throw ConfigError(config_file.string() + ": key '" + key + "': no such file '" + p + "' (looked in " +
                      (dir.empty() ? fs::path(".") : dir).string() + " and the working directory)");
  }
  return file;
}

}  // namespace occloop
