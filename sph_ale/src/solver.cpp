// Solver, part 1 of 3: set-up, neighbour lists, time stepping, state checks, totals and
// probes. The boundary corrections are in solver_wall_renormalisation.cpp and
// solver_wall_gap_closure.cpp, the right-hand side in solver_fluxes.cpp.
#include "sph_ale/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/film_pressure.hpp"
#include "sph_ale/solid_regions.hpp"
#include "sph_ale/fluid_init.hpp"
#include "sph_ale/rk3.hpp"
#include "sph_ale/wall_gap_closure.hpp"
#include "sph_ale/wall_geometry.hpp"

namespace sph_ale {

namespace {
double automatic_c0(const SimConfig& cfg) {
  const double g = cfg.gravity.norm();
  double H = 0.0;
  if (g > 0.0) {
    const Vec3 down = cfg.gravity / g;
    for (const auto& b : cfg.blocks) H = std::max(H, std::abs((b.max - b.min).dot(down)));
  }
  // ten times the Ritter front speed 2 sqrt(g H), the fastest a column of height H
  // collapses: keeps c0 >= 10 u_max (density variations below 1 %) for dam breaks
  return 20.0 * std::sqrt(g * H);
}

constexpr double kMinParallelPairs = 8000.0;  // particle pairs per stage (update_derived)
}  // namespace

Solver::Solver(const SimConfig& config)
    : config_(config), kernel_(config.dimension, config.h()) {
  if (config_.dimension != 2 && config_.dimension != 3)
    throw std::invalid_argument("dimension must be 2 or 3, got " + std::to_string(config_.dimension));
  if (!(config_.dx > 0.0)) throw std::invalid_argument("numerics.dx must be > 0");
  if (config_.constant_mass && config_.wall_gap_closure > 0.0)
    throw std::invalid_argument("numerics.constant_mass needs the Lagrangian transport velocity: "
                                "numerics.wall_gap_closure = " + std::to_string(config_.wall_gap_closure) +
                                " moves particles relative to the fluid; set one of them off");
  if (config_.c0 <= 0.0) config_.c0 = automatic_c0(config_);
  if (config_.blocks.empty() && !(config_.c0 > 0.0)) config_.c0 = 1.0;  // no fluid: unused
  if (!(config_.c0 > 0.0))
    throw std::invalid_argument("fluid.c0 = 0 (automatic) needs gravity and a fluid column; set fluid.c0");
  if (!(config_.neighbour_skin >= 0.0 && config_.neighbour_skin <= 1.0))
    throw std::invalid_argument("numerics.neighbour_skin must be in [0, 1] (supports), got " +
                                std::to_string(config_.neighbour_skin));
  if (config_.threads > 0) omp_set_num_threads(config_.threads);
  eos_.rho0 = config_.rho0;
  eos_.c0 = config_.c0;
  eos_.gamma = config_.gamma;
  lattice_neighbours_ = static_cast<double>(lattice_neighbour_count(config_.dx, kernel_.support(), config_.dimension));

  fill_fluid_blocks(config_, eos_, particles_);
  if (particles_.size() == 0 && !config_.blocks.empty()) throw std::invalid_argument("the fluid blocks hold no particle at this dx");

  SolidRegions solids;  // the obstacles' insides: no fluid starts there
  for (const WallSpec& w : config_.walls) {
    const int owner = elements_.add_owner(w.name);
    switch (w.kind) {
      case WallSpec::Kind::Box:
        add_box(elements_, owner, config_.dimension, w.min, w.max, w.fluid_inside, w.open_faces,
                config_.dx, w.velocity);
        if (!w.fluid_inside) solids.add_box(w.min, w.max, config_.dimension);
        break;
      case WallSpec::Kind::Polygon:
        add_polygon(elements_, owner, w.points, w.fluid_inside, config_.dx, w.velocity);
        if (!w.fluid_inside) solids.add_polygon(w.points);
        break;
      case WallSpec::Kind::Stl: {
        TriangleMesh mesh = read_stl(w.file);
        for (auto& tri : mesh.triangles)
          for (Vec3& v : tri) v = v * w.scale + w.translate;
        add_triangle_mesh(elements_, owner, mesh, w.fluid_inside, config_.dx, w.velocity);
        if (!w.fluid_inside && mesh.is_closed()) solids.add_closed_mesh(mesh.triangles);
        break;
      }
    }
  }
  remove_fluid_inside(solids);
  add_open_boundaries();
  element_x0_ = elements_.x;

  const double support = kernel_.support();
  const Vec3 pad = Vec3::Constant(support);
  // cells of half the candidates' reach (support + skin), two on each side: a third fewer
  // candidates than cells of that reach
  candidate_skin_ = config_.neighbour_skin * support;
  particle_grid_.configure(config_.dimension, config_.domain_min - pad, config_.domain_max + pad,
                           0.5 * (support + candidate_skin_), 2);
  element_grid_.configure(config_.dimension, config_.domain_min - pad, config_.domain_max + pad, support);
}

void Solver::set_decomposition(DomainDecomposition* decomposition) {
  decomp_ = decomposition;
  if (!decomp_) return;
  decomp_->keep_owned(particles_);
  n_owned_ = particles_.size();
}

std::size_t Solver::remove_fluid_inside(const SolidRegions& solids) {
  if (solids.empty()) return 0;
  const double margin = 0.25 * config_.dx;
  const std::size_t removed = remove_particles([&](const Vec3& p) { return solids.contains(p, margin); });
  removed_inside_walls_ += removed;
  return removed;
}

std::size_t Solver::remove_particles(const std::function<bool(const Vec3&)>& remove) {
  return remove_owned_if([&](std::size_t i) { return remove(particles_.x[i]); });
}

std::size_t Solver::remove_owned_if(const std::function<bool(std::size_t)>& remove) {
  Particles& P = particles_;
  P.resize(owned());  // the halo is rebuilt at the next stage
  const std::size_t removed = P.remove_unless([&](std::size_t i) { return !remove(i); });
  if (decomp_) n_owned_ = P.size();
  if (removed > 0) particles_renumbered();
  return removed;
}

void Solver::particles_renumbered() {
  lists_renumbered_ = true;
  candidates_valid_ = false;
}

Particles Solver::gathered_particles() const {
  if (!decomp_) return particles_;
  return decomp_->gather(particles_, n_owned_);
}

void Solver::update_derived() {
  Particles& P = particles_;
  const std::size_t n = P.size();
  // Threads from about 8000 particle pairs per stage on (300 particles in 2D, 70 in 3D at
  // h/dx = 1.5); below that thread start-up and barriers cost more than they save.
  // Measured on the 2-core machine, 2 threads against 1 (same outputs to the last digit):
  // 2D tank 100 particles x0.87, 225 x0.98, 400 x1.34; dam break 1250 x1.57; 3D tank
  // 1000 x1.71, 2197 x1.85.
  parallel_ = static_cast<double>(n) * lattice_neighbours_ >= kMinParallelPairs;
  if (inv_c2_.size() < n) inv_c2_.resize(n);  // only grows: no allocation in steady steps
#pragma omp parallel for schedule(static) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    P.rho[i] = P.m[i] / P.w[i];
    eos_.pressure_and_sound_speed(P.rho[i], P.p[i], P.c[i]);
    inv_c2_[i] = 1.0 / (P.c[i] * P.c[i]);
    P.u[i] = P.mom[i] / P.m[i];
    P.u0[i] = P.u[i];  // Lagrangian transport; the wall gap closure corrects it beside walls
  }
}

