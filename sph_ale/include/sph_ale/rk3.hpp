// Third-order TVD (strong-stability-preserving) Runge-Kutta, Shu & Osher (1988):
//   U1 = U0 + dt L(U0)
//   U2 = 3/4 U0 + 1/4 (U1 + dt L(U1))
//   U3 = 1/3 U0 + 2/3 (U2 + dt L(U2))
// Stage k computes U_k = a0_k U0 + a1_k (U_{k-1} + dt L(U_{k-1})), evaluated at time
// t0 + c_k dt. The solver and the rigid bodies share these coefficients.
#pragma once
#include <array>
#include <cstddef>

namespace sph_ale {

struct RK3Stage {
  double a0;      // weight of the state at the start of the step
  double a1;      // weight of the Euler update of the previous stage
  double c_time;  // time of the previous stage, in units of dt, where L is evaluated
};

inline constexpr std::array<RK3Stage, 3> kSSPRK3 = {{
    {0.0, 1.0, 0.0},
    {0.75, 0.25, 1.0},
    {1.0 / 3.0, 2.0 / 3.0, 0.5},
}};

// Weight of stage s's rate L_s in the completed step, U3 = U0 + dt sum_s b_s L_s (exact for
// a constant rate): b_s = a1_s prod_{k > s} a1_k, i.e. 1/6, 1/6, 2/3. Impulses accumulated
// over a step (the surface elements' loads) use these.
constexpr double rk3_rate_weight(std::size_t s) {
  double b = kSSPRK3[s].a1;
  for (std::size_t k = s + 1; k < kSSPRK3.size(); ++k) b *= kSSPRK3[k].a1;
  return b;
}

// Generic step for a state type that supports y + a*y and scalar*y (used by the ODE
// order test and by small rigid-body systems). rhs(t, y) returns dy/dt.
template <class State, class Rhs>
State ssprk3_step(const State& y0, double t0, double dt, Rhs&& rhs) {
  State y = y0;
  for (const RK3Stage& s : kSSPRK3) {
    State euler = y + dt * rhs(t0 + s.c_time * dt, y);
    y = s.a0 * y0 + s.a1 * euler;
  }
  return y;
}

}  // namespace sph_ale
