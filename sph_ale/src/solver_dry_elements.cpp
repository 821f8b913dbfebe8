// Solver: contact fraction of body elements (sph_ale/dry_elements.hpp), evaluated after the
// neighbour lists of each stage and applied to the wall weights before the consistency fit.
#include <algorithm>
#include <cmath>

#include "sph_ale/domain_decomposition.hpp"
#include "sph_ale/dry_elements.hpp"
#include "sph_ale/solver.hpp"

namespace sph_ale {

namespace {
constexpr double kGrid = 1048576.0;  // 2^20
}  // namespace

void Solver::compute_element_contact() {
  const Particles& P = particles_;
  const SurfaceElements& E = elements_;
  const std::size_t ne = E.size();
  element_contact_.assign(ne, 1.0);
  any_dry_element_ = false;
  if (!config_.dry_body_elements) return;
  bool bodies = false;
  for (std::size_t b = 0; b < ne && !bodies; ++b) bodies = E.owner_is_body[E.owner[b]];
  // standalone ranks all hold every element (the same answer everywhere); under the
  // LIGGGHTS fix a rank without bodies still takes part in the partners' sum
  if (!bodies && !element_reduction_) return;
  std::fill(element_contact_.begin(), element_contact_.end(), 0.0);  // walls: 1 at the end
  const double inv_dx = 1.0 / config_.dx;
  for (std::size_t i = 0; i < owned(); ++i)
    for (std::size_t k = wall_start_[i]; k < wall_start_[i + 1]; ++k) {
      const std::size_t b = wall_b_[k];
      if (!E.owner_is_body[E.owner[b]]) continue;
      const Vec3 d = P.x[i] - E.x[b];
      const double dn = d.dot(E.n[b]);
      const double normal_dx = dn * inv_dx;
      if (!(normal_dx > -1.0) || normal_dx >= 1.25) continue;  // contact_weight is 0 there
      // on a grid of 2^-20: the sum is exact in any order, so ranks that split the
      // particles differently get the same contact bit for bit
      element_contact_[b] += std::round(contact_weight(normal_dx, (d - dn * E.n[b]).norm() * inv_dx) * kGrid) / kGrid;
    }
  // ranks add the parts of their own particles (collective: every rank, every stage)
  if (element_reduction_) {
    // the partners' sum sends only the elements whose second value is non-zero (the kernel
    // weight of the loads): the contact sum itself serves as that value
    contact_scratch_ = element_contact_;
    element_reduction_(element_contact_.data(), contact_scratch_.data(), ne);
  } else if (decomp_ && ne > 0) {
    decomp_->sum(element_contact_.data(), static_cast<int>(ne));  // every rank holds every element
  }
  for (std::size_t b = 0; b < ne; ++b) {
    element_contact_[b] = E.owner_is_body[E.owner[b]] ? std::min(1.0, element_contact_[b]) : 1.0;
    any_dry_element_ = any_dry_element_ || element_contact_[b] < 1.0;
  }
}

}  // namespace sph_ale
