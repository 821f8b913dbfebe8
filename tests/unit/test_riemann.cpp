// Unit tests of the Riemann solvers (sph_ale/riemann.hpp) against the exact Tait solver of
// exact_tait_riemann.hpp, which is first verified on its own.
//
// Wave strength: eps is the relative density jump the problem is built with, i.e. the
// initial density jump, or a velocity jump of 2 eps c0 between two equal states (which
// makes each wave's density jump ~eps). The linearised solvers are exact for acoustic
// waves, so their error must be O(eps^2). Leading term: both the shock and the rarefaction
// curve of side K are f_K(p) = dp/Z_K - k dp^2 + O(dp^3), dp = p - p_K, with
// k = (dZ/dp) / (2 Z^2) = (gamma+1) / (4 rho^2 c^3) (since d(rho c)/drho = (gamma+1) c / 2).
// Subtracting the linearised relations from the exact ones gives, with the wave strengths
// e_K = (p* - p_K) / (rho0 c0^2),
//   p*_lin - p*_exact = -(gamma+1)/8 rho0 c0^2 (e_L^2 + e_R^2),
//   u*_lin - u*_exact =  (gamma+1)/8 c0 (e_R^2 - e_L^2),
// e.g. 2 eps^2 rho0 c0^2 for a symmetric collision (e_L = e_R = eps, gamma = 7).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "exact_tait_riemann.hpp"
#include "sph_ale/eos.hpp"
#include "sph_ale/riemann.hpp"
#include "sph_ale/vec.hpp"

