// Solver, part 2 of 3: the boundary consistency factors and the wall renormalisation
// (docs/validation.md, "the wall renormalisation"; docs/numerics in solver.hpp).
//   Consistency: each particle's wall weights, grouped by normal, are scaled so that
//     sum_b s_b n_b W~_ib = gamma_i = sum_j w_j grad_i W_ij  (uniform pressure balances).
//   Renormalisation: the response T_i of the pressure force to a linear pressure field,
//     T_i = sum_j w_j grad_i W_ij r_ij^T - 2 sum_b s_b W~_ib n_b (x_b - x_i)^T,
//     and F_i -> T_i^-1 F_i where walls explain the truncation (Randles & Libersky 1996;
//     Ferrand et al. 2013 for the kernel-fraction idea), blended off towards a free surface;
//     at a tank's edges and corners the mirror images of the neighbours give the target.
// The fluxes themselves are in solver_fluxes.cpp, the set-up and time stepping in solver.cpp.
#include <algorithm>
#include <cmath>

#include "sph_ale/solver.hpp"

namespace sph_ale {

namespace {
// Accepted corrections: T's singular values within [1 / gain, kMaxSingular], with the
// gain 2 in general and 4 where two or more walls around a particle form a concave
// arrangement (a tank's edges and corners, a body's face above the bed: in the first
// corner cell of a 3D tank T's smallest singular value is 0.35)
constexpr double kMaxSingular = 2.0, kMaxGain = 2.0, kMaxConcaveGain = 4.0;
constexpr int kMaxClusters = 4;  // wall-normal clusters of one particle's elements

// In 2D the z row and column of a moment are those of the identity.
void restrict_to_plane(Mat3& A) {
  A.row(2).setZero();
  A.col(2).setZero();
  A(2, 2) = 1.0;
}

}  // namespace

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
  // numerics.free_surface_images: a single wall is mirrored only within a support of the
  // free surface, where the pressure is below that of a column one support tall (deeper, a
  // residual of the consistency fit is disorder, and the images' force, ~p, pushed
  // particles through the bed under a resting body); without gravity, nowhere
  const double surface_layer_pressure =
      config_.free_surface_images ? config_.rho0 * config_.gravity.norm() * kernel_.support() : 0.0;
#pragma omp parallel for schedule(dynamic, 256) if (parallel_)
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k0 = wall_start_[i], k1 = wall_start_[i + 1];
    wall_renorm_[i].setIdentity();
    wall_surface_force_[i].setZero();
    wall_image_normal_force_[i].setZero();
    wall_omega_[i] = 0.0;
    wall_mirrored_[i] = 0;
    if (k0 == k1) continue;
    // dry body elements (dry_elements.hpp) take no part: weights scaled before the fit
    if (any_dry_element_)
      for (std::size_t k = k0; k < k1; ++k) wall_w_[k] *= element_contact_[wall_b_[k]];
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
    // Clusters are seeded in the particle's list order (element keys: the same on every
    // rank and for neighbouring particles, so neighbours share their cluster axes), by
    // elements that carry weight only: a dry body element (weight 0) took up one of the
    // kMaxClusters seeds, and with its key order depending on LIGGGHTS' atom tags the
    // clusters differed between 1 and 2 ranks (docs/validation.md, many disks). Seeding by
    // weight instead (the heaviest first) made neighbours' axes differ: a floating sphere
    // (920 kg/m^3, d = 6 dx) sat 10.9 % high instead of 2.0 %.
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
    // first pass: an element joins the nearest axis seeded so far; the second pass (the
    // factors, below) takes the nearest of all axes, which differs where a later seed is
    // nearer
    Vec3 centre[kMaxClusters];
    for (Vec3& x : centre) x.setZero();
    double weight[kMaxClusters] = {};
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t b = wall_b_[k];
      const double sw = elements_.area[b] * wall_w_[k];
      if (!(sw > 0.0)) continue;  // dry: no seed, nothing to add
      const int c = cluster_of(elements_.n[b]);
      beta[c] += sw * elements_.n[b];
      centre[c] += sw * elements_.x[b];
      weight[c] += sw;
    }
    if (nc == 0) continue;  // only dry elements: a free-surface particle (its weights are zero)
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
    const bool single = nc == 1 && surface_layer_pressure > 0.0 && P.p[i] < surface_layer_pressure;
    // a free surface alone in the support and no mirror possible: no correction (identity)
    if (omega == 0.0 && !concave && !single) continue;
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
    // with P_f the directions in which the images' force is taken (P_f = I at a single
    // wall, with numerics.free_surface_images only; P_f = P_t, along the walls, at edges and
    // corners, where the normal part keeps T^-1)
    //   F = C F_raw + 2 w_i p_i P_f (T_m T^-1 r - gamma_m),   C = (P_f T_m + I - P_f) T^-1.
    // At a single wall the images' wall-normal force is a push of the wall: the element
    // loads carry its reaction (compute_element_loads). On the initial lattice of a 3D tank
    // every particle at a wall then starts as the free surface away from walls does
    // (-0.07 g; tests/unit/test_wall_renormalisation.cpp). Not applied on bodies (the
    // wedge's peak entry force +27 % instead of +20 %) nor where the free surface is not
    // in the support (omega = 1: images everywhere gave a tank at rest to 3e-4 m/s but a
    // closed-box momentum imbalance of 257 %). docs/validation.md has the numbers.
    bool mirror = omega < 1.0 && (concave || single);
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
      mirror = owner < elements_.owner_is_body.size() && !elements_.owner_is_body[owner] && !elements_.open(b) &&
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
      // at a single wall the images' force in full (P_f = I), at edges and corners along
      // the walls only (P_f = P_t; with the normal part too the closed-box imbalance rose
      // from 13 to 65 %)
      const Mat3 P_f = single ? Mat3::Identity() : P_t;
      const Mat3 C = (P_f * t_mirror + (Mat3::Identity() - P_f)) * T_inv;
      if (singular_values_within(C, 1.0 / gain, gain)) {
        wall_renorm_[i] = omega * wall_only + (1.0 - omega) * C;
        const Vec3 S = (1.0 - omega) * 2.0 * P.w[i] * P.p[i] * (t_mirror * T_inv * (gamma - beta_fit) - gamma_mirror);
        wall_surface_force_[i] = P_f * S;
        // its wall-normal part is a push of the wall: the loads carry its reaction
        if (single) wall_image_normal_force_[i] = P_n * S;
        wall_mirrored_[i] = 1;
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
    restrict_to_plane(moment);
    gamma.z() = 0.0;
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
  if (config_.dimension == 2) restrict_to_plane(T);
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

}  // namespace sph_ale
