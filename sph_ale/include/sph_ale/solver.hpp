// SPH-ALE solver (Vila 1999; Marongiu et al. 2010), weakly compressible Tait fluid.
// Per particle i, with transport velocity u0 (Lagrangian by default, u0 = u) and
// grad_i W_ij = |W'(r)| e_ij, e_ij = (x_j - x_i)/r:
//   dx_i/dt = u0_i
//   dw_i/dt = w_i sum_j w_j (u0_j - u0_i).grad_i W_ij - w_i sum_b s_b (u0_b - u0_i).n_b W_ib
//   dm_i/dt = - w_i sum_j w_j 2 rho*(u*_n - u0_ij.e_ij) |W'|
//   d(m u)_i/dt = - w_i sum_j w_j 2 [rho* u* (u*_n - u0_ij.e_ij) + P* e_ij] |W'|
//                 + w_i sum_b 2 s_b P*_ib n_b W_ib + m_i g
// (rho*, u*, P*) solve the linearised Riemann problem between the MUSCL-reconstructed
// states at the pair midpoint (pairs) or at the element centre (walls, partial Riemann).
// Pair fluxes are evaluated once per unordered pair in a canonical order, so mass and
// momentum are conserved to round-off. Time stepping: SSP-RK3 (rk3.hpp).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sph_ale/cell_grid.hpp"
#include "sph_ale/blowup.hpp"
#include "sph_ale/config.hpp"
#include "sph_ale/eos.hpp"
#include "sph_ale/film_pressure.hpp"
#include "sph_ale/kernel.hpp"
#include "sph_ale/particles.hpp"
#include "sph_ale/riemann.hpp"
#include "sph_ale/surface_elements.hpp"

namespace sph_ale {

// Moves surface elements that belong to bodies and receives their loads; the coupling
// layer implements it. The solver calls, in every SSP-RK3 step:
//   for each stage s = 0, 1, 2:  set_stage -> (fluid right-hand side) -> stage_loads
//                                -> (fluid stage update) -> advance_stage(s, dt)
//   end_step (after the last stage: contacts, final element placement)
// so bodies advance with the same stage coefficients as the fluid.
class BoundaryMotion {
 public:
  virtual ~BoundaryMotion() = default;
  // Set element positions and velocities for the stage evaluated at time t.
  virtual void set_stage(double t, int stage, SurfaceElements& elements) = 0;
  // Element loads of that stage are ready (elements.force, elements.pressure).
  virtual void stage_loads(double t, int stage, const SurfaceElements& elements) = 0;
  // Form the next stage state with the fluid's coefficients (stage s of kSSPRK3).
  virtual void advance_stage(int stage, double dt) = 0;
  // The step is complete at time t: final positions of the elements.
  virtual void end_step(double t, double dt, SurfaceElements& elements) = 0;
  // The step is discarded (blow-up): back to its start.
  virtual void restore_step_start(SurfaceElements& elements) = 0;
  // Largest speed of any element, for the CFL condition.
  virtual double max_element_speed() const = 0;
};


struct FluidTotals {
  double mass = 0.0;
  Vec3 momentum = Vec3::Zero();
  double kinetic_energy = 0.0;
  double max_speed = 0.0;
  Vec3 max_position = Vec3::Constant(-1e300);
  // the spread of the particle masses, which the ALE mass fluxes let drift apart from the
  // lattice's (relative to their mean; 0 / 1 / 1 without particles)
  double particles = 0.0;
  double mass_std_over_mean = 0.0, mass_min_over_mean = 1.0, mass_max_over_mean = 1.0;
};

class DomainDecomposition;
class SolidRegions;

// What an open boundary has passed so far (solver_open_boundaries.cpp): particles and mass
// created at an inflow, or removed behind an outflow, since the start.
struct OpenBoundaryTotals {
  std::string name;
  bool inflow = true;
  std::size_t particles = 0;
  double mass = 0.0;  // kg (kg/m in 2D)
};

class Solver {
 public:
  explicit Solver(const SimConfig& config);

  const SimConfig& config() const { return config_; }
  const TaitEOS& eos() const { return eos_; }
  const WendlandC2& kernel() const { return kernel_; }
  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  SurfaceElements& elements() { return elements_; }
  const SurfaceElements& elements() const { return elements_; }

