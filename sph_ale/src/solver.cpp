#include "sph_ale/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/film_pressure.hpp"
#include "sph_ale/fluid_init.hpp"
#include "sph_ale/rk3.hpp"
#include "sph_ale/wall_gap_closure.hpp"
#include "sph_ale/wall_geometry.hpp"

namespace sph_ale {

namespace {
// Accepted corrections: T's singular values within [1 / gain, kMaxSingular], with the
// gain 2 in general and 4 where two or more walls around a particle form a concave
// arrangement (a tank's edges and corners, a body's face above the bed: in the first
// corner cell of a 3D tank T's smallest singular value is 0.35)
constexpr double kMaxSingular = 2.0, kMaxGain = 2.0, kMaxConcaveGain = 4.0;
constexpr int kMaxClusters = 4;  // wall-normal clusters of one particle's elements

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
}  // namespace

Solver::Solver(const SimConfig& config)
    : config_(config), kernel_(config.dimension, config.h()) {
  if (config_.dimension != 2 && config_.dimension != 3)
    throw std::invalid_argument("dimension must be 2 or 3, got " + std::to_string(config_.dimension));
  if (!(config_.dx > 0.0)) throw std::invalid_argument("numerics.dx must be > 0");
  if (config_.c0 <= 0.0) config_.c0 = automatic_c0(config_);
  if (config_.blocks.empty() && !(config_.c0 > 0.0)) config_.c0 = 1.0;  // no fluid: unused
  if (!(config_.c0 > 0.0))
    throw std::invalid_argument("fluid.c0 = 0 (automatic) needs gravity and a fluid column; set fluid.c0");
  if (config_.threads > 0) omp_set_num_threads(config_.threads);
  eos_.rho0 = config_.rho0;
  eos_.c0 = config_.c0;
  eos_.gamma = config_.gamma;
  lattice_neighbours_ = static_cast<double>(lattice_neighbour_count(config_.dx, kernel_.support(), config_.dimension));

  fill_fluid_blocks(config_, eos_, particles_);
  if (particles_.size() == 0 && !config_.blocks.empty()) throw std::invalid_argument("the fluid blocks hold no particle at this dx");

  for (const WallSpec& w : config_.walls) {
    const int owner = elements_.add_owner(w.name);
    switch (w.kind) {
      case WallSpec::Kind::Box:
        add_box(elements_, owner, config_.dimension, w.min, w.max, w.fluid_inside, w.open_faces,
                config_.dx, w.velocity);
        break;
      case WallSpec::Kind::Polygon:
        add_polygon(elements_, owner, w.points, w.fluid_inside, config_.dx, w.velocity);
        break;
      case WallSpec::Kind::Stl: {
        TriangleMesh mesh = read_stl(w.file);
        for (auto& tri : mesh.triangles)
          for (Vec3& v : tri) v = v * w.scale + w.translate;
        add_triangle_mesh(elements_, owner, mesh, w.fluid_inside, config_.dx, w.velocity);
        break;
      }
    }
  }
  element_x0_ = elements_.x;

  const double support = kernel_.support();
  const Vec3 pad = Vec3::Constant(support);
  // half-support cells, two on each side: a third fewer candidate pairs than support cells
  particle_grid_.configure(config_.dimension, config_.domain_min - pad, config_.domain_max + pad, 0.5 * support, 2);
  element_grid_.configure(config_.dimension, config_.domain_min - pad, config_.domain_max + pad, support);
}

void Solver::set_decomposition(DomainDecomposition* decomposition) {
  decomp_ = decomposition;
  if (!decomp_) return;
  decomp_->keep_owned(particles_);
  n_owned_ = particles_.size();
}

std::size_t Solver::remove_particles(const std::function<bool(const Vec3&)>& remove) {
  Particles& P = particles_;
  P.resize(owned());  // the halo is rebuilt at the next stage
  const std::size_t removed = P.remove_unless([&](std::size_t i) { return !remove(P.x[i]); });
  if (decomp_) n_owned_ = P.size();
  return removed;
}

Particles Solver::gathered_particles() const {
  if (!decomp_) return particles_;
  return decomp_->gather(particles_, n_owned_);
}

void Solver::update_derived() {
  Particles& P = particles_;
  const std::size_t n = P.size();
  // below a few thousand particles thread start-up and barriers cost more than they save
  parallel_ = n >= 3000;
#pragma omp parallel for schedule(static) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    P.rho[i] = P.m[i] / P.w[i];
    eos_.pressure_and_sound_speed(P.rho[i], P.p[i], P.c[i]);
    P.u[i] = P.mom[i] / P.m[i];
    P.u0[i] = P.u[i];  // Lagrangian transport; the wall gap closure corrects it beside walls
  }
}

