// Solver: the wall gap closure (model and measurements in sph_ale/wall_gap_closure.hpp).
#include <algorithm>
#include <cmath>

#include "sph_ale/solver.hpp"
#include "sph_ale/wall_gap_closure.hpp"

namespace sph_ale {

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
    if (elements_.open(nearest)) continue;  // fluid enters or leaves there: no gap to close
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

}  // namespace sph_ale
