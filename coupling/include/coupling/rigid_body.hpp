// Rigid body in 2D (3 degrees of freedom) or 3D (6), paper eq. 10-12:
//   m dv/dt = F_fluid + F_contact + m g,      dx/dt = v
//   dL/dt = T_fluid + T_contact,              omega = I_w^-1 L,  I_w = R I_b R^T
//   dq/dt = 1/2 (0, omega) q                  (unit quaternion q, renormalised each stage)
// with the fluid load F = sum_b F_b, T = sum_b (x_b - x) x F_b over the body's surface
// elements. A locked degree of freedom keeps its initial velocity (zero for rotations):
// its row of the inverse mass (inertia) is zero, so neither loads nor impulses change it.
// In 2D z, rx and ry are always locked.
#pragma once
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "coupling/shape.hpp"

namespace coupling {

using Quat = Eigen::Quaterniond;

struct BodyState {
  Vec3 x = Vec3::Zero();     // centre of mass, m
  Quat q = Quat::Identity(); // orientation (body -> world)
  Vec3 v = Vec3::Zero();     // velocity, m/s
  Vec3 L = Vec3::Zero();     // angular momentum about the centre of mass, world axes
};

class RigidBody {
 public:
  RigidBody(std::string name, Shape shape, double mass, int dimension);

  const std::string& name() const { return name_; }
  const Shape& shape() const { return shape_; }
  int dimension() const { return dimension_; }
  double mass() const { return mass_; }
  const Mat3& inertia_body() const { return inertia_body_; }

  // locks: axis 0..2 translation x, y, z; 3..5 rotation about x, y, z
  void lock(int dof) { locked_[dof] = true; }
  bool locked(int dof) const { return locked_[dof]; }
  // Held fixed until release_time (s): every degree of freedom locked at zero velocity
  // (an immovable wall for the fluid and for contacts), while its loads are computed as
  // usual. release_if_due(t) then restores its own locks and gives it the velocity v and
  // the rotation rate omega; it returns true when it released the body.
  void hold_until(double release_time, const Vec3& v, const Vec3& omega);
  bool release_if_due(double t);
  bool held() const { return held_; }

  double restitution() const { return restitution_; }
  double friction() const { return friction_; }
  void set_contact(double restitution, double friction) { restitution_ = restitution; friction_ = friction; }

  BodyState& state() { return state_; }
  const BodyState& state() const { return state_; }
  void set_angular_velocity(const Vec3& omega);  // sets L = I_w omega on free axes

  Vec3 omega() const;                        // world angular velocity
  Mat3 inverse_inertia_world() const;        // zero on locked rotation axes
  Vec3 inverse_mass() const;                 // per axis, zero when locked
  Vec3 to_world(const Vec3& local) const { return state_.x + state_.q * local; }
  Vec3 velocity_at(const Vec3& world_point) const {
    return state_.v + omega().cross(world_point - state_.x);
  }

  // Time derivative of the state under a total external force and torque.
  BodyState derivative(const Vec3& force, const Vec3& torque) const;

  // Added-mass stabilisation of the explicit coupling (light bodies): with an estimate
  // m_a of the added mass, the translation is advanced with
  //   (m + m_a) dv/dt = F + m_a a_prev
  // where a_prev is the body's acceleration at the previous stage. At a steady
  // acceleration this is the plain equation; between stages it damps the exchange that
  // makes bodies lighter than their added mass unstable. m_a = 0 (default) switches it off.
  void set_added_mass(double ma) { added_mass_ = ma; }
  double added_mass() const { return added_mass_; }
  // Derivative with the stabilisation; updates a_prev.
  BodyState stabilised_derivative(const Vec3& force, const Vec3& torque);
  // Instantaneous impulse J at a world point (contact): dv = M^-1 J, dL = r x J.
  void apply_impulse(const Vec3& J, const Vec3& world_point);
  // Rigid translation and rotation by a small rotation vector (position projection).
  void displace(const Vec3& dx) { for (int d = 0; d < 3; ++d) if (!locked_[d]) state_.x[d] += dx[d]; }

  double kinetic_energy() const;

  // SSP-RK3 stage combination y = a0 y0 + a1 (y + dt f), quaternion renormalised.
  static BodyState combine(const BodyState& y0, double a0, const BodyState& y, const BodyState& f,
                           double a1, double dt);

 private:
  std::string name_;
  Shape shape_;
  int dimension_;
  double mass_;
  Mat3 inertia_body_;
  Mat3 inverse_inertia_body_;
  std::array<bool, 6> locked_{};
  bool held_ = false;
  std::array<bool, 6> own_locks_{};  // the locks to restore at the release
  double release_time_ = 0.0;
  Vec3 release_v_ = Vec3::Zero(), release_omega_ = Vec3::Zero();
  double restitution_ = 0.8, friction_ = 0.0;
  double added_mass_ = 0.0;
  Vec3 last_accel_ = Vec3::Zero();
  BodyState state_;
};

}  // namespace coupling