void Solver::build_neighbours() {
  Particles& P = particles_;
  const std::size_t n = owned();  // lists for owned particles; the grid holds the halo too
  const double support = kernel_.support();
  const double s2 = support * support;
  particle_grid_.build(P.x);
  element_grid_.build(elements_.x);
  pair_start_.resize(n + 1);
  wall_start_.resize(n + 1);
  wall_renorm_.resize(n);
  wall_omega_.resize(n);
  wall_surface_force_.resize(n);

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
    std::size_t np = 0, nw = 0;  // pairs and wall pairs listed so far in this block
    for (std::size_t i = lo; i < hi; ++i) {
      const Vec3 xi = P.x[i];
      const std::size_t np0 = np, nw0 = nw;
      buf.reserve(np + particle_grid_.count_near(xi), nw + element_grid_.count_near(xi));
      particle_grid_.for_each_within(xi, s2, [&](std::size_t j, const Vec3& d, double r2) {
        if (j == i) return;
        const double r = std::sqrt(r2);
        const double dw = -kernel_.derivative(r);
        buf.j[np] = j;
        buf.dw[np] = dw;
        buf.grad[np] = (dw / r) * d;  // |W'| e_ij
        ++np;
      });
      element_grid_.for_each_within(xi, s2, [&](std::size_t b, const Vec3&, double r2) {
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
#pragma omp barrier
#pragma omp single
    {
      pair_start_[0] = 0;
      wall_start_[0] = 0;
      for (std::size_t i = 0; i < n; ++i) {
        pair_start_[i + 1] += pair_start_[i];
        wall_start_[i + 1] += wall_start_[i];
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
  reverse_cursor_.assign(pair_start_.begin(), pair_start_.end() - 1);
  const std::size_t total = P.size();
  for (std::size_t s = 0; s < total; ++s) {
    const std::size_t i = particle_grid_.sorted(s);
    if (i >= n) continue;  // halo particles have no lists
    for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const std::size_t j = pair_j_[k];
      if (j >= n) continue;
      // j's list also holds halo particles, which have no list of their own: step over
      // those that come before i (sorted lists: they are the ones at the cursor)
      std::size_t& m = reverse_cursor_[j];
      while (pair_j_[m] >= n) ++m;
      pair_reverse_[k] = m++;
      assert(pair_j_[pair_reverse_[k]] == i);
    }
  }
  compute_wall_factors();
}

// Discrete consistency of the boundary terms: for a uniform pressure the pair sum
// gamma_i = sum_j w_j grad_i W_ij must equal beta_i = sum_b s_b n_b W_ib (divergence
// theorem on the kernel interpolant). On a lattice next to a wall they differ by a few
// per cent (measured: 2 % at h/dx = 1.5), which drives spurious wall-normal flows of
// order 10 m/s^2 at 1 m depth. The elements a particle sees are grouped by normal
// direction (clusters within 25 deg); cluster k gets a factor f_k so that
//   sum_k f_k beta_k = gamma_i   in the least-squares sense, regularised towards f = 1,
// which balances flat walls and corners exactly while a free surface (a deficit of
// gamma along no wall normal) is left alone. The factors scale the stored kernel weights,
// which then serve the fluid fluxes and the element pressures alike, so the momentum
// exchanged with walls stays exact.
void Solver::compute_wall_factors() {
  Particles& P = particles_;
  const std::size_t n = owned();
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k0 = wall_start_[i], k1 = wall_start_[i + 1];
    wall_renorm_[i].setIdentity();
    wall_surface_force_[i].setZero();
    wall_omega_[i] = 0.0;
    if (k0 == k1) continue;
    // one pass over the pairs: gamma_i and the pair part of T_i (wall renormalisation)
    Vec3 gamma = Vec3::Zero();
    Mat3 t_pairs = Mat3::Zero();
    for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const std::size_t j = pair_j_[k];
      const Vec3 gw = P.w[j] * pair_grad_[k];
      gamma += gw;
      t_pairs += gw * (P.x[j] - P.x[i]).transpose();
    }
    Vec3 axis[kMaxClusters];
    Vec3 beta[kMaxClusters];
    int nc = 0;
    auto nearest_cluster = [&](const Vec3& nb, double& best_dot) {
      int best = 0;
      best_dot = -2.0;
      for (int c = 0; c < nc; ++c) {
        const double d = axis[c].dot(nb);
        if (d > best_dot) { best_dot = d; best = c; }
      }
      return best;
    };
    auto cluster_of = [&](const Vec3& nb) {
      double best_dot;
      const int best = nearest_cluster(nb, best_dot);
      if ((best_dot < 0.9 || nc == 0) && nc < kMaxClusters) {
        axis[nc] = nb;
        beta[nc].setZero();
        return nc++;
      }
      return best;
    };
    // first pass: cluster ids are recomputed identically in the second pass
    Vec3 centre[kMaxClusters];
    for (Vec3& x : centre) x.setZero();
    double weight[kMaxClusters] = {};
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t b = wall_b_[k];
      const int c = cluster_of(elements_.n[b]);
      const double sw = elements_.area[b] * wall_w_[k];
      beta[c] += sw * elements_.n[b];
      centre[c] += sw * elements_.x[b];
      weight[c] += sw;
    }
    Eigen::Matrix4d G = Eigen::Matrix4d::Identity();
    Eigen::Vector4d r = Eigen::Vector4d::Ones();
    double trace = 0.0;
    for (int c = 0; c < nc; ++c) trace += beta[c].squaredNorm();
    const double lambda = 1e-3 * trace + 1e-300;
    for (int c = 0; c < nc; ++c) {
      for (int d = 0; d < nc; ++d) G(c, d) = beta[c].dot(beta[d]) + (c == d ? lambda : 0.0);
      r(c) = beta[c].dot(gamma) + lambda;
    }
    // unused clusters keep G = I, r = 1, hence f = 1; fixed size: no allocation
    Eigen::Vector4d f = G.ldlt().solve(r);
    for (int c = 0; c < nc; ++c) f(c) = std::clamp(f(c), 0.1, 10.0);
    for (std::size_t k = k0; k < k1; ++k) {
      double best_dot;
      const int best = nearest_cluster(elements_.n[wall_b_[k]], best_dot);
      wall_w_[k] *= f(best);
    }
    // Where the walls explain the kernel truncation (gamma - beta~ balanced) the particle
    // is a wall particle; a free surface in the support leaves gamma - beta~ unbalanced,
    // and renormalising there would amplify the free-surface force. Blend from full
    // correction (|r| h <= 0.05) to none (>= 0.1).
    Vec3 beta_fit = Vec3::Zero();
    for (int c = 0; c < nc; ++c) beta_fit += f(c) * beta[c];
    const double residual = (gamma - beta_fit).norm() * kernel_.h();
    const double omega = std::clamp((0.1 - residual) / 0.05, 0.0, 1.0);
    wall_omega_[i] = omega;
    if (!config_.wall_renormalisation) continue;
    // The walls as planes, one per cluster; concave: two or more clusters, each at least
    // dx/4 in front of the others' planes (a tank's edges and corners; a convex body
    // corner has them behind)
    WallPlane planes[kMaxClusters];
    for (int c = 0; c < nc; ++c)
      if (weight[c] > 0.0) planes[c] = {centre[c] / weight[c], beta[c].normalized()};
    bool concave = nc >= 2;
    for (int c = 0; c < nc; ++c) concave = concave && weight[c] > 0.0;
    for (int a = 0; a < nc && concave; ++a)
      for (int b = 0; b < nc; ++b)
        if (a != b && (planes[a].point - planes[b].point).dot(planes[b].normal) < 0.25 * config_.dx) concave = false;
    // a free surface alone in the support and no mirror possible: no correction (identity)
    if (omega == 0.0 && !concave) continue;
    Mat3 T;
    if (!wall_response(i, t_pairs, T)) continue;
    const Mat3 T_inv = T.inverse();
    const double gain = concave ? kMaxConcaveGain : kMaxGain;
    const Mat3 wall_only = singular_values_within(T, 1.0 / gain, kMaxSingular) ? T_inv : Mat3::Identity();
    // Where a free surface also truncates the support, T holds its deficit too and T^-1
    // would amplify the free-surface force, so the correction is blended off by omega. At
    // the edges and corners of flat static walls that left the particles at the top of a
    // 3D tank's vertical edges without ~60 % of their vertical support (-0.62 g at t = 0;
    // the edge columns sank all run, bottom force +3.6 %). There the target is the force
    // the particle would feel if the walls were fluid, the mirror images of its neighbours
    // across the wall planes (moment T_m, kernel-gradient sum gamma_m). For a linear
    // p = p_i + G.(x - x_i), with r = gamma - sum_k f_k beta_k the free-surface residual
    // of the consistency fit,
    //   F_raw = -w_i (2 p_i r + T G),   F_m = -w_i (2 p_i gamma_m + T_m G),
    // and along the walls (projector P_t; the normal part P_n keeps T^-1)
    //   F = C F_raw + 2 w_i p_i P_t (T_m T^-1 r - gamma_m),   C = (P_t T_m + P_n) T^-1.
    // Not applied at single walls (in a 2D tank it drove a 3.2e-3 m/s circulation up the
    // wall columns) nor on bodies (the wedge's peak entry force +27 % instead of +20 %);
    // the images' wall-normal force is left out because the wall loads do not see it
    // (closed-box momentum imbalance 256 % with it). docs/validation.md has the numbers.
    bool mirror = omega < 1.0 && concave;
    for (int a = 0; a < nc && mirror; ++a)  // planes at right angles or facing each other
      for (int b = a + 1; b < nc; ++b) {
        const double cosine = planes[a].normal.dot(planes[b].normal);
        if (std::abs(cosine) > 0.2 && cosine > -0.95) mirror = false;
      }
    for (std::size_t k = k0; k < k1 && mirror; ++k) {  // flat (0.05 dx) static walls
      const std::size_t b = wall_b_[k];
      double best_dot;
      const WallPlane& plane = planes[nearest_cluster(elements_.n[b], best_dot)];
      const std::size_t owner = static_cast<std::size_t>(elements_.owner[b]);
      mirror = owner < elements_.owner_is_body.size() && !elements_.owner_is_body[owner] &&
               std::abs((elements_.x[b] - plane.point).dot(plane.normal)) <= 0.05 * config_.dx;
    }
    if (mirror) {
      Mat3 t_mirror = t_pairs;
      Vec3 gamma_mirror = gamma;
      mirrored_support(i, planes, nc, t_mirror, gamma_mirror);
      // P_n projects on the wall normals, P_t along the walls
      Mat3 P_n = Mat3::Zero();
      for (int a = 0; a < nc; ++a) {
        bool repeated = false;  // a wall facing an earlier one: the same direction
        for (int b = 0; b < a; ++b) repeated = repeated || planes[a].normal.dot(planes[b].normal) < -0.95;
        if (!repeated) P_n += planes[a].normal * planes[a].normal.transpose();
      }
      const Mat3 P_t = Mat3::Identity() - P_n;
      const Mat3 C = (P_t * t_mirror + P_n) * T_inv;
      if (singular_values_within(C, 1.0 / gain, gain)) {
        wall_renorm_[i] = omega * wall_only + (1.0 - omega) * C;
        wall_surface_force_[i] = (1.0 - omega) * 2.0 * P.w[i] * P.p[i] * P_t * (t_mirror * T_inv * (gamma - beta_fit) - gamma_mirror);
        continue;
      }
    }
    // Elsewhere: T^-1 where the walls explain the truncation, blended to no correction
    // towards a free surface.
    wall_renorm_[i] = omega * wall_only + (1.0 - omega) * Mat3::Identity();
  }
}

// The support of particle i with the walls replaced by fluid: the mirror images j' of i
// and its neighbours across the wall planes add w_j grad_i W(x_i - x_j') to gamma and
// w_j grad_i W(x_i - x_j') (x_j' - x_i)^T to the moment. Single reflections, and double
// and triple ones across near-perpendicular planes (a tank's edges and corners: there the
// images tile the space around the particle).
void Solver::mirrored_support(std::size_t i, const WallPlane* planes, int count, Mat3& moment, Vec3& gamma) const {
  const Particles& P = particles_;
  const double support = kernel_.support();
  const double s2 = support * support;
  // the sets of planes to reflect across: single planes, and sets of mutually
  // perpendicular ones (reflections across those commute: y = x - 2 sum_a d_a n_a)
  unsigned sets[1u << kMaxClusters];
  int n_sets = 0;
  for (unsigned set = 1; set < (1u << count); ++set) {
    bool perpendicular = true;
    for (int a = 0; a < count; ++a)
      for (int b = a + 1; b < count; ++b)
        if ((set >> a & 1u) && (set >> b & 1u) && std::abs(planes[a].normal.dot(planes[b].normal)) > 0.2) perpendicular = false;
    if (perpendicular) sets[n_sets++] = set;
  }
  const Vec3 xi = P.x[i];
  double di[kMaxClusters];
  for (int a = 0; a < count; ++a) di[a] = (xi - planes[a].point).dot(planes[a].normal);
  auto add_images = [&](const Vec3& x, double w) {
    double d[kMaxClusters];
    for (int a = 0; a < count; ++a) d[a] = (x - planes[a].point).dot(planes[a].normal);
    for (int s = 0; s < n_sets; ++s) {
      Vec3 y = x;
      bool image = true;
      for (int a = 0; a < count && image; ++a) {
        if (!(sets[s] >> a & 1u)) continue;
        // no image of a point behind the plane, none beyond the support across it
        image = d[a] >= 0.0 && d[a] + di[a] < support;
        y -= 2.0 * d[a] * planes[a].normal;
      }
      if (!image) continue;
      const Vec3 r = y - xi;
      const double dist2 = r.squaredNorm();
      if (dist2 >= s2 || dist2 <= 0.0) continue;
      const double dist = std::sqrt(dist2);
      const Vec3 grad = (-kernel_.derivative(dist) / dist) * r;  // grad_i W = W'(r) (x_i - y) / r
      gamma += w * grad;
      moment += (w * grad) * r.transpose();
    }
  };
  add_images(xi, P.w[i]);
  for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) add_images(P.x[pair_j_[k]], P.w[pair_j_[k]]);
  if (config_.dimension == 2) {
    moment.row(2).setZero();
    moment.col(2).setZero();
    moment(2, 2) = 1.0;
    gamma.z() = 0.0;
  }
}

