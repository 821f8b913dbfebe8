// Rigid bodies in a standalone run (sph_ale::run_simulation): builds them from the
// configuration, adds their surface elements after the walls, and writes
//   body_<name>.csv  t, position, orientation (quaternion and angle about z), velocity,
//                    angular velocity, fluid force and torque, cumulative contact impulse,
//                    mean contact force since the previous row (rows every output
//                    interval / 100), fluid clearance of its wetted surface (area-
//                    weighted mean, in dx) and the fraction of it facing a void
//                    (clearance > 1.25 dx; Solver::element_clearance)
//   contacts.csv     one row per bouncing impact: time of impact, body, other, approach
//                    speed, normal impulse
// and the metrics.bodies object of summary.json. Body surfaces, coloured by pressure,
// are in walls.vtp (field owner) beside the walls.
#pragma once
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "coupling/body_spec.hpp"
#include "coupling/body_system.hpp"
#include "sph_ale/simulation.hpp"

namespace coupling {

class BodiesRun : public sph_ale::RunExtension {
 public:
  explicit BodiesRun(BodiesConfig config) : config_(std::move(config)) {}

  void attach(sph_ale::Solver& solver) override;
  sph_ale::BoundaryMotion* motion() override { return system_.get(); }
  void open(const std::string& dir) override;
  void after_step(const sph_ale::Solver& solver) override;
  void write_frame(const sph_ale::Solver& solver, const std::string& dir, bool vtk) override;
  std::optional<std::string> check_state(const sph_ale::Solver& solver) const override;
  // A body whose centre left its [stop_min, stop_max] box (BodySpec).
  std::optional<std::string> stop_reason(const sph_ale::Solver& solver) const override;
  nlohmann::json metrics(const sph_ale::Solver& solver) const override;

  const BodySystem& system() const { return *system_; }

 private:
  struct Clearance {
    double mean_dx, void_fraction;  // NaN where no element is wetted
  };
  void write_rows(const sph_ale::Solver& solver);
  Clearance clearance_of(std::size_t body, const sph_ale::Solver& solver) const;

  BodiesConfig config_;
  std::unique_ptr<BodySystem> system_;
  std::vector<std::unique_ptr<std::ofstream>> csv_;
  std::unique_ptr<std::ofstream> contacts_csv_;
  std::vector<Vec3> impulse_at_row_;
  double last_row_t_ = 0.0, next_row_ = 0.0, row_interval_ = 0.0;
  // mean contact force over the last fifth of the run
  double tail_start_ = 0.0, tail_t0_ = -1.0;
  std::vector<Vec3> tail_impulse0_;
  std::vector<double> tail_clearance_, tail_void_;  // sums over the rows of the last fifth
  std::vector<std::size_t> tail_rows_;
  std::vector<double> clearance_;  // per element, at the last row
  bool writes_ = false;            // this rank writes the outputs (rank 0)
  std::size_t impacts_ = 0;
  std::size_t removed_particles_ = 0;
  double max_overlap_ = 0.0;
};

}  // namespace coupling
