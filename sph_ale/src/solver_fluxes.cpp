// Solver, part 3 of 3: the right-hand side of the SPH-ALE equations (DESIGN.md 2-3; Vila
// 1999), evaluated at each Runge-Kutta stage. With w the particle volumes, u0 the transport
// velocity and e_ij the unit vector from i to j:
//   dm_i/dt     = - sum_j F^m_ij,    F^m_ij = 2 w_i w_j |W'_ij| rho* (u*_n - s_ij)
//   d(m u)_i/dt = - sum_j F^q_ij + 2 w_i sum_b s_b p*_ib W~_ib n_b + m_i g,
//                 F^q_ij = 2 w_i w_j |W'_ij| (rho* (u*_n - s_ij) u* + p* e_ij)
//   dw_i/dt     = w_i [sum_j w_j (u0_j - u0_i) . grad W_ij - sum_b s_b (u_b - u0_i) . n_b W~_ib]
// With numerics.constant_mass (Zhang, Hu & Adams 2017, J. Comput. Phys. 340) F^m_ij / rho*
// is a volume flux instead: dm_i/dt = 0, dw_i/dt gains + sum_j 2 w_i w_j |W'_ij| (u*_n - s_ij)
// and F^q_ij = 2 w_i w_j |W'_ij| p* e_ij.
// where s_ij = (u0_i + u0_j) / 2 . e_ij, (rho*, u*, p*) solve the linearised Riemann
// problem (riemann.hpp) between MUSCL-reconstructed states (reconstruction.hpp) and p*_ib
// the partial Riemann problem at wall element b. The momentum rate is multiplied by the
// wall renormalisation (solver_wall_renormalisation.cpp); element loads follow paper eq. 4.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/film_pressure.hpp"
#include "sph_ale/solver.hpp"

namespace sph_ale {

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
    double ps = 0.0, us2 = 0.0;  // largest |dp| and |du|^2 over the neighbours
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
      us2 = std::max(us2, du.squaredNorm());
    }
    // Renormalised gradient (Randles & Libersky 1996): exact for linear fields where the
    // correction matrix is well conditioned; first order (zero slope) where it is not
    // (free surface, isolated particles). Beside walls (edges and corners in 3D keep
    // det M ~ 0.05-0.15) the truncation is geometric, not noise, so a lower bound holds;
    // with numerics.free_surface_images also at the mirrored particles (a contact line of a
    // wall and the free surface has det M ~ 0.08: without its slope the images' force,
    // exact for linear fields, left those particles at -0.32 g instead of -0.07 g).
    const double det = M.determinant();
    P.grad_p[i].setZero();
    P.grad_u[i].setZero();
    const bool beside_wall = wall_omega_[i] > 0.0 || (config_.free_surface_images && wall_mirrored_[i]);
    if (det > (beside_wall ? 0.01 : 0.1)) {
      const MatD Minv = M.inverse();
      // sum w_j df (x) gw = M^T grad f for linear f
      P.grad_p[i].template head<Dim>() = Minv.transpose() * gp;
      P.grad_u[i].template topLeftCorner<Dim, Dim>() = gu * Minv;
    }
    p_spread_[i] = ps;
    u_spread_[i] = std::sqrt(us2);  // one root per particle (sqrt is monotonic: the same value)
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
  // both increments bounded by the spread of the neighbour values (no new extrema)
  const double dp = bounded_pressure_increment(i, P.grad_p[i].dot(d));
  Vec3 du = P.grad_u[i] * d;
  const double dun = du.norm();
  if (dun > u_spread_[i]) du *= u_spread_[i] / dun;
  return PrimitiveState{P.rho[i] + dp / (P.c[i] * P.c[i]), P.p[i] + dp, P.c[i], P.u[i] + du};
}

// Sigma_i = sum_b s_b W~_ib over particle i's elements (consistency factors included).
double Solver::wall_weight_sum(std::size_t i) const {
  double sum = 0.0;
  for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) sum += elements_.area[wall_b_[k]] * wall_w_[k];
  return sum;
}