// Wall gap closure (wall_gap_closure.hpp): first-row particles farther than dx/2 from their
// nearest element move towards it through u0 (set to u by update_derived).
void Solver::apply_wall_gap_closure() {
  Particles& P = particles_;
  const std::size_t n = owned();
  const double speed = config_.wall_gap_closure * eos_.c0;
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k0 = wall_start_[i], k1 = wall_start_[i + 1];
    if (k0 == k1) continue;
    const double fill = static_cast<double>(pair_start_[i + 1] - pair_start_[i]) / lattice_neighbours_;
    const double held = std::clamp((fill - 0.25) / 0.25, 0.0, 1.0);
    if (held == 0.0) continue;
    std::size_t nearest = wall_b_[k0];
    double best = 1e300;
    for (std::size_t k = k0; k < k1; ++k) {
      const double r2 = (elements_.x[wall_b_[k]] - P.x[i]).squaredNorm();
      if (r2 < best) { best = r2; nearest = wall_b_[k]; }
    }
    const Vec3& n_near = elements_.n[nearest];
    bool film = false;  // between two solids: the film pressure's business
    for (std::size_t k = k0; k < k1 && !film; ++k) {
      const std::size_t b = wall_b_[k];
      film = surfaces_face(elements_.n[b], n_near) && (P.x[i] - elements_.x[b]).dot(elements_.n[b]) < 1.5 * config_.dx;
    }
    if (film) continue;
    const WallGap g = first_row_gap(P.x[i], elements_.x[nearest], n_near, config_.dx, [&](auto&& f) {
      for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) f(P.x[pair_j_[k]]);
    });
    if (g.gap > 0.0) P.u0[i] = P.u[i] - (speed * held * std::min(g.gap / kernel_.h(), 1.0)) * g.normal;
  }
}