// The candidates of the last grid build still hold every pair within the support while no
// particle has moved more than half the skin since (two particles close by at most the
// skin) and they are valid: nobody was removed or renumbered (particles_renumbered) and
// the grid was not rebuilt in between (the inflows). The sizes guard against particles
// added through particles(). Under a domain decomposition the halo is re-exchanged every
// stage: always rebuilt there.
bool Solver::candidates_usable() const {
  const Particles& P = particles_;
  if (!candidates_valid_ || decomp_ || candidate_x_.size() != P.size()) return false;
  const double limit2 = 0.25 * candidate_skin_ * candidate_skin_;
  const std::size_t n = P.size();
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) moved |= (P.x[i] - candidate_x_[i]).squaredNorm() <= limit2 ? 0 : 1;  // NaN: moved
  return moved == 0;
}

void Solver::build_neighbours() {
  Particles& P = particles_;
  const std::size_t n = owned();  // lists for owned particles; the grid holds the halo too
  const double support = kernel_.support();
  const double s2 = support * support;
  const double reach = support + candidate_skin_, reach2 = reach * reach;
  // Candidate pairs (a Verlet list with a skin): a grid build lists each particle's
  // candidates within support + skin; a stage while they hold lists its pairs from them
  // (1.2x the pairs in 2D, 1.3x in 3D, against 2x for a scan of the grid's cells), and
  // the grid keeps the slots of that build. The pairs are the same either way, in the
  // slot order of the last build.
  const bool rebuild = !candidates_usable();
  if (rebuild) {
    particle_grid_.build(P.x);
    candidate_x_ = P.x;
    candidate_start_.resize(n + 1);
    ++neighbour_builds_;
  }
  element_grid_.build(elements_.x);
  pair_start_.resize(n + 1);
  wall_start_.resize(n + 1);
  lists_renumbered_ = false;
  wall_renorm_.resize(n);
  wall_omega_.resize(n);
  wall_mirrored_.resize(n);
  wall_surface_force_.resize(n);
  wall_image_normal_force_.resize(n);

  // One pass over the cells: each thread lists the pairs of a contiguous block of
  // particles into its own buffers (capacity kept between stages), then the blocks are
  // concatenated in particle order, so the lists are the same for any thread count.
  // The first block is written in place: thread 0's buffers are the lists themselves.
  const int threads = parallel_ ? omp_get_max_threads() : 1;
  if (neighbour_buffers_.size() < static_cast<std::size_t>(threads)) neighbour_buffers_.resize(threads);
  const auto swap_first_block = [this] {
    NeighbourBuffer& first = neighbour_buffers_[0];
    first.j.swap(pair_j_);
    first.dw.swap(pair_dw_);
    first.grad.swap(pair_grad_);
    first.b.swap(wall_b_);
    first.w.swap(wall_w_);
  };
  swap_first_block();
#pragma omp parallel num_threads(threads) if (parallel_)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
    NeighbourBuffer& buf = neighbour_buffers_[t];
    std::size_t np = 0, nw = 0, nc = 0;  // pairs, wall pairs and candidates listed so far in this block
    const std::size_t most_near = particle_grid_.max_near(), most_walls = element_grid_.max_near();
    const auto list_block = [&]<int Dim>() {
      for (std::size_t i = lo; i < hi; ++i) {
        const Vec3 xi = P.x[i];
        const std::size_t np0 = np, nw0 = nw;
        // the candidates' slots: from the grid (within support + skin, a branch-free pass
        // over the cells' points) or from the last build
        const std::size_t* slots;
        std::size_t count;
        if (rebuild) {
          if (buf.candidates.size() < nc + most_near) buf.candidates.resize(2 * (nc + most_near));
          count = particle_grid_.collect_within<Dim>(xi, reach2, i, buf.candidates.data() + nc);
          slots = buf.candidates.data() + nc;
          candidate_start_[i + 1] = count;
          nc += count;
        } else {
          slots = candidate_slot_.data() + candidate_start_[i];
          count = candidate_start_[i + 1] - candidate_start_[i];
        }
        buf.reserve(np + count, nw + most_walls);
        // the pairs within the support (written in place, the count advanced by the test),
        // then their kernel gradients
        for (std::size_t c = 0; c < count; ++c) {
          const std::size_t j = particle_grid_.sorted(slots[c]);
          const Vec3& xj = P.x[j];
          const Vec3 d(xj[0] - xi[0], xj[1] - xi[1], Dim == 3 ? xj[2] - xi[2] : 0.0);
          const double r2 = Dim == 3 ? d[0] * d[0] + d[1] * d[1] + d[2] * d[2] : d[0] * d[0] + d[1] * d[1];
          buf.j[np] = j;
          buf.dw[np] = r2;
          buf.grad[np] = d;
          np += static_cast<std::size_t>(r2 < s2);
        }
        for (std::size_t k = np0; k < np; ++k) {
          const double r = std::sqrt(buf.dw[k]);
          const double dw = -kernel_.derivative(r);
          buf.dw[k] = dw;
          buf.grad[k] = (dw / r) * buf.grad[k];  // |W'| e_ij
        }
        element_grid_.for_each_within<Dim>(xi, s2, [&](std::size_t b, const Vec3&, double r2) {
          buf.b[nw] = b;
          buf.w[nw] = kernel_.value(std::sqrt(r2));
          ++nw;
        });
        // The particle's elements in the canonical order (element index, or the order keys
        // a caller set): the normal clusters of compute_wall_factors are seeded in this
        // order, which must not depend on the cell the element lies in, nor on how the
        // elements happen to be numbered on an MPI rank.
        const std::vector<std::uint64_t>* keys = element_order_;
        const auto before = [&](std::size_t ka, std::size_t kc) {
          return keys ? (*keys)[buf.b[ka]] < (*keys)[buf.b[kc]] : buf.b[ka] < buf.b[kc];
        };
        for (std::size_t k = nw0 + 1; k < nw; ++k)  // insertion sort: a few elements
          for (std::size_t m = k; m > nw0 && before(m, m - 1); --m) {
            std::swap(buf.b[m], buf.b[m - 1]);
            std::swap(buf.w[m], buf.w[m - 1]);
          }
        pair_start_[i + 1] = np - np0;  // counts; offsets after the barrier
        wall_start_[i + 1] = nw - nw0;
      }
    };
    if (config_.dimension == 2) list_block.template operator()<2>();
    else list_block.template operator()<3>();
#pragma omp barrier
#pragma omp single
    {
      pair_start_[0] = 0;
      wall_start_[0] = 0;
      for (std::size_t i = 0; i < n; ++i) {
        pair_start_[i + 1] += pair_start_[i];
        wall_start_[i + 1] += wall_start_[i];
      }
      if (rebuild) {
        candidate_start_[0] = 0;
        for (std::size_t i = 0; i < n; ++i) candidate_start_[i + 1] += candidate_start_[i];
        if (candidate_slot_.size() < candidate_start_[n]) candidate_slot_.resize(candidate_start_[n]);
      }
      const std::size_t np = pair_start_[n], nw = wall_start_[n];
      swap_first_block();  // the lists hold the first block; the others are copied in below
      // the arrays only grow (their sizes are capacities; pair_start_ and wall_start_ say
      // what is valid), so steady stages neither allocate nor clear memory
      const auto grow = [](auto& v, std::size_t size) { if (v.size() < size) v.resize(size); };
      grow(pair_j_, np);
      grow(pair_grad_, np);
      grow(pair_dw_, np);
      grow(pair_reverse_, np);
      grow(pair_flux_m_, np);
      grow(pair_flux_mom_, np);
      grow(wall_b_, nw);
      grow(wall_w_, nw);
      grow(wall_pstar_, nw);
    }  // implicit barrier
    if (rebuild) std::copy_n(buf.candidates.begin(), nc, candidate_slot_.begin() + candidate_start_[lo]);
    if (t > 0) {
      std::copy_n(buf.j.begin(), np, pair_j_.begin() + pair_start_[lo]);
      std::copy_n(buf.dw.begin(), np, pair_dw_.begin() + pair_start_[lo]);
      std::copy_n(buf.grad.begin(), np, pair_grad_.begin() + pair_start_[lo]);
      std::copy_n(buf.b.begin(), nw, wall_b_.begin() + wall_start_[lo]);
      std::copy_n(buf.w.begin(), nw, wall_w_.begin() + wall_start_[lo]);
    }
  }
  // Reverse index: for j < i, the position of i in j's list, where the pair flux is
  // stored. Every list is sorted by grid slot (cell_grid.hpp) and the lists of owned
  // particles are symmetric, so visiting the particles in slot order and appending each
  // to its neighbours' lists reproduces those lists entry by entry (halo entries aside):
  // a counter per list gives the position (a CSR transpose, O(pairs), no search).
  // Threaded over blocks of slots: the entries that block t appends to list j are the
  // contiguous run of j's entries with slots in the block, so each thread starts its own
  // counters at the first entry of j with a slot at or above its block's first slot (a
  // binary search per list); the result is the same for any thread count.
  const std::size_t total = P.size();
  if (reverse_cursor_.size() < static_cast<std::size_t>(threads) * n) reverse_cursor_.resize(static_cast<std::size_t>(threads) * n);
