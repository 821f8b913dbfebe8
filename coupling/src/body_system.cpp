#include "coupling/body_system.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sph_ale/rk3.hpp"
#include "sph_ale/stl_reader.hpp"

namespace coupling {

BodySystem::BodySystem(int dimension, const Vec3& gravity, const ContactConfig& contact, double dx)
    : dimension_(dimension), gravity_(gravity), contacts_(contact, dx, gravity.norm()) {}

Kinematics BodySystem::kinematics(const RigidBody& b) const {
  return {b.state().x, b.state().q, b.state().v, b.omega()};
}

void BodySystem::attach(sph_ale::SurfaceElements& elements, double dx) {
  walls_.clear();
  for (std::size_t e = 0; e < elements.size(); ++e) walls_.push_back(e);
  for (const RigidBody& b : bodies_) surfaces_.add(elements, b.name(), b.shape().surface(dx), kinematics(b));
  loads_.assign(bodies_.size(), BodyLoad{});
  impulse_.assign(bodies_.size(), Vec3::Zero());
  start_.clear();
  for (const RigidBody& b : bodies_) start_.push_back(b.state());
  // overlaps at the start are set-up errors
  std::vector<Contact> found;
  contacts_.detect(bodies_, elements, walls_, 0.0, found);
  for (const Contact& c : found) {
    if (c.depth <= 1e-9) continue;
    const std::string other = c.b >= 0 ? "body '" + bodies_[c.b].name() + "'"
                                       : "wall '" + elements.owner_names[elements.owner[c.element]] + "'";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g m", c.depth);
    throw std::invalid_argument("body '" + bodies_[c.a].name() + "' overlaps " + other +
                                " at the start by " + buf);
  }
}

void BodySystem::set_stage(double, int, sph_ale::SurfaceElements& elements) {
  for (std::size_t k = 0; k < bodies_.size(); ++k) surfaces_.place(k, kinematics(bodies_[k]), elements);
}

void BodySystem::stage_loads(double, int, const sph_ale::SurfaceElements& elements) {
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    loads_[k] = surfaces_.load(k, bodies_[k].state().x, elements);
}

void BodySystem::advance_stage(int stage, double dt) {
  const sph_ale::RK3Stage& c = sph_ale::kSSPRK3[stage];
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    RigidBody& b = bodies_[k];
    if (stage == 0) start_[k] = b.state();
    const BodyState f = b.stabilised_derivative(loads_[k].force + b.mass() * gravity_, loads_[k].torque);
    b.state() = RigidBody::combine(start_[k], c.a0, b.state(), f, c.a1, dt);
  }
}

void BodySystem::end_step(double t, double dt, sph_ale::SurfaceElements& elements) {
  contacts_.resolve(bodies_, start_, elements, walls_, dt, impulse_);
  contact_count_ = contacts_.last_contacts().size();
  for (RigidBody& b : bodies_) b.release_if_due(t);  // held bodies (BodySpec::release_time)
  set_stage(0.0, 0, elements);
}

void BodySystem::restore_step_start(sph_ale::SurfaceElements& elements) {
  for (std::size_t k = 0; k < bodies_.size(); ++k) bodies_[k].state() = start_[k];
  set_stage(0.0, 0, elements);
}

double BodySystem::max_element_speed() const {
  double v = 0.0;
  for (const RigidBody& b : bodies_)
    v = std::max(v, b.state().v.norm() + b.omega().norm() * b.shape().bounding_radius());
  return v;
}

std::vector<RigidBody> make_bodies(const BodiesConfig& config, int dimension) {
  std::vector<RigidBody> out;
  for (const BodySpec& s : config.bodies) {
    const std::string who = "body '" + s.name + "': ";
    try {
      Shape shape = Shape::circle(1.0);
      Vec3 centre = s.position;
      switch (s.kind) {
        case BodySpec::Kind::Circle: shape = Shape::circle(s.radius); break;
        case BodySpec::Kind::Sphere: shape = Shape::sphere(s.radius); break;
        case BodySpec::Kind::Box: shape = Shape::box(dimension, s.size); break;
        case BodySpec::Kind::Polygon: std::tie(shape, centre) = Shape::polygon(s.points); break;
        case BodySpec::Kind::Stl: {
          sph_ale::TriangleMesh mesh = sph_ale::read_stl(s.file);
          for (auto& tri : mesh.triangles)
            for (Vec3& v : tri) v = v * s.scale + s.translate;
          std::tie(shape, centre) = Shape::mesh(mesh);
          break;
        }
      }
      double mass = s.mass;
      if (s.density > 0.0 && s.mass > 0.0) throw std::invalid_argument("give density or mass, not both");
      if (s.density > 0.0) mass = s.density * shape.measure();
      if (!(mass > 0.0)) throw std::invalid_argument("needs a density or a mass > 0");
      RigidBody b(s.name, shape, mass, dimension);
      static const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
      for (const std::string& l : s.locks) {
        int dof = -1;
        for (int d = 0; d < 6; ++d)
          if (l == names[d]) dof = d;
        if (dof < 0) throw std::invalid_argument("unknown lock '" + l + "' (expected x, y, z, rx, ry, rz)");
        b.lock(dof);
      }
      b.set_contact(s.restitution, s.friction);
      b.set_added_mass(s.added_mass_coefficient * config.fluid_density * shape.measure());
      b.state().x = centre;
      b.state().q = Quat(Eigen::AngleAxisd(s.angle_deg * std::numbers::pi / 180.0, Vec3::UnitZ()));
      b.state().v = s.velocity;
      b.set_angular_velocity(s.angular_velocity);
      if (!(s.release_time >= 0.0)) throw std::invalid_argument("release_time must be >= 0");
      if (s.release_time > 0.0) b.hold_until(s.release_time, s.velocity, s.angular_velocity);
      out.push_back(std::move(b));
    } catch (const sph_ale::StlError& e) {
      throw std::invalid_argument(who + e.what());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(who + e.what());
    }
  }
  return out;
}

}  // namespace coupling
