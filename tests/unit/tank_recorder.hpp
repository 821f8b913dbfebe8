// Test helper: wraps the boundary motion of a run and records the impulse of the tank
// (owner 0) on the fluid, RK3-weighted over the stages as the solver integrates it, so
// momentum balances can be checked to round-off.
#pragma once
#include "sph_ale/solver.hpp"

class TankRecorder : public sph_ale::BoundaryMotion {
 public:
  explicit TankRecorder(sph_ale::BoundaryMotion& inner) : inner_(inner) {}
  sph_ale::Vec3 tank_impulse = sph_ale::Vec3::Zero();

  void set_stage(double t, int st, sph_ale::SurfaceElements& e) override { inner_.set_stage(t, st, e); }
  void stage_loads(double t, int st, const sph_ale::SurfaceElements& e) override {
    f_ = e.owner_forces()[0];
    inner_.stage_loads(t, st, e);
  }
  void advance_stage(int st, double dt) override {
    static constexpr double w[3] = {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0};
    tank_impulse += dt * w[st] * f_;
    inner_.advance_stage(st, dt);
  }
  void end_step(double t, double dt, sph_ale::SurfaceElements& e) override { inner_.end_step(t, dt, e); }
  void restore_step_start(sph_ale::SurfaceElements& e) override { inner_.restore_step_start(e); }
  double max_element_speed() const override { return inner_.max_element_speed(); }

 private:
  sph_ale::BoundaryMotion& inner_;
  sph_ale::Vec3 f_ = sph_ale::Vec3::Zero();
};