#pragma omp parallel num_threads(threads) if (parallel_)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::size_t s_lo = total * t / nt, s_hi = total * (t + 1) / nt;
    std::size_t* cursor = reverse_cursor_.data() + static_cast<std::size_t>(t) * n;
    for (std::size_t j = 0; j < n; ++j) {
      const auto first = pair_j_.begin() + pair_start_[j], last = pair_j_.begin() + pair_start_[j + 1];
      cursor[j] = s_lo == 0 ? pair_start_[j]
                            : pair_start_[j] + static_cast<std::size_t>(std::partition_point(first, last, [&](std::size_t q) {
                                return particle_grid_.slot_of(q) < s_lo;
                              }) - first);
    }
    for (std::size_t s = s_lo; s < s_hi; ++s) {
      const std::size_t i = particle_grid_.sorted(s);
      if (i >= n) continue;  // halo particles have no lists
      for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
        const std::size_t j = pair_j_[k];
        if (j >= n) continue;
        // j's list also holds halo particles, which have no list of their own: step over
        // those that come before i (sorted lists: they are the ones at the cursor)
        std::size_t& m = cursor[j];
        while (pair_j_[m] >= n) ++m;
        pair_reverse_[k] = m++;
        assert(pair_j_[pair_reverse_[k]] == i);
      }
    }
  }
  candidates_valid_ = true;
  compute_element_contact();
  compute_wall_factors();
}

