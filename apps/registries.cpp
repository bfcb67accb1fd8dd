// Fills every registry once, for all subcommands (the only app file that includes torch headers).

#include "apps/commands.hpp"
#include "perception/occnet/occnet_source.hpp"
#include "planning/gru/gru_refiner.hpp"
#include "planning/gru/learned_cost_volume.hpp"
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
  registerGruRefiner();
  registerLearnedCostVolume();
  registerBuiltinPerceptionSources();
  registerOccNetSource();
}

}  // namespace occloop::apps
