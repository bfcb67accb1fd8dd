#include "sim/traffic/scenario_generation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <tuple>
#include <pugixml.hpp>
#include <sstream>

#include "core/process/external_tool.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "sim/traffic/sumo_environment.hpp"

namespace occloop {
namespace fs = std::filesystem;

void runTool(const std::string& command, const fs::path& log, const std::string& what) {
  ensureSumoHome();
  runExternalTool(command, log, what);
}

void generateNet(const NetGenerationParams& p, const fs::path& net_file, const std::string& junction_type) {
  if (net_file.has_parent_path()) fs::create_directories(net_file.parent_path());
  std::string cmd = shellQuote(sumoBinary("netgenerate").string());
  if (p.kind == "grid") {
    cmd += fmt::format(" --grid --grid.number {} --grid.length {}", p.grid_number, p.grid_length);
  } else if (p.kind == "spider") {
    cmd += fmt::format(" --spider --spider.arm-number {} --spider.circle-number {} --spider.space-radius {}",
                       p.spider_arms, p.spider_circles, p.spider_space);
  } else if (p.kind == "rand") {
    cmd += fmt::format(" --rand --rand.iterations {}", p.rand_iterations);
  } else {
    throw std::invalid_argument("generateNet: unknown kind '" + p.kind + "' (known: grid, spider, rand)");
  }
  cmd += fmt::format(" --default.lanenumber {} --default.speed {} --seed {} --no-turnarounds true", p.lanes,
                     p.speed_limit, p.seed);
  if (p.sidewalks) cmd += " --sidewalks.guess true";
  if (p.crossings) cmd += " --crossings.guess true";
  if (!junction_type.empty()) cmd += " --default-junction-type " + junction_type;
  cmd += " -o " + shellQuote(net_file.string());
  runTool(cmd, net_file.string() + ".log", "netgenerate");
}

const std::map<std::string, VehicleTypeDims>& vehicleTypeDims() {
  static const std::map<std::string, VehicleTypeDims> dims = [] {
    std::map<std::string, VehicleTypeDims> out;
    for (const auto& t : actorTypes()) out[t.name] = {t.vclass, t.length, t.width, t.height};
    return out;
  }();
  return dims;
}

namespace {

// A vType element for SUMO (with `probability` inside a distribution; 0: none).
std::string vTypeXml(const std::string& name, const VehicleTypeDims& d, double probability) {
  const std::string p = probability > 0 ? fmt::format(" probability=\"{}\"", probability) : "";
  return fmt::format("<vType id=\"{}\" vClass=\"{}\" length=\"{}\" width=\"{}\" height=\"{}\"{}/>\n", name, d.vclass,
                     d.length, d.width, d.height, p);
}

}  // namespace

VehicleTypeFiles writeVehicleTypes(const std::map<std::string, double>& mix, const fs::path& stem) {
  const auto& dims = vehicleTypeDims();
  // Types with a probability form the distribution "mix"; those without stand alone (scripted
  // actors' types that random traffic does not draw).
  std::ostringstream types, standalone;
  types << "<additional>\n  <vTypeDistribution id=\"mix\">\n";
  standalone << "<additional>\n";
  bool any_drawn = false, any_standalone = false;
  for (const auto& [name, prob] : mix) {
    auto it = dims.find(name);
    if (it == dims.end()) {
      std::string known;
      for (const auto& [n, d] : dims) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument("vehicle_mix: unknown vehicle type '" + name + "' (known: " + known + ")");
    }
    const VehicleTypeDims& d = it->second;
    if (prob > 0) {
      types << "    " << vTypeXml(name, d, prob);
      any_drawn = true;
    } else {
      standalone << "  " << vTypeXml(name, d, 0.0);
      any_standalone = true;
    }
  }
  types << "  </vTypeDistribution>\n</additional>\n";
  standalone << "</additional>\n";
  VehicleTypeFiles files;
  if (any_drawn) {
    files.types = stem.string() + ".types.add.xml";
    std::ofstream(files.types) << types.str();
  }
  if (any_standalone) {
    files.standalone = stem.string() + ".standalone.add.xml";
    std::ofstream(files.standalone) << standalone.str();
  }
  const fs::path ego_file = stem.string() + ".ego.add.xml";
  const VehicleParams& ego = egoVehicle();
  std::ofstream(ego_file) << fmt::format(
      "<additional>\n  <vType id=\"ego\" vClass=\"passenger\" length=\"{}\" width=\"{}\" height=\"{}\" minGap=\"2.0\"/>\n"
      "</additional>\n",
      ego.length, ego.width, ego.height);
  files.ego = ego_file;
  return files;
}

void mergeRouteFiles(const fs::path& routes, const fs::path& extra) {
  pugi::xml_document main, more;
  if (!main.load_file(routes.c_str())) throw std::runtime_error("mergeRouteFiles: cannot parse " + routes.string());
  if (!more.load_file(extra.c_str())) throw std::runtime_error("mergeRouteFiles: cannot parse " + extra.string());
  pugi::xml_node root = main.document_element();
  std::set<std::pair<std::string, std::string>> defined;  // (element, id) of what is not a departure
  std::vector<std::pair<double, pugi::xml_node>> departures;
  for (pugi::xml_node n : root.children()) {
    if (n.attribute("depart")) {
      departures.emplace_back(n.attribute("depart").as_double(), n);
    } else if (n.attribute("id")) {
      defined.emplace(n.name(), n.attribute("id").value());
    }
  }
  std::vector<std::pair<double, pugi::xml_node>> added;
  for (pugi::xml_node n : more.document_element().children()) {
    if (n.type() != pugi::node_element) continue;
    if (n.attribute("depart")) {
      added.emplace_back(n.attribute("depart").as_double(), n);
    } else if (!n.attribute("id") || !defined.count({n.name(), n.attribute("id").value()})) {
      if (departures.empty()) {
        root.append_copy(n);
      } else {
        root.insert_copy_before(n, departures.front().second);
      }
    }
  }
  // Every departure, old and new, in order; the old ones are moved, the new ones copied.
  std::vector<std::tuple<double, int, std::size_t>> order;
  for (std::size_t k = 0; k < departures.size(); ++k) order.emplace_back(departures[k].first, 0, k);
  for (std::size_t k = 0; k < added.size(); ++k) order.emplace_back(added[k].first, 1, k);
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
  for (const auto& [depart, from_extra, k] : order) {
    if (from_extra) {
      root.append_copy(added[k].second);
    } else {
      root.append_move(departures[k].second);
    }
  }
  if (!main.save_file(routes.c_str(), "    ")) throw std::runtime_error("mergeRouteFiles: cannot write " + routes.string());
}

namespace {

// randomTrips.py once more for trips through the given edges (its via weights), merged into the
// vehicles' route file.
void addThroughTraffic(const fs::path& net_file, const TripGenerationParams& p, const ThroughTraffic& through,
                       const fs::path& types_file, const fs::path& vehicles, const fs::path& stem) {
  const std::string prefix = stem.string() + ".through";
  std::string weights = "<edgedata>\n  <interval begin=\"0\" end=\"1e9\">\n";
  for (const auto& e : through.via_edges) weights += fmt::format("    <edge id=\"{}\" value=\"1\"/>\n", e);
  std::ofstream(prefix + ".via.xml") << weights << "  </interval>\n</edgedata>\n";
  const std::string python = "python3 " + shellQuote(sumoTool("randomTrips.py").string());
  runTool(fmt::format("{} -n {} -a {} -o {} -r {} -b {} -e {} -p {} --fringe-factor {} --seed {} --validate "
                      "--weights-prefix {} --intermediate 1 --prefix through --trip-attributes {}",
                      python, shellQuote(net_file.string()), shellQuote(types_file.string()),
                      shellQuote(prefix + ".trips.xml"), shellQuote(prefix + ".rou.xml"), p.begin, p.end, through.period,
                      p.fringe_factor, through.seed, shellQuote(prefix), shellQuote("type=\"mix\"")),
          prefix + ".log", "randomTrips.py (through traffic)");
  mergeRouteFiles(vehicles, prefix + ".rou.xml");
}

}  // namespace

std::vector<fs::path> generateRoutes(const fs::path& net_file, const TripGenerationParams& p, const fs::path& stem,
                                     const ThroughTraffic& through) {
  if (!fs::exists(net_file)) throw std::runtime_error("generateRoutes: net not found: " + net_file.string());
  const std::string python = "python3 " + shellQuote(sumoTool("randomTrips.py").string());
  const VehicleTypeFiles type_files = writeVehicleTypes(p.vehicle_mix, stem);
  if (type_files.types.empty()) throw std::invalid_argument("generateRoutes: vehicle_mix gives no type a probability");
  const fs::path& types_file = type_files.types;
  std::vector<fs::path> out = {type_files.ego};
  if (!type_files.standalone.empty()) out.push_back(type_files.standalone);  // types no trip draws
  const fs::path vehicles = stem.string() + ".rou.xml";
  runTool(fmt::format("{} -n {} -a {} -o {} -r {} -b {} -e {} -p {} --fringe-factor {} --seed {} --validate "
                      "--trip-attributes {}",
                      python, shellQuote(net_file.string()), shellQuote(types_file.string()), shellQuote(stem.string() + ".trips.xml"),
                      shellQuote(vehicles.string()), p.begin, p.end, p.vehicle_period, p.fringe_factor, p.seed,
                      shellQuote("type=\"mix\"")),
          stem.string() + ".trips.log", "randomTrips.py (vehicles)");
  if (through.period > 0 && !through.via_edges.empty()) {
    addThroughTraffic(net_file, p, through, types_file, vehicles, stem);
  }
  out.push_back(vehicles);
  if (p.pedestrians) {
    const fs::path persons = stem.string() + ".ped.rou.xml";
    runTool(fmt::format("{} -n {} -o {} -r {} -b {} -e {} -p {} --seed {} --pedestrians --prefix ped --max-distance 2000",
                        python, shellQuote(net_file.string()), shellQuote(stem.string() + ".ped.trips.xml"),
                        shellQuote(persons.string()), p.begin, p.end, p.pedestrian_period, p.seed + 1),
            stem.string() + ".ped.log", "randomTrips.py (pedestrians)");
    out.push_back(persons);
  }
  return out;
}

fs::path writeActorTypes(const std::set<std::string>& types, const fs::path& routes, const fs::path& stem) {
  const auto& dims = vehicleTypeDims();
  std::string xml = "<additional>\n";
  for (const auto& name : types) {
    const auto it = dims.find(name);
    if (it == dims.end()) throw std::invalid_argument("writeActorTypes: unknown vehicle type '" + name + "'");
    xml += "  " + vTypeXml(name, it->second, 0.0);
  }
  const fs::path file = stem.string() + ".actors.add.xml";
  std::ofstream(file) << xml << "</additional>\n";
  pugi::xml_document doc;
  if (!doc.load_file(routes.c_str())) throw std::runtime_error("writeActorTypes: cannot parse " + routes.string());
  std::vector<pugi::xml_node> defined;
  for (const pugi::xpath_node& n : doc.select_nodes("//vType")) {
    if (types.count(n.node().attribute("id").value())) defined.push_back(n.node());
  }
  for (auto& n : defined) n.parent().remove_child(n);
  if (!defined.empty() && !doc.save_file(routes.c_str(), "    ")) {
    throw std::runtime_error("writeActorTypes: cannot write " + routes.string());
  }
  return file;
}

}  // namespace occloop