void Solver::add_element_impulse(double weighted_dt) {
  const std::size_t n = elements_.size();
  if (element_impulse_.size() != n) reset_element_impulse();
  for (std::size_t b = 0; b < n; ++b) element_impulse_[b] += weighted_dt * elements_.force[b];
}

std::vector<Vec3> Solver::element_mean_loads() const {
  std::vector<Vec3> mean = elements_.force;
  if (element_impulse_time_ > 0.0 && element_impulse_.size() == mean.size())
    for (std::size_t b = 0; b < mean.size(); ++b) mean[b] = element_impulse_[b] / element_impulse_time_;
  return mean;
}

void Solver::reset_element_impulse() {
  element_impulse_.assign(elements_.size(), Vec3::Zero());
  element_impulse_time_ = 0.0;
}

void Solver::element_clearance(std::vector<double>& clearance) const {
  const Particles& P = particles_;
  const SurfaceElements& E = elements_;
  clearance.assign(E.size(), std::numeric_limits<double>::infinity());
  const double lateral = 0.75 * config_.dx;
  auto visit = [&](std::size_t i, std::size_t b) {
    const Vec3 d = P.x[i] - E.x[b];
    const double dn = d.dot(E.n[b]);
    if (dn > 0.0 && (d - dn * E.n[b]).norm() < lateral) clearance[b] = std::min(clearance[b], dn);
  };
  if (lists_renumbered_) {
    // particles were removed since the last stage (an outflow, Solver::remove_particles):
    // the lists name other particles now; the elements around each particle from the grid
    // (built on the elements' end-of-step positions by enforce_impermeability)
    const double s2 = kernel_.support() * kernel_.support();
    for (std::size_t i = 0; i < owned(); ++i)
      element_grid_.for_each_within(P.x[i], s2, [&](std::size_t b, const Vec3&, double) { visit(i, b); });
  } else {
    const std::size_t listed = wall_start_.empty() ? 0 : std::min(owned(), wall_start_.size() - 1);
    for (std::size_t i = 0; i < listed; ++i)
      for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) visit(i, wall_b_[k]);
  }
  if (decomp_ && !element_reduction_ && !clearance.empty()) decomp_->min(clearance.data(), static_cast<int>(clearance.size()));
}

