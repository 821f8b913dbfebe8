// Boundary surface elements (Marongiu et al. 2010): centre x_b, unit normal n_b pointing
// into the fluid, area s_b (length in 2D), velocity u_b and the owner (a wall or a body).
// Each stage the solver fills the element pressure (paper eq. 4, pressure below)
//   P_b = sum_j 2 w_j P*_bj W_bj
// and its load on the owner (eq. 5) F_b = - s_b P_b n_b. The same partial-Riemann values
// enter the fluid momentum, so fluid and walls exchange momentum exactly.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "sph_ale/vec.hpp"

namespace sph_ale {

// What an element imposes on the fluid: a wall (its velocity, no mass through it), an
// inflow (a normal velocity, the element stays in place) or an outflow (a pressure;
// particles pass through it). Open boundaries: solver_open_boundaries.cpp.
enum class ElementKind : unsigned char { Wall = 0, Inflow = 1, Outflow = 2 };

struct SurfaceElements {
  std::vector<Vec3> x;         // centre, m
  std::vector<Vec3> n;         // unit normal into the fluid
  std::vector<double> area;    // m^2 (m in 2D)
  std::vector<Vec3> u;         // velocity, m/s
  std::vector<int> owner;      // index into owner_names
  std::vector<double> pressure;  // P_b, Pa (output)
  std::vector<Vec3> force;       // -s_b P_b n_b, N (N/m in 2D)
  // Shepard-normalised element pressure sum_j 2 w_j P* W / sum_j 2 w_j W: the local
  // pressure a sensor reads (P_b of eq. 4 carries the kernel-sum error, ~2 % here, but
  // keeps the exchanged momentum exact, so forces use P_b).
  std::vector<double> pressure_shepard;
  std::vector<ElementKind> kind;           // wall, inflow or outflow
  std::vector<double> imposed_pressure;    // outflow: the pressure the element imposes, Pa

  std::vector<std::string> owner_names;
  std::vector<char> owner_is_body;  // a body's (coupling layer) or a wall's elements

  std::size_t size() const { return x.size(); }

  int add_owner(const std::string& name, bool is_body = false) {
    owner_names.push_back(name);
    owner_is_body.push_back(is_body);
    return static_cast<int>(owner_names.size()) - 1;
  }

  void add(const Vec3& centre, const Vec3& normal, double a, const Vec3& velocity, int who) {
    x.push_back(centre); n.push_back(normal.normalized()); area.push_back(a);
    u.push_back(velocity); owner.push_back(who); pressure.push_back(0.0);
    pressure_shepard.push_back(0.0);
    force.push_back(Vec3::Zero());
    kind.push_back(ElementKind::Wall);
    imposed_pressure.push_back(0.0);
  }

  // an element of an open boundary (inflow or outflow): fixed in place whatever its velocity
  bool open(std::size_t b) const { return kind[b] != ElementKind::Wall; }

  // Sum of a per-element quantity (one entry per element) over each owner's elements.
  std::vector<Vec3> sum_by_owner(const std::vector<Vec3>& per_element) const {
    std::vector<Vec3> f(owner_names.size(), Vec3::Zero());
    for (std::size_t b = 0; b < size(); ++b) f[owner[b]] += per_element[b];
    return f;
  }
  // Total load on each owner.
  std::vector<Vec3> owner_forces() const { return sum_by_owner(force); }
};

// Wetted fraction of an element from its kernel sum N_b = sum_j 2 w_j W~_bj (~1 on a flat
// wetted wall): 0 at N_b <= 0.3 (contact lines, droplets), 1 at N_b >= 0.5, linear between.
// Blends the element's load (solver_fluxes.cpp) and marks dry elements (film_pressure.cpp).
inline double element_wetness(double weight) { return std::clamp((weight - 0.3) / 0.2, 0.0, 1.0); }

// Two surfaces face each other (a film between two solids) when their normals into the
// fluid are more than 120 deg apart. Used by the film pressure and the wall gap closure.
inline bool surfaces_face(const Vec3& n_a, const Vec3& n_b) { return n_a.dot(n_b) < -0.5; }

}  // namespace sph_ale
