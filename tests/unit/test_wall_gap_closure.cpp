// Wall gap closure (sph_ale/wall_gap_closure.hpp): particles that sit farther from a wall
// than a lattice would move towards it with the ALE transport velocity; the scheme stays
// conservative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sph_ale/kernel.hpp"
#include "sph_ale/solver.hpp"
#include "sph_ale/wall_gap_closure.hpp"

using namespace sph_ale;

TEST(WallGapClosure, LatticeFactorMatchesAnIndependentSum) {
  // gamma.n / beta for the first row, computed separately with numpy (lattice sum over
  // 6 rows, wall integral with 6000 points): 0.4212 / 0.4071 (2D), 0.4296 / 0.4130 (3D)
  for (double dx : {1.0, 0.01}) {
    EXPECT_NEAR(lattice_wall_factor(WendlandC2(2, 1.5 * dx), dx, 2), 1.0346, 5e-4);
    EXPECT_NEAR(lattice_wall_factor(WendlandC2(3, 1.5 * dx), dx, 3), 1.0402, 5e-4);
  }
  // the lattice sum tends to the integral as the kernel covers more particles
  // (measured 1.0143 at h = 3 dx, 1.0041 at h = 6 dx)
  EXPECT_NEAR(lattice_wall_factor(WendlandC2(2, 6.0), 1.0, 2), 1.0, 0.006);
  EXPECT_NEAR(lattice_wall_factor(WendlandC2(3, 6.0), 1.0, 3), 1.0, 0.006);
}

namespace {

// A 0.5 m x 0.4 m block (dx 0.05 m) in a box whose bottom lies `gap` lower than the
// lattice puts it (first row gap + dx/2 above it), no gravity; returns the mean height of
// the lowest row above the bottom after `steps` steps, in dx, and the relative mass change.
std::pair<double, double> lowest_row_after(double kappa, double gap, int steps) {
  SimConfig c;
  c.dimension = 2;
  c.dx = 0.05;
  c.c0 = 20.0;
  c.gravity = Vec3::Zero();
  c.wall_gap_closure = kappa;
  c.domain_min = Vec3(-1.0, -1.0, 0.0);
  c.domain_max = Vec3(2.0, 2.0, 0.0);
  FluidBlockSpec b;
  b.min = Vec3::Zero();
  b.max = Vec3(0.5, 0.4, 0.0);
  b.hydrostatic = false;
  c.blocks.push_back(b);
  WallSpec w;
  w.name = "box";
  w.min = Vec3(0.0, -gap, 0.0);
  w.max = Vec3(0.5, 0.6, 0.0);
  c.walls.push_back(w);
  Solver s(c);
  const double m0 = s.totals().mass;
  for (int k = 0; k < steps; ++k) s.step();
  std::vector<double> y;
  for (const Vec3& x : s.particles().x) y.push_back(x.y());
  std::sort(y.begin(), y.end());
  double mean = 0.0;
  for (int k = 0; k < 10; ++k) mean += y[k] / 10.0;  // the lowest row: 10 particles
  return {(mean + gap) / c.dx, std::abs(s.totals().mass - m0) / m0};
}

}  // namespace

TEST(WallGapClosure, AGapToTheWallClosesToHalfASpacing) {
  // measured after 400 steps (0.9 s): 0.57 dx with kappa 0.03; 1.00 dx without the closure
  const auto [closed, mass_change] = lowest_row_after(0.03, 0.025, 400);
  EXPECT_NEAR(closed, 0.5, 0.1);
  EXPECT_LT(mass_change, 1e-12);  // the ALE fluxes stay conservative for any u0
  const auto [open, unused] = lowest_row_after(0.0, 0.025, 400);
  EXPECT_GT(open, 0.9);
  // a row at the lattice distance stays there
  const double kept = lowest_row_after(0.03, 0.0, 400).first;
  EXPECT_NEAR(kept, 0.5, 0.05);
  std::printf("lowest row: %.3f dx closed, %.3f dx without closure, %.3f dx from the lattice\n", closed, open, kept);
}