void Solver::rhs(double t, int stage, BoundaryMotion* motion) {
  if (motion) motion->set_stage(t, stage, elements_);
  if (decomp_) decomp_->exchange_halo(particles_, n_owned_);
  update_derived();
  build_neighbours();
  if (config_.wall_gap_closure > 0.0) {
    apply_wall_gap_closure();
    if (decomp_) decomp_->exchange_halo_transport(particles_, n_owned_);
  }
  if (config_.order >= 2) compute_gradients();
  compute_fluxes();
  compute_element_loads();
  if (motion) motion->stage_loads(t, stage, elements_);
}

void Solver::evaluate(BoundaryMotion* motion) {
  rhs(time_, 0, motion);
  const Particles& P = particles_;
  double sig = motion && P.size() > 0 ? eos_.c0 + motion->max_element_speed() : 0.0;
  double acc = 0.0, vmax = 0.0;
  for (std::size_t i = 0; i < owned(); ++i) {
    const double v = P.u[i].norm();
    vmax = std::max(vmax, v);
    sig = std::max(sig, P.c[i] + v);
    acc = std::max(acc, (P.dmom_dt[i] / P.m[i]).norm());
  }
  if (decomp_) {  // one time step for all ranks
    sig = decomp_->max(sig);
    acc = decomp_->max(acc);
    vmax = decomp_->max(vmax);
  }
  max_signal_ = sig;
  max_accel_ = acc;
  max_speed_seen_ = std::max(max_speed_seen_, vmax);
}

double Solver::stable_dt() const {
  const double h = kernel_.h();
  double dt = config_.cfl * h / std::max(max_signal_, 1e-300);
  if (max_accel_ > 0.0) dt = std::min(dt, config_.force_cfl * std::sqrt(h / max_accel_));
  return dt;
}

