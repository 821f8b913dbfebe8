// Unit tests of the third-order SSP Runge-Kutta scheme (sph_ale/rk3.hpp).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sph_ale/rk3.hpp"

namespace {

using sph_ale::kSSPRK3;
using sph_ale::ssprk3_step;

template <class State, class Rhs>
State integrate(State y, double t0, double t1, int steps, Rhs rhs) {
  const double dt = (t1 - t0) / steps;
  for (int k = 0; k < steps; ++k) y = ssprk3_step(y, t0 + k * dt, dt, rhs);
  return y;
}

// Global error of a third-order method: e(dt)/e(dt/2) = 8 (1 + O(dt)). The step counts
// below keep the O(dt) term small (measured ratios are printed); the brief's 10 % window
// [7.2, 8.8] separates order 3 from 2 (ratio 4) and 4 (16).
constexpr double kRatioLo = 7.2, kRatioHi = 8.8;

TEST(SSPRK3, ThirdOrderOnExponentialDecay) {
  auto rhs = [](double, double y) { return -y; };
  const double exact = std::exp(-1.0);
  double previous = 0.0;
  for (int steps : {10, 20, 40, 80}) {
    const double err = std::abs(integrate(1.0, 0.0, 1.0, steps, rhs) - exact);
    if (previous > 0.0) {
      const double ratio = previous / err;
      std::printf("[measured] dy/dt=-y  N=%d  error=%.3e  ratio=%.3f\n", steps, err, ratio);
      EXPECT_GT(ratio, kRatioLo) << steps;
      EXPECT_LT(ratio, kRatioHi) << steps;
    }
    previous = err;
  }
}

TEST(SSPRK3, ThirdOrderOnHarmonicOscillator) {
  const double omega = 2.0 * std::numbers::pi;  // one period over [0, 1]
  auto rhs = [omega](double, const Eigen::Vector2d& y) -> Eigen::Vector2d {
    return Eigen::Vector2d(y(1), -omega * omega * y(0));
  };
  const Eigen::Vector2d y0(1.0, 0.0);
  double previous = 0.0;
  for (int steps : {40, 80, 160, 320}) {
    const Eigen::Vector2d y = integrate(y0, 0.0, 1.0, steps, rhs);
    // Exact: back to (1, 0) after one period; velocity error scaled by omega.
    const double err = std::hypot(y(0) - 1.0, y(1) / omega);
    if (previous > 0.0) {
      const double ratio = previous / err;
      std::printf("[measured] oscillator N=%d  error=%.3e  ratio=%.3f\n", steps, err, ratio);
      EXPECT_GT(ratio, kRatioLo) << steps;
      EXPECT_LT(ratio, kRatioHi) << steps;
    }
    previous = err;
  }
}

TEST(SSPRK3, ThirdOrderOnNonAutonomousProblem) {
  // dy/dt = -y + sin(3t): wrong stage times c_k would drop the order.
  auto rhs = [](double t, double y) { return -y + std::sin(3.0 * t); };
  auto exact = [](double t) {
    const double particular = (std::sin(3.0 * t) - 3.0 * std::cos(3.0 * t)) / 10.0;
    return (1.0 + 0.3) * std::exp(-t) + particular;  // y(0) = 1
  };
  double previous = 0.0;
  for (int steps : {20, 40, 80, 160}) {
    const double err = std::abs(integrate(1.0, 0.0, 2.0, steps, rhs) - exact(2.0));
    if (previous > 0.0) {
      const double ratio = previous / err;
      std::printf("[measured] non-autonomous N=%d  error=%.3e  ratio=%.3f\n", steps, err, ratio);
      EXPECT_GT(ratio, kRatioLo) << steps;
      EXPECT_LT(ratio, kRatioHi) << steps;
    }
    previous = err;
  }
}

TEST(SSPRK3, ExactForCubicQuadrature) {
  // With dy/dt = f(t) the step is Simpson's rule (weights 1/6, 1/6, 2/3 at t0, t0 + dt,
  // t0 + dt/2), exact for cubics: round-off only (1e-14 of the increment).
  auto f = [](double t, double) { return 1.0 + 2.0 * t - 3.0 * t * t + 4.0 * t * t * t; };
  auto F = [](double t) { return t + t * t - t * t * t + t * t * t * t; };
  const double t0 = 0.3, dt = 0.7, y0 = 2.0;
  const double y1 = ssprk3_step(y0, t0, dt, f);
  EXPECT_NEAR(y1, y0 + F(t0 + dt) - F(t0), 1e-14 * std::abs(F(t0 + dt) - F(t0)) + 1e-15);
}

TEST(SSPRK3, CoefficientTable) {
  // Exact rationals in double: 1e-15 covers their rounding.
  for (const auto& s : kSSPRK3) EXPECT_NEAR(s.a0 + s.a1, 1.0, 1e-15);  // consistency
  EXPECT_EQ(kSSPRK3[0].a0, 0.0);  // the first stage is a plain Euler step from U0

  // Convert the Shu-Osher form U_k = a0 U0 + a1 (U_{k-1} + dt L(U_{k-1})) into Butcher
  // form U_k = U0 + dt sum_j A_kj L(U_j) (k = 1..3, U_3 the result) and check the four
  // third-order conditions and that L(U_j) is evaluated at the abscissa c_j = sum A_jl.
  double A[4][3] = {};
  for (int k = 1; k <= 3; ++k) {
    const auto& s = kSSPRK3[k - 1];
    for (int j = 0; j < k - 1; ++j) A[k][j] = s.a1 * A[k - 1][j];
    A[k][k - 1] = s.a1;
  }
  double c[3];
  for (int j = 0; j < 3; ++j) c[j] = A[j][0] + A[j][1] + A[j][2];
  const double* b = A[3];
  double sb = 0.0, sbc = 0.0, sbc2 = 0.0, sbac = 0.0;
  for (int i = 0; i < 3; ++i) {
    sb += b[i];
    sbc += b[i] * c[i];
    sbc2 += b[i] * c[i] * c[i];
    for (int j = 0; j < 3; ++j) sbac += b[i] * A[i][j] * c[j];
  }
  EXPECT_NEAR(sb, 1.0, 1e-15);
  EXPECT_NEAR(sbc, 1.0 / 2.0, 1e-15);
  EXPECT_NEAR(sbc2, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(sbac, 1.0 / 6.0, 1e-15);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(kSSPRK3[k].c_time, c[k], 1e-15) << "stage " << k;
  // Shu & Osher's weights 1/6, 1/6, 2/3.
  EXPECT_NEAR(b[0], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(b[1], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(b[2], 2.0 / 3.0, 1e-15);
  // the per-stage weights the solver accumulates element impulses with are these b
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sph_ale::rk3_rate_weight(k), b[k], 1e-16) << "stage " << k;
}

}  // namespace
