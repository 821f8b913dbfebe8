// Dry body elements: a body's surface elements take part in the boundary terms only where
// the fluid touches them.
//
// The boundary consistency factors (solver_wall_renormalisation.cpp) scale each particle's
// wall weights so that sum_k f_k beta_k = gamma_i, the truncation of its kernel support.
// Any element within the support is given that role, so a body approaching the free
// surface, or separated from the fluid by a void, is treated as a wall in contact with
// every particle within 2h: a free-surface particle 2 dx below a wedge received the
// partial-Riemann impact pressure rho c V of the wedge through the air, and the wedge's
// entry force ran ahead of the measurement (Zhao et al. 1997: peak at 10 ms instead of
// 14.5 ms, L2 0.54 at dx 0.01 m; docs/bodies.md). Here an element is wet in proportion to
// the fluid directly in front of it,
//   phi_b = min(1, sum_i s(d_i; 0.75 dx, 1.25 dx) s(-d_i; 0.5 dx, 1 dx) s(l_i; 0.75 dx, 1 dx)),
// d_i = (x_i - x_b).n_b the particle's normal distance (behind the plane down to -dx:
// contact_weight), l_i its lateral offset and s(x; a, b) the linear ramp from 1 at x <= a to 0 at x >= b (the first row of a
// lattice sits at dx/2; in 3D a lattice column is at most dx/sqrt(2) away laterally); every
// particle's weights of element b are multiplied by phi_b before the consistency fit: a
// particle facing only dry elements is a free-surface particle. The sum is over owned
// particles, so ranks add their parts (no minimum across ranks). Static walls are always
// wet (a tank's fluid is against them from the start). Solver::compute_element_contact.
#pragma once
#include <algorithm>

namespace sph_ale {

inline double dry_ramp(double x, double full, double none) {
  return std::clamp((none - x) / (none - full), 0.0, 1.0);
}

// One particle's contribution to the contact of an element, from its normal distance and
// lateral offset in units of dx. A particle up to half a dx behind the element's plane is
// in contact too (it has penetrated the body, or is squeezed in a film under it: without it
// the element went dry and let the heavy square land on such particles, which then left
// through the bed), faded out to one dx behind; deeper, it belongs to another face.
inline double contact_weight(double normal_dx, double lateral_dx) {
  // continuous in both (a jump turned round-off differences between MPI decompositions
  // into different trajectories)
  return dry_ramp(normal_dx, 0.75, 1.25) * dry_ramp(-normal_dx, 0.5, 1.0) * dry_ramp(lateral_dx, 0.75, 1.0);
}

}  // namespace sph_ale
