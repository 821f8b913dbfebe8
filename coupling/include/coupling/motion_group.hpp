// Several sph_ale::BoundaryMotion parts seen by the solver as one (the LIGGGHTS fix moves
// bodies and mesh walls): every call goes to each part in order; the element speed is
// the largest of the parts'.
#pragma once
#include <algorithm>
#include <vector>

#include "sph_ale/solver.hpp"

namespace coupling {

class MotionGroup : public sph_ale::BoundaryMotion {
 public:
  void add(sph_ale::BoundaryMotion* part) { parts_.push_back(part); }

  void set_stage(double t, int stage, sph_ale::SurfaceElements& e) override {
    for (auto* p : parts_) p->set_stage(t, stage, e);
  }
  void stage_loads(double t, int stage, const sph_ale::SurfaceElements& e) override {
    for (auto* p : parts_) p->stage_loads(t, stage, e);
  }
  void advance_stage(int stage, double dt) override {
    for (auto* p : parts_) p->advance_stage(stage, dt);
  }
  void end_step(double t, double dt, sph_ale::SurfaceElements& e) override {
    for (auto* p : parts_) p->end_step(t, dt, e);
  }
  void restore_step_start(sph_ale::SurfaceElements& e) override {
    for (auto* p : parts_) p->restore_step_start(e);
  }
  double max_element_speed() const override {
    double v = 0.0;
    for (const auto* p : parts_) v = std::max(v, p->max_element_speed());
    return v;
  }

 private:
  std::vector<sph_ale::BoundaryMotion*> parts_;
};

}  // namespace coupling
