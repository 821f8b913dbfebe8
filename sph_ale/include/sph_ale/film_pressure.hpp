// Pressure in fluid films thinner than the particles can resolve (a body resting on, or
// about to touch, a wall).
//
// The fluid keeps about dx/2 from every surface, more from moving ones, so where a body
// comes within a kernel support of another surface no particle stays between them: the
// elements there are dry and, by eq. 4, carry no pressure. A real film of water transmits
// the pressure of the fluid around it (the quasi-static limit of lubrication theory), and
// without it a body resting on the bed carries the water above it as if stuck to the bed
// (a flat face: 6.5 times its submerged weight, a sphere: +40 %). Closure: an element b
// of a body with kernel weight N_b = sum_j 2 w_j W~_bj below the wetted range (dryness
// d_b = 1 - clamp((N_b - 0.3)/0.2, 0, 1), the same blend as the element loads) that faces
// an element c of a wall within a kernel support (n_b . n_c < -0.5, c in front of b
// or less than a quarter support behind it: resting contacts overlap a little)
// is topped up to the film pressure
//   p_f = max(0, P_w + rho0 g . (x_b - x_w))
// from the nearest wetted element w of its own body (N_w >= 0.5, Shepard pressure P_w),
// carried hydrostatically to b: with P_load the pressure its fluid load already carries
// (the few particles that reach it), the pair exchanges
//   F_b = - d_b s_b max(0, p_f - P_load) n_b,   F_c = - F_b
// (a force between the two solids; the fluid's momentum is not involved, so fluid plus
// solids still conserve momentum). A dry element with no wetted element on its body (a body
// out of the water) gets nothing. Dynamic film pressures (squeeze flow in a fast approach)
// are not modelled, nor films between two bodies: in a pile of disks of 2.5 dx (few wetted
// elements, the nearest far from the film) such films pushed the disks apart and fed
// energy in until disks left the tank (examples/liggghts_many_disks).
#pragma once
#include <vector>

#include "sph_ale/cell_grid.hpp"
#include "sph_ale/surface_elements.hpp"

namespace sph_ale {

struct FilmPressureStats {
  std::size_t elements = 0;  // body elements that received a film load
  double max_pressure = 0.0;  // Pa
};

// Scratch arrays kept between calls (no allocation in a step once they have grown).
struct FilmPressureWorkspace {
  std::vector<std::size_t> wet_start, wet;  // wetted body elements grouped by owner (CSR)
};

// Adds the film loads to E.force. weight[b] = N_b, load_pressure[b] = the pressure of its
// fluid load (E.force[b] = -s_b load_pressure[b] n_b); E.pressure_shepard holds the
// Shepard pressures; grid holds E.x with cells of at least `support`.
FilmPressureStats apply_film_pressure(SurfaceElements& E, const std::vector<double>& weight,
                                      const std::vector<double>& load_pressure, const CellGrid& grid,
                                      double support, double rho0, const Vec3& gravity,
                                      FilmPressureWorkspace& work);

}  // namespace sph_ale
