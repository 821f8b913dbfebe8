// Exact solver of the 1D Riemann problem for the barotropic Tait fluid (test-only reference
// for sph_ale::solve_pair_riemann and solve_wall_riemann).
//
// For a barotropic fluid there is no energy equation, so the solution has two nonlinear
// waves (shock or rarefaction) around a contact across which p and therefore rho are
// continuous: one star state (p*, u*). As in Toro (2009, ch. 4), u* is found from
//   f_L(p*) + f_R(p*) + (u_R - u_L) = 0,   u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2,
// where f_K(p) is the velocity jump across the wave of side K that takes p_K to p:
//   shock (p > p_K), Rankine-Hugoniot mass and momentum jumps of barotropic flow:
//     f_K = sqrt((p - p_K) (rho - rho_K) / (rho rho_K)),   rho = rho_Tait(p)
//   rarefaction (p <= p_K), Riemann invariant u +/- int c/rho drho, which for Tait is
//     f_K = 2/(gamma-1) (c(rho) - c_K).
// Both branches have f_K' = 1/(rho_K c_K) at p = p_K and agree to second order there.
// f = f_L + f_R + du is monotone increasing in p; it is solved by Newton's method kept
// inside a bracket (bisection when a Newton step leaves it) to round-off.
#pragma once
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sph_ale/eos.hpp"

namespace exact_tait {

struct Side {
  double rho;  // density
  double u;    // velocity along the problem axis (from L to R)
};

struct Solution {
  double p;           // star pressure
  double u;           // star (contact) velocity
  double rho;         // star density rho_Tait(p)
  bool shock_left;    // left wave is a shock (else a rarefaction)
  bool shock_right;
  int iterations;
};

// f_K(p) and df_K/dp for the state of density rho_K.
inline double wave_function(double p, double rho_K, const sph_ale::TaitEOS& eos,
                            double* dfdp = nullptr) {
  const double p_K = eos.pressure(rho_K);
  const double c_K = eos.sound_speed(rho_K);
  const double rho = eos.density(p);
  const double c = eos.sound_speed(rho);
  if (p <= p_K) {
    if (dfdp) *dfdp = 1.0 / (rho * c);
    return 2.0 / (eos.gamma - 1.0) * (c - c_K);
  }
  const double dv = (rho - rho_K) / (rho * rho_K);  // 1/rho_K - 1/rho > 0
  const double f = std::sqrt((p - p_K) * dv);
  if (dfdp) {
    // d/dp [(p - p_K) dv] = dv + (p - p_K) / (rho c)^2, since d(1/rho)/dp = -1/(rho c)^2.
    const double dg = dv + (p - p_K) / (rho * rho * c * c);
    *dfdp = (f > 0.0) ? 0.5 * dg / f : 1.0 / (rho_K * c_K);
  }
  return f;
}

inline Solution solve(const Side& L, const Side& R, const sph_ale::TaitEOS& eos) {
  const double du = R.u - L.u;
  auto F = [&](double p, double* dF) {
    double dL = 0.0, dR = 0.0;
    const double v = wave_function(p, L.rho, eos, &dL) + wave_function(p, R.rho, eos, &dR) + du;
    if (dF) *dF = dL + dR;
    return v;
  };
  const double B = eos.B();
  // Lower end of the bracket: just above the cavitation pressure -B (rho -> 0, c -> 0).
  double lo = -B * (1.0 - 1e-12);
  if (F(lo, nullptr) > 0.0) {
    throw std::domain_error("exact_tait::solve: the rarefactions cavitate (vacuum state)");
  }
  double hi = std::max(eos.pressure(L.rho), eos.pressure(R.rho));
  double step = B;
  while (F(hi, nullptr) < 0.0) {
    lo = hi;
    hi += step;
    step *= 2.0;
  }
  // Independent start (not the linearised solver under test): the mean pressure.
  double p = 0.5 * (eos.pressure(L.rho) + eos.pressure(R.rho));
  if (!(p > lo && p < hi)) p = 0.5 * (lo + hi);
  int it = 0;
  const double tol = 1e-12 * (B + std::abs(p));  // Newton: the error after a step this small is ~its square
  for (; it < 200; ++it) {
    double dF = 0.0;
    const double Fp = F(p, &dF);
    if (Fp == 0.0) break;
    if (Fp < 0.0) lo = p; else hi = p;
    double next = p - Fp / dF;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double change = std::abs(next - p);
    p = next;
    if (change <= tol || hi - lo <= tol) break;
  }
  Solution s;
  s.p = p;
  s.u = 0.5 * (L.u + R.u) + 0.5 * (wave_function(p, R.rho, eos) - wave_function(p, L.rho, eos));
  s.rho = eos.density(p);
  s.shock_left = p > eos.pressure(L.rho);
  s.shock_right = p > eos.pressure(R.rho);
  s.iterations = it;
  return s;
}

}  // namespace exact_tait
