// The rigid bodies of a run, advanced with the fluid (sph_ale::BoundaryMotion): each
// SSP-RK3 stage places the body surface elements (body_surfaces.hpp), takes the fluid
// load of the stage, and forms the body's next stage state with the fluid's
// coefficients, so fluid and bodies stay at the same stage time (paper eq. 10-12). After
// the step the hard-sphere contacts (hard_contact.hpp) act on the end-of-step states.
#pragma once
#include <string>
#include <vector>

#include "coupling/body_spec.hpp"
#include "coupling/body_surfaces.hpp"
#include "coupling/hard_contact.hpp"
#include "coupling/rigid_body.hpp"
#include "sph_ale/solver.hpp"

namespace coupling {

class BodySystem : public sph_ale::BoundaryMotion {
 public:
  BodySystem(int dimension, const Vec3& gravity, const ContactConfig& contact, double dx);

  // Adds a body; call attach() once all are added.
  void add(RigidBody body) { bodies_.push_back(std::move(body)); }
  // Appends the surface elements of every body to `elements` (after the walls) and
  // remembers which elements are walls for the contacts.
  void attach(sph_ale::SurfaceElements& elements, double dx);

  std::vector<RigidBody>& bodies() { return bodies_; }
  const std::vector<RigidBody>& bodies() const { return bodies_; }
  // Fluid load of the last stage evaluated, per body.
  const std::vector<BodyLoad>& fluid_loads() const { return loads_; }
  // Contact impulse accumulated since the start, per body, N s (N s/m in 2D).
  const std::vector<Vec3>& contact_impulse() const { return impulse_; }
  const HardContacts& contacts() const { return contacts_; }
  const BodySurfaces& surfaces() const { return surfaces_; }
  std::size_t contact_count() const { return contact_count_; }

  // sph_ale::BoundaryMotion
  void set_stage(double t, int stage, sph_ale::SurfaceElements& elements) override;
  void stage_loads(double t, int stage, const sph_ale::SurfaceElements& elements) override;
  void advance_stage(int stage, double dt) override;
  void end_step(double t, double dt, sph_ale::SurfaceElements& elements) override;
  void restore_step_start(sph_ale::SurfaceElements& elements) override;
  double max_element_speed() const override;

 private:
  Kinematics kinematics(const RigidBody& b) const;

  int dimension_;
  Vec3 gravity_;
  std::vector<RigidBody> bodies_;
  std::vector<BodyState> start_;   // states at the start of the step
  std::vector<BodyLoad> loads_;
  std::vector<Vec3> impulse_;
  std::vector<std::size_t> walls_;
  BodySurfaces surfaces_;
  HardContacts contacts_;
  std::size_t contact_count_ = 0;
};

// Builds the bodies of a configuration (shapes, mass, inertia, initial state, locks).
// Throws std::invalid_argument with a one-line message naming the body on bad input.
std::vector<RigidBody> make_bodies(const BodiesConfig& config, int dimension);

}  // namespace coupling
