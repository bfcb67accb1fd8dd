#pragma once
// The picture of a built scenario without running it (occloop check-scenario): the net's roads,
// the ego's route (blue) and start, every scripted actor at its start (parked ones at their pose,
// irregular types outlined in orange), signalled junctions, a scale bar and the scenario's name,
// description and tags. North up; the view fits the route and the actors with a margin.

#include "core/image/image.hpp"
#include "sim/closedloop/scenario.hpp"

namespace occloop {

ImageRGB renderScenario(const BuiltScenario& scenario);

}  // namespace occloop