double Solver::step(double dt, double max_dt, BoundaryMotion* motion) {
  Particles& P = particles_;
  if (decomp_) {  // particles that crossed into a neighbour's box change owner
    P.resize(n_owned_);
    decomp_->migrate(P);
    n_owned_ = P.size();
  }
  const std::size_t n = P.size();
  P.x0 = P.x; P.w0 = P.w; P.m0 = P.m; P.mom0 = P.mom;
  element_x0_ = elements_.x;
  element_impulse0_ = element_impulse_;  // a discarded step (blow-up) leaves no impulse
  element_impulse_time0_ = element_impulse_time_;

  for (std::size_t s = 0; s < kSSPRK3.size(); ++s) {
    const RK3Stage& c = kSSPRK3[s];
    const double t_stage = time_ + c.c_time * (s == 0 ? 0.0 : dt);
    if (s == 0) {
      evaluate(motion);
      if (dt <= 0.0) dt = stable_dt();
      dt = std::min(dt, max_dt);
      add_element_impulse(rk3_rate_weight(0) * dt);
    } else {
      // prescribed wall velocities translate the elements through the stage (an inflow's
      // velocity is the fluid's: its elements stay in place)
      for (std::size_t b = 0; b < elements_.size(); ++b)
        if (!elements_.open(b)) elements_.x[b] = element_x0_[b] + c.c_time * dt * elements_.u[b];
      rhs(t_stage, static_cast<int>(s), motion);
      add_element_impulse(rk3_rate_weight(s) * dt);  // SSP-RK3: dt (L0 + L1 + 4 L2) / 6
    }
    const double a0 = c.a0, a1 = c.a1;
#pragma omp parallel for schedule(static) if (parallel_)
    for (std::size_t i = 0; i < n; ++i) {
      P.x[i] = a0 * P.x0[i] + a1 * (P.x[i] + dt * P.dx_dt[i]);
      P.w[i] = a0 * P.w0[i] + a1 * (P.w[i] + dt * P.dw_dt[i]);
      P.m[i] = a0 * P.m0[i] + a1 * (P.m[i] + dt * P.dm_dt[i]);
      P.mom[i] = a0 * P.mom0[i] + a1 * (P.mom[i] + dt * P.dmom_dt[i]);
    }
    if (motion) motion->advance_stage(static_cast<int>(s), dt);
  }
  for (std::size_t b = 0; b < elements_.size(); ++b)
    if (!elements_.open(b)) elements_.x[b] = element_x0_[b] + dt * elements_.u[b];
  if (motion) motion->end_step(time_ + dt, dt, elements_);
  shift_particles();
  penetrations_ += enforce_impermeability();
  remove_trapped_particles();  // uses the element grid enforce_impermeability built
  apply_open_boundaries();  // after enforce_impermeability, which rebuilds the element grid
  time_ += dt;
  element_impulse_time_ += dt;
  ++steps_;
  return dt;
}

// r = x - x_b, d = r . n_b: x lies over element b's footprint (within half its size of the
// centre across the normal; half its diagonal in 3D)
bool Solver::within_footprint(std::size_t b, const Vec3& r, double d) const {
  const SurfaceElements& E = elements_;
  const double half = config_.dimension == 2 ? 0.5 : 0.5 * std::sqrt(2.0);
  const double size = config_.dimension == 2 ? E.area[b] : std::sqrt(E.area[b]);
  return (r - d * E.n[b]).norm() <= half * size;
}

// Safeguard against particles tunnelling through a wall in violent impacts (the partial
// Riemann flux repels a particle only while it is within 2h of the elements, and a
// particle that crossed the wall loses its neighbours). A particle found behind an
// element, within its footprint and within 2h of its plane, is mirrored back across the
// plane and its normal velocity relative to the wall is reversed (elastic reflection).
// Counted in summary.json (metrics.wall_penetrations, wall_penetration_max_depth_m). On
// the Buchner dam break (dx = 0.02 m) there are 60, most of them the front-tip particle
// grazing the bed at ~1e-6 m, the deepest 3.6e-4 m (0.02 dx); without the safeguard a
// particle leaked out of the tank at t = 1.5 s.
std::size_t Solver::enforce_impermeability() {
  Particles& P = particles_;
  const SurfaceElements& E = elements_;
  if (E.size() == 0) return 0;
  element_grid_.build(E.x);
  const double support = kernel_.support();
  std::size_t count = 0;
  for (std::size_t i = 0; i < owned(); ++i) {
    double best_d = 0.0;
    std::size_t best_b = E.size();
    element_grid_.for_each_near(P.x[i], [&](std::size_t b) {
      if (E.kind[b] == ElementKind::Outflow) return;  // the fluid leaves through it
      const Vec3 r = P.x[i] - E.x[b];
      const double d = r.dot(E.n[b]);
      if (d >= 0.0 || d <= -support) return;
      if (!within_footprint(b, r, d)) return;
      if (d < best_d) { best_d = d; best_b = b; }
    });
    if (best_b == E.size()) continue;
    const Vec3& nb = E.n[best_b];
    max_penetration_depth_ = std::max(max_penetration_depth_, -best_d);
    P.x[i] -= 2.0 * best_d * nb;
    const Vec3 u = P.mom[i] / P.m[i];
    const double un_rel = (u - E.u[best_b]).dot(nb);
    if (un_rel < 0.0) P.mom[i] -= 2.0 * P.m[i] * un_rel * nb;
    ++count;
  }
  return count;
}