// Response of the pressure force to a linear pressure p = p_i + G.(x - x_i), with the
// midpoint and wall reconstructions exact for it:
//   F_i = -w_i T_i G,  T_i = sum_j w_j grad_i W_ij r_ij^T - 2 sum_b s_b W~_ib n_b (x_b - x_i)^T
// (the constant part cancels by the consistency factors above). Away from walls T = I; a
// kernel truncated by a wall gives T_tt ~ 0.75 along the wall in the first row, which left
// alone makes the fluid beside a side wall sink. The fluxes are multiplied by T_i^-1
// (renormalisation in the spirit of Randles & Libersky 1996 and of the kernel-fraction
// normalisation of Ferrand et al. 2013), so that hydrostatic states balance exactly.
// Where T_i is ill-conditioned (isolated or splashing particles) no correction is made.
bool Solver::wall_response(std::size_t i, const Mat3& t_pairs, Mat3& T) const {
  const Particles& P = particles_;
  T = t_pairs;  // sum_j w_j grad_i W_ij r_ij^T, summed with gamma_i
  for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) {
    const std::size_t b = wall_b_[k];
    T -= 2.0 * elements_.area[b] * wall_w_[k] * elements_.n[b] * (elements_.x[b] - P.x[i]).transpose();
  }
  if (config_.dimension == 2) {
    T.row(2).setZero();
    T.col(2).setZero();
    T(2, 2) = 1.0;
  }
  const double det = T.determinant();
  return det > 0.05 && det < 20.0;
}

