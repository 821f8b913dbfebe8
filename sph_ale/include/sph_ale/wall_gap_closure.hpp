// Wall gap closure: an ALE transport-velocity correction that keeps the fluid against walls.
//
// The partial-Riemann wall flux balances a particle's pressure at any distance from a wall
// (the consistency factors of solver_wall_renormalisation.cpp make sum_k f_k beta_k = gamma_i there), so once a
// moving body has pushed the fluid away nothing brings it back: beside a floating body the
// nearest particles sat 1.4 dx from its faces, and the body floated too high. A particle of
// the first row (no neighbour between it and its nearest wall element b) whose distance
// d_i = (x_i - x_b).n_b exceeds the lattice's dx/2 moves towards the wall with the
// transport velocity (Vila 1999: the ALE scheme stays conservative for any u0)
//   u0_i = u_i - kappa c0 s_i min((d_i - dx/2) / h, 1) n_b,  s_i = clamp(4 N_i / N_lat - 1, 0, 1)
// N_i the particle's fluid neighbours, N_lat those of a full support on the lattice: a
// particle with half a support of fluid or more (beside a wall, also at the waterline) is
// held, one with a quarter or less (a drop, a jet leaving a wall) is not. Never away
// from a wall (the wall pressure pushes an approaching particle back); not in a film
// between two solids (an element facing the nearest one, surfaces_face(), within 1.5 dx
// of the particle): pulled into the gap under a sinking square, the particles held it
// 0.6 dx above the bed (the film there is film_pressure.hpp's). Solver::apply_wall_gap_closure.
// Its cost: the fluid flows through the pulled particles, so their masses drift apart with
// each push and pull of a landing (a dropped square at dx 0.01 m: 0.18-4.8 x the lattice
// mass at 4.5 s, metrics.particle_mass_spread; with the particle shifting it then blew up
// at 5.85 s). Moving the particles with their mass instead keeps the masses but held the
// light square flat (docs/bodies.md, branch experiment/gap-closure-displacement).
// A geometric distance rather than the consistency factor: f_k measured the gap on flat
// walls, but beside a convex body (a sphere of 6 dx) it pulled the fluid in too far and
// the spheres floated 7-16 % deep.
#pragma once
#include "sph_ale/vec.hpp"

namespace sph_ale {

// Neighbours of a particle within the support on the full lattice of spacing dx.
inline int lattice_neighbour_count(double dx, double support, int dimension) {
  const int reach = static_cast<int>(support / dx) + 1;
  int count = 0;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = dimension == 3 ? -reach : 0; k <= (dimension == 3 ? reach : 0); ++k) {
        const double r2 = (i * i + j * j + k * k) * dx * dx;
        if (r2 > 0.0 && r2 < support * support) ++count;
      }
  return count;
}

struct WallGap {
  double gap = 0.0;  // d_i - dx/2 (> 0), 0 when i is not a first-row particle or is near enough
  Vec3 normal = Vec3::Zero();  // n_b of the nearest element, into the fluid
};

// xi the particle, (xb, nb) its nearest wall element; for_each_neighbour(f) calls f(x_j)
// for the particle's fluid neighbours. A neighbour "between" i and the wall is nearer to it
// by more than dx/2 and within dx of i's normal line.
template <class ForEachNeighbour>
WallGap first_row_gap(const Vec3& xi, const Vec3& xb, const Vec3& nb, double dx,
                      ForEachNeighbour&& for_each_neighbour) {
  const double d = (xi - xb).dot(nb);
  WallGap g;
  if (!(d > 0.5 * dx)) return g;
  bool shielded = false;
  for_each_neighbour([&](const Vec3& xj) {
    const Vec3 r = xj - xi;
    const double towards = -r.dot(nb);  // how much nearer the wall j is
    if (towards > 0.5 * dx && (r + towards * nb).squaredNorm() < dx * dx) shielded = true;
  });
  if (shielded) return g;
  g.gap = d - 0.5 * dx;
  g.normal = nb;
  return g;
}

}  // namespace sph_ale
