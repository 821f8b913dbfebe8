// Bodies whose motion another code integrates (a DEM code: the LIGGGHTS fix), seen by the
// fluid as moving boundaries (sph_ale::BoundaryMotion).
//
// The outside code hands over the end state of each body for an interval [t0, t1]; the
// fluid then advances through it in one or more SSP-RK3 steps while each body moves
//   x(t) = x0 + (t - t0)/(t1 - t0) (x1 - x0),   v = (x1 - x0)/(t1 - t0)
// (for velocity Verlet this is exactly the DEM's own position update), its orientation by
// slerp q0 -> q1 and its angular velocity omega1. The load handed back is the fluid's
// impulse over the interval divided by its length, summed over the steps with the
// SSP-RK3 weights (1/6, 1/6, 2/3) of the stage loads, so the momentum that leaves the
// fluid is exactly the momentum the bodies receive.
#pragma once
#include <string>
#include <vector>

#include "coupling/body_surfaces.hpp"
#include "coupling/shape.hpp"
#include "sph_ale/solver.hpp"

namespace coupling {

class PrescribedBodies : public sph_ale::BoundaryMotion {
 public:
  // Appends a body's surface elements (size about dx) to `elements`, after every wall and
  // earlier body; returns its index. Starts at rest at kinematics k.
  std::size_t add(sph_ale::SurfaceElements& elements, const std::string& name, const Shape& shape,
                  double dx, const Kinematics& k);
  // A body that left the outside code: its elements get zero area (no flux, no load).
  void deactivate(std::size_t body, sph_ale::SurfaceElements& elements);
  // A deactivated body comes back at kinematics k (at rest until the next interval): an
  // atom that left this rank's view and entered it again.
  void reactivate(std::size_t body, sph_ale::SurfaceElements& elements, const Kinematics& k);
  std::size_t first_element(std::size_t body) const { return surfaces_.first_element(body); }
  std::size_t element_count(std::size_t body) const { return surfaces_.element_count(body); }
  bool active(std::size_t body) const { return bodies_[body].active; }
  std::size_t size() const { return bodies_.size(); }
  const Shape& shape(std::size_t body) const { return bodies_[body].shape; }
  const Kinematics& kinematics(std::size_t body) const { return bodies_[body].now; }

  // The next interval: every body moves from its present kinematics to end[k] by t1.
  // Resets the interval loads. Throws std::invalid_argument if t1 <= t0 or sizes differ.
  void begin_interval(double t0, double t1, const std::vector<Kinematics>& end,
                      sph_ale::SurfaceElements& elements);
  // Mean fluid load on each body over the interval (impulse / (t1 - t0)); complete once
  // the fluid has reached t1.
  BodyLoad mean_load(std::size_t body) const;
  double interval_covered() const { return covered_; }

  // sph_ale::BoundaryMotion
  void set_stage(double t, int stage, sph_ale::SurfaceElements& elements) override;
  void stage_loads(double t, int stage, const sph_ale::SurfaceElements& elements) override;
  void advance_stage(int stage, double dt) override;
  void end_step(double t, double dt, sph_ale::SurfaceElements& elements) override;
  void restore_step_start(sph_ale::SurfaceElements& elements) override;
  double max_element_speed() const override;

 private:
  struct Body {
    Shape shape;
    Kinematics start, end, now;
    BodyLoad impulse, step_impulse;  // interval so far; the step in progress
    bool active = true;
  };
  Kinematics at(const Body& b, double t) const;
  void place_all(double t, sph_ale::SurfaceElements& elements);

  std::vector<Body> bodies_;
  BodySurfaces surfaces_;
  double t0_ = 0.0, t1_ = 0.0, step_t_ = 0.0;
  double covered_ = 0.0;  // fluid time advanced inside the interval
};

}  // namespace coupling
