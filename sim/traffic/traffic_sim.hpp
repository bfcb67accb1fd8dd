#pragma once
// SUMO traffic in-process (libsumo), behind one class that owns the simulation's lifetime. The
// class is an interface: libsumo's implementation lives in the SUMO module (sim/traffic/sumo_module.hpp),
// which open() loads on its first call.
//
// libsumo is static and one-simulation-per-process: at most one TrafficSim may be open at a time
// (a second open() throws); run parallel simulations as separate processes.
//
// Frames (reference.md section 7): the world frame is SUMO's net frame (x east, y north, z up, m).
// SUMO reports a vehicle's front-bumper centre and an angle clockwise from north; this class
// converts once, here: ActorState holds the body centre and yaw counter-clockwise from east.

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/config/domain.hpp"

namespace occloop {

struct TrafficSimParams {
  double step_length = 0.1;   // s
  std::uint64_t seed = 42;
  std::string collision_action = "warn";  // none | warn | teleport | remove
  bool check_junction_collisions = true;
  std::vector<std::string> extra_args;    // appended to the SUMO command line
  template <class A>
  void visit(A& a) {
    a("step_length", step_length, Domain::openClosed(0, 10));
    a("seed", seed);
    a.oneOf("collision_action", collision_action, {"none", "warn", "teleport", "remove"});
    a("check_junction_collisions", check_junction_collisions);
    a("extra_args", extra_args);
  }
};

// What to load: a .sumocfg, or a net with route and additional files.
struct SumoScenarioFiles {
  std::filesystem::path sumocfg;
  std::filesystem::path net;
  std::vector<std::filesystem::path> routes;
  std::vector<std::filesystem::path> additional;
};

enum class ActorKind { Vehicle, Person };

struct ActorState {
  std::string id;
  ActorKind kind = ActorKind::Vehicle;
  std::string type_id;
  std::string vehicle_class;  // SUMO vClass: passenger, truck, bus, trailer, motorcycle, bicycle, pedestrian, ...
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // body centre, world frame
  double yaw = 0.0;           // rad, counter-clockwise from east
  double speed = 0.0;         // m/s
  double acceleration = 0.0;  // m/s^2
  double length = 0.0, width = 0.0, height = 0.0;
  Eigen::Vector2d frontBumper() const;
};

// SUMO vehicles that stand in for what only the project's world holds (a construction zone's
// closed lane): SUMO's drivers see them and keep out; the project's sensing leaves them out (the
// world has the cones and barriers themselves). Their vType ids start with this prefix.
inline constexpr std::string_view kStandInTypePrefix = "occloop_standin";
inline bool isStandIn(const ActorState& a) { return a.type_id.rfind(kStandInTypePrefix, 0) == 0; }

struct TrafficCollision {
  std::string collider, victim, type, lane;
  double position = 0.0;
};

// SUMO angle (degrees clockwise from north) <-> yaw (radians counter-clockwise from east).
double yawFromSumoAngle(double angle_deg);
double sumoAngleFromYaw(double yaw);

class TrafficSim {
 public:
  // Starts SUMO on the scenario; throws std::runtime_error naming the missing or malformed file.
  static std::unique_ptr<TrafficSim> open(const SumoScenarioFiles& files, const TrafficSimParams& params = {});
  virtual ~TrafficSim();
  TrafficSim(const TrafficSim&) = delete;
  TrafficSim& operator=(const TrafficSim&) = delete;

  virtual double time() const = 0;  // s
  double stepLength() const { return params_.step_length; }
  virtual void step() = 0;
  void stepUntil(double t);

  // Vehicles and persons in the simulation now, sorted by id (deterministic order).
  virtual std::vector<ActorState> actors() const = 0;
  virtual std::optional<ActorState> actor(const std::string& id) const = 0;
  // Collisions SUMO detected in the last step.
  virtual std::vector<TrafficCollision> collisions() const = 0;
  virtual int expectedVehicles() const = 0;  // still to depart or running
  virtual std::vector<std::string> edgeIds() const = 0;  // the net's edges, internal (junction) edges excluded
  // The fastest route between two edges for a vehicle type; empty when there is none.
  struct Route {
    std::vector<std::string> edges;
    double length = 0.0;
  };
  virtual Route findRoute(const std::string& from_edge, const std::string& to_edge, const std::string& type_id) const = 0;

  // The ego: a vehicle of type `type_id` on the route of edges, inserted now. With `external`
  // set, SUMO neither drives it nor keeps its speed safe: moveEgo places it every step.
  virtual void addEgo(const std::string& id, const std::vector<std::string>& route_edges, const std::string& type_id,
                      bool external = true) = 0;
  // A vehicle of a loaded type on a route of edges, departing at `depart` (s, >= now) on lane
  // `lane` at `position` (m from the lane start) with `speed`. Throws std::runtime_error naming the
  // vehicle and SUMO's reason.
  struct VehicleSpawn {
    std::string id, type_id;
    std::vector<std::string> route_edges;
    double depart = 0.0, position = 0.0, speed = 0.0;
    int lane = 0;
  };
  virtual void addVehicle(const VehicleSpawn& spawn) = 0;
  // Takes a vehicle out, running or still waiting to depart (its id can then be added again).
  virtual void removeVehicle(const std::string& id) = 0;
  // Holds a vehicle at `speed` from now on (0: it stops where it is and stays; SUMO's drivers
  // behind it brake or change lanes).
  virtual void holdSpeed(const std::string& id, double speed) = 0;
  // Makes a vehicle brake to stand, for good, with its front at `position` m along lane `lane` of
  // `edge` (an edge of its route still ahead; SUMO's stop semantics).
  virtual void stopAt(const std::string& id, const std::string& edge, double position, int lane) = 0;
  // Moves a vehicle to lane `lane` of its edge within `duration` s, whatever the gap: its own
  // lane-change model stops (a scripted cut-in), SUMO only avoids an immediate collision.
  virtual void forceLaneChange(const std::string& id, int lane, double duration) = 0;
  // Hands a vehicle (in the simulation) to the caller: SUMO no longer drives it or keeps its speed
  // safe; moveVehicle places it every step.
  virtual void setExternal(const std::string& id) = 0;

  // Places a vehicle with its body centre at `center` (world frame) heading `yaw`; effective at
  // the next step (moveToXY semantics), anywhere, also off the road. With `keep_route` the
  // position is matched onto the vehicle's route (the ego: route progress and traffic lights).
  virtual void moveVehicle(const std::string& id, const Eigen::Vector2d& center, double yaw, double speed,
                           bool keep_route = false) = 0;

  // Traffic lights. The signals ahead of a vehicle on its route (nearest first): the light's id,
  // the controlled link, the distance from the vehicle's front to the stop line, and the signal
  // state (SUMO's letters: r red, y yellow, G/g green, ...).
  struct SignalAhead {
    std::string tls;
    int link = 0;
    double distance = 0.0;
    char state = 'r';
  };
  virtual std::vector<SignalAhead> signalsAhead(const std::string& vehicle_id) const = 0;
  virtual std::string trafficLightState(const std::string& tls) const = 0;  // one letter per link, now
  // Sets every link's signal (one letter per link) until the next call or the end of the run.
  virtual void setTrafficLightState(const std::string& tls, const std::string& state) = 0;

 protected:
  explicit TrafficSim(TrafficSimParams params) : params_(std::move(params)) {}

 private:
  TrafficSimParams params_;
};

}  // namespace occloop
