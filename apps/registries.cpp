// Fills every registry once, for all subcommands.

#include "apps/registries.hpp"
#include "apps/torch_module.hpp"
#include "python/planner/python_planner.hpp"
#include "planning/planners/planner.hpp"
#include "perception/sources/perception_source.hpp"
#include "planning/raster/rasterizer.hpp"

namespace occloop::apps {

void registerAll() {
  registerBuiltinPlanners();
  registerBuiltinRasterizers();
  registerBuiltinCostTerms();
  registerBuiltinNormalizations();
  registerBuiltinRefiners();
  registerPythonPlanner();
  registerBuiltinPerceptionSources();
  registerTorchParts();  // OccNet's source, the GRU refiner, the learned cost volume: loaded on first use
}

}  // namespace occloop::apps