// With constant masses (numerics.constant_mass) a particle caught where two solids close
// on each other (a body settling onto the bed) cannot give its mass to its neighbours as the
// ALE mass fluxes let it, and is squeezed through a wall (the heavy falling square at dx
// 0.01 m: through the bed at 2.4 s). It is removed once two facing surfaces of different
// owners (n_b . n_c < -0.5), both in front of it within their footprints, are less than dx/2
// apart there: no room for a particle. The mass removed is reported (summary.json).
void Solver::remove_trapped_particles() {
  if (!config_.constant_mass || elements_.size() == 0) return;
  Particles& P = particles_;
  const SurfaceElements& E = elements_;
  const std::size_t n = owned();
  const double room = 0.5 * config_.dx;
  trapped_.assign(n, 0);
  std::size_t found = 0;
  for (std::size_t i = 0; i < n; ++i) {
    struct Face { double d; std::size_t b; };
    Face faces[32];
    int count = 0;
    element_grid_.for_each_near(P.x[i], [&](std::size_t b) {
      if (E.open(b) || count == 32) return;
      const Vec3 r = P.x[i] - E.x[b];
      const double d = r.dot(E.n[b]);
      if (d < -0.1 * room || d > room) return;  // (a squeezed particle may sit a little behind)
      if (!within_footprint(b, r, d)) return;
      faces[count++] = Face{d, b};
    });
    for (int a = 0; a < count && !trapped_[i]; ++a)
      for (int c = a + 1; c < count; ++c) {
        const std::size_t b1 = faces[a].b, b2 = faces[c].b;
        if (E.owner[b1] != E.owner[b2] && E.n[b1].dot(E.n[b2]) < -0.5 && faces[a].d + faces[c].d < room) {
          trapped_[i] = 1;
          break;
        }
      }
    if (trapped_[i]) {
      ++found;
      trapped_mass_ += P.m[i];
    }
  }
  if (found == 0) return;
  trapped_removed_ += remove_owned_if([&](std::size_t i) { return trapped_[i] != 0; });
}

std::optional<BlowUp> Solver::check_state() const {
  std::optional<BlowUp> found = local_blowup();
  if (!decomp_) return found;
  return decomp_->agree(found);
}

std::optional<BlowUp> Solver::local_blowup() const {
  const Particles& P = particles_;
  const double tol = config_.max_density_ratio;
  const double vmax = config_.c0;  // Mach 1 ends the weakly compressible model
  for (std::size_t i = 0; i < owned(); ++i) {
    BlowUp b;
    b.step = steps_;
    b.time = time_;
    b.particle = i;
    const double rho = P.m[i] / P.w[i];
    const Vec3 u = P.mom[i] / P.m[i];
    if (!P.x[i].allFinite() || !std::isfinite(rho) || !u.allFinite()) {
      b.quantity = "NaN";
      b.value = rho;
    } else if (P.w[i] <= 0.0 || P.m[i] <= 0.0) {
      b.quantity = "volume";
      b.value = P.w[i];
    } else if (std::abs(rho / config_.rho0 - 1.0) > tol) {
      b.quantity = "density";
      b.value = rho;
    } else if (u.norm() > vmax) {
      b.quantity = "speed";
      b.value = u.norm();
    } else {
      bool outside = false;
      for (int d = 0; d < config_.dimension; ++d)
        outside = outside || P.x[i][d] < config_.domain_min[d] || P.x[i][d] > config_.domain_max[d];
      if (!outside) continue;
      b.quantity = "position";
      b.value = 0.0;
    }
    std::ostringstream msg;
    msg.precision(6);
    msg << "blow-up at step " << b.step << " (t = " << b.time << " s): particle " << i << " at ("
        << P.x[i].x() << ", " << P.x[i].y() << ", " << P.x[i].z() << ") ";
    if (b.quantity == "density")
      msg << "density " << rho << " kg/m^3 deviates from rho0 = " << config_.rho0
          << " by more than numerics.max_density_ratio = " << tol;
    else if (b.quantity == "speed")
      msg << "speed " << u.norm() << " m/s exceeds the sound speed c0 = " << config_.c0 << " m/s";
    else if (b.quantity == "position")
      msg << "left the domain";
    else if (b.quantity == "volume")
      msg << "has a non-positive volume " << P.w[i];
    else
      msg << "has a non-finite position, density or velocity";
    b.message = msg.str();
    return b;
  }
  return std::nullopt;
}

