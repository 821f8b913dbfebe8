// Hard-sphere (impulse) contact model for rigid bodies of arbitrary convex shape and for
// walls made of surface elements (DESIGN.md §4). Contacts are found at the end of each
// step from overlaps and resolved instantaneously, with no contact stiffness and so no
// t_c/50 step limit:
//   normal:   j_n = -(1 + e) v_n / K_n,   K_n = n.(M_a^-1 n) + (I_a^-1 (r_a x n)) x r_a . n + (b)
//   friction: j_t = -v_t / K_t, clamped to |j_t| <= mu j_n (Coulomb)
// solved by sequential impulses (Gauss-Seidel sweeps over the contacts with accumulated,
// non-negative normal impulses), which also settles several simultaneous contacts.
//
// Impact timing. A fast impact with a wall (approach speed above the rest speed) is
// rewound to its time of impact inside the step, tau from d - v_n tau + a_n tau^2 / 2 = 0
// with the step's mean acceleration, the impulse applied there, and the body advanced
// again over tau; a ballistic bounce is then exact whatever the step.
//
// Resting contact. Approach speeds below the rest speed v_r = max(2 |g| dt,
// sqrt(2 |g| 0.1 dx)) are resolved with e = 0 and the remaining overlap beyond a slop is
// removed by moving the bodies (position projection, no velocity change). A body resting
// on a bed thus receives each step the impulse that cancels what gravity and the fluid
// gave it: the mean contact force equals the net load. Rebounds lower than about
// v_r^2 / 2|g| (0.1 dx at coarse steps) are not resolved: the model stops being valid
// there and in dense piles with many simultaneous contacts, where the sweeps converge
// slowly (use LIGGGHTS' soft spheres there).
#pragma once
#include <cstddef>
#include <vector>

#include "coupling/body_spec.hpp"
#include "coupling/rigid_body.hpp"
#include "sph_ale/surface_elements.hpp"

namespace coupling {

struct Contact {
  int a = -1, b = -1;     // body indices; b = -1: a wall element
  std::size_t element = 0;
  Vec3 point = Vec3::Zero();  // world contact point
  Vec3 n = Vec3::UnitY();     // unit normal, pushes body a along +n
  double depth = 0.0;         // overlap, m (> 0)
  Vec3 wall_velocity = Vec3::Zero();
  double e = 0.0, mu = 0.0;
  double approach = 0.0;      // approach speed -v_n before the contact, m/s
  bool fast = false;          // approach above the rest speed: bounces with e
  double target = 0.0;        // normal velocity after the contact
  double jn = 0.0;            // accumulated normal impulse
  Vec3 jt = Vec3::Zero();     // accumulated friction impulse
};

// A fast impact (one that bounces), for the contact log.
struct Impact {
  int a = -1, b = -1;
  std::size_t element = 0;
  double before_end = 0.0;  // time of impact before the end of the step, s
  double approach_speed = 0.0;
  double impulse = 0.0;     // normal impulse, N s
};

class HardContacts {
 public:
  HardContacts(const ContactConfig& cfg, double dx, double gravity);

  // Finds and resolves the contacts of the bodies (end-of-step states; `start` holds the
  // states at the start of the step) with each other and with the wall elements listed.
  // Adds the impulses given to each body to `impulse`.
  void resolve(std::vector<RigidBody>& bodies, const std::vector<BodyState>& start,
               const sph_ale::SurfaceElements& elements, const std::vector<std::size_t>& walls,
               double dt, std::vector<Vec3>& impulse);

  double rest_speed(double dt) const;
  const std::vector<Contact>& last_contacts() const { return contacts_; }
  double max_overlap() const { return max_overlap_; }
  const std::vector<Impact>& last_impacts() const { return impacts_; }

  // Contact detection only (public for tests).
  void detect(const std::vector<RigidBody>& bodies, const sph_ale::SurfaceElements& elements,
              const std::vector<std::size_t>& walls, double dt, std::vector<Contact>& out) const;

 private:
  void sweep(std::vector<RigidBody>& bodies, std::vector<Contact>& cs, std::vector<Vec3>& impulse,
             bool only_body, int body, int iterations) const;
  void project(std::vector<RigidBody>& bodies, const std::vector<Contact>& cs) const;

  ContactConfig cfg_;
  double dx_, g_;
  std::vector<Contact> contacts_;
  std::vector<Impact> impacts_;
  double max_overlap_ = 0.0;
};

}  // namespace coupling
