// Particle shifting after each step (numerics.particle_shifting,
// sph_ale/src/solver_particle_shifting.cpp): dr = -A h^2 grad C in the bulk, none at and
// near the free surface; mass and momentum untouched, so both stay exact; disorder decays.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "scene_builders.hpp"
#include "sph_ale/kernel.hpp"
#include "sph_ale/solver.hpp"

using namespace sph_ale;

namespace {

constexpr double kDx = 0.02;

// A 2D block of fluid at rest in free space (no gravity, no walls), 25 x 20 particles.
SimConfig block_config(double shifting) {
  SimConfig c = test_scenes::free_block(2, kDx, Vec3(0.5, 0.4, 0.0));
  c.particle_shifting = shifting;
  return c;
}

// Every particle moved by up to 0.15 dx in each direction (the same draw for every solver),
// the fluid 1 % denser than rho0 (about 4 kPa), so that the pressure forces of the disorder
// act too.
void jitter(Solver& s) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-0.15 * kDx, 0.15 * kDx);
  Particles& P = s.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.x[i] += Vec3(d(rng), d(rng), 0.0);
    P.m[i] *= 1.01;
  }
}

bool interior(const Vec3& x, double margin) {
  return x.x() > margin && x.x() < 0.5 - margin && x.y() > margin && x.y() < 0.4 - margin;
}

// Spread of the kernel sum C_i = sum_j w_j W_ij (self included) over the particles at
// least 3 h inside the block: 0 on a lattice, the disorder measure here.
double kernel_sum_spread(const Solver& s) {
  const Particles& P = s.particles();
  const double h = 1.5 * kDx;
  WendlandC2 W(2, h);
  double sum = 0.0, sum2 = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!interior(P.x[i], 3.0 * h)) continue;
    double c = 0.0;
    for (std::size_t j = 0; j < P.size(); ++j) {
      const double r = (P.x[j] - P.x[i]).norm();
      if (r < 2.0 * h) c += P.w[j] * W.value(r);
    }
    sum += c;
    sum2 += c * c;
    ++count;
  }
  const double mean = sum / count;
  return std::sqrt(std::max(sum2 / count - mean * mean, 0.0));
}

}  // namespace

TEST(ParticleShifting, ConservesMassAndMomentumToRoundOff) {
  Solver s(block_config(0.1));
  jitter(s);
  const FluidTotals t0 = s.totals();
  for (int k = 0; k < 50; ++k) s.step();
  const FluidTotals t1 = s.totals();
  EXPECT_LT(std::abs(t1.mass - t0.mass) / t0.mass, 1e-12);
  // the disordered block moves (velocities of order 1e-2 m/s), its total momentum does not
  EXPECT_LT((t1.momentum - t0.momentum).norm() / t0.mass, 1e-12);
}

TEST(ParticleShifting, DisorderDecaysFasterThanWithout) {
  Solver plain(block_config(0.0)), shifted(block_config(0.1));
  jitter(plain);
  jitter(shifted);
  const double start = kernel_sum_spread(plain);
  ASSERT_DOUBLE_EQ(start, kernel_sum_spread(shifted));
  for (int k = 0; k < 100; ++k) {
    plain.step();
    shifted.step();
  }
  const double p = kernel_sum_spread(plain), q = kernel_sum_spread(shifted);
  std::printf("kernel-sum spread: start %.3e, 100 steps without shifting %.3e, with %.3e\n", start, p, q);
  EXPECT_LT(q, 0.5 * p);
  EXPECT_LT(q, 0.5 * start);
}

TEST(ParticleShifting, LeavesTheFreeSurfaceLayerInPlace) {
  // After one step the particles within a support of the free surface are where the
  // unshifted scheme puts them, bit for bit; the interior has moved.
  Solver plain(block_config(0.0)), shifted(block_config(0.1));
  jitter(plain);
  jitter(shifted);
  plain.step();
  shifted.step();
  const Particles& A = plain.particles();
  const Particles& B = shifted.particles();
  ASSERT_EQ(A.size(), B.size());
  const double h = 1.5 * kDx;
  int surface_layer = 0, moved_inside = 0;
  for (std::size_t i = 0; i < A.size(); ++i) {
    if (!interior(A.x[i], 2.0 * h)) {  // the outer rows are free surface or next to it
      if (!interior(A.x[i], 1.0 * kDx)) {
        EXPECT_EQ(A.x[i], B.x[i]) << "surface particle " << i << " was shifted";
        ++surface_layer;
      }
    } else if (interior(A.x[i], 4.0 * h) && (A.x[i] - B.x[i]).norm() > 1e-9) {
      ++moved_inside;
    }
  }
  EXPECT_GT(surface_layer, 50);
  EXPECT_GT(moved_inside, 10);
}