// Only moderate corrections: at a flat wall the singular values of T lie in [0.7, 1.1],
// at a 3D tank's edge down to 0.47 and in its corner to 0.35; far outside, or at convex
// corners of moving bodies and in splashes, the truncation is not the one the correction
// models, and amplifying the flux there made a sinking square blow up.
bool Solver::singular_values_within(const Mat3& A, double lo, double hi) {
  const Eigen::JacobiSVD<Mat3> svd(A);
  const Vec3 sv = svd.singularValues();
  return sv.maxCoeff() <= hi && sv.minCoeff() >= lo;
}

// In 2D the z components of positions, velocities and gradients are zero: the loops over
// pairs run on the leading Dim components only (Dim = 2 or 3, same arithmetic otherwise).
template <int Dim>
void Solver::compute_gradients() {
  using VecD = Eigen::Matrix<double, Dim, 1>;
  using MatD = Eigen::Matrix<double, Dim, Dim>;
  Particles& P = particles_;
  const std::size_t n = owned();
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    MatD M = MatD::Zero();
    VecD gp = VecD::Zero();
    MatD gu = MatD::Zero();
    double ps = 0.0, us = 0.0;
    const VecD xi = P.x[i].template head<Dim>();
    const VecD ui = P.u[i].template head<Dim>();
    const double pi = P.p[i];
    for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const std::size_t j = pair_j_[k];
      const VecD gw = P.w[j] * pair_grad_[k].template head<Dim>();
      const double dp = P.p[j] - pi;
      const VecD du = P.u[j].template head<Dim>() - ui;
      M.noalias() += (P.x[j].template head<Dim>() - xi) * gw.transpose();
      gp += dp * gw;
      gu.noalias() += du * gw.transpose();
      ps = std::max(ps, std::abs(dp));
      us = std::max(us, du.norm());
    }
    // Renormalised gradient (Randles & Libersky 1996): exact for linear fields where the
    // correction matrix is well conditioned; first order (zero slope) where it is not
    // (free surface, isolated particles). Beside walls (edges and corners in 3D keep
    // det M ~ 0.05-0.15) the truncation is geometric, not noise, so a lower bound holds.
    const double det = M.determinant();
    P.grad_p[i].setZero();
    P.grad_u[i].setZero();
    if (det > (wall_omega_[i] > 0.0 ? 0.01 : 0.1)) {
      const MatD Minv = M.inverse();
      // sum w_j df (x) gw = M^T grad f for linear f
      P.grad_p[i].template head<Dim>() = Minv.transpose() * gp;
      P.grad_u[i].template topLeftCorner<Dim, Dim>() = gu * Minv;
    }
    p_spread_[i] = ps;
    u_spread_[i] = us;
  }
}

