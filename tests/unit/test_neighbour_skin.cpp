// Candidate pairs with a skin (solver.cpp, build_neighbours; numerics.neighbour_skin): the
// stages that list their pairs from the candidates of an earlier grid build find the same
// pairs as a grid rebuilt every stage (skin 0), so the flow is the same up to the order of
// the sums; and the grid is rebuilt on far fewer stages. A collapsing column in a closed
// tank (2D, walls and a free surface) and a block sheared in free space (3D). Both fail
// when the candidates are kept for good (checked by hand: 0.015 dx apart in 2D).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scene_builders.hpp"
#include "sph_ale/solver.hpp"

using namespace sph_ale;

namespace {

// Largest difference of positions (over dx) and of velocities (over the largest speed).
struct Difference {
  double position = 0.0, velocity = 0.0;
};

// u_x = shear (z - z_mid): the layers slide past each other, so pairs keep changing.
void shear(Solver& s, double rate) {
  Particles& P = s.particles();
  for (std::size_t i = 0; i < P.size(); ++i) P.mom[i] = P.m[i] * Vec3(rate * (P.x[i].z() - 0.15), 0.0, 0.0);
}

Difference run_both(SimConfig c, int steps, std::size_t& builds_with_skin, std::size_t& builds_without,
                    double shear_rate = 0.0) {
  c.neighbour_skin = 0.1;
  Solver kept(c);
  c.neighbour_skin = 0.0;
  Solver rebuilt(c);
  if (shear_rate != 0.0) {
    shear(kept, shear_rate);
    shear(rebuilt, shear_rate);
  }
  for (int k = 0; k < steps; ++k) {
    kept.step();
    rebuilt.step();
  }
  builds_with_skin = kept.neighbour_builds();
  builds_without = rebuilt.neighbour_builds();
  const Particles& A = kept.particles();
  const Particles& B = rebuilt.particles();
  EXPECT_EQ(A.size(), B.size());
  double umax = 0.0;
  for (std::size_t i = 0; i < B.size(); ++i) umax = std::max(umax, B.u[i].norm());
  Difference d;
  for (std::size_t i = 0; i < std::min(A.size(), B.size()); ++i) {
    d.position = std::max(d.position, (A.x[i] - B.x[i]).norm() / c.dx);
    d.velocity = std::max(d.velocity, (A.u[i] - B.u[i]).norm() / umax);
  }
  return d;
}

}  // namespace

TEST(NeighbourSkin, CollapsingColumnSameAsRebuiltEveryStage2D) {
  const SimConfig c = test_scenes::closed_tank_2d(0.02, Vec3(0.2, 0.4, 0.0), Vec3(1.0, 0.6, 0.0), Vec3(1.1, 0.7, 0.0));
  const int steps = 150;
  std::size_t with_skin = 0, without = 0;
  const Difference d = run_both(c, steps, with_skin, without);
  // skin 0: every stage whose particles moved (all but those of the first step's start)
  EXPECT_GE(without, static_cast<std::size_t>(3 * steps - 1));
  EXPECT_LT(with_skin, without / 4) << "grid builds with the skin: " << with_skin;
  // the same pairs: only the summation order differs (round-off, growing slowly)
  EXPECT_LT(d.position, 1e-9);
  EXPECT_LT(d.velocity, 1e-8);
  std::printf("builds %zu / %zu, position %.3g dx, velocity %.3g u_max\n", with_skin, without, d.position, d.velocity);
}

TEST(NeighbourSkin, ShearedBlockSameAsRebuiltEveryStage3D) {
  const SimConfig c = test_scenes::free_block(3, 0.05, Vec3(0.3, 0.3, 0.3));
  const int steps = 60;
  std::size_t with_skin = 0, without = 0;
  const Difference d = run_both(c, steps, with_skin, without, 5.0);
  EXPECT_LT(with_skin, without / 2) << "grid builds with the skin: " << with_skin;
  EXPECT_LT(d.position, 1e-9);
  EXPECT_LT(d.velocity, 1e-8);
  std::printf("builds %zu / %zu, position %.3g dx, velocity %.3g u_max\n", with_skin, without, d.position, d.velocity);
}

TEST(NeighbourSkin, RejectsASkinOutsideZeroToOne) {
  SimConfig c = test_scenes::free_block(2, 0.05, Vec3(0.3, 0.3, 0.0));
  c.neighbour_skin = -0.1;
  EXPECT_THROW(Solver s(c), std::invalid_argument);
  c.neighbour_skin = 1.5;
  EXPECT_THROW(Solver s(c), std::invalid_argument);
}
