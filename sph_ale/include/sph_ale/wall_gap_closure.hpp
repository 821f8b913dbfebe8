// Wall gap closure: an ALE transport-velocity correction that keeps the fluid against walls.
//
// The partial-Riemann wall flux balances a particle's pressure at any distance from a wall
// (the consistency factors f_k of solver.cpp make sum_k f_k beta_k = gamma_i there), so
// once a moving body has pushed the fluid away nothing brings it back: on a floating body
// the nearest particles sat 1.4 dx from its faces, and the body floated too high. The
// factor itself measures the gap: for the first row of a lattice at distance d from a flat
// wall (2D, h = 1.5 dx) f = 0.92 / 1.04 / 1.38 / 3.7 at d = 0.3 / 0.5 / 0.8 / 1.4 dx. A
// particle whose factor exceeds the lattice value f_lat (the factor at d = dx/2) moves
// towards the wall with the transport velocity (Vila 1999: the ALE scheme stays
// conservative for any u0)
//   u0_i = u_i - kappa c0 omega_i h sum_k max(f_k - f_lat, 0) beta_k      (|.| capped at kappa c0)
// beta_k = sum_b s_b W_ib n_b of the wall cluster k (n_b into the fluid), omega_i the
// solver's wall-particle weight (0 where a free surface is in the support). Never away
// from a wall: f < f_lat is also what a thin layer under a free surface gives, and the wall
// pressure pushes an approaching particle back anyway.
#pragma once

namespace sph_ale {

class WendlandC2;

// f_lat: gamma . n / beta of a particle in the first row of a square (2D) or cubic (3D)
// lattice of spacing dx whose last row is dx/2 from a flat wall, beta the continuous
// wall integral of W (element sums of size ~dx reproduce it within 0.3 %). Exact lattice
// sum, quadrature for the integral.
double lattice_wall_factor(const WendlandC2& kernel, double dx, int dimension);

}  // namespace sph_ale