// The walls' acoustic relaxation and the step (numerics.wall_damping_limit = C).
// The impulsive part of the partial-Riemann wall pressure, rho_i c_i (u_w - u_i).n_b,
// drives particle i's normal velocity towards the wall's at the rate
//   lambda_i = 2 c_i Sigma_i |T_i^-1|,  Sigma_i = sum_b s_b W~_ib
// (the consistency factors included in W~, T_i^-1 the wall renormalisation, its 2-norm
// bounded by sqrt(|T^-1|_1 |T^-1|_inf)). Explicit SSP-RK3 damps such a relaxation only for
// lambda dt <= 2.51 (its stability interval on the negative real axis). On the dam break's
// first rows lambda_i h / c0 is 1.9 without T^-1 and 3.3 with it, up to 4.7 in a corner:
// lambda dt passes 2.51 from cfl ~0.75 on, and these particles, not the bulk, limit the
// scheme (c0 62.64 m/s: blow-up at cfl 1.1, 1-4 dx above the bed; at cfl 1.2 with the
// body-force limit on, accelerations of 1.1-1.5e4 m/s^2 at particles 0.2-0.55 dx above the
// bed, their pressure swinging from -1.8 to +37 kPa, set dt). With C > 0 the impulsive part
// is scaled by phi_i = min(1, C / (lambda_i dt_max)), dt_max = cfl h / c0 the largest
// acoustic step, so the relaxation stays within what the step resolves; the pressure part
// p_L is untouched. Measured (docs/validation.md, Speed): with C = 1 the dam break's first
// blow-up moves from cfl 1.1 to 1.4 (dx 0.02 m; 1.5 at dx 0.04 m, then in the bulk) with
// the same fronts. Off by default: the body and impact cases were validated without it.
double Solver::wall_damping_factor(std::size_t i) const {
  const double C = config_.wall_damping_limit;
  if (!(C > 0.0) || wall_start_[i + 1] == wall_start_[i]) return 1.0;
  const double sigma = wall_weight_sum(i);
  const Mat3& T = wall_renorm_[i];
  const double norm1 = T.cwiseAbs().colwise().sum().maxCoeff();
  const double norm_inf = T.cwiseAbs().rowwise().sum().maxCoeff();
  const double lambda_dt = 2.0 * particles_.c[i] * sigma * std::sqrt(norm1 * norm_inf) * config_.cfl * kernel_.h() / eos_.c0;
  return lambda_dt > C ? C / lambda_dt : 1.0;
}

