// Configuration of an SPH-ALE run: plain data, no parsing. The scene reader of the
// standalone driver (sph_ale/driver/scene.*) and the LIGGGHTS fix both fill this struct;
// every default here is the documented default of the matching scene key.
#pragma once
#include <string>
#include <vector>

#include "sph_ale/reconstruction.hpp"
#include "sph_ale/vec.hpp"

namespace sph_ale {

// A rectangular block (2D) or box (3D) filled with fluid particles on a regular lattice
// of spacing dx, cell-centred (the first particle sits dx/2 inside the block's corner).
struct FluidBlockSpec {
  Vec3 min = Vec3::Zero();  // m
  Vec3 max = Vec3::Zero();  // m
  Vec3 velocity = Vec3::Zero();  // initial velocity, m/s
  bool hydrostatic = true;  // initial pressure rho0 g (surface - z) with surface = max along -g
};

// A wall made of surface elements. Normals point into the fluid.
struct WallSpec {
  enum class Kind { Box, Polygon, Stl };
  Kind kind = Kind::Box;
  std::string name;                 // used in output (forces CSV, VTK)
  Vec3 min = Vec3::Zero();          // box corners, m
  Vec3 max = Vec3::Zero();
  bool fluid_inside = true;         // box/polygon: fluid inside (tank) or outside (obstacle)
  std::vector<bool> open_faces;     // box: faces without elements, order -x,+x,-y,+y,-z,+z
  std::vector<Vec3> points;         // polygon vertices (2D, counter-clockwise or not)
  std::string file;                 // STL file
  double scale = 1.0;               // STL scale
  Vec3 translate = Vec3::Zero();    // STL translation, m
  Vec3 velocity = Vec3::Zero();     // prescribed rigid translation velocity, m/s
};

// An open boundary (DESIGN.md 3; sph_ale/src/solver_open_boundaries.cpp): a flat
// axis-aligned rectangle (a segment in 2D) of surface elements through which fluid enters
// or leaves. Inflow: the elements impose the normal velocity `speed` (the partial Riemann
// problem of a wall moving at that speed, which stays in place) and a particle is created
// dx/2 in front of an element wherever no particle lies within dx of that point; the new
// particle carries the hydrostatic pressure below `level`. Outflow: the elements impose
// the hydrostatic pressure rho0 |g| (level - height), zero above the level, and particles
// that pass behind the plane are removed.
struct OpenBoundarySpec {
  enum class Kind { Inflow, Outflow };
  Kind kind = Kind::Inflow;
  std::string name;
  Vec3 min = Vec3::Zero();   // corners; min[axis] == max[axis]
  Vec3 max = Vec3::Zero();
  int axis = 0;              // the plane's normal axis (0 x, 1 y, 2 z)
  double side = 1.0;         // normal into the fluid: side * e_axis
  double speed = 0.0;        // inflow: velocity along the normal into the fluid, m/s (> 0)
  double level = 0.0;        // height (along -g) of the free surface of the imposed pressure, m
  // outflow: the imposed level follows outgoing long surface waves (non-reflecting,
  // solver_open_boundaries.cpp); false: the level stays fixed (reflects them)
  bool absorbing = true;
  Vec3 normal() const { Vec3 n = Vec3::Zero(); n[axis] = side; return n; }
};

// A pressure probe: pressure interpolated at a point (Shepard-normalised kernel sum).
struct ProbeSpec {
  std::string name;
  Vec3 position = Vec3::Zero();
};

struct SimConfig {
  int dimension = 2;
  Vec3 domain_min = Vec3::Zero();  // particles leaving this box stop the run, m
  Vec3 domain_max = Vec3::Zero();

  // fluid
  double rho0 = 1000.0;    // kg/m^3
  double c0 = 0.0;         // m/s; 0 = 20 sqrt(g H_max) from the fluid blocks
  double gamma = 7.0;
  Vec3 gravity = Vec3(0.0, -9.81, 0.0);  // m/s^2

