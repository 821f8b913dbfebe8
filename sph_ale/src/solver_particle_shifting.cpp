// Solver: particle shifting of the positions after each step (numerics.particle_shifting,
// off by default; docs/bodies.md "Particle shifting" has what it changes and why it is off).
// Fick's-law shifting (Xu et al. 2009; Lind et al. 2012) of the positions, not of the
// transport velocity (the ALE form gained a volume source, docs/bodies.md):
//   grad C_i = sum_j w_j grad_i W_ij - sum_b s_b n_b W~_ib    (the walls: the missing support;
//              with the consistency factors of solver_wall_renormalisation.cpp it has no
//              wall-normal part on a flat wall, so particles are not pushed into walls)
//   dr_i     = -A h^2 grad C_i,   |dr_i| <= 0.05 h per step,
// none at the free surface (|grad C_i| h > 0.3; a lattice's top row has 0.47-0.63) nor
// within a support of it or of an open boundary's elements. Each particle keeps its mass
// and momentum (both stay exactly conserved). Its volume at the new place, from the ALE volume equation for the displacement
// and a Taylor step of the pressure along its MUSCL gradient:
//   w_i' = m_i / rho(p_i + grad p_i . dr_i) * (1 + sum_j w_j (dr_j - dr_i) . grad_i W_ij)
// (every particle whose neighbours moved, unshifted ones included; without the dilation term
// the column of a dropped square stood 5 % too tall). Uses the lists and gradients of the
// step's last stage (positions one stage update old: |x - x_stage| ~ dt |u| << h); under MPI
// grad C and dr of the halo come from their owners.
#include <algorithm>
#include <cmath>

#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/solver.hpp"

namespace sph_ale {

namespace {
// |grad C| h on a lattice (2D, h = 1.5 dx): 0.47-0.63 in the top row, 0.09-0.12 in the
// second, < 1e-3 below; disordered particles ~0.05
constexpr double kSurfaceGradient = 0.3;
}  // namespace

void Solver::shift_particles() {
  Particles& P = particles_;
  const std::size_t n = owned();
  const double coefficient = config_.particle_shifting;
  if (coefficient <= 0.0) return;  // the same on every rank (the halo exchanges below are collective)
  const double h = kernel_.h();
  const double max_shift = 0.05 * h;
  shift_grad_c_.resize(P.size());
  shift_dr_.resize(P.size());
  shift_surface_.resize(P.size());
  shift_volume_.resize(n);
  // the halo's volumes at the end of the step, as the owned ones (they are one stage old)
  if (decomp_) decomp_->exchange_halo_scalars(P.w, n);
  // pass 1: grad C and the free-surface flag
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 grad_c = Vec3::Zero();
    for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const std::size_t j = pair_j_[k];
      const Vec3 gw = P.w[j] * pair_grad_[k];
      grad_c += gw;
    }
    for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) {
      const std::size_t b = wall_b_[k];
      const double sw = elements_.area[b] * wall_w_[k];
      grad_c -= sw * elements_.n[b];
    }
    shift_grad_c_[i] = grad_c;
  }
  if (decomp_) decomp_->exchange_halo_vectors(shift_grad_c_, n);
  for (std::size_t i = 0; i < P.size(); ++i)
    shift_surface_[i] = shift_grad_c_[i].norm() * h > kSurfaceGradient ? 1 : 0;
  // pass 2: the shift (the move and the new volumes in pass 3 and after)
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    // none within a support of the free surface (there grad C is the surface's)
    bool near_surface = shift_surface_[i] != 0;
    for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1] && !near_surface; ++k)
      near_surface = shift_surface_[pair_j_[k]] != 0;
    // nor within a support of an open boundary: particles are created there at the spacing
    // dx and leave there, and a shift would move them against the flow (an inflow then
    // created 10 % fewer particles: the channel's depth and fluxes 12-13 % off)
    for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1] && !near_surface; ++k)
      near_surface = elements_.open(wall_b_[k]);
    if (near_surface) {
      shift_dr_[i].setZero();
      continue;
    }
    Vec3 dr = (-coefficient * h * h) * shift_grad_c_[i];
    if (config_.dimension == 2) dr.z() = 0.0;
    const double len = dr.norm();
    if (len > max_shift) dr *= max_shift / len;
    shift_dr_[i] = dr;
  }
  if (decomp_) decomp_->exchange_halo_vectors(shift_dr_, n);
  // pass 3: the density at the new position, transported (Taylor step) and dilated by the
  // shifts of the neighbours (the ALE volume equation for the displacement), every
  // particle whose support moved, frozen ones included
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& dr = shift_dr_[i];
    double div = 0.0;
    for (std::size_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k) {
      const std::size_t j = pair_j_[k];
      div += P.w[j] * (shift_dr_[j] - dr).dot(pair_grad_[k]);
    }
    double w = P.w[i];  // the step's end state
    if (dr.squaredNorm() > 0.0 && config_.order >= 2) {
      const double dp = bounded_pressure_increment(i, P.grad_p[i].dot(dr));
      w = P.m[i] / eos_.density(eos_.pressure(P.m[i] / w) + dp);
    }
    shift_volume_[i] = w * (1.0 + div);
  }
#pragma omp parallel for schedule(static) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    P.x[i] += shift_dr_[i];
    P.w[i] = shift_volume_[i];
  }
}

}  // namespace sph_ale