void Solver::compute_gradients() {
  Particles& P = particles_;
  p_spread_.resize(P.size());
  u_spread_.resize(P.size());
  if (config_.dimension == 2) compute_gradients<2>();
  else compute_gradients<3>();
  if (decomp_) decomp_->exchange_halo_gradients(P, p_spread_, u_spread_, owned());
}

PrimitiveState Solver::wall_side_state(std::size_t i, const Vec3& at) const {
  const Particles& P = particles_;
  if (config_.order < 2) return PrimitiveState{P.rho[i], P.p[i], P.c[i], P.u[i]};
  const Vec3 d = at - P.x[i];
  double dp = P.grad_p[i].dot(d);
  Vec3 du = P.grad_u[i] * d;
  // bounded by the spread of the neighbour values (no new extrema beyond the stencil's)
  if (std::abs(dp) > p_spread_[i]) dp = std::copysign(p_spread_[i], dp);
  const double dun = du.norm();
  if (dun > u_spread_[i]) du *= u_spread_[i] / dun;
  return PrimitiveState{P.rho[i] + dp / (P.c[i] * P.c[i]), P.p[i] + dp, P.c[i], P.u[i] + du};
}

// Pair fluxes, once per unordered pair (i < j, left state i, axis e_ij from i to j). The
// stored value F_k = 2 w_i w_j |W'| (mass flux, momentum flux) leaves i and enters j, so
// mass and momentum are conserved exactly whatever the summation order.
template <int Dim, bool Muscl, Limiter Lim>
void Solver::compute_pair_fluxes() {
  const Particles& P = particles_;
  const std::size_t n = owned();
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t a = 0; a < n; ++a) {
    using VecD = Eigen::Matrix<double, Dim, 1>;
    using MatD = Eigen::Matrix<double, Dim, Dim>;
    // particle a's values, loaded once for all its pairs
    const VecD xa = P.x[a].template head<Dim>();
    const VecD ua = P.u[a].template head<Dim>();
    const VecD gpa = P.grad_p[a].template head<Dim>();
    const MatD gua = P.grad_u[a].template topLeftCorner<Dim, Dim>();
    const double pa = P.p[a], ca = P.c[a], rhoa = P.rho[a], inv_ca2 = 1.0 / (ca * ca);
    const double wa2 = 2.0 * P.w[a];
    const Vec3 u0a = P.u0[a];
    for (std::size_t k = pair_start_[a]; k < pair_start_[a + 1]; ++k) {
      const std::size_t b = pair_j_[k];
      if (b < a) continue;
      const double dw = pair_dw_[k];
      if (!(dw > 0.0)) {  // at r = 2h the kernel gradient, and so the flux, vanishes
        pair_flux_m_[k] = 0.0;
        pair_flux_mom_[k].setZero();
        continue;
      }
      const Vec3 e = pair_grad_[k] * (1.0 / dw);
      PrimitiveState L, R;
      if constexpr (Muscl) {
        const VecD rab = P.x[b].template head<Dim>() - xa;
        const double pb = P.p[b], cb = P.c[b];
        const double pL = pa + limited_increment(0.5 * gpa.dot(rab), 0.5 * (pb - pa), Lim);
        const double pR = pb + limited_increment(-0.5 * P.grad_p[b].template head<Dim>().dot(rab), 0.5 * (pa - pb), Lim);
        const VecD ga = 0.5 * (gua * rab);
        const VecD gb = -0.5 * (P.grad_u[b].template topLeftCorner<Dim, Dim>() * rab);
        const VecD ub = P.u[b].template head<Dim>();
        const VecD half = 0.5 * (ub - ua);
        Vec3 uL = Vec3::Zero(), uR = Vec3::Zero();  // z stays 0 in 2D
        for (int c = 0; c < Dim; ++c) {
          uL[c] = ua[c] + limited_increment(ga[c], half[c], Lim);
          uR[c] = ub[c] + limited_increment(gb[c], -half[c], Lim);
        }
        // density and sound speed linearised about each particle (acoustic solver)
        L = PrimitiveState{rhoa + (pL - pa) * inv_ca2, pL, ca, uL};
        R = PrimitiveState{P.rho[b] + (pR - pb) / (cb * cb), pR, cb, uR};
      } else {
        L = PrimitiveState{rhoa, pa, ca, P.u[a]};
        R = PrimitiveState{P.rho[b], P.p[b], P.c[b], P.u[b]};
      }
      const double s = 0.5 * (u0a + P.u0[b]).dot(e);
      const StarState st = solve_pair_riemann(L, R, e, s, eos_);
      const double rel = st.un - s;
      const double scale = wa2 * P.w[b] * dw;
      pair_flux_m_[k] = scale * st.rho * rel;
      pair_flux_mom_[k] = scale * (st.rho * rel * st.u + st.p * e);
    }
  }
}

