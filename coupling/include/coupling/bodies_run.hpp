// Rigid bodies in a standalone run (sph_ale::run_simulation): builds them from the
// configuration, adds their surface elements after the walls, and writes
//   body_<name>.csv  t, position, orientation (quaternion and angle about z), velocity,
//                    angular velocity, fluid force and torque, cumulative contact impulse,
//                    mean contact force since the previous row (rows every output
//                    interval / 100)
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
  nlohmann::json metrics(const sph_ale::Solver& solver) const override;

  const BodySystem& system() const { return *system_; }

 private:
  void write_rows(double t);

  BodiesConfig config_;
  std::unique_ptr<BodySystem> system_;
  std::vector<std::unique_ptr<std::ofstream>> csv_;
  std::unique_ptr<std::ofstream> contacts_csv_;
  std::vector<Vec3> impulse_at_row_;
  double last_row_t_ = 0.0, next_row_ = 0.0, row_interval_ = 0.0;
  // mean contact force over the last fifth of the run
  double tail_start_ = 0.0, tail_t0_ = -1.0;
  std::vector<Vec3> tail_impulse0_;
  std::size_t impacts_ = 0;
  std::size_t removed_particles_ = 0;
  double max_overlap_ = 0.0;
};

}  // namespace coupling
