// Linearised Riemann solvers for the Tait fluid (acoustic / PVRS type; Toro 2009, ch. 9).
//
// Pair problem along the unit axis n (from left state L to right state R), with acoustic
// impedances Z = rho c of each side:
//   p* = (Z_R p_L + Z_L p_R + Z_L Z_R (u_L - u_R)) / (Z_L + Z_R)
//   u* = (Z_L u_L + Z_R u_R + p_L - p_R) / (Z_L + Z_R)          (normal components)
//   rho* = rho_K + (p* - p_K) / c_K^2 on the upwind side K (the Tait EOS linearised
//          about that side, consistent with the acoustic solver; no pow() per pair)
// The tangential velocity is taken upwind of the contact relative to the interface,
// which moves with normal speed s = u0 . n (ALE).
//
// Partial Riemann problem at a wall (Dubois 2001), the wall's normal n points into the
// fluid, the fluid state is L, the wall moves with u_w:
//   u*_n = u_w . n,   p* = p_L + Z_L (u_w . n - u_L . n)
// Both are exact for acoustic waves and are checked against an exact Tait Riemann solver
// in tests/unit.
#pragma once
#include "sph_ale/eos.hpp"
#include "sph_ale/vec.hpp"

namespace sph_ale {

// V: the velocity vector type (Vec3; the solver's 2D and 3D loops use Eigen vectors of
// their dimension, so that 2D pairs do no z arithmetic).
template <class V>
struct PrimitiveStateT {
  double rho;  // density, kg/m^3
  double p;    // pressure, Pa
  double c;    // sound speed, m/s
  V u;         // velocity, m/s
};
using PrimitiveState = PrimitiveStateT<Vec3>;

template <class V>
struct StarStateT {
  double rho;
  double p;
  double un;  // normal velocity of the contact
  V u;        // full velocity in the star region (normal from the solver, tangential upwind)
};
using StarState = StarStateT<Vec3>;

// inv_cL2, inv_cR2: 1 / c^2 of each side (the solver keeps them per particle)
template <class V>
inline StarStateT<V> solve_pair_riemann(const PrimitiveStateT<V>& L, const PrimitiveStateT<V>& R, const V& n,
                                        double interface_speed, double inv_cL2, double inv_cR2) {
  const double uL = L.u.dot(n);
  const double uR = R.u.dot(n);
  const double ZL = L.rho * L.c;
  const double ZR = R.rho * R.c;
  const double inv = 1.0 / (ZL + ZR);
  StarStateT<V> s;
  s.p = (ZR * L.p + ZL * R.p + ZL * ZR * (uL - uR)) * inv;
  s.un = (ZL * uL + ZR * uR + L.p - R.p) * inv;
  const bool left = s.un - interface_speed >= 0.0;
  const PrimitiveStateT<V>& K = left ? L : R;
  s.rho = K.rho + (s.p - K.p) * (left ? inv_cL2 : inv_cR2);
  s.u = K.u + (s.un - K.u.dot(n)) * n;
  return s;
}

inline StarState solve_pair_riemann(const PrimitiveState& L, const PrimitiveState& R,
                                    const Vec3& n, double interface_speed,
                                    const TaitEOS& eos) {
  (void)eos;
  return solve_pair_riemann(L, R, n, interface_speed, 1.0 / (L.c * L.c), 1.0 / (R.c * R.c));
}

inline StarState solve_wall_riemann(const PrimitiveState& L, const Vec3& n,
                                    const Vec3& wall_velocity, const TaitEOS& eos) {
  const double uw = wall_velocity.dot(n);
  StarState s;
  s.un = uw;
  s.p = L.p + L.rho * L.c * (uw - L.u.dot(n));
  s.rho = L.rho + (s.p - L.p) / (L.c * L.c);
  (void)eos;
  s.u = L.u + (uw - L.u.dot(n)) * n;  // inviscid slip: tangential velocity of the fluid
  return s;
}

// Partial Riemann problem at an element that imposes a pressure p_b (an outflow): the
// acoustic wave into the fluid along n (into the fluid) gives
//   p* = p_b,  u*_n = u_L.n + (p_b - p_L) / (rho_L c_L),
// the tangential velocity is the fluid's. The element then moves with u*_n (no mass flux
// through it, DESIGN.md 3): the fluid leaves through the plane with its particles.
inline StarState solve_pressure_riemann(const PrimitiveState& L, const Vec3& n, double p_b) {
  StarState s;
  s.p = p_b;
  s.un = L.u.dot(n) + (p_b - L.p) / (L.rho * L.c);
  s.rho = L.rho + (p_b - L.p) / (L.c * L.c);
  s.u = L.u + (s.un - L.u.dot(n)) * n;
  return s;
}

}  // namespace sph_ale
