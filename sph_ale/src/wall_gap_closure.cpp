#include "sph_ale/wall_gap_closure.hpp"

#include <cmath>
#include <numbers>

#include "sph_ale/kernel.hpp"

namespace sph_ale {

double lattice_wall_factor(const WendlandC2& kernel, double dx, int dimension) {
  const double support = kernel.support();
  const double z0 = 0.5 * dx;  // the particle, first row, dx/2 above the wall
  const int reach = static_cast<int>(std::ceil(support / dx)) + 1;
  // gamma . n = sum_j dx^d |W'(r)| (z_j - z0) / r over the lattice rows z_j = z0 + k dx, k >= 0
  double gamma_n = 0.0;
  const int ny = dimension == 3 ? reach : 0;
  for (int k = 0; k <= reach; ++k)
    for (int ix = -reach; ix <= reach; ++ix)
      for (int iy = -ny; iy <= ny; ++iy) {
        const double ez = k * dx;
        const double r = std::sqrt(ez * ez + (ix * dx) * (ix * dx) + (iy * dx) * (iy * dx));
        if (r == 0.0 || r >= support) continue;
        gamma_n += -kernel.derivative(r) * ez / r;
      }
  gamma_n *= std::pow(dx, dimension);
  // beta = integral of W over the wall: 2D 2 int_0^R W(sqrt(s^2 + z0^2)) ds,
  // 3D int_0^R 2 pi rho W(sqrt(rho^2 + z0^2)) drho, R = sqrt(support^2 - z0^2); midpoint rule
  const double R = std::sqrt(support * support - z0 * z0);
  constexpr int kSteps = 4000;
  const double ds = R / kSteps;
  double beta = 0.0;
  for (int m = 0; m < kSteps; ++m) {
    const double s = (m + 0.5) * ds;
    const double w = kernel.value(std::sqrt(s * s + z0 * z0));
    beta += dimension == 2 ? 2.0 * w * ds : 2.0 * std::numbers::pi * s * w * ds;
  }
  return gamma_n / beta;
}

}  // namespace sph_ale