// Pair fluxes, once per unordered pair (i < j, left state i, axis e_ij from i to j). The
// stored value F_k = 2 w_i w_j |W'| (mass flux, momentum flux) leaves i and enters j, so
// mass and momentum are conserved exactly whatever the summation order.
template <int Dim, bool Muscl, Limiter Lim>
void Solver::compute_pair_fluxes() {
  const Particles& P = particles_;
  const std::size_t n = owned();
  const bool constant_mass = config_.constant_mass;
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t a = 0; a < n; ++a) {
    using VecD = Eigen::Matrix<double, Dim, 1>;
    using MatD = Eigen::Matrix<double, Dim, Dim>;
    // particle a's values, loaded once for all its pairs
    const VecD xa = P.x[a].template head<Dim>();
    const VecD ua = P.u[a].template head<Dim>();
    const VecD gpa = P.grad_p[a].template head<Dim>();
    const MatD gua = P.grad_u[a].template topLeftCorner<Dim, Dim>();
    const double pa = P.p[a], ca = P.c[a], rhoa = P.rho[a], inv_ca2 = inv_c2_[a];
    const double wa2 = 2.0 * P.w[a];
    const VecD u0a = P.u0[a].template head<Dim>();
    for (std::size_t k = pair_start_[a]; k < pair_start_[a + 1]; ++k) {
      const std::size_t b = pair_j_[k];
      if (b < a) continue;
      const double dw = pair_dw_[k];
      if (!(dw > 0.0)) {  // at r = 2h the kernel gradient, and so the flux, vanishes
        pair_flux_m_[k] = 0.0;
        pair_flux_mom_[k].setZero();
        continue;
      }
      const VecD e = pair_grad_[k].template head<Dim>() * (1.0 / dw);
      const double inv_cb2 = inv_c2_[b];
      PrimitiveStateT<VecD> L, R;
      if constexpr (Muscl) {
        const VecD rab = P.x[b].template head<Dim>() - xa;
        const double pb = P.p[b];
        const double pL = pa + limited_increment(0.5 * gpa.dot(rab), 0.5 * (pb - pa), Lim);
        const double pR = pb + limited_increment(-0.5 * P.grad_p[b].template head<Dim>().dot(rab), 0.5 * (pa - pb), Lim);
        const VecD ga = 0.5 * (gua * rab);
        const VecD gb = -0.5 * (P.grad_u[b].template topLeftCorner<Dim, Dim>() * rab);
        const VecD ub = P.u[b].template head<Dim>();
        const VecD half = 0.5 * (ub - ua);
        VecD uL, uR;
        for (int c = 0; c < Dim; ++c) {
          uL[c] = ua[c] + limited_increment(ga[c], half[c], Lim);
          uR[c] = ub[c] + limited_increment(gb[c], -half[c], Lim);
        }
        // density and sound speed linearised about each particle (acoustic solver)
        L = PrimitiveStateT<VecD>{rhoa + (pL - pa) * inv_ca2, pL, ca, uL};
        R = PrimitiveStateT<VecD>{P.rho[b] + (pR - pb) * inv_cb2, pR, P.c[b], uR};
      } else {
        L = PrimitiveStateT<VecD>{rhoa, pa, ca, ua};
        R = PrimitiveStateT<VecD>{P.rho[b], P.p[b], P.c[b], P.u[b].template head<Dim>()};
      }
      const double s = 0.5 * (u0a + P.u0[b].template head<Dim>()).dot(e);
      const StarStateT<VecD> st = solve_pair_riemann(L, R, e, s, inv_ca2, inv_cb2);
      const double rel = st.un - s;
      const double scale = wa2 * P.w[b] * dw;
      Vec3 mom = Vec3::Zero();  // z stays 0 in 2D
      if (constant_mass) {  // the volume flux 2 w_a w_b |W'| (u*_n - s): enters a, leaves b
        pair_flux_m_[k] = scale * rel;
        mom.template head<Dim>() = scale * st.p * e;
      } else {
        pair_flux_m_[k] = scale * st.rho * rel;
        mom.template head<Dim>() = scale * (st.rho * rel * st.u + st.p * e);
      }
      pair_flux_mom_[k] = mom;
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
    // constant masses: the pair values are volume fluxes, entering the lower index
    double dw_riemann = 0.0;
    if (config_.constant_mass) {
      dw_riemann = -dm;
      dm = 0.0;
    }
    // boundary surface elements: partial Riemann problems
    Vec3 dmom_wall = Vec3::Zero();
    const double phi = wall_damping_factor(i);
    for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) {
      const std::size_t bidx = wall_b_[k];
      const double W = wall_w_[k];
      const PrimitiveState L = wall_side_state(i, E.x[bidx]);
      const Vec3& nb = E.n[bidx];
      // an outflow imposes a pressure and moves with the fluid's normal velocity there (no
      // mass through it); walls and inflows impose their normal velocity
      const bool outflow = E.kind[bidx] == ElementKind::Outflow;
      StarState st = outflow ? solve_pressure_riemann(L, nb, E.imposed_pressure[bidx])
                             : solve_wall_riemann(L, nb, E.u[bidx], eos_);
      if (!outflow && phi < 1.0) st.p = L.p + phi * (st.p - L.p);  // (st.rho is not used below)
      // a wall pushes but does not pull: below wall_min_pressure the fluid separates
      const double pstar = outflow ? st.p : std::max(st.p, pmin);
      wall_pstar_[k] = pstar;
      dmom_wall += 2.0 * E.area[bidx] * W * pstar * nb;
      dw -= E.area[bidx] * (outflow ? st.un - P.u0[i].dot(nb) : (E.u[bidx] - P.u0[i]).dot(nb)) * W;
    }
    P.dm_dt[i] = dm;
    P.dmom_dt[i] = wall_renorm_[i] * (dmom + wi * dmom_wall) + wall_surface_force_[i] + P.m[i] * g;
    P.dw_dt[i] = wi * dw + dw_riemann;
    P.dx_dt[i] = P.u0[i];
  }
}