  // numerics
  double dx = 0.0;          // particle spacing, m (required)
  double h_over_dx = 1.5;   // smoothing length over spacing (support 2h)
  double cfl = 0.6;         // acoustic CFL on h / (c + |u|)
  double force_cfl = 0.25;  // body-force limit dt <= force_cfl sqrt(h / |a|)
  int order = 2;            // 1 = first order, 2 = MUSCL
  Limiter limiter = Limiter::VanAlbada;
  double t_end = 1.0;       // s
  double max_density_ratio = 0.2;  // |rho/rho0 - 1| above this is a blow-up
  // Near walls, multiply the pressure/flux force of a particle by T_i^-1, where T_i is the
  // discrete response of that force to a linear pressure field (see solver_wall_renormalisation.cpp), so that
  // hydrostatic states balance exactly. Breaks exact fluid-wall momentum exchange by the
  // size of the correction; false keeps the scheme exactly conservative.
  bool wall_renormalisation = true;
  // Mirror images also at single flat static walls within a support of the free surface
  // (pressure below rho0 |g| 2h), with the MUSCL slope kept at every mirrored particle and
  // the images' wall-normal force returned to the loads (solver_wall_renormalisation.cpp).
  // On by default since 2026-12-17: a tank at rest stays at rest to 2.1e-3 m/s in 3D
  // (5.9e-3 without) and 2D runs 60 s without bursts; off, a fixed submerged sphere reads
  // its buoyancy within 0.2 % instead of -1.8 % (docs/validation.md, item 5).
  bool free_surface_images = true;
  bool film_pressure = true;  // pressure in unresolved films between solids (film_pressure.hpp)
  // Body elements take part in the boundary terms only where the fluid touches them
  // (dry_elements.hpp). On by default since 2026-12-17 (fifth session): the wedge's L2 force
  // error 0.54 -> 0.28 at dx 0.01 m; false = the earlier scheme (every element in a
  // particle's support is a wall in contact).
  bool dry_body_elements = true;
  // Wall gap closure (wall_gap_closure.hpp): first-row particles farther than dx/2 from
  // a wall move towards it at up to kappa c0 (ALE transport velocity). kappa; 0 = off
  // (the Lagrangian scheme).
  double wall_gap_closure = 0.0;
  // Particle shifting after each step (solver_particle_shifting.cpp): dr = -A h^2 grad C,
  // at most 0.05 h per step, none within a support of the free surface; mass and momentum
  // unchanged. A; 0 = off (the default: a 2D tank at rest drifts to 8e-3 m/s over 60 s with
  // A = 0.03; docs/bodies.md).
  double particle_shifting = 0.0;
  // Constant particle masses (solver_fluxes.cpp): the Riemann solver's interface velocity
  // moves volume between particles instead of mass (dm_i/dt = 0, the pair's
  // 2 w_i w_j |W'| (u*_n - s_ij) enters dw_i/dt and leaves dw_j/dt; the momentum flux is
  // p* alone), the Riemann-SPH form of Zhang, Hu & Adams 2017. Needs the Lagrangian
  // transport velocity (no wall gap closure). false = Vila's mass fluxes (the default).
  bool constant_mass = false;
  // Lower bound of the partial-Riemann wall pressure P*: a wall pushes but does not pull
  // fluid below this (gauge) pressure. Off by default: a floor at 0 Pa changed the wedge
  // force by 2 % only and made the dam break at cfl = 3 blow up (tests/python/test_stability.py).
  double wall_min_pressure = -1e30;  // Pa
  // Cap C on lambda_i dt of the wall's acoustic relaxation (solver_fluxes.cpp,
  // wall_damping_factor): the impulsive part rho c (u_w - u).n of the partial-Riemann wall
  // pressure is scaled by min(1, C / (lambda_i cfl h / c0)). 0 = off (the default); 1 lifts
  // the dam break's stable cfl from 1.0 to 1.3 (docs/validation.md, Speed).
  double wall_damping_limit = 0.0;
  // Skin of the candidate pairs (Verlet 1967; solver.cpp, build_neighbours), in kernel
  // supports: a grid build lists each particle's neighbours within (1 + skin) support, and
  // the stages that follow list their pairs from those until a particle has moved skin / 2.
  // 0 = the grid is rebuilt every stage. Only the order of the sums depends on it.
  double neighbour_skin = 0.1;
  double max_dt = 0.0;      // s, upper bound of the step; 0 = none (needed without fluid)
  int threads = 0;          // OpenMP threads, 0 = default

  // output
  std::string out_dir = "out";
  double output_interval = 0.05;  // s between VTK frames and CSV rows
  bool write_vtk = true;
  bool progress = true;

  std::vector<FluidBlockSpec> blocks;
  std::vector<WallSpec> walls;
  std::vector<ProbeSpec> probes;
  std::vector<OpenBoundarySpec> open_boundaries;

  double h() const { return h_over_dx * dx; }
};

}  // namespace sph_ale
