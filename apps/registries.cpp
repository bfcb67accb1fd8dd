// Fills every registry once, for all subcommands.

#include "apps/registries.hpp"
#include "perception/occnet/occnet_source.hpp"
#include "planning/gru/registration.hpp"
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
  registerGruRefiner();
  registerLearnedCostVolume();
  registerBuiltinPerceptionSources();
  registerOccNetSource();
}

}  // namespace occloop::apps
