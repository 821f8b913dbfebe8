// Wall gap closure (sph_ale/wall_gap_closure.hpp): first-row particles farther than dx/2
// from a wall move towards it with the ALE transport velocity; the scheme stays conservative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "scene_builders.hpp"
#include "sph_ale/solver.hpp"
#include "sph_ale/wall_gap_closure.hpp"

using namespace sph_ale;

TEST(WallGapClosure, OnlyFirstRowParticlesFartherThanHalfASpacingHaveAGap) {
  const double dx = 0.1;
  const Vec3 xb(0.0, 0.0, 0.0), nb(0.0, 1.0, 0.0);  // a wall element at y = 0, fluid above
  auto gap_with = [&](const Vec3& xi, std::vector<Vec3> neighbours) {
    return first_row_gap(xi, xb, nb, dx, [&](auto&& f) { for (const Vec3& x : neighbours) f(x); });
  };
  const Vec3 xi(0.02, 0.14, 0.0);  // 1.4 dx above the wall
  const WallGap g = gap_with(xi, {Vec3(0.12, 0.14, 0.0), Vec3(0.02, 0.24, 0.0)});  // beside and above
  EXPECT_NEAR(g.gap, 0.09, 1e-12);
  EXPECT_EQ(g.normal, nb);
  // a particle between it and the wall (nearer by more than dx/2, within dx of its normal line)
  EXPECT_EQ(gap_with(xi, {Vec3(0.07, 0.05, 0.0)}).gap, 0.0);
  // one nearer the wall but off to the side does not shield it, nor one only slightly nearer
  EXPECT_NEAR(gap_with(xi, {Vec3(0.14, 0.05, 0.0), Vec3(0.02, 0.10, 0.0)}).gap, 0.09, 1e-12);
  // at dx/2 or nearer: no gap
  EXPECT_EQ(gap_with(Vec3(0.0, 0.05, 0.0), {}).gap, 0.0);
  EXPECT_EQ(gap_with(Vec3(0.0, 0.03, 0.0), {}).gap, 0.0);
}

TEST(WallGapClosure, LatticeNeighbourCount) {
  // lattice points with 0 < r < 3 dx (h = 1.5 dx), counted by hand: 24 in 2D, 92 in 3D
  EXPECT_EQ(lattice_neighbour_count(1.0, 3.0, 2), 24);
  EXPECT_EQ(lattice_neighbour_count(1.0, 3.0, 3), 92);
}

namespace {

// A 0.5 m x 0.4 m block (dx 0.05 m) in a box whose bottom lies `gap` lower than the
// lattice puts it (first row gap + dx/2 above it), no gravity; returns the mean height of
// the lowest row above the bottom after `steps` steps, in dx, and the relative mass change.
std::pair<double, double> lowest_row_after(double kappa, double gap, int steps) {
  SimConfig c = test_scenes::free_block(2, 0.05, Vec3(0.5, 0.4, 0.0));
  c.wall_gap_closure = kappa;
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
