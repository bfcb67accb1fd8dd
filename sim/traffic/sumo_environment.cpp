#include "sim/traffic/sumo_environment.hpp"

#include <cstdlib>
#include <stdexcept>

#include "sim/traffic/sumo_module.hpp"

namespace occloop {
namespace fs = std::filesystem;

fs::path ensureSumoHome() {
  const char* home = std::getenv("SUMO_HOME");
  if (home && *home) return home;
  const fs::path fallback = "/usr/share/sumo";
  if (!fs::exists(fallback / "tools")) {
    throw std::runtime_error("SUMO not found: SUMO_HOME is unset and " + fallback.string() +
                             "/tools does not exist (install the Debian packages sumo and sumo-tools)");
  }
  setenv("SUMO_HOME", fallback.c_str(), 0);
  return fallback;
}

fs::path sumoBinary(const std::string& name) {
  if (const char* path = std::getenv("PATH")) {
    std::string p = path;
    std::size_t start = 0;
    while (start <= p.size()) {
      const std::size_t end = p.find(':', start);
      const fs::path dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!dir.empty() && fs::exists(dir / name)) return dir / name;
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  if (fs::exists(fs::path("/usr/bin") / name)) return fs::path("/usr/bin") / name;
  throw std::runtime_error("SUMO program '" + name + "' not found on PATH or in /usr/bin (install the Debian package sumo)");
}

fs::path sumoTool(const std::string& name) {
  const fs::path p = ensureSumoHome() / "tools" / name;
  if (!fs::exists(p)) throw std::runtime_error("SUMO tool not found: " + p.string() + " (install sumo-tools)");
  return p;
}

std::string libsumoVersion() { return sumoModule().version(); }

}  // namespace occloop
