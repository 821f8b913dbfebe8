// Fluid particles in structure-of-arrays form. Conserved per particle: mass m = w rho and
// momentum m u; evolved alongside: position x and volume w (SPH-ALE, Vila 1999).
#pragma once
#include <cstddef>
#include <vector>

#include "sph_ale/vec.hpp"

namespace sph_ale {

struct Particles {
  // evolved state
  std::vector<Vec3> x;        // position, m
  std::vector<double> w;      // volume, m^3 (m^2 in 2D)
  std::vector<double> m;      // mass, kg
  std::vector<Vec3> mom;      // momentum m u, kg m/s

  // derived each stage
  std::vector<Vec3> u;        // velocity
  std::vector<Vec3> u0;       // transport velocity (Lagrangian: u0 = u)
  std::vector<double> rho, p, c;

  // gradients for MUSCL (renormalised SPH gradient)
  std::vector<Vec3> grad_p;
  std::vector<Mat3> grad_u;   // grad_u(a, b) = d u_a / d x_b

  // time derivatives
  std::vector<Vec3> dx_dt;
  std::vector<double> dw_dt, dm_dt;
  std::vector<Vec3> dmom_dt;

  // state at the start of the Runge-Kutta step
  std::vector<Vec3> x0, mom0;
  std::vector<double> w0, m0;

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    x.resize(n); w.resize(n); m.resize(n); mom.resize(n);
    u.resize(n); u0.resize(n); rho.resize(n); p.resize(n); c.resize(n);
    grad_p.resize(n); grad_u.resize(n);
    dx_dt.resize(n); dw_dt.resize(n); dm_dt.resize(n); dmom_dt.resize(n);
    x0.resize(n); mom0.resize(n); w0.resize(n); m0.resize(n);
  }

  // Keeps the particles for which keep(i) is true (in order); used at set-up, e.g. to
  // remove the fluid that a body's volume occupies.
  template <class Keep>
  std::size_t remove_unless(Keep&& keep) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      if (!keep(i)) continue;
      x[k] = x[i]; w[k] = w[i]; m[k] = m[i]; mom[k] = mom[i]; u[k] = u[i]; u0[k] = u0[i];
      rho[k] = rho[i]; p[k] = p[i]; c[k] = c[i];
      ++k;
    }
    const std::size_t removed = size() - k;
    resize(k);
    return removed;
  }

  void add(const Vec3& pos, double volume, double mass, const Vec3& velocity) {
    const std::size_t n = size();
    resize(n + 1);
    x[n] = pos; w[n] = volume; m[n] = mass; mom[n] = mass * velocity;
    u[n] = velocity; u0[n] = velocity;
  }
};

}  // namespace sph_ale
