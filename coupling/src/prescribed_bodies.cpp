#include "coupling/prescribed_bodies.hpp"

#include <algorithm>
#include <stdexcept>

#include "sph_ale/rk3.hpp"

namespace coupling {

namespace {
// Weight of stage s's right-hand side in the SSP-RK3 step (U3 = U0 + dt sum b_s L_s).
constexpr double kStageWeight[3] = {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0};
}  // namespace

std::size_t PrescribedBodies::add(sph_ale::SurfaceElements& elements, const std::string& name,
                                  const Shape& shape, double dx, const Kinematics& k) {
  Body b{shape, k, k, k, {}, {}, true};
  b.start.v = b.end.v = b.now.v = Vec3::Zero();
  surfaces_.add(elements, name, shape.surface(dx), b.now);
  bodies_.push_back(std::move(b));
  return bodies_.size() - 1;
}

void PrescribedBodies::deactivate(std::size_t body, sph_ale::SurfaceElements& elements) {
  bodies_[body].active = false;
  const std::size_t first = surfaces_.first_element(body);
  for (std::size_t e = first; e < first + surfaces_.element_count(body); ++e) {
    elements.area[e] = 0.0;
    elements.u[e] = Vec3::Zero();
    elements.force[e] = Vec3::Zero();
  }
}

void PrescribedBodies::reactivate(std::size_t body, sph_ale::SurfaceElements& elements, const Kinematics& k) {
  Body& b = bodies_[body];
  b.active = true;
  b.start = b.end = b.now = k;
  b.start.v = b.end.v = b.now.v = Vec3::Zero();
  b.impulse = b.step_impulse = BodyLoad{};
  surfaces_.restore_areas(body, elements);
  surfaces_.place(body, b.now, elements);
}

void PrescribedBodies::begin_interval(double t0, double t1, const std::vector<Kinematics>& end,
                                      sph_ale::SurfaceElements& elements) {
  if (!(t1 > t0)) throw std::invalid_argument("coupling interval must have t1 > t0");
  if (end.size() != bodies_.size())
    throw std::invalid_argument("coupling interval: " + std::to_string(end.size()) +
                                " end states for " + std::to_string(bodies_.size()) + " bodies");
  t0_ = t0;
  t1_ = t1;
  covered_ = 0.0;
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    Body& b = bodies_[k];
    b.start = b.now;
    b.end = end[k];
    b.end.v = (b.end.x - b.start.x) / (t1 - t0);
    b.impulse = b.step_impulse = BodyLoad{};
  }
  place_all(t0, elements);
}

Kinematics PrescribedBodies::at(const Body& b, double t) const {
  // before the first interval (t1 = t0) every body stays where it was added
  const double s = t1_ > t0_ ? std::clamp((t - t0_) / (t1_ - t0_), 0.0, 1.0) : 1.0;
  Kinematics k;
  k.x = b.start.x + s * (b.end.x - b.start.x);
  k.q = b.start.q.slerp(s, b.end.q);
  k.v = b.end.v;
  k.omega = b.end.omega;
  return k;
}

void PrescribedBodies::place_all(double t, sph_ale::SurfaceElements& elements) {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    Body& b = bodies_[k];
    if (!b.active) continue;
    b.now = at(b, t);
    surfaces_.place(k, b.now, elements);
  }
}

BodyLoad PrescribedBodies::mean_load(std::size_t body) const {
  const double T = t1_ - t0_;
  BodyLoad l = bodies_[body].impulse;
  if (T > 0.0) {
    l.force /= T;
    l.torque /= T;
  }
  return l;
}

void PrescribedBodies::set_stage(double t, int stage, sph_ale::SurfaceElements& elements) {
  if (stage == 0) step_t_ = t;
  place_all(t, elements);
}

void PrescribedBodies::stage_loads(double, int stage, const sph_ale::SurfaceElements& elements) {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    Body& b = bodies_[k];
    if (stage == 0) b.step_impulse = BodyLoad{};
    if (!b.active) continue;
    const BodyLoad l = surfaces_.load(k, b.now.x, elements);
    b.step_impulse.force += kStageWeight[stage] * l.force;
    b.step_impulse.torque += kStageWeight[stage] * l.torque;
  }
}

void PrescribedBodies::advance_stage(int, double) {}

void PrescribedBodies::end_step(double t, double dt, sph_ale::SurfaceElements& elements) {
  for (Body& b : bodies_) {
    b.impulse.force += dt * b.step_impulse.force;
    b.impulse.torque += dt * b.step_impulse.torque;
    b.step_impulse = BodyLoad{};
  }
  covered_ += dt;
  place_all(t, elements);
}

void PrescribedBodies::restore_step_start(sph_ale::SurfaceElements& elements) {
  for (Body& b : bodies_) b.step_impulse = BodyLoad{};
  place_all(step_t_, elements);
}

double PrescribedBodies::max_element_speed() const {
  double v = 0.0;
  for (const Body& b : bodies_)
    if (b.active) v = std::max(v, b.end.v.norm() + b.end.omega.norm() * b.shape.bounding_radius());
  return v;
}

}  // namespace coupling
