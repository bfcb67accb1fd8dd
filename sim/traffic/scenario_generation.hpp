#pragma once
// SUMO scenarios made at run time: nets from netgenerate (grid, spider, random) and routes from
// randomTrips.py, both seeded, so the same parameters give the same files.

#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "sim/world/actor_types.hpp"

namespace occloop {

struct NetGenerationParams {
  std::string kind = "grid";  // grid | spider | rand
  int grid_number = 4;        // grid: junctions per side
  double grid_length = 150;   // grid: edge length (m)
  int spider_arms = 6;
  int spider_circles = 4;
  double spider_space = 80;
  int rand_iterations = 60;
  int lanes = 2;
  double speed_limit = 13.89;  // m/s
  bool sidewalks = true;       // --sidewalks.guess
  bool crossings = true;       // --crossings.guess
  std::uint64_t seed = 1;
  template <class A>
  void visit(A& a) {
    a.oneOf("kind", kind, {"grid", "spider", "rand"});
    a("grid_number", grid_number, Domain::closed(2, 100));
    a("grid_length", grid_length, Domain::closed(10, 10000));
    a("spider_arms", spider_arms, Domain::closed(3, 100));
    a("spider_circles", spider_circles, Domain::closed(1, 100));
    a("spider_space", spider_space, Domain::closed(10, 10000));
    a("rand_iterations", rand_iterations, Domain::closed(1, 100000));
    a("lanes", lanes, Domain::closed(1, 10));
    a("speed_limit", speed_limit, Domain::openClosed(0, 100));
    a("sidewalks", sidewalks);
    a("crossings", crossings);
    a("seed", seed);
  }
};

struct TripGenerationParams {
  double begin = 0;
  double end = 300;              // s
  double vehicle_period = 1.0;   // s between departures
  bool pedestrians = true;       // person trips (needs sidewalks)
  double pedestrian_period = 2.0;
  double fringe_factor = 5.0;
  // Vehicle types by probability (the table's shares by default, sim/world/actor_types.hpp).
  std::map<std::string, double> vehicle_mix = defaultVehicleMix();
  std::uint64_t seed = 1;
  template <class A>
  void visit(A& a) {
    a("vehicle_mix", vehicle_mix, Domain::nonNegative());
    a("begin", begin, Domain::nonNegative());
    a("end", end, Domain::nonNegative());
    a("vehicle_period", vehicle_period, Domain::closed(0.01, 100000));
    a("pedestrians", pedestrians);
    a("pedestrian_period", pedestrian_period, Domain::closed(0.01, 100000));
    a("fringe_factor", fringe_factor, Domain::nonNegative());
    a("seed", seed);
  }
};

// A vehicle type's SUMO class and full extent (m): what SUMO's vType and the world's shapes use,
// from the table of sim/world/actor_types.hpp.
struct VehicleTypeDims {
  const char* vclass;
  double length, width, height;
};
const std::map<std::string, VehicleTypeDims>& vehicleTypeDims();

// Runs netgenerate; throws std::runtime_error with the tool's output when it fails.
// `junction_type` is netgenerate's --default-junction-type ("" leaves its default; "traffic_light"
// puts a signal with SUMO's default programme at every junction).
void generateNet(const NetGenerationParams& params, const std::filesystem::path& net_file,
                 const std::string& junction_type = "");
// The vehicle types of a mix: <stem>.types.add.xml, a vTypeDistribution "mix" of the types with a
// probability (each type addressable by its id too); <stem>.standalone.add.xml, the types given
// probability 0 as plain vTypes (scripted actors' types random traffic does not draw); and the
// ego's type as <stem>.ego.add.xml (sized by configs/vehicle). A file with no type is not written
// (its path stays empty). Throws std::invalid_argument for an unknown type.
struct VehicleTypeFiles {
  std::filesystem::path types, standalone, ego;
};
VehicleTypeFiles writeVehicleTypes(const std::map<std::string, double>& mix, const std::filesystem::path& stem);

// Trips that pass through chosen edges (a route the ego drives, say): randomTrips.py with those
// edges as its only way points, one per trip, drawn by their own seed. None with a period of 0.
struct ThroughTraffic {
  std::vector<std::string> via_edges;
  double period = 0.0;  // s between departures
  std::uint64_t seed = 1;
};

// Runs randomTrips.py (and duarouter through it) for vehicles of the configured mix, and again for
// pedestrians when asked. Returns the files to load, in order: <stem>.ego.add.xml (the ego's vType
// "ego", sized by configs/vehicle), <stem>.standalone.add.xml where the mix has types of
// probability 0, <stem>.rou.xml and, with pedestrians, <stem>.ped.rou.xml. Through traffic, where
// asked, is routed the same way and merged into <stem>.rou.xml in order of departure (SUMO reads
// a route file in that order).
std::vector<std::filesystem::path> generateRoutes(const std::filesystem::path& net_file, const TripGenerationParams& params,
                                                  const std::filesystem::path& stem, const ThroughTraffic& through = {});

// Moves the vehicles of `extra` (a duarouter output) into `routes`, every element with a departure
// in order of departure (stable: `routes`' first on a tie); types and routes that `routes` defines
// already are not copied again. Throws naming a file that cannot be read or written.
void mergeRouteFiles(const std::filesystem::path& routes, const std::filesystem::path& extra);

// The vehicle types that scripted actors name, for SUMO to load at its start beside random traffic:
// SUMO reads route files as the simulation goes, and duarouter defines a type where a trip first
// uses it, so an actor inserted at the start could not name it. Writes <stem>.actors.add.xml (an
// additional file) and removes these types' definitions from `routes` (duarouter's output), so
// that each is defined once.
std::filesystem::path writeActorTypes(const std::set<std::string>& types, const std::filesystem::path& routes,
                                      const std::filesystem::path& stem);

// Runs a command line, its output to `log`; throws naming the command and the log's tail on failure.
void runTool(const std::string& command, const std::filesystem::path& log, const std::string& what);

}  // namespace occloop
