#pragma once
// Refinement of the selected candidate, by name:
//   none   the candidate as it is
//   ceres  a smoother (Ceres) that stays near the candidate while minimising jerk and curvature
//          change, with the safety cost map as a penalty
//   gru    the ST-P3 GRU (planning/gru, registered by registerGruRefiner from occloop_gru)

#include <functional>
#include <memory>
#include <string>

#include "core/config/domain.hpp"
#include "core/registry/registry.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/costs/cost_context.hpp"

namespace occloop {

struct CeresRefinerParams {
  double stay_weight = 1.0;        // squared distance to the candidate's poses
  double jerk_weight = 0.5;        // squared third differences of position
  double curvature_weight = 2.0;   // squared second differences of heading
  double safety_weight = 5.0;      // obstacle occupancy under the footprint centre (bilinear)
  int max_iterations = 50;
  template <class A>
  void visit(A& a) {
    a("stay_weight", stay_weight, Domain::nonNegative());
    a("jerk_weight", jerk_weight, Domain::nonNegative());
    a("curvature_weight", curvature_weight, Domain::nonNegative());
    a("safety_weight", safety_weight, Domain::nonNegative());
    a("max_iterations", max_iterations, Domain::closed(0, 100000));
  }
};

std::vector<std::string> refinerNames();  // the registered ones, built-ins included

struct RefinerSpec {
  std::string name = "none";
  CeresRefinerParams ceres;
  std::string checkpoint;  // gru: the trained model
  template <class A>
  void visit(A& a) {
    a.named("name", name, "refiner", refinerNames());
    a("ceres", ceres);
    a("checkpoint", checkpoint);
  }
};

class Refiner {
 public:
  virtual ~Refiner() = default;
  virtual std::string name() const = 0;
  virtual Trajectory refine(CostContext& ctx, const Trajectory& selected, float initial_speed) const = 0;
};

using RefinerFactory = std::function<std::unique_ptr<Refiner>(const RefinerSpec& spec)>;
Registry<RefinerFactory>& refinerRegistry();
void registerBuiltinRefiners();  // none, ceres
std::unique_ptr<Refiner> makeRefiner(const RefinerSpec& spec);

}  // namespace occloop
