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
  // P and c together; gamma = 7 (water, the default) by products instead of pow().
  void pressure_and_sound_speed(double rho, double& p, double& c) const {
    if (gamma == 7.0) {
      const double r = rho / rho0, r2 = r * r, r3 = r2 * r;
      p = B() * (r3 * r3 * r - 1.0);
      c = c0 * r3;
      return;
    }
    p = pressure(rho);
    c = sound_speed(rho);
  }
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
