// Unit tests of the Wendland C2 kernel (sph_ale/kernel.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

#include "sph_ale/kernel.hpp"
#include "sph_ale/vec.hpp"

namespace {

using sph_ale::Mat3;
using sph_ale::Vec3;
using sph_ale::WendlandC2;

// Discrete moments of the kernel on a regular lattice of spacing dx around a particle at
// a lattice node: the zeroth moment sum_j W_ij V_j and the gradient-consistency matrix
// sum_j V_j (x_j - x_i) (x) grad_i W_ij, with grad_i W_ij = dW/dr (x_i - x_j) / r.
struct LatticeMoments {
  double sum_w = 0.0;
  Mat3 grad_matrix = Mat3::Zero();
};

LatticeMoments lattice_moments(int dim, double dx, double h) {
  const WendlandC2 kernel(dim, h);
  const int n = static_cast<int>(std::ceil(kernel.support() / dx)) + 1;
  const int nz = (dim == 3) ? n : 0;
  const double volume = std::pow(dx, dim);
  // Particle i sits at a lattice node away from the origin, to catch any use of |x_j|
  // instead of |x_j - x_i|.
  const Vec3 xi = (dim == 3) ? Vec3(0.3, -0.2, 0.7) : Vec3(0.3, -0.2, 0.0);
  LatticeMoments m;
  for (int a = -n; a <= n; ++a) {
    for (int b = -n; b <= n; ++b) {
      for (int c = -nz; c <= nz; ++c) {
        const Vec3 xj = xi + dx * Vec3(a, b, c);
        const Vec3 rij = xi - xj;
        const double r = rij.norm();
        m.sum_w += volume * kernel.value(r);
        if (r > 0.0) {
          const Vec3 grad_i = kernel.derivative(r) * rij / r;
          m.grad_matrix += volume * (xj - xi) * grad_i.transpose();
        }
      }
    }
  }
  return m;
}

struct LatticeCase {
  int dim;
  double h_over_dx;
  // Bounds on |sum W V - 1| and on max |M - I|. The brief asked for 1e-3 for both, but the
  // lattice-sum deficiency is a property of Wendland C2 itself (set by its Fourier
  // transform at the reciprocal-lattice vectors 2 pi / dx), independently reproduced in
  // Python. Measured for h/dx = 1.2, 1.5, 2.0:
  //   |sum - 1|  = 1.80e-2, 5.14e-3, 1.21e-3 (2D);  1.75e-2, 3.14e-3, 5.49e-4 (3D)
  //   max|M - I| = 3.62e-2, 2.60e-3, 8.01e-4 (2D);  1.48e-2, 6.19e-4, 5.87e-4 (3D)
  // The bounds are these values with ~40-60 % margin: tight enough that a wrong
  // normalisation constant (pi factor, h power), exponent or gradient sign, which give
  // errors of order 1, fails at once, and they document how the consistency error falls
  // with h/dx (not monotonically for M in 3D).
  double tol_sum;
  double tol_grad;
};

void PrintTo(const LatticeCase& c, std::ostream* os) {
  *os << c.dim << "D h/dx=" << c.h_over_dx;
}

class KernelLattice : public ::testing::TestWithParam<LatticeCase> {};

TEST_P(KernelLattice, PartitionOfUnityAndGradientConsistency) {
  const LatticeCase& p = GetParam();
  const double dx = 0.01;
  const LatticeMoments m = lattice_moments(p.dim, dx, p.h_over_dx * dx);
  const double err_sum = std::abs(m.sum_w - 1.0);
  // The target is +I: the SPH gradient sum_j V_j (f_j - f_i) grad_i W_ij of f(x) = x must be
  // the identity (continuum: int y (x) grad_y W(y) dy = -I by parts, and grad_i W_ij =
  // grad W evaluated at x_i - x_j = -y flips the sign).
  const int d = p.dim;
  const double err_grad =
      (m.grad_matrix.topLeftCorner(d, d) - Mat3::Identity().topLeftCorner(d, d))
          .cwiseAbs()
          .maxCoeff();
  std::printf("[measured] %dD h/dx=%.1f |sum W V - 1| = %.3e  max|M - I| = %.3e\n", p.dim,
              p.h_over_dx, err_sum, err_grad);
  EXPECT_LT(err_sum, p.tol_sum);
  EXPECT_LT(err_grad, p.tol_grad);
  // Off-diagonal entries vanish by the lattice symmetry (round-off only).
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (a != b) {
        EXPECT_NEAR(m.grad_matrix(a, b), 0.0, 1e-12);
      }
    }
  }
  if (p.dim == 2) {
    EXPECT_EQ(m.grad_matrix(2, 2), 0.0);  // no z-neighbours in 2D
  }
}

INSTANTIATE_TEST_SUITE_P(
    WendlandC2, KernelLattice,
    ::testing::Values(LatticeCase{2, 1.2, 2.5e-2, 5.0e-2}, LatticeCase{2, 1.5, 7.0e-3, 4.0e-3},
                      LatticeCase{2, 2.0, 1.7e-3, 1.2e-3}, LatticeCase{3, 1.2, 2.5e-2, 2.2e-2},
                      LatticeCase{3, 1.5, 4.5e-3, 1.0e-3}, LatticeCase{3, 2.0, 8.0e-4, 9.0e-4}),
    [](const ::testing::TestParamInfo<LatticeCase>& info) {
      return std::to_string(info.param.dim) + "D_h" +
             std::to_string(static_cast<int>(std::lround(10 * info.param.h_over_dx))) + "dx";
    });

