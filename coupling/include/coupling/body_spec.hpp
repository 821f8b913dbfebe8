// Configuration of the rigid bodies and of the hard-sphere contact model: plain data, no
// parsing. The standalone driver's scene reader fills it from [[body]] and [contact];
// every default here is the documented default of the matching scene key.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "sph_ale/vec.hpp"

namespace coupling {

using sph_ale::Vec3;

struct BodySpec {
  enum class Kind { Circle, Polygon, Sphere, Box, Stl };
  Kind kind = Kind::Circle;
  std::string name;
  double radius = 0.0;               // circle, sphere, m
  Vec3 size = Vec3::Zero();          // box edges, m
  std::vector<Vec3> points;          // polygon vertices at t = 0 (world), m
  std::string file;                  // STL (world coordinates after scale, translate)
  double scale = 1.0;
  Vec3 translate = Vec3::Zero();
  Vec3 position = Vec3::Zero();      // centre (circle, sphere, box), m
  double angle_deg = 0.0;            // initial rotation about z (circle, polygon, box), deg
  double density = 0.0;              // kg/m^3; exactly one of density and mass
  double mass = 0.0;                 // kg (kg/m in 2D)
  Vec3 velocity = Vec3::Zero();      // m/s
  Vec3 angular_velocity = Vec3::Zero();  // rad/s (2D: z component)
  std::vector<std::string> locks;    // "x", "y", "z", "rx", "ry", "rz"
  double restitution = 0.8;          // normal coefficient of restitution
  double friction = 0.0;             // Coulomb coefficient
  // Added-mass stabilisation (rigid_body.hpp): m_a = coefficient * rho_fluid * volume;
  // 0 = off. About 1 for a circle or sphere-like body; needed below the density ratio
  // where the explicit coupling goes unstable (docs/validation.md).
  double added_mass_coefficient = 0.0;
  // Held fixed (an immovable wall, loads reported) until this time, then free with its
  // velocity and angular_velocity, e.g. while a flow is spun up around it; s, 0 = free
  // from the start.
  double release_time = 0.0;
  // The run stops (status "stopped", exit code 0) once the body's centre leaves the box
  // [stop_min, stop_max] (the first dimension components), e.g. when a block has been drawn
  // under a cover; unbounded by default.
  Vec3 stop_min = Vec3::Constant(-std::numeric_limits<double>::infinity());
  Vec3 stop_max = Vec3::Constant(std::numeric_limits<double>::infinity());
};

struct ContactConfig {
  // Impacts slower than this are resolved as perfectly inelastic (resting contact);
  // 0 = automatic: max(2 |g| dt, sqrt(2 |g| 0.1 dx)).
  double rest_speed = 0.0;   // m/s
  int iterations = 20;       // sequential-impulse sweeps per step
  double slop = 0.0;         // allowed overlap before position projection, m; 0 = 1e-3 dx
};

struct BodiesConfig {
  std::vector<BodySpec> bodies;
  double fluid_density = 1000.0;  // rho0 of the fluid, kg/m^3 (for the added mass)
  ContactConfig contact;
};

}  // namespace coupling
