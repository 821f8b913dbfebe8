// Tait equation of state (Batchelor 1967; Monaghan 1994):
//   P(rho) = B [(rho/rho0)^gamma - 1],  B = rho0 c0^2 / gamma
//   c(rho) = c0 (rho/rho0)^((gamma-1)/2)
//   rho(P) = rho0 (1 + P/B)^(1/gamma)
#pragma once
#include <cmath>

namespace sph_ale {

struct TaitEOS {
  double rho0 = 1000.0;
  double c0 = 10.0;
  double gamma = 7.0;

  double B() const { return rho0 * c0 * c0 / gamma; }
  double pressure(double rho) const { return B() * (std::pow(rho / rho0, gamma) - 1.0); }
  double sound_speed(double rho) const {
    return c0 * std::pow(rho / rho0, 0.5 * (gamma - 1.0));
  }
  // Inverse; pressures below -B (cavitation of the Tait fluid) clamp to a tiny density.
  double density(double p) const {
    const double ratio = 1.0 + p / B();
    if (ratio <= 1e-12) return rho0 * std::pow(1e-12, 1.0 / gamma);
    return rho0 * std::pow(ratio, 1.0 / gamma);
  }
};

}  // namespace sph_ale
