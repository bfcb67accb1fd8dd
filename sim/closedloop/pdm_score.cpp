#include "sim/closedloop/pdm_score.hpp"

#include <algorithm>
#include <stdexcept>

namespace occloop {

PdmScore pdmScore(const EpisodeMetrics& m, double reference_progress_m, const PdmsConfig& c) {
  const double weights = c.weight_ttc + c.weight_progress + c.weight_comfort;
  if (!(weights > 0)) throw std::invalid_argument("pdms: the weights of TTC, progress and comfort sum to 0");
  PdmScore s;
  const bool hard = m.at_fault_by_kind.count("vehicle") && m.at_fault_by_kind.at("vehicle") > 0;
  const bool vru = m.at_fault_by_kind.count("vru") && m.at_fault_by_kind.at("vru") > 0;
  const bool static_only = m.at_fault_by_kind.count("static") && m.at_fault_by_kind.at("static") > 0;
  s.nc = hard || vru ? 0.0 : static_only ? 0.5 : 1.0;
  s.dac = m.drivable_compliant ? 1.0 : 0.0;
  s.ttc = m.subscores.count("time_to_collision") ? m.subscores.at("time_to_collision") : 1.0;
  s.comfort = m.comfortable ? 1.0 : 0.0;
  const double most = std::max(m.progress_m, reference_progress_m);
  s.ep = most < c.progress_threshold_m ? 1.0 : std::clamp(m.progress_m / most, 0.0, 1.0);
  s.score = s.nc * s.dac * (c.weight_ttc * s.ttc + c.weight_progress * s.ep + c.weight_comfort * s.comfort) / weights;
  return s;
}

}  // namespace occloop