namespace {

using sph_ale::PrimitiveState;
using sph_ale::StarState;
using sph_ale::TaitEOS;
using sph_ale::Vec3;

TaitEOS make_eos(double c0) {
  TaitEOS eos;
  eos.rho0 = 1000.0;
  eos.c0 = c0;
  eos.gamma = 7.0;
  return eos;
}

PrimitiveState make_state(const TaitEOS& eos, double rho, const Vec3& u) {
  return PrimitiveState{rho, eos.pressure(rho), eos.sound_speed(rho), u};
}

// ---------------------------------------------------------------------------------------
// The exact solver on its own.
// ---------------------------------------------------------------------------------------

TEST(ExactTaitRiemann, SymmetricCollisionAndExpansion) {
  for (double c0 : {20.0, 60.0}) {
    const TaitEOS eos = make_eos(c0);
    const double rho = 1002.0, p = eos.pressure(rho), c = eos.sound_speed(rho);
    for (double eps : {1e-3, 1e-2, 5e-2}) {
      const double v = eps * c0;
      // Collision: two equal shocks, contact at rest (u* = 0 up to round-off of the two
      // wave functions, ~1e-16 c), p* from the closed-form shock relation
      // v^2 = (p* - p)(rho* - rho)/(rho* rho), checked to 1e-12 relative.
      const exact_tait::Solution col = exact_tait::solve({rho, v}, {rho, -v}, eos);
      EXPECT_TRUE(col.shock_left && col.shock_right);
      EXPECT_NEAR(col.u, 0.0, 1e-13 * c0);
      EXPECT_GT(col.p, p);
      const double rs = eos.density(col.p);
      EXPECT_NEAR((col.p - p) * (rs - rho) / (rs * rho), v * v, 1e-12 * v * v);

      // Expansion: two equal rarefactions, closed form from the Riemann invariant
      // u + 2c/(gamma-1): c* = c - (gamma-1) v / 2, so rho* = rho (c*/c)^(2/(gamma-1)).
      const exact_tait::Solution exp = exact_tait::solve({rho, -v}, {rho, v}, eos);
      EXPECT_FALSE(exp.shock_left || exp.shock_right);
      EXPECT_NEAR(exp.u, 0.0, 1e-13 * c0);
      const double c_star = c - 0.5 * (eos.gamma - 1.0) * v;
      const double rho_star = rho * std::pow(c_star / c, 2.0 / (eos.gamma - 1.0));
      // Newton converges to ~1e-12 B; pow/EOS round-off is far smaller.
      EXPECT_NEAR(exp.p, eos.pressure(rho_star), 1e-10 * eos.B());
      EXPECT_LT(exp.p, p);
    }
  }
}

// Checks the star state against each side's wave relations, written independently of
// the solver: Rankine-Hugoniot (mass and momentum) in the shock frame, Lax's entropy
// condition, or the Riemann invariant through a rarefaction.
void check_wave_relations(const exact_tait::Side& L, const exact_tait::Side& R,
                          const TaitEOS& eos, const std::string& label) {
  const exact_tait::Solution s = exact_tait::solve(L, R, eos);
  const double rs = eos.density(s.p), cs = eos.sound_speed(rs);
  const double g = 2.0 / (eos.gamma - 1.0);
  for (int side = 0; side < 2; ++side) {
    const exact_tait::Side& K = side == 0 ? L : R;
    const double pK = eos.pressure(K.rho), cK = eos.sound_speed(K.rho);
    const double sign = side == 0 ? -1.0 : 1.0;  // left wave moves with u - c, right u + c
    if (s.p > pK) {
      // Shock speed from mass conservation, then momentum conservation must hold too.
      // The jumps are >= 1e-2 rho here, so the cancellation in S costs < 1e-12 relative.
      const double S = (rs * s.u - K.rho * K.u) / (rs - K.rho);
      const double mom_K = K.rho * (K.u - S) * (K.u - S) + pK;
      const double mom_s = rs * (s.u - S) * (s.u - S) + s.p;
      EXPECT_NEAR(mom_K, mom_s, 1e-9 * (s.p - pK)) << label << " side " << side;
      // Lax: the shock is overtaken by the characteristics of both sides.
      if (side == 0) {
        EXPECT_LT(S, K.u - cK) << label;
        EXPECT_GT(S, s.u - cs) << label;
      } else {
        EXPECT_GT(S, K.u + cK) << label;
        EXPECT_LT(S, s.u + cs) << label;
      }
    } else {
      // Rarefaction: u - sign * g c is constant through the fan (u + g c for the left).
      EXPECT_NEAR(K.u - sign * g * cK, s.u - sign * g * cs, 1e-11 * eos.c0)
          << label << " side " << side;
    }
  }
}

TEST(ExactTaitRiemann, BothSidesSatisfyTheirWaveRelations) {
  for (double c0 : {20.0, 60.0}) {
    const TaitEOS eos = make_eos(c0);
    for (double eps : {1e-2, 3e-2, 1e-1}) {
      const double v = eps * c0, r = 1000.0;
      check_wave_relations({r, v}, {r, -v}, eos, "collision");
      check_wave_relations({r, -v}, {r, v}, eos, "expansion");
      check_wave_relations({r * (1 + eps), 0.0}, {r, 0.0}, eos, "dam-break like");
      check_wave_relations({r, 0.0}, {r * (1 + eps), 0.0}, eos, "mirror dam-break");
      check_wave_relations({r * (1 + 0.5 * eps), 1.2 * v}, {r * (1 - 0.5 * eps), -0.3 * v}, eos,
                           "asymmetric shocks");
      check_wave_relations({r * (1 + eps), 0.3 * v}, {r * (1 - 0.5 * eps), -0.4 * v}, eos,
                           "asymmetric mixed");
    }
  }
}

TEST(ExactTaitRiemann, GalileanInvarianceAndMirrorSymmetry) {
  const TaitEOS eos = make_eos(40.0);
  const exact_tait::Side L{1010.0, 0.7}, R{995.0, -0.2};
  const exact_tait::Solution base = exact_tait::solve(L, R, eos);
  // Only differences of velocities enter f, so a uniform shift U moves u* by U and keeps
  // p* (to the Newton tolerance, 1e-12 B).
  for (double U : {-5.0, 3.0, 30.0}) {
    const exact_tait::Solution s = exact_tait::solve({L.rho, L.u + U}, {R.rho, R.u + U}, eos);
    EXPECT_NEAR(s.p, base.p, 1e-10 * eos.B());
    EXPECT_NEAR(s.u, base.u + U, 1e-12 * eos.c0);
  }
  // Mirror x -> -x: swap the sides and reverse the velocities.
  const exact_tait::Solution m = exact_tait::solve({R.rho, -R.u}, {L.rho, -L.u}, eos);
  EXPECT_NEAR(m.p, base.p, 1e-10 * eos.B());
  EXPECT_NEAR(m.u, -base.u, 1e-12 * eos.c0);
}

TEST(ExactTaitRiemann, AcousticLimit) {
  // For an initial density jump eps at rest, acoustics gives p* = (Z_R p_L + Z_L p_R) /
  // (Z_L + Z_R) with a relative error O(eps) of the jump: it must shrink ~10x per decade.
  const TaitEOS eos = make_eos(20.0);
  double previous = 1.0;
  for (double eps : {1e-3, 1e-4, 1e-5}) {
    const double rL = 1000.0 * (1.0 + eps), rR = 1000.0;
    const double pL = eos.pressure(rL), pR = eos.pressure(rR);
    const double ZL = rL * eos.sound_speed(rL), ZR = rR * eos.sound_speed(rR);
    const double acoustic = (ZR * pL + ZL * pR) / (ZL + ZR);
    const exact_tait::Solution s = exact_tait::solve({rL, 0.0}, {rR, 0.0}, eos);
    const double rel = std::abs(s.p - acoustic) / (pL - pR);
    EXPECT_LT(rel, eps);  // leading term is (gamma+1)/16 eps = 0.5 eps
    EXPECT_LT(rel, 0.2 * previous);
    previous = rel;
  }
}

TEST(ExactTaitRiemann, CavitatingExpansionThrows) {
  const TaitEOS eos = make_eos(20.0);
  // Rarefactions can lower u by at most 2 c0/(gamma-1) each: 200 m/s apart cavitates.
  EXPECT_THROW(exact_tait::solve({1000.0, -100.0}, {1000.0, 100.0}, eos), std::domain_error);
}

// ---------------------------------------------------------------------------------------
// Linearised pair solver against the exact solution.
// ---------------------------------------------------------------------------------------

struct PairCase {
  const char* name;
  bool shock_left, shock_right;  // expected wave types
  // (rho_L, u_L, rho_R, u_R) for strength eps and sound speed c0.
  std::array<double, 4> (*build)(double eps, double c0);
};

const std::vector<PairCase>& pair_cases() {
  static const std::vector<PairCase> cases = {
      {"collision", true, true,
       [](double e, double c) { return std::array<double, 4>{1000.0, e * c, 1000.0, -e * c}; }},
      {"expansion", false, false,
       [](double e, double c) { return std::array<double, 4>{1000.0, -e * c, 1000.0, e * c}; }},
      {"density_jump_at_rest", false, true,
       [](double e, double) { return std::array<double, 4>{1000.0 * (1 + e), 0.0, 1000.0, 0.0}; }},
      {"asymmetric_shocks", true, true,
       [](double e, double c) {
         return std::array<double, 4>{1000.0 * (1 + 0.5 * e), 1.2 * e * c, 1000.0 * (1 - 0.5 * e),
                                      -0.3 * e * c};
       }},
      {"asymmetric_expansion", false, false,
       [](double e, double c) {
         return std::array<double, 4>{1000.0 * (1 + 0.5 * e), -1.2 * e * c,
                                      1000.0 * (1 - 0.5 * e), 0.3 * e * c};
       }},
      {"asymmetric_mixed", false, true,
       [](double e, double c) {
         return std::array<double, 4>{1005.0 * (1 + e), 0.3 * e * c, 1005.0 * (1 - 0.5 * e),
                                      -0.4 * e * c};
       }},
  };
  return cases;
}

struct PairError {
  double p, u;            // linearised minus exact
  double lead_p, lead_u;  // leading-order prediction of p, u (header comment)
};

PairError pair_error(const PairCase& pc, double eps, double c0, bool check_types) {
  const TaitEOS eos = make_eos(c0);
  const auto s = pc.build(eps, c0);
  // A tilted axis and transverse velocity components: the solver must use only u . n.
  const Vec3 n = Vec3(1.0, 2.0, -0.5).normalized();
  const Vec3 t = Vec3(2.0, -1.0, 0.0).normalized();  // t . n = 0
  const PrimitiveState L = make_state(eos, s[0], s[1] * n + 0.3 * t);
  const PrimitiveState R = make_state(eos, s[2], s[3] * n - 0.2 * t);
  const StarState lin = sph_ale::solve_pair_riemann(L, R, n, 0.0, eos);
  const exact_tait::Solution ex = exact_tait::solve({s[0], s[1]}, {s[2], s[3]}, eos);
  if (check_types) {
    EXPECT_EQ(ex.shock_left, pc.shock_left) << pc.name;
    EXPECT_EQ(ex.shock_right, pc.shock_right) << pc.name;
  }
  const double rho_c2 = eos.rho0 * c0 * c0;
  const double eL = (ex.p - eos.pressure(s[0])) / rho_c2, eR = (ex.p - eos.pressure(s[2])) / rho_c2;
  const double k = (eos.gamma + 1.0) / 8.0;
  return {lin.p - ex.p, lin.un - ex.u, -k * rho_c2 * (eL * eL + eR * eR),
          k * c0 * (eR * eR - eL * eL)};
}

TEST(LinearisedPairRiemann, SecondOrderInWaveStrength) {
  for (const PairCase& pc : pair_cases()) {
    for (double c0 : {20.0, 40.0, 60.0}) {
      const double rho_c2 = 1000.0 * c0 * c0;
      for (double eps : {1e-3, 1e-2, 3e-2}) {
        const PairError e1 = pair_error(pc, eps, c0, true);
        const PairError e2 = pair_error(pc, 0.5 * eps, c0, false);
        const std::string where =
            std::string(pc.name) + " c0=" + std::to_string(c0) + " eps=" + std::to_string(eps);
        // Bounds: 2.5 eps^2 rho0 c0^2 for p*, i.e. the coefficient 2 of the symmetric
        // collision (the largest of these cases) with 25 % margin; 2 eps^2 c0 for u*
        // (largest leading coefficient here 1.5, the asymmetric cases, with 33 % margin).
        // At eps = 1 % the p* bound is 2.5 % of the pressure jump rho0 c0^2 eps.
        EXPECT_LT(std::abs(e1.p), 2.5 * eps * eps * rho_c2) << where;
        EXPECT_LT(std::abs(e1.u), 2.0 * eps * eps * c0) << where;
        // Up to eps = 1 % the errors match the leading-order prediction: the next term is
        // O(eps) relative, plus ~3.5 % from evaluating it with rho0 c0^2 where the base
        // density is 1005, hence 10 %. The u* prediction is checked where it is not ~0.
        if (eps <= 1e-2) {
          EXPECT_NEAR(e1.p / e1.lead_p, 1.0, 0.1) << where;
          if (std::abs(e1.lead_u) > 0.1 * eps * eps * c0) {
            EXPECT_NEAR(e1.u / e1.lead_u, 1.0, 0.1) << where;
          }
        }
        // Halving the strength divides the p* error by 4 (1 + O(eps)): observed 3.96-4.30
        // over these cases up to eps = 3 %, so [3.5, 4.5] separates order 2 from 1 or 3.
        const double ratio_p = e1.p / e2.p;
        EXPECT_GT(ratio_p, 3.5) << where;
        EXPECT_LT(ratio_p, 4.5) << where;
        // u* is exactly 0 in the symmetric cases and third order in the density jump at
        // rest; elsewhere second order. Require at least second order where measurable.
        if (std::abs(e1.u) > 1e-12 * c0) {
          EXPECT_GT(e1.u / e2.u, 3.5) << where;
        }
        if (c0 == 20.0 && (eps == 1e-2 || eps == 1e-3)) {
          std::printf(
              "[measured] %-22s eps=%.3f: dp*/(rho0 c0^2 eps) = %+.3e (lead %+.3e)"
              "  du*/(c0 eps) = %+.3e (lead %+.3e)  ratio(p) = %.3f\n",
              pc.name, eps, e1.p / (rho_c2 * eps), e1.lead_p / (rho_c2 * eps),
              e1.u / (c0 * eps), e1.lead_u / (c0 * eps), ratio_p);
        }
      }
    }
  }
}

TEST(LinearisedPairRiemann, AntisymmetricUnderSwap) {
  const TaitEOS eos = make_eos(30.0);
  const Vec3 n = Vec3(0.3, -0.8, 0.52).normalized();
  const std::vector<std::array<double, 2>> rhos = {{1000.0, 1000.0}, {1012.0, 991.0}, {985.0, 1003.0}};
  for (const auto& r : rhos) {
    for (double s : {0.0, 0.4, -1.3}) {
      const PrimitiveState L = make_state(eos, r[0], Vec3(0.5, -0.2, 0.9));
      const PrimitiveState R = make_state(eos, r[1], Vec3(-0.7, 0.4, 0.1));
      const StarState a = sph_ale::solve_pair_riemann(L, R, n, s, eos);
      const StarState b = sph_ale::solve_pair_riemann(R, L, -n, -s, eos);
      // Same formula with the terms in another order: round-off of the largest term,
      // |p| + Z|u| ~ 1e5 Pa for p* and |p|/Z ~ 1 m/s for u*.
      const double Z = L.rho * L.c;
      const double p_scale = std::abs(L.p) + std::abs(R.p) + Z * (L.u.norm() + R.u.norm());
      EXPECT_NEAR(a.p, b.p, 1e-14 * p_scale);
      EXPECT_NEAR(a.un, -b.un, 1e-14 * p_scale / Z);
      EXPECT_NEAR(a.rho, b.rho, 1e-14 * a.rho);
      // Same upwind side either way (no tie here), so the same full velocity vector.
      EXPECT_LT((a.u - b.u).norm(), 1e-14 * p_scale / Z);
    }
  }
}

TEST(LinearisedPairRiemann, EqualStatesAreReturned) {
  const TaitEOS eos = make_eos(25.0);
  const Vec3 n = Vec3(1.0, 1.0, 0.0).normalized();
  for (double rho : {990.0, 1000.0, 1017.0}) {
    const Vec3 u(0.4, -1.1, 0.25);
    const PrimitiveState S = make_state(eos, rho, u);
    const StarState s = sph_ale::solve_pair_riemann(S, S, n, 0.1, eos);
    // Round-off of the weighted averages (1e-14 of |p| + B).
    EXPECT_NEAR(s.p, S.p, 1e-14 * (std::abs(S.p) + eos.B()));
    EXPECT_NEAR(s.un, u.dot(n), 1e-14);
    EXPECT_LT((s.u - u).norm(), 1e-14);
    // rho* = rho_Tait(p*), the EOS round trip (pow twice): 1e-13 relative.
    EXPECT_NEAR(s.rho, rho, 1e-13 * rho);
  }
}

TEST(LinearisedPairRiemann, StarDensityFollowsEOS) {
  const TaitEOS eos = make_eos(30.0);
  const PrimitiveState L = make_state(eos, 1010.0, Vec3(1.0, 0.0, 0.0));
  const PrimitiveState R = make_state(eos, 1000.0, Vec3(-0.5, 0.0, 0.0));
  const StarState s = sph_ale::solve_pair_riemann(L, R, Vec3::UnitX(), 0.0, eos);
  // rho* is the Tait EOS linearised about the upwind side K: its error against the exact
  // inversion is (gamma - 1)/2 (drho/rho)^2 relative to leading order (drho = rho* - rho_K);
  // the bound allows 50 % above that.
  {
    const double jump = std::max(std::abs(eos.density(s.p) - L.rho) / L.rho,
                                 std::abs(eos.density(s.p) - R.rho) / R.rho);
    EXPECT_NEAR(s.rho, eos.density(s.p), 1.5 * 0.5 * (eos.gamma - 1.0) * jump * jump * s.rho);
  }
}

TEST(LinearisedPairRiemann, TangentialVelocityIsUpwind) {
  const TaitEOS eos = make_eos(20.0);
  const Vec3 n = Vec3(0.0, 0.6, 0.8);  // unit
  const Vec3 t1 = Vec3(1.0, 0.0, 0.0), t2 = Vec3(0.0, 0.8, -0.6);
  // Equal densities: u*_n = (u_L.n + u_R.n)/2 = 1.5 m/s.
  const PrimitiveState L = make_state(eos, 1000.0, 2.0 * n + 3.0 * t1 - 1.0 * t2);
  const PrimitiveState R = make_state(eos, 1000.0, 1.0 * n - 4.0 * t1 + 5.0 * t2);
  const auto tangential = [&](const Vec3& u) -> Vec3 { return u - u.dot(n) * n; };
  // Interface at rest or slower than the contact: the contact moves right relative to the
  // interface, so the interface sees the left state's tangential velocity.
  for (double speed : {0.0, 1.0, -3.0}) {
    const StarState s = sph_ale::solve_pair_riemann(L, R, n, speed, eos);
    EXPECT_NEAR(s.un, 1.5, 1e-12);
    EXPECT_NEAR(s.u.dot(n), s.un, 1e-12);
    EXPECT_LT((tangential(s.u) - tangential(L.u)).norm(), 1e-12) << "speed " << speed;
  }
  // Interface faster than the contact: the right state's tangential velocity.
  for (double speed : {2.0, 10.0}) {
    const StarState s = sph_ale::solve_pair_riemann(L, R, n, speed, eos);
    EXPECT_NEAR(s.u.dot(n), s.un, 1e-12);
    EXPECT_LT((tangential(s.u) - tangential(R.u)).norm(), 1e-12) << "speed " << speed;
  }
}

// ---------------------------------------------------------------------------------------
// Wall (partial Riemann problem) against the exact solution of the mirrored problem.
// ---------------------------------------------------------------------------------------

struct WallSetup {
  PrimitiveState fluid;
  Vec3 n;       // wall normal, into the fluid
  Vec3 u_wall;
};

// Fluid approaching the wall with normal speed a = (u_w - u_f) . n (> 0: approach).
WallSetup wall_setup(const TaitEOS& eos, double rho, double a) {
  const Vec3 n = Vec3(0.2, 1.0, -0.3).normalized();
  const Vec3 t = Vec3(1.0, 0.0, 2.0 / 3.0).normalized();  // t . n = 0
  const Vec3 u_wall = 0.8 * n + 0.5 * t;                        // a moving wall
  const Vec3 u_fluid = u_wall - a * n + 1.7 * t;                // slip along the wall
  return {make_state(eos, rho, u_fluid), n, u_wall};
}

// The mirror image: same density, normal velocity reflected about the wall's.
exact_tait::Solution exact_mirror(const WallSetup& w, const TaitEOS& eos) {
  const Vec3 m = -w.n;  // axis from the fluid (left) towards its image (right)
  const double uf = w.fluid.u.dot(m);
  const double ui = 2.0 * w.u_wall.dot(m) - uf;
  return exact_tait::solve({w.fluid.rho, uf}, {w.fluid.rho, ui}, eos);
}

TEST(WallRiemann, MatchesExactMirroredProblemToSecondOrder) {
  for (double c0 : {20.0, 60.0}) {
    const TaitEOS eos = make_eos(c0);
    for (double rho : {1000.0, 1004.0}) {
      for (double eps : {1e-3, 1e-2, 3e-2}) {
        double err[2];
        for (int k = 0; k < 2; ++k) {
          const double a = (k == 0 ? eps : 0.5 * eps) * c0;
          const WallSetup w = wall_setup(eos, rho, a);
          const StarState s = sph_ale::solve_wall_riemann(w.fluid, w.n, w.u_wall, eos);
          const exact_tait::Solution ex = exact_mirror(w, eos);
          // By symmetry the exact contact moves with the wall (Newton round-off ~1e-12 c0).
          EXPECT_NEAR(ex.u, w.u_wall.dot(-w.n), 1e-10 * c0);
          EXPECT_NEAR(s.un, w.u_wall.dot(w.n), 1e-14 * c0);
          err[k] = s.p - ex.p;
        }
        // Same expansion as the symmetric collision: error (gamma+1)/4 rho a^2 = 2 rho c^2
        // (a/c)^2; the bound 2.5 (a/c)^2 rho0 c0^2 leaves 25 % margin.
        const double rho_c2 = 1000.0 * c0 * c0;
        EXPECT_LT(std::abs(err[0]), 2.5 * eps * eps * rho_c2) << "c0 " << c0 << " eps " << eps;
        const double ratio = err[0] / err[1];
        EXPECT_GT(ratio, 3.5) << "c0 " << c0 << " eps " << eps;
        EXPECT_LT(ratio, 4.5) << "c0 " << c0 << " eps " << eps;
        if (c0 == 20.0 && rho == 1000.0 && eps == 1e-2)
          std::printf("[measured] wall a/c=0.01: |dp*|/(rho0 c0^2 (a/c)) = %.3e ratio = %.3f\n",
                      std::abs(err[0]) / (rho_c2 * eps), ratio);
      }
    }
  }
}

TEST(WallRiemann, ApproachRaisesPressureAndSeparationLowersIt) {
  const TaitEOS eos = make_eos(20.0);
  for (double rho : {995.0, 1000.0, 1010.0}) {
    const double p = eos.pressure(rho);
    for (double a : {0.01, 0.5, 2.0}) {
      const WallSetup in = wall_setup(eos, rho, a);
      EXPECT_GT(sph_ale::solve_wall_riemann(in.fluid, in.n, in.u_wall, eos).p, p);
      const WallSetup out = wall_setup(eos, rho, -a);
      EXPECT_LT(sph_ale::solve_wall_riemann(out.fluid, out.n, out.u_wall, eos).p, p);
    }
    // Sliding along the wall only: no pressure change (round-off of p + Z * 0).
    const WallSetup slide = wall_setup(eos, rho, 0.0);
    EXPECT_NEAR(sph_ale::solve_wall_riemann(slide.fluid, slide.n, slide.u_wall, eos).p, p,
                1e-14 * eos.B());
  }
}

TEST(WallRiemann, SlipVelocityAndPairEquivalence) {
  const TaitEOS eos = make_eos(35.0);
  const WallSetup w = wall_setup(eos, 1003.0, 0.9);
  const StarState s = sph_ale::solve_wall_riemann(w.fluid, w.n, w.u_wall, eos);
  // Normal velocity of the wall, tangential velocity of the fluid (inviscid slip).
  const Vec3 ut_fluid = w.fluid.u - w.fluid.u.dot(w.n) * w.n;
  const Vec3 ut_star = s.u - s.u.dot(w.n) * w.n;
  EXPECT_NEAR(s.u.dot(w.n), w.u_wall.dot(w.n), 1e-14);
  EXPECT_LT((ut_star - ut_fluid).norm(), 1e-14);
  // rho* is the Tait EOS linearised about the fluid state: error (gamma - 1)/2 (drho/rho)^2
  // relative to leading order; the bound allows 50 % above that.
  {
    const double jump = std::abs(eos.density(s.p) - w.fluid.rho) / w.fluid.rho;
    EXPECT_NEAR(s.rho, eos.density(s.p), 1.5 * 0.5 * (eos.gamma - 1.0) * jump * jump * s.rho);
  }
  // The linearised pair solver on the mirrored pair gives the same star state (equal
  // impedances make its formula collapse to the wall one): round-off only.
  const Vec3 m = -w.n;
  PrimitiveState image = w.fluid;
  image.u = w.fluid.u + 2.0 * (w.u_wall - w.fluid.u).dot(m) * m;
  const StarState pair = sph_ale::solve_pair_riemann(w.fluid, image, m, w.u_wall.dot(m), eos);
  EXPECT_NEAR(pair.p, s.p, 1e-14 * (std::abs(s.p) + eos.B()));
  EXPECT_NEAR(pair.un, -s.un, 1e-13);
}

// Outflow elements (solver_open_boundaries.cpp) impose a pressure instead of a velocity:
// the same acoustic relation p* - p_L = rho_L c_L (u*_n - u_L.n) solved for u*_n. It must
// invert the wall problem exactly, keep the fluid's tangential velocity, and draw fluid out
// (u*_n below u_L.n, n into the fluid) where the imposed pressure is below the fluid's.
TEST(PressureRiemann, InvertsTheWallProblemAndDrawsFluidOut) {
  const TaitEOS eos = make_eos(20.0);
  for (double rho : {998.0, 1000.0, 1004.0})
    for (double a : {-0.7, 0.0, 0.05, 1.3}) {
      const WallSetup w = wall_setup(eos, rho, a);
      const StarState wall = sph_ale::solve_wall_riemann(w.fluid, w.n, w.u_wall, eos);
      const StarState open = sph_ale::solve_pressure_riemann(w.fluid, w.n, wall.p);
      EXPECT_EQ(open.p, wall.p);
      EXPECT_NEAR(open.un, w.u_wall.dot(w.n), 1e-13);
      EXPECT_NEAR(open.rho, wall.rho, 1e-12 * rho);
      const Vec3 ut_fluid = w.fluid.u - w.fluid.u.dot(w.n) * w.n;
      EXPECT_LT(((open.u - open.u.dot(w.n) * w.n) - ut_fluid).norm(), 1e-13);
      EXPECT_NEAR(open.u.dot(w.n), open.un, 1e-13);
      const double un_fluid = w.fluid.u.dot(w.n);
      EXPECT_LT(sph_ale::solve_pressure_riemann(w.fluid, w.n, w.fluid.p - 100.0).un, un_fluid);
      EXPECT_GT(sph_ale::solve_pressure_riemann(w.fluid, w.n, w.fluid.p + 100.0).un, un_fluid);
      EXPECT_NEAR(sph_ale::solve_pressure_riemann(w.fluid, w.n, w.fluid.p).un, un_fluid, 1e-14);
    }
}

}  // namespace