void Solver::compute_element_loads() {
  // P_b = sum_i 2 w_i P*_ib W_ib (paper eq. 4) from the values the fluxes used; a serial
  // pass over the particle-element pairs keeps the sum deterministic.
  // With the wall renormalisation the load is the local pressure in front of the element
  // (below), so only particles in front of its plane, (x_i - x_b) . n_b > 0, enter: around
  // a body's convex corner, or across a body thinner than the kernel support, a particle
  // behind the plane reads the fluid on another face (its pressure extrapolated through
  // the corner: a fixed square in still water read 5.7 % under its buoyancy with them,
  // docs/bodies.md). Particles in a tank are in front of every wall: the same sums there.
  // Those behind it are faded out over dx/4 (a jump turned round-off differences between
  // MPI decompositions into different body trajectories).
  SurfaceElements& E = elements_;
  const Particles& P = particles_;
  const bool front_only = config_.wall_renormalisation;
  const double fade = 1.0 / (0.25 * config_.dx);
  std::fill(E.pressure.begin(), E.pressure.end(), 0.0);
  std::fill(E.pressure_shepard.begin(), E.pressure_shepard.end(), 0.0);  // holds the weights first
  for (std::size_t i = 0; i < owned(); ++i)
    for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) {
      const std::size_t b = wall_b_[k];
      double weight = wall_w_[k];
      if (front_only) {
        const double dn = (P.x[i] - E.x[b]).dot(E.n[b]);
        if (!(dn > 0.0)) weight *= std::max(0.0, 1.0 + dn * fade);
      }
      E.pressure[b] += 2.0 * P.w[i] * wall_pstar_[k] * weight;
      E.pressure_shepard[b] += 2.0 * P.w[i] * weight;
    }
  // The reaction of the mirror images' wall-normal force (compute_wall_factors) as a
  // pressure on the particle's elements, shared in proportion to s_b W~_ib:
  //   q_b = sum_i (s_b W~_ib / sum_c s_c W~_ic) (F_img,i . n_b) / s_b
  const bool images = config_.free_surface_images;  // the same on every rank
  if (images) {
    image_pressure_.assign(E.size(), 0.0);
    for (std::size_t i = 0; i < owned(); ++i) {
      const Vec3& f = wall_image_normal_force_[i];
      if (f.squaredNorm() == 0.0) continue;
      const double sum = wall_weight_sum(i);
      for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) {
        const std::size_t b = wall_b_[k];
        image_pressure_[b] += wall_w_[k] / sum * f.dot(E.n[b]);
      }
    }
  }
  if (element_reduction_) {
    if (images) image_weight_ = E.pressure_shepard;  // this rank's part: marks the elements it touched
    element_reduction_(E.pressure.data(), E.pressure_shepard.data(), E.size());
    if (images) element_reduction_(image_pressure_.data(), image_weight_.data(), E.size());  // collective
  } else if (decomp_ && E.size() > 0) {  // every rank holds every element: sum the ranks' parts
    decomp_->sum(E.pressure.data(), static_cast<int>(E.size()));
    decomp_->sum(E.pressure_shepard.data(), static_cast<int>(E.size()));
    if (images) decomp_->sum(image_pressure_.data(), static_cast<int>(E.size()));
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
    if (images) load_pressure += image_pressure_[b];
    E.force[b] = -E.area[b] * load_pressure * E.n[b];
    element_load_pressure_[b] = load_pressure;
  }
  if (config_.film_pressure)
    film_ = apply_film_pressure(E, element_weight_, element_load_pressure_, element_grid_, kernel_.support(), config_.rho0, config_.gravity, film_work_);
}

}  // namespace sph_ale