void Solver::restore_step_start(BoundaryMotion* motion) {
  Particles& P = particles_;
  P.x = P.x0; P.w = P.w0; P.m = P.m0; P.mom = P.mom0;
  elements_.x = element_x0_;
  element_impulse_ = element_impulse0_;
  element_impulse_time_ = element_impulse_time0_;
  if (motion) motion->restore_step_start(elements_);
}

FluidTotals Solver::totals() const {
  const Particles& P = particles_;
  FluidTotals t;
  double mass_sq = 0.0, m_min = std::numeric_limits<double>::infinity(), m_max = 0.0;
  for (std::size_t i = 0; i < owned(); ++i) {
    t.mass += P.m[i];
    mass_sq += P.m[i] * P.m[i];
    m_min = std::min(m_min, P.m[i]);
    m_max = std::max(m_max, P.m[i]);
    t.momentum += P.mom[i];
    const Vec3 u = P.mom[i] / P.m[i];
    t.kinetic_energy += 0.5 * P.m[i] * u.squaredNorm();
    t.max_speed = std::max(t.max_speed, u.norm());
    t.max_position = t.max_position.cwiseMax(P.x[i]);
  }
  t.particles = static_cast<double>(owned());
  if (decomp_) {
    double v[7] = {t.mass, t.momentum.x(), t.momentum.y(), t.momentum.z(), t.kinetic_energy, mass_sq, t.particles};
    decomp_->sum(v, 7);
    t.mass = v[0];
    t.momentum = Vec3(v[1], v[2], v[3]);
    t.kinetic_energy = v[4];
    mass_sq = v[5];
    t.particles = v[6];
    t.max_speed = decomp_->max(t.max_speed);
    for (int d = 0; d < 3; ++d) t.max_position[d] = decomp_->max(t.max_position[d]);
    decomp_->min(&m_min, 1);
    m_max = decomp_->max(m_max);
  }
  if (t.particles > 0.0 && t.mass > 0.0) {
    const double mean = t.mass / t.particles;
    t.mass_std_over_mean = std::sqrt(std::max(mass_sq / t.particles - mean * mean, 0.0)) / mean;
    t.mass_min_over_mean = m_min / mean;
    t.mass_max_over_mean = m_max / mean;
  }
  return t;
}

double Solver::probe_pressure(const Vec3& position) const {
  // A probe on a wall (within 0.1 dx of the plane of its nearest element) reads the
  // (Shepard-normalised) pressure of the elements around it, as a pressure sensor does:
  // the mean over the coplanar elements as near as the nearest (to 1e-3 dx), so a probe
  // on the junction of four elements of a 3D wall reads their mean. Elsewhere the
  // Shepard-normalised kernel sum of the fluid.
  const SurfaceElements& E = elements_;
  double best = 1e300;
  std::size_t nearest = 0;
  for (std::size_t b = 0; b < E.size(); ++b) {
    const double d = (E.x[b] - position).norm();
    if (d < best) { best = d; nearest = b; }
  }
  const double dx = config_.dx;
  if (E.size() > 0 && best <= 0.75 * dx && std::abs((position - E.x[nearest]).dot(E.n[nearest])) < 0.1 * dx) {
    double sum = 0.0;
    int count = 0;
    for (std::size_t b = 0; b < E.size(); ++b)
      if ((E.x[b] - position).norm() <= best + 1e-3 * dx && E.n[b].dot(E.n[nearest]) > 0.99) {
        sum += E.pressure_shepard[b];
        ++count;
      }
    return sum / count;
  }
  const Particles& P = particles_;
  const double s2 = kernel_.support() * kernel_.support();
  double num = 0.0, den = 0.0;
  // the grid was built at the last stage; positions moved since by at most one step
  for (std::size_t i = 0; i < owned(); ++i) {
    const double r2 = (P.x[i] - position).squaredNorm();
    if (r2 >= s2) continue;
    const double W = kernel_.value(std::sqrt(r2));
    num += P.w[i] * P.p[i] * W;
    den += P.w[i] * W;
  }
  if (decomp_) {
    double v[2] = {num, den};
    decomp_->sum(v, 2);
    num = v[0];
    den = v[1];
  }
  return den > 0.0 ? num / den : 0.0;
}

}  // namespace sph_ale