  // Runs this solver as one rank of a domain decomposition (call once, before the first
  // evaluate or step): keeps the particles inside this rank's box; the others' near it
  // arrive as halo particles each stage. particles() then holds the owned particles
  // first (owned() of them) and the halo after them.
  void set_decomposition(DomainDecomposition* decomposition);
  const DomainDecomposition* decomposition() const { return decomp_; }
  std::size_t owned() const { return decomp_ ? n_owned_ : particles_.size(); }
  // All ranks' particles on rank 0 (empty elsewhere), or this solver's particles when
  // serial; collective under a decomposition. For output frames.
  Particles gathered_particles() const;
  // Under a decomposition whose ranks hold different surface elements (the LIGGGHTS fix),
  // completes the per-element sums of eq. 4 over the ranks: called each stage with this
  // rank's parts of sum_j 2 w_j P* W (pressure) and sum_j 2 w_j W (weight), n elements.
  // Without it, a decomposition adds the ranks' parts with an allreduce (every rank
  // holding every element, as the standalone driver does).
  using ElementReduction = std::function<void(double* pressure, double* weight, std::size_t n)>;
  void set_element_reduction(ElementReduction reduce) { element_reduction_ = std::move(reduce); }
  // Canonical order of the elements (a key per element, unique; default: the element
  // index), in which each particle visits the elements it sees: ranks that number the same
  // elements differently (the LIGGGHTS fix) then compute the same fluxes. The vector must
  // outlive the solver's use of it and hold a key for every element.
  void set_element_order(const std::vector<std::uint64_t>* keys) { element_order_ = keys; }
  // Removes the owned particles for which remove(x) is true (between steps, e.g. where a
  // new body appears); returns how many.
  std::size_t remove_particles(const std::function<bool(const Vec3&)>& remove);
  // Removes the owned particles inside the solids or within dx/4 of their surfaces
  // (solid_regions.hpp); the constructor does it for the scene's obstacles, the LIGGGHTS fix
  // for its closed mesh walls. Returns how many; removed_inside_walls() counts them all.
  std::size_t remove_fluid_inside(const SolidRegions& solids);
  std::size_t removed_inside_walls() const { return removed_inside_walls_; }

  double time() const { return time_; }
  std::size_t steps() const { return steps_; }
  // Builds of the particle grid and candidate pairs so far (three stages a step; fewer
  // builds with a larger numerics.neighbour_skin).
  std::size_t neighbour_builds() const { return neighbour_builds_; }
  // One entry per [[open_boundary]], in the configuration's order: this rank's part.
  const std::vector<OpenBoundaryTotals>& open_boundaries() const { return open_totals_; }
  // The same summed over the ranks (collective under a decomposition).
  std::vector<OpenBoundaryTotals> open_boundary_totals() const;
  // The level an outflow imposes now (m): its `level`, or for an absorbing one the level
  // following the outgoing waves; NaN for an inflow.
  double open_boundary_level(std::size_t k) const;

  // Evaluates the right-hand side at the current state (fills derived fields, element
  // pressures and loads) without advancing; used at start-up and for diagnostics.
  void evaluate(BoundaryMotion* motion = nullptr);

  // One SSP-RK3 step. dt <= 0 picks the stable step (CFL and body-force limits), which is
  // capped at max_dt. Returns the dt taken.
  double step(double dt = 0.0, double max_dt = 1e300, BoundaryMotion* motion = nullptr);

  // Stable step from the last evaluation at the start of a step.
  double stable_dt() const;

  // Checks the state after a step; on failure the caller may restore_step_start().
  std::optional<BlowUp> check_state() const;
  void restore_step_start(BoundaryMotion* motion = nullptr);

  FluidTotals totals() const;
  double probe_pressure(const Vec3& position) const;  // Shepard-normalised kernel sum
  // Fluid clearance of each surface element (m): the smallest distance along its normal
  // of a fluid particle in front of it (lateral offset below 0.75 dx) among the particles
  // whose support holds it; +infinity where none. On a lattice beside a wall 0.5 dx; a
  // void between a body and the fluid shows as more than about 1.25 dx (docs/bodies.md).
  // From the neighbour lists of the last stage (the element grid where particles were
  // removed since: an outflow, remove_particles); collective under a regular-grid MPI
  // decomposition (minimum over the ranks); with an element reduction (the LIGGGHTS fix)
  // the values are this rank's.
  void element_clearance(std::vector<double>& clearance) const;
  double max_speed_seen() const { return max_speed_seen_; }
  // The impulse each surface element received since reset_element_impulse(), its loads of
  // the three Runge-Kutta stages weighted as the state is, dt (F_0 + F_1 + 4 F_2) / 6, and
  // the time that covers: impulse / time is the element's mean load over that span, free
  // of the acoustic ringing a single frame samples (without the wall renormalisation the
  // impulses on all elements balance the fluid's momentum change to round-off). Restarts
  // from zero if the number of elements changes; restore_step_start() takes a discarded
  // step's impulse back out.
  const std::vector<Vec3>& element_impulse() const { return element_impulse_; }
  double element_impulse_time() const { return element_impulse_time_; }
  // impulse / time per element: the mean loads since reset_element_impulse(); the current
  // loads where no time has passed since (or the elements changed) (output frames)
  std::vector<Vec3> element_mean_loads() const;
  void reset_element_impulse();
  std::size_t wall_penetrations() const { return penetrations_; }
  // With numerics.constant_mass: particles removed where two solids closed on them
  // (remove_trapped_particles), and their mass (this rank's).
  std::size_t trapped_particles_removed() const { return trapped_removed_; }
  double trapped_mass_removed() const { return trapped_mass_; }
  // Film loads of the last evaluated stage (film_pressure.hpp).
  const FilmPressureStats& film_pressure() const { return film_; }
  double wall_penetration_max_depth() const { return max_penetration_depth_; }