template <int Dim>
void Solver::compute_pair_fluxes() {
  const bool muscl = config_.order >= 2;
  switch (muscl ? config_.limiter : Limiter::None) {
    case Limiter::None:
      if (muscl) compute_pair_fluxes<Dim, true, Limiter::None>();
      else compute_pair_fluxes<Dim, false, Limiter::None>();
      break;
    case Limiter::Minmod: compute_pair_fluxes<Dim, true, Limiter::Minmod>(); break;
    case Limiter::VanLeer: compute_pair_fluxes<Dim, true, Limiter::VanLeer>(); break;
    case Limiter::VanAlbada: compute_pair_fluxes<Dim, true, Limiter::VanAlbada>(); break;
  }
}

void Solver::compute_fluxes() {
  if (config_.dimension == 2) compute_pair_fluxes<2>();
  else compute_pair_fluxes<3>();

  Particles& P = particles_;
  const std::size_t n = owned();
  const Vec3 g = config_.gravity;
  const SurfaceElements& E = elements_;
  const double pmin = config_.wall_min_pressure;
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    double dm = 0.0, dw = 0.0;
    Vec3 dmom = Vec3::Zero();
    const double wi = P.w[i];
    for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const std::size_t j = pair_j_[k];
      dw += P.w[j] * (P.u0[j] - P.u0[i]).dot(pair_grad_[k]);
      if (i < j) {
        dm -= pair_flux_m_[k];
        dmom -= pair_flux_mom_[k];
      } else {
        const std::size_t r = pair_reverse_[k];
        dm += pair_flux_m_[r];
        dmom += pair_flux_mom_[r];
      }
    }
    // boundary surface elements: partial Riemann problems
    Vec3 dmom_wall = Vec3::Zero();
    for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) {
      const std::size_t bidx = wall_b_[k];
      const double W = wall_w_[k];
      const PrimitiveState L = wall_side_state(i, E.x[bidx]);
      const StarState st = solve_wall_riemann(L, E.n[bidx], E.u[bidx], eos_);
      // a wall pushes but does not pull: below wall_min_pressure the fluid separates
      const double pstar = std::max(st.p, pmin);
      wall_pstar_[k] = pstar;
      dmom_wall += 2.0 * E.area[bidx] * W * pstar * E.n[bidx];
      dw -= E.area[bidx] * (E.u[bidx] - P.u0[i]).dot(E.n[bidx]) * W;
    }
    P.dm_dt[i] = dm;
    P.dmom_dt[i] = wall_renorm_[i] * (dmom + wi * dmom_wall) + wall_surface_force_[i] + P.m[i] * g;
    P.dw_dt[i] = wi * dw;
    P.dx_dt[i] = P.u0[i];
  }
}

