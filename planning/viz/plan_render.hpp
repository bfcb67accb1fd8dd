#pragma once
// A picture of one planning call: the BEV layers (drivable area, lane dividers, obstacles now and
// in the future), every candidate coloured by its total cost, the chosen candidate and the refined
// trajectory.

#include <string>

#include "core/image/image.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"

namespace occloop {

struct PlanRenderOptions {
  double half_range_m = 40.0;
  double pixels_per_m = 10.0;
  int max_candidates_drawn = 1800;
};

ImageRGB renderPlan(const PlanningInput& input, const Plan& plan, const std::string& title,
                    const PlanRenderOptions& options = {});

}  // namespace occloop