 private:
  std::optional<BlowUp> local_blowup() const;
  void update_derived();
  void build_neighbours();
  void compute_gradients();
  template <int Dim>
  void compute_gradients();
  void compute_fluxes();
  template <int Dim>
  void compute_pair_fluxes();
  template <int Dim, bool Muscl, Limiter Lim>
  void compute_pair_fluxes();
  void compute_element_loads();
  void rhs(double t, int stage, BoundaryMotion* motion);
  PrimitiveState wall_side_state(std::size_t i, const Vec3& at) const;
  // sum_b s_b W~_ib over particle i's wall elements, and the factor on the impulsive part
  // of its wall pressures (numerics.wall_damping_limit); solver_fluxes.cpp
  double wall_weight_sum(std::size_t i) const;
  double wall_damping_factor(std::size_t i) const;
  // a pressure increment dp from particle i along its MUSCL gradient, bounded by the spread
  // of its neighbours' pressures (no new extrema beyond the stencil's)
  double bounded_pressure_increment(std::size_t i, double dp) const {
    return std::abs(dp) > p_spread_[i] ? std::copysign(p_spread_[i], dp) : dp;
  }
  void compute_element_contact();  // solver_dry_elements.cpp
  void compute_wall_factors();
  void add_open_boundaries();
  void apply_open_boundaries();
  void absorb_outgoing_waves();
  void apply_wall_gap_closure();
  void shift_particles();
  std::size_t enforce_impermeability();
  void remove_trapped_particles();
  bool within_footprint(std::size_t b, const Vec3& r, double d) const;
  // removes the owned particles i with remove(i), drops the halo; the number removed
  std::size_t remove_owned_if(const std::function<bool(std::size_t)>& remove);
  // T_i, the response of i's pressure force to a linear pressure; false where det T_i is
  // too far from 1 to invert
  bool wall_response(std::size_t i, const Mat3& t_pairs, Mat3& T) const;
  static bool singular_values_within(const Mat3& A, double lo, double hi);
  struct WallPlane {  // a cluster of a particle's wall elements as a plane
    Vec3 point, normal;
  };
  // moment and kernel-gradient sum of i's support with the walls replaced by the mirror
  // images of the fluid (the starting values t_pairs, gamma are i's pair sums)
  void mirrored_support(std::size_t i, const WallPlane* planes, int count, Mat3& moment, Vec3& gamma) const;

  SimConfig config_;
  TaitEOS eos_;
  WendlandC2 kernel_;
  Particles particles_;
  SurfaceElements elements_;
  std::vector<Vec3> element_x0_;

