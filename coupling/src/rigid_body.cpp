#include "coupling/rigid_body.hpp"

#include <stdexcept>

namespace coupling {

RigidBody::RigidBody(std::string name, Shape shape, double mass, int dimension)
    : name_(std::move(name)), shape_(std::move(shape)), dimension_(dimension), mass_(mass) {
  if (!(mass_ > 0.0)) throw std::invalid_argument("mass must be > 0");
  inertia_body_ = shape_.inertia_per_density() * (mass_ / shape_.measure());
  inverse_inertia_body_ = inertia_body_.inverse();
  if (dimension_ == 2) locked_[2] = locked_[3] = locked_[4] = true;
}

Mat3 RigidBody::inverse_inertia_world() const {
  const Mat3 R = state_.q.toRotationMatrix();
  Mat3 inv = R * inverse_inertia_body_ * R.transpose();
  bool any = false;
  for (int a = 0; a < 3; ++a) any = any || locked_[3 + a];
  if (!any) return inv;
  // restrict to the free axes: omega_free = (P I_w P)^-1 L_free
  const Mat3 Iw = R * inertia_body_ * R.transpose();
  Mat3 P = Mat3::Zero();
  for (int a = 0; a < 3; ++a) P(a, a) = locked_[3 + a] ? 0.0 : 1.0;
  const Mat3 restricted = P * Iw * P + (Mat3::Identity() - P);
  return P * restricted.inverse() * P;
}

Vec3 RigidBody::inverse_mass() const {
  Vec3 m;
  for (int d = 0; d < 3; ++d) m[d] = locked_[d] ? 0.0 : 1.0 / mass_;
  return m;
}

void RigidBody::hold_until(double release_time, const Vec3& v, const Vec3& omega) {
  if (!held_) own_locks_ = locked_;
  held_ = true;
  release_time_ = release_time;
  release_v_ = v;
  release_omega_ = omega;
  locked_.fill(true);
  state_.v = Vec3::Zero();
  state_.L = Vec3::Zero();
}

bool RigidBody::release_if_due(double t) {
  if (!held_ || t < release_time_) return false;
  held_ = false;
  locked_ = own_locks_;
  state_.v = release_v_;
  set_angular_velocity(release_omega_);
  return true;
}

Vec3 RigidBody::omega() const { return inverse_inertia_world() * state_.L; }

void RigidBody::set_angular_velocity(const Vec3& omega) {
  const Mat3 R = state_.q.toRotationMatrix();
  Vec3 w = omega;
  for (int a = 0; a < 3; ++a)
    if (locked_[3 + a]) w[a] = 0.0;
  state_.L = R * inertia_body_ * R.transpose() * w;
}

BodyState RigidBody::derivative(const Vec3& force, const Vec3& torque) const {
  BodyState f;
  f.x = state_.v;
  const Vec3 w = omega();
  const Quat wq(0.0, w.x(), w.y(), w.z());
  f.q.coeffs() = 0.5 * (wq * state_.q).coeffs();
  f.v = inverse_mass().cwiseProduct(force);
  f.L = torque;
  for (int a = 0; a < 3; ++a)
    if (locked_[3 + a]) f.L[a] = 0.0;
  return f;
}

BodyState RigidBody::stabilised_derivative(const Vec3& force, const Vec3& torque) {
  if (added_mass_ <= 0.0) return derivative(force, torque);
  BodyState f = derivative(force + added_mass_ * last_accel_, torque);
  f.v *= mass_ / (mass_ + added_mass_);
  last_accel_ = f.v;
  return f;
}

void RigidBody::apply_impulse(const Vec3& J, const Vec3& p) {
  state_.v += inverse_mass().cwiseProduct(J);
  Vec3 dL = (p - state_.x).cross(J);
  for (int a = 0; a < 3; ++a)
    if (locked_[3 + a]) dL[a] = 0.0;
  state_.L += dL;
}

double RigidBody::kinetic_energy() const {
  return 0.5 * mass_ * state_.v.squaredNorm() + 0.5 * omega().dot(state_.L);
}

BodyState RigidBody::combine(const BodyState& y0, double a0, const BodyState& y, const BodyState& f,
                             double a1, double dt) {
  BodyState r;
  r.x = a0 * y0.x + a1 * (y.x + dt * f.x);
  r.v = a0 * y0.v + a1 * (y.v + dt * f.v);
  r.L = a0 * y0.L + a1 * (y.L + dt * f.L);
  r.q.coeffs() = a0 * y0.q.coeffs() + a1 * (y.q.coeffs() + dt * f.q.coeffs());
  r.q.normalize();
  return r;
}

}  // namespace coupling
