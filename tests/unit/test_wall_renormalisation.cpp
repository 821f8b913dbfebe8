// The wall renormalisation where walls meet the free surface or each other
// (solver_wall_renormalisation.cpp, compute_wall_factors; docs/validation.md, "the wall
// renormalisation"): in a 3D tank at rest on its initial hydrostatic lattice, the particles
// at the walls must be balanced as the free surface away from walls is (-0.07 g, the
// usual truncation of the free surface). Before the mirror images, the top particle of a
// vertical edge started at -0.62 g (the edge columns sank all run) and the corner particle
// at the bottom at -0.48 g (its correction was refused: T's smallest singular value is
// 0.35). With images at the edges only the edge top starts at -0.32 g and the
// contact line of a single wall at -0.49 g (those particles creep along the walls at
// 7e-3 m/s); numerics.free_surface_images (the default since 2026-12-17) adds images at single walls near the free
// surface and keeps the MUSCL slope of every mirrored particle (det M ~ 0.08 there, below
// the free-surface bound 0.1): then every particle at a wall starts as the free surface
// away from walls does.
#include <gtest/gtest.h>

#include <cmath>

#include "sph_ale/config.hpp"
#include "sph_ale/solver.hpp"

using namespace sph_ale;

namespace {

constexpr double kG = 9.81;

SimConfig tank_3d() {
  SimConfig c;
  c.dimension = 3;
  c.dx = 0.05;
  c.gravity = Vec3(0.0, 0.0, -kG);
  c.domain_min = Vec3::Constant(-0.05);
  c.domain_max = Vec3(0.55, 0.55, 0.8);
  FluidBlockSpec b;
  b.max = Vec3(0.5, 0.5, 0.5);
  c.blocks.push_back(b);
  WallSpec w;
  w.name = "tank";
  w.max = Vec3(0.5, 0.5, 0.75);
  w.open_faces = {false, false, false, false, false, true};  // open at the top
  c.walls.push_back(w);
  return c;
}

// Vertical acceleration, in g, of the particle nearest to x.
double vertical_acceleration(const Solver& s, const Vec3& x) {
  const Particles& P = s.particles();
  std::size_t best = 0;
  for (std::size_t i = 1; i < P.size(); ++i)
    if ((P.x[i] - x).squaredNorm() < (P.x[best] - x).squaredNorm()) best = i;
  EXPECT_LT((P.x[best] - x).norm(), 1e-9);
  return P.dmom_dt[best].z() / (P.m[best] * kG);
}

}  // namespace

TEST(WallRenormalisation, TankEdgesAndCornersAreBalanced) {
  SimConfig c = tank_3d();
  c.free_surface_images = false;  // the images at the edges and corners only (the default's below)
  Solver s(c);
  s.evaluate();
  const double top = 0.475, first = 0.025, middle = 0.225;
  // instantaneous values on the initial lattice (measured; before 2026-12-17 in brackets)
  const double free_surface = vertical_acceleration(s, Vec3(middle, middle, top));  // -0.070 (same)
  const double edge_top = vertical_acceleration(s, Vec3(first, first, top));        // -0.320 (-0.622)
  const double wall_top = vertical_acceleration(s, Vec3(middle, first, top));       // -0.493 (same)
  const double corner = vertical_acceleration(s, Vec3(first, first, first));        // -0.004 (-0.483)
  const double edge_mid = vertical_acceleration(s, Vec3(first, first, 0.275));      // -0.001 (-0.001)
  std::printf("a_z / g: free surface %.3f, edge top %.3f, wall top %.3f, corner %.3f, edge middle %.3f\n",
              free_surface, edge_top, wall_top, corner, edge_mid);
  EXPECT_GT(edge_top, -0.4);
  EXPECT_LT(std::abs(corner), 0.05);
  EXPECT_LT(std::abs(edge_mid), 0.02);
}

TEST(WallRenormalisation, FreeSurfaceImagesBalanceTheContactLines) {
  SimConfig c = tank_3d();
  c.free_surface_images = true;  // the default since 2026-12-17
  Solver s(c);
  s.evaluate();
  const double top = 0.475, first = 0.025, middle = 0.225;
  const double free_surface = vertical_acceleration(s, Vec3(middle, middle, top));        // -0.070
  const double edge_top = vertical_acceleration(s, Vec3(first, first, top));              // -0.070
  const double wall_top = vertical_acceleration(s, Vec3(middle, first, top));             // -0.070
  const double wall_second = vertical_acceleration(s, Vec3(middle, first, top - 0.05));   // +0.137
  const double corner = vertical_acceleration(s, Vec3(first, first, first));              // -0.004
  std::printf("with images at single walls: a_z / g: free surface %.3f, edge top %.3f, wall top %.3f, "
              "second row %.3f, corner %.3f\n", free_surface, edge_top, wall_top, wall_second, corner);
  EXPECT_NEAR(edge_top, free_surface, 0.02);
  EXPECT_NEAR(wall_top, free_surface, 0.02);
  // the second row is blended between the images and T^-1 (omega ~ 0.5): over-pushed
  // (away from walls +0.071); without the blend it matched, but the 2D tank then rested
  // no better (3.1e-3 m/s at 5 s) and the 3D one worse
  EXPECT_GT(wall_second, 0.0);
  EXPECT_LT(wall_second, 0.2);
  EXPECT_LT(std::abs(corner), 0.05);
  // no push off a single wall at its contact line (the images' normal force; measured 0)
  const Particles& P = s.particles();
  for (std::size_t i = 0; i < P.size(); ++i)
    if ((P.x[i] - Vec3(middle, first, top)).norm() < 1e-9) {
      EXPECT_LT(std::abs(P.dmom_dt[i].y() / (P.m[i] * kG)), 0.02);
    }
}

TEST(WallRenormalisation, OffLeavesEdgesAndCornersUnbalanced) {
  // pins that the tests above measure the correction (measured: edge top -0.622, contact
  // line -0.493, corner -0.483)
  SimConfig c = tank_3d();
  c.wall_renormalisation = false;
  Solver s(c);
  s.evaluate();
  EXPECT_LT(vertical_acceleration(s, Vec3(0.025, 0.025, 0.475)), -0.5);
  EXPECT_LT(vertical_acceleration(s, Vec3(0.225, 0.025, 0.475)), -0.4);
  EXPECT_LT(vertical_acceleration(s, Vec3(0.025, 0.025, 0.025)), -0.3);
}