  CellGrid particle_grid_, element_grid_;
  // CSR neighbour lists (capacity reused between stages)
  std::vector<std::size_t> pair_start_, pair_j_;
  std::vector<Vec3> pair_grad_;  // grad_i W_ij
  std::vector<double> pair_dw_;  // |W'(r_ij)|
  std::vector<std::size_t> pair_reverse_;  // for j < i: slot of i in j's list
  std::vector<std::size_t> reverse_cursor_;  // next free slot of each list (reverse index)
  std::vector<double> pair_flux_m_;        // for i < j: 2 w_i w_j |W'| mass flux i -> j
  std::vector<Vec3> pair_flux_mom_;        // same for momentum
  std::vector<std::size_t> wall_start_, wall_b_;
  std::vector<double> wall_w_;   // W_ib times the consistency factor
  std::vector<double> inv_c2_;   // 1 / c^2 of every particle, halo included (update_derived)
  struct NeighbourBuffer {  // one thread's block of pair and wall lists
    std::vector<std::size_t> j, b;
    std::vector<double> dw, w;
    std::vector<Vec3> grad;
    std::vector<std::size_t> candidates;  // candidate slots of the block (at a grid build)
    // room for np pairs and nw wall pairs (grows geometrically, capacity kept)
    void reserve(std::size_t np, std::size_t nw) {
      if (j.size() < np) { const std::size_t s = 2 * np; j.resize(s); dw.resize(s); grad.resize(s); }
      if (b.size() < nw) { const std::size_t s = 2 * nw; b.resize(s); w.resize(s); }
    }
  };
  std::vector<NeighbourBuffer> neighbour_buffers_;
  std::vector<double> p_spread_, u_spread_;
  std::vector<double> wall_pstar_;  // P* of each particle-element pair
  std::vector<Mat3> wall_renorm_;   // T_i^-1 near walls, identity elsewhere
  std::vector<Vec3> wall_surface_force_;  // free-surface force correction beside walls (zero elsewhere)
  std::vector<Vec3> wall_image_normal_force_;  // wall-normal part of the images' force (single walls)
  std::vector<double> image_pressure_, image_weight_;  // its reaction on the elements, per element
  std::vector<double> wall_omega_;  // 1: truncation explained by walls, 0: free surface
  std::vector<unsigned char> wall_mirrored_;  // 1 where the mirror images set the correction
  std::vector<Vec3> shift_grad_c_, shift_dr_;  // particle shifting: grad C and the shift
  std::vector<double> shift_volume_;  // particle shifting: volume at the new position
  std::vector<unsigned char> shift_surface_;  // particle shifting: 1 at the free surface
  std::vector<double> element_contact_;  // phi_b of dry_elements.hpp, 1 for walls
  std::vector<double> contact_scratch_;
  bool any_dry_element_ = false;
  std::vector<double> element_weight_;  // N_b = sum_j 2 w_j W~_bj of the last stage
  std::vector<double> element_load_pressure_;  // pressure of each element's fluid load
  FilmPressureStats film_;
  FilmPressureWorkspace film_work_;
  std::vector<OpenBoundaryTotals> open_totals_;
  std::vector<std::size_t> open_first_, open_end_;  // each open boundary's elements
  struct Created {  // a particle an inflow creates at the end of a step
    Vec3 x;
    double volume, mass;
    Vec3 velocity;
  };
  std::vector<Created> created_;  // capacity kept between steps
  struct OutflowWave {  // an outflow's level (absorb_outgoing_waves)
    bool absorbing = false;  // an absorbing outflow with a vertical extent
    double depth = 0.0;      // level - the rectangle's lowest point, m
    double level = 0.0;      // the level imposed now, m
  };
  std::vector<OutflowWave> outflow_waves_;  // one per open boundary (used by absorbing outflows)
  double absorbing_steady_velocity_ = 0.0;  // the inflows' discharge over the absorbing outflows' wetted area, m/s
  std::vector<double> outflow_sums_;  // per open boundary: sum w u_out, sum w (capacity kept)

  DomainDecomposition* decomp_ = nullptr;
  ElementReduction element_reduction_;
  const std::vector<std::uint64_t>* element_order_ = nullptr;
  std::size_t n_owned_ = 0;
  std::size_t removed_inside_walls_ = 0;  // remove_fluid_inside, this rank
  bool parallel_ = true;
  double time_ = 0.0;
  std::size_t steps_ = 0;
  std::size_t penetrations_ = 0;
  std::vector<Vec3> element_impulse_, element_impulse0_;  // now; at the start of the step
  double element_impulse_time_ = 0.0, element_impulse_time0_ = 0.0;
  void add_element_impulse(double weighted_dt);
  std::size_t trapped_removed_ = 0;
  double trapped_mass_ = 0.0;
  std::vector<char> trapped_;
  double max_penetration_depth_ = 0.0;
  double max_signal_ = 0.0, max_accel_ = 0.0;
  double max_speed_seen_ = 0.0;
  double lattice_neighbours_ = 1.0;  // neighbours within a support on the initial lattice
  bool lists_renumbered_ = false;  // particles removed since the lists were built (element_clearance)
  // Candidate pairs (Verlet 1967): each particle's neighbours within support + skin at the
  // last grid build, as grid slots in slot order; a stage lists its pairs from them while
  // no particle has moved more than skin / 2 since (build_neighbours).
  bool candidates_valid_ = false;
  double candidate_skin_ = 0.0;
  std::size_t neighbour_builds_ = 0;
  std::vector<std::size_t> candidate_start_, candidate_slot_;
  std::vector<Vec3> candidate_x_;  // the positions at the build
  bool candidates_usable() const;
  // After particles were removed (or reordered): the lists and candidates name others now.
  void particles_renumbered();
};

}  // namespace sph_ale
