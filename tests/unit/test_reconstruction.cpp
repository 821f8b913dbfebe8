// Unit tests of the MUSCL slope limiters (sph_ale/reconstruction.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sph_ale/reconstruction.hpp"

namespace {

using sph_ale::limited_increment;
using sph_ale::Limiter;

constexpr std::array<Limiter, 4> kAll = {Limiter::None, Limiter::Minmod, Limiter::VanLeer,
                                         Limiter::VanAlbada};
constexpr std::array<Limiter, 3> kLimiting = {Limiter::Minmod, Limiter::VanLeer,
                                              Limiter::VanAlbada};

// Increments spanning the magnitudes met in practice (velocities, densities, pressures).
std::vector<double> sample_values() {
  std::vector<double> v;
  for (double m : {1e-8, 1e-3, 0.37, 1.0, 2.5, 40.0, 1e3, 7.3e5})
    for (double s : {1.0, -1.0}) v.push_back(s * m);
  return v;
}

TEST(Limiters, ReproduceConsistentIncrement) {
  // d_grad == d_c: every limiter returns d_c. The expressions (e.g. 2 d^2 / (2 d) for van
  // Leer) round at most twice, hence EXPECT_DOUBLE_EQ (4 ulp).
  for (Limiter lim : kAll)
    for (double d : sample_values())
      EXPECT_DOUBLE_EQ(limited_increment(d, d, lim), d) << static_cast<int>(lim) << " d=" << d;
  for (Limiter lim : kAll) EXPECT_EQ(limited_increment(0.0, 0.0, lim), 0.0);
}

TEST(Limiters, LinearFieldIsReconstructedExactly) {
  // f(x) = f0 + g x with the exact gradient g: the midpoint value f_i + phi(g dx/2,
  // (f_j - f_i)/2) equals f((x_i + x_j)/2) up to round-off of f: |f| < 10 here, so 1e-13
  // is a few ulp.
  const double f0 = 3.2, g = -1.7;
  auto f = [&](double x) { return f0 + g * x; };
  for (Limiter lim : kAll) {
    for (double xi : {-1.0, 0.1, 2.3}) {
      for (double dx : {0.01, -0.02, 0.5}) {
        const double xj = xi + dx;
        const double d_grad = 0.5 * g * dx;
        const double d_c = 0.5 * (f(xj) - f(xi));
        const double mid = f(xi) + limited_increment(d_grad, d_c, lim);
        EXPECT_NEAR(mid, f(0.5 * (xi + xj)), 1e-13) << static_cast<int>(lim);
      }
    }
  }
}

TEST(Limiters, ZeroAtExtrema) {
  // Opposite signs (a local extremum between i and j) or a zero slope: first order, exactly 0.
  for (Limiter lim : kLimiting) {
    for (double a : sample_values()) {
      for (double b : sample_values()) {
        if (a * b < 0.0) {
          EXPECT_EQ(limited_increment(a, b, lim), 0.0) << a << " " << b;
        }
      }
      EXPECT_EQ(limited_increment(a, 0.0, lim), 0.0);
      EXPECT_EQ(limited_increment(0.0, a, lim), 0.0);
    }
  }
  // No limiter: the unlimited gradient increment is used as it is.
  EXPECT_EQ(limited_increment(1.5, -2.0, Limiter::None), 1.5);
  EXPECT_EQ(limited_increment(-0.25, 3.0, Limiter::None), -0.25);
}

TEST(Limiters, MinmodPicksTheSmaller) {
  for (double a : sample_values()) {
    for (double b : sample_values()) {
      if (a * b > 0.0) {
        EXPECT_EQ(limited_increment(a, b, Limiter::Minmod), std::abs(a) < std::abs(b) ? a : b);
      }
    }
  }
}

TEST(Limiters, TVDBoundsAndSymmetry) {
  // For same-sign increments every limiter lies between min and max of |d_grad|, |d_c|
  // (the harmonic mean, van Albada and minmod all do) and within the TVD bound 2 min;
  // it keeps the sign, is symmetric in its arguments and odd. Relative slack 1e-15 covers
  // the rounding of the limiter formulas.
  const double slack = 1e-15;
  for (Limiter lim : kLimiting) {
    for (double a : sample_values()) {
      for (double b : sample_values()) {
        if (a * b <= 0.0) continue;
        const double phi = limited_increment(a, b, lim);
        const double lo = std::min(std::abs(a), std::abs(b));
        const double hi = std::max(std::abs(a), std::abs(b));
        EXPECT_GT(phi * b, 0.0) << a << " " << b;
        EXPECT_GE(std::abs(phi), lo * (1.0 - slack)) << static_cast<int>(lim) << " " << a << " " << b;
        EXPECT_LE(std::abs(phi), hi * (1.0 + slack)) << static_cast<int>(lim) << " " << a << " " << b;
        EXPECT_LE(std::abs(phi), 2.0 * lo * (1.0 + slack));
        EXPECT_NEAR(limited_increment(b, a, lim), phi, slack * hi);
        EXPECT_NEAR(limited_increment(-a, -b, lim), -phi, slack * hi);
      }
    }
  }
}

TEST(Limiters, ParseNames) {
  Limiter out = Limiter::None;
  EXPECT_TRUE(sph_ale::parse_limiter("minmod", out));
  EXPECT_EQ(out, Limiter::Minmod);
  EXPECT_TRUE(sph_ale::parse_limiter("vanleer", out));
  EXPECT_EQ(out, Limiter::VanLeer);
  EXPECT_TRUE(sph_ale::parse_limiter("vanalbada", out));
  EXPECT_EQ(out, Limiter::VanAlbada);
  EXPECT_TRUE(sph_ale::parse_limiter("none", out));
  EXPECT_EQ(out, Limiter::None);
  out = Limiter::Minmod;
  EXPECT_FALSE(sph_ale::parse_limiter("superbee", out));
  EXPECT_EQ(out, Limiter::Minmod);  // untouched on failure
}

}  // namespace
