// A complete run of a configured scene: time loop, blow-up detection, progress line, and
// the outputs of DIR: summary.json, fluid.csv, walls.csv, probes.csv, VTK time series.
#pragma once
#include <string>

#include "sph_ale/config.hpp"

namespace sph_ale {

struct RunOutcome {
  int exit_code = 0;        // 0 ok, 3 blow-up
  std::string message;      // one line for the user
};

// scene_name is recorded in summary.json. Throws std::exception for set-up errors
// (before anything is written to the output directory).
RunOutcome run_simulation(const SimConfig& config, const std::string& scene_name);

}  // namespace sph_ale