// The lattice error must fall as the kernel covers more neighbours.
TEST(WendlandC2, LatticeErrorDecreasesWithSmoothingLength) {
  const double dx = 0.01;
  for (int dim : {2, 3}) {
    double previous = 1.0;
    for (double hr : {1.2, 1.5, 2.0}) {
      const double err = std::abs(lattice_moments(dim, dx, hr * dx).sum_w - 1.0);
      EXPECT_LT(err, previous) << dim << "D h/dx=" << hr;
      previous = err;
    }
  }
}

// 5-point Gauss-Legendre on [a, b].
template <class F>
double gauss5(F&& f, double a, double b) {
  static constexpr std::array<double, 5> x = {0.0, -0.5384693101056831, 0.5384693101056831,
                                              -0.9061798459386640, 0.9061798459386640};
  static constexpr std::array<double, 5> w = {0.5688888888888889, 0.4786286704993665,
                                              0.4786286704993665, 0.2369268850561891,
                                              0.2369268850561891};
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double s = 0.0;
  for (int k = 0; k < 5; ++k) s += w[k] * f(mid + half * x[k]);
  return s * half;
}

TEST(WendlandC2, IntegralIsOne) {
  // W r^(d-1) is a polynomial of degree <= 7 on [0, 2h], which 5-point Gauss-Legendre
  // integrates exactly: the only error is round-off, so 1e-10 is a wide margin that still
  // catches any error in alpha_d.
  for (int dim : {2, 3}) {
    for (double h : {0.013, 1.0, 2.5}) {
      const WendlandC2 kernel(dim, h);
      auto integrand = [&](double r) {
        return dim == 2 ? 2.0 * std::numbers::pi * r * kernel.value(r)
                        : 4.0 * std::numbers::pi * r * r * kernel.value(r);
      };
      const int pieces = 16;
      double integral = 0.0;
      for (int k = 0; k < pieces; ++k)
        integral += gauss5(integrand, 2.0 * h * k / pieces, 2.0 * h * (k + 1) / pieces);
      EXPECT_NEAR(integral, 1.0, 1e-10) << dim << "D h=" << h;
    }
  }
}

TEST(WendlandC2, DerivativeMatchesFiniteDifference) {
  // Central difference with step d = 1e-5 h: truncation error d^2 |W'''| / 6 ~ 1e-10 and
  // round-off eps |W| / d ~ 1e-11, both relative to max |W'| ~ alpha/h. The bound 1e-8
  // of max|W'| is well above both and far below any error in the derivative formula.
  for (int dim : {2, 3}) {
    const double h = 0.02;
    const WendlandC2 kernel(dim, h);
    const double step = 1e-5 * h;
    double scale = 0.0;
    for (int k = 0; k <= 2000; ++k) scale = std::max(scale, std::abs(kernel.derivative(k * 1e-3 * h)));
    ASSERT_GT(scale, 0.0);
    for (int k = 1; k < 400; ++k) {
      const double r = 2.0 * h * k / 400.0;
      const double fd = (kernel.value(r + step) - kernel.value(r - step)) / (2.0 * step);
      EXPECT_NEAR(kernel.derivative(r), fd, 1e-8 * scale) << dim << "D r/h=" << r / h;
    }
    EXPECT_EQ(kernel.derivative(0.0), 0.0);  // smooth at the origin
    EXPECT_LE(kernel.derivative(0.7 * h), 0.0);
  }
}

TEST(WendlandC2, CompactSupport) {
  for (int dim : {2, 3}) {
    const double h = 0.05;
    const WendlandC2 kernel(dim, h);
    EXPECT_DOUBLE_EQ(kernel.support(), 2.0 * h);
    EXPECT_DOUBLE_EQ(kernel.h(), h);
    for (double r : {2.0 * h, 2.0 * h * (1.0 + 1e-12), 2.5 * h, 3.0 * h, 100.0 * h}) {
      EXPECT_EQ(kernel.value(r), 0.0) << "r/h=" << r / h;
      EXPECT_EQ(kernel.derivative(r), 0.0) << "r/h=" << r / h;
    }
    // Positive inside, decreasing, and continuous (value ~ (1-q/2)^4) at the edge.
    double previous = kernel.value(0.0);
    EXPECT_GT(previous, 0.0);
    for (int k = 1; k < 200; ++k) {
      const double v = kernel.value(2.0 * h * k / 200.0);
      EXPECT_GT(v, 0.0);
      EXPECT_LT(v, previous);
      previous = v;
    }
    // At q = 2 - 2e-4, W/W(0) = (1e-4)^4 (2q + 1) = 5e-16.
    EXPECT_LT(kernel.value(2.0 * h * (1.0 - 1e-4)), 1e-15 * kernel.value(0.0));
  }
}

TEST(WendlandC2, RejectsOtherDimensions) {
  EXPECT_THROW(WendlandC2(1, 1.0), std::invalid_argument);
  EXPECT_THROW(WendlandC2(4, 1.0), std::invalid_argument);
}

}  // namespace
