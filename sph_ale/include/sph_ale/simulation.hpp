// A complete run of a configured scene: time loop, blow-up detection, progress line, and
// the outputs of DIR: summary.json, fluid.csv, walls.csv, probes.csv, VTK time series.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "sph_ale/config.hpp"

namespace sph_ale {

class Solver;
class BoundaryMotion;
struct FluidTotals;

// summary.json's metrics.particle_mass_spread: the particle masses relative to their mean
// (std, min, max), which the ALE mass fluxes let drift apart from the lattice's.
nlohmann::json particle_mass_spread_json(const FluidTotals& totals);

// More state in a run (the coupling's rigid bodies): the run loop calls these hooks.
class RunExtension {
 public:
  virtual ~RunExtension() = default;
  // After the solver is built and before anything is written: add elements, check the
  // set-up (throw std::exception with a one-line message on bad input).
  virtual void attach(Solver& solver) = 0;
  virtual BoundaryMotion* motion() = 0;
  // Output files in dir, written at the start (open), after every step and per frame.
  // Under MPI every rank runs the extension (its state is replicated) and only rank 0
  // writes: the others get open("") and must then write nothing.
  virtual void open(const std::string& dir) = 0;
  virtual void after_step(const Solver& solver) = 0;
  virtual void write_frame(const Solver& solver, const std::string& dir, bool vtk) = 0;
  // A problem in the extension's state after a step (non-finite, out of the domain).
  virtual std::optional<std::string> check_state(const Solver& solver) const = 0;
  // A reason to end the run early and normally (status "stopped", exit code 0), checked
  // after every step; none by default.
  virtual std::optional<std::string> stop_reason(const Solver&) const { return std::nullopt; }
  // Added to summary.json: metrics[key] = value for each item.
  virtual nlohmann::json metrics(const Solver& solver) const = 0;
};

struct RunOutcome {
  int exit_code = 0;        // 0 ok, 3 blow-up
  std::string message;      // one line for the user
};

// scene_name is recorded in summary.json. Throws std::exception for set-up errors
// (before anything is written to the output directory).
RunOutcome run_simulation(const SimConfig& config, const std::string& scene_name,
                          RunExtension* extension = nullptr);

}  // namespace sph_ale