void Solver::compute_element_loads() {
  // P_b = sum_i 2 w_i P*_ib W_ib (paper eq. 4) from the values the fluxes used; a serial
  // pass over the particle-element pairs keeps the sum deterministic.
  SurfaceElements& E = elements_;
  const Particles& P = particles_;
  std::fill(E.pressure.begin(), E.pressure.end(), 0.0);
  std::fill(E.pressure_shepard.begin(), E.pressure_shepard.end(), 0.0);  // holds the weights first
  for (std::size_t i = 0; i < owned(); ++i)
    for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) {
      E.pressure[wall_b_[k]] += 2.0 * P.w[i] * wall_pstar_[k] * wall_w_[k];
      E.pressure_shepard[wall_b_[k]] += 2.0 * P.w[i] * wall_w_[k];
    }
  if (element_reduction_) {
    element_reduction_(E.pressure.data(), E.pressure_shepard.data(), E.size());
  } else if (decomp_ && E.size() > 0) {  // every rank holds every element: sum the ranks' parts
    decomp_->sum(E.pressure.data(), static_cast<int>(E.size()));
    decomp_->sum(E.pressure_shepard.data(), static_cast<int>(E.size()));
  }
  // Loads. Without the wall renormalisation, eq. 4 keeps the exchanged momentum exact
  // (tests/unit/test_conservation.cpp). With it, the fluid no longer receives exactly
  // -s_b P_b n_b and the load that matches the fluid's state is the local pressure: on a
  // wetted element the Shepard value P_b / N_b (kernel sum N_b = sum 2 w W~: ~1 on a flat
  // wall, 0.75 at a 2D corner, where eq. 4 under-reads the pressure by 25 %); where only a
  // few particles touch the element's support (N_b <= 0.3: contact lines, droplets) eq. 4
  // itself, which tapers the load with the wetted fraction; linear in between.
  const bool local_load = config_.wall_renormalisation;
  element_weight_.resize(E.size());
  element_load_pressure_.resize(E.size());
  for (std::size_t b = 0; b < E.size(); ++b) {
    const double norm = E.pressure_shepard[b];
    element_weight_[b] = norm;
    E.pressure_shepard[b] = norm > 0.0 ? E.pressure[b] / norm : 0.0;
    double load_pressure = E.pressure[b];
    if (local_load && norm > 0.0) {
      const double wet = element_wetness(norm);
      load_pressure = E.pressure[b] / (wet * norm + (1.0 - wet));
    }
    E.force[b] = -E.area[b] * load_pressure * E.n[b];
    element_load_pressure_[b] = load_pressure;
  }
  if (config_.film_pressure)
    film_ = apply_film_pressure(E, element_weight_, element_load_pressure_, element_grid_, kernel_.support(), config_.rho0, config_.gravity, film_work_);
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

  for (std::size_t s = 0; s < kSSPRK3.size(); ++s) {
    const RK3Stage& c = kSSPRK3[s];
    const double t_stage = time_ + c.c_time * (s == 0 ? 0.0 : dt);
    if (s == 0) {
      evaluate(motion);
      if (dt <= 0.0) dt = stable_dt();
      dt = std::min(dt, max_dt);
    } else {
      // prescribed wall velocities translate the elements through the stage
      for (std::size_t b = 0; b < elements_.size(); ++b)
        elements_.x[b] = element_x0_[b] + c.c_time * dt * elements_.u[b];
      rhs(t_stage, static_cast<int>(s), motion);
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
    elements_.x[b] = element_x0_[b] + dt * elements_.u[b];
  if (motion) motion->end_step(time_ + dt, dt, elements_);
  penetrations_ += enforce_impermeability();
  time_ += dt;
  ++steps_;
  return dt;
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
  const double half = config_.dimension == 2 ? 0.5 : 0.5 * std::sqrt(2.0);
  std::size_t count = 0;
  for (std::size_t i = 0; i < owned(); ++i) {
    double best_d = 0.0;
    std::size_t best_b = E.size();
    element_grid_.for_each_near(P.x[i], [&](std::size_t b) {
      const Vec3 r = P.x[i] - E.x[b];
      const double d = r.dot(E.n[b]);
      if (d >= 0.0 || d <= -support) return;
      const double lateral = (r - d * E.n[b]).norm();
      const double size = config_.dimension == 2 ? E.area[b] : std::sqrt(E.area[b]);
      if (lateral > half * size) return;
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
  if (motion) motion->restore_step_start(elements_);
}

FluidTotals Solver::totals() const {
  const Particles& P = particles_;
  FluidTotals t;
  for (std::size_t i = 0; i < owned(); ++i) {
    t.mass += P.m[i];
    t.momentum += P.mom[i];
    const Vec3 u = P.mom[i] / P.m[i];
    t.kinetic_energy += 0.5 * P.m[i] * u.squaredNorm();
    t.max_speed = std::max(t.max_speed, u.norm());
    t.max_position = t.max_position.cwiseMax(P.x[i]);
  }
  if (decomp_) {
    double v[5] = {t.mass, t.momentum.x(), t.momentum.y(), t.momentum.z(), t.kinetic_energy};
    decomp_->sum(v, 5);
    t.mass = v[0];
    t.momentum = Vec3(v[1], v[2], v[3]);
    t.kinetic_energy = v[4];
    t.max_speed = decomp_->max(t.max_speed);
    for (int d = 0; d < 3; ++d) t.max_position[d] = decomp_->max(t.max_position[d]);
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
