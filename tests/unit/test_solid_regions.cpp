// The solid side of obstacles (sph_ale/solid_regions.hpp): fluid blocks lose the particles
// that land inside an obstacle box, polygon or closed mesh, or within dx/4 of its surface;
// tanks and open meshes remove nothing.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "scene_builders.hpp"
#include "sph_ale/solid_regions.hpp"
#include "sph_ale/solver.hpp"

using namespace sph_ale;

namespace {

using Tri = std::array<Vec3, 3>;

// The 12 triangles of the box [lo, hi], outward normals (right-hand rule).
std::vector<Tri> box_mesh(const Vec3& lo, const Vec3& hi) {
  const Vec3 v[8] = {{lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()},
                     {lo.x(), hi.y(), lo.z()}, {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()},
                     {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  std::vector<Tri> t;
  for (const auto& q : quads) {
    t.push_back({v[q[0]], v[q[1]], v[q[2]]});
    t.push_back({v[q[0]], v[q[2]], v[q[3]]});
  }
  return t;
}

bool in_box(const Vec3& p, const Vec3& lo, const Vec3& hi, double m) {
  return (p.array() > lo.array() - m).all() && (p.array() < hi.array() + m).all();
}

}  // namespace

TEST(SolidRegions, DistanceToATriangle) {
  const Tri t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  EXPECT_NEAR(distance_to_triangle(Vec3(0.2, 0.2, 0.5), t), 0.5, 1e-15);   // over the face
  EXPECT_NEAR(distance_to_triangle(Vec3(0.5, -0.3, 0.4), t), 0.5, 1e-15);  // beside an edge
  EXPECT_NEAR(distance_to_triangle(Vec3(-0.3, -0.4, 0.0), t), 0.5, 1e-15); // past a vertex
  EXPECT_NEAR(distance_to_triangle(Vec3(1.0, 1.0, 0.0), t), std::sqrt(0.5), 1e-15);
}

TEST(SolidRegions, AClosedMeshHoldsWhatItsBoxHolds) {
  const Vec3 lo(0.1, 0.2, 0.0), hi(0.3, 0.7, 0.5);
  SolidRegions solids;
  solids.add_closed_mesh(box_mesh(lo, hi));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 1.0);
  int inside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const bool expected = in_box(p, lo, hi, 0.0);
    EXPECT_EQ(solids.contains(p, 0.0), expected) << p.transpose();
    inside += expected;
  }
  EXPECT_GT(inside, 500);
  // the margin reaches out from every face, and not farther
  EXPECT_TRUE(solids.contains(Vec3(0.05, 0.4, 0.25), 0.051));
  EXPECT_FALSE(solids.contains(Vec3(0.05, 0.4, 0.25), 0.049));
  EXPECT_TRUE(solids.contains(Vec3(0.2, 0.4, 0.53), 0.031));
  EXPECT_FALSE(solids.contains(Vec3(0.2, 0.4, 0.53), 0.029));
}

TEST(SolidRegions, APolygonHoldsItsInside) {
  // an L: the unit square without its upper right quarter
  SolidRegions solids;
  solids.add_polygon({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0.5, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 1, 0), Vec3(0, 1, 0)});
  EXPECT_TRUE(solids.contains(Vec3(0.25, 0.75, 0), 0.0));
  EXPECT_TRUE(solids.contains(Vec3(0.75, 0.25, 0), 0.0));
  EXPECT_FALSE(solids.contains(Vec3(0.75, 0.75, 0), 0.0));
  EXPECT_FALSE(solids.contains(Vec3(1.2, 0.25, 0), 0.0));
  EXPECT_TRUE(solids.contains(Vec3(1.05, 0.25, 0), 0.06));
}

namespace {

// A 1 m x 0.5 m x 0.3 m block at dx 0.05 m (20 x 10 x 6 particles) with an obstacle box
// (a pier) from (x0, 0.2, -0.1) to (0.5, 0.3, 0.5) standing through it.
SimConfig block_with_pier(double x0) {
  SimConfig c = test_scenes::free_block(3, 0.05, Vec3(1.0, 0.5, 0.3));
  WallSpec pier;
  pier.name = "pier";
  pier.min = Vec3(x0, 0.2, -0.1);
  pier.max = Vec3(0.5, 0.3, 0.5);
  pier.fluid_inside = false;
  c.walls.push_back(pier);
  return c;
}

}  // namespace

TEST(SolidRegions, AnObstacleBoxTakesTheFluidInsideIt) {
  // the pier x 0.4-0.5, y 0.2-0.3: the 2 x 2 x 6 particles inside it go
  SimConfig c = block_with_pier(0.4);
  const WallSpec& pier = c.walls.back();
  Solver s(c);
  EXPECT_EQ(s.particles().size(), 20u * 10u * 6u - 2u * 2u * 6u);
  EXPECT_EQ(s.removed_inside_walls(), 24u);
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    EXPECT_FALSE(in_box(s.particles().x[i], pier.min, pier.max, 0.0)) << s.particles().x[i].transpose();

  // the same box as a tank (fluid inside) removes nothing
  c.walls.back().fluid_inside = true;
  Solver tank(c);
  EXPECT_EQ(tank.particles().size(), 20u * 10u * 6u);
  EXPECT_EQ(tank.removed_inside_walls(), 0u);
}

TEST(SolidRegions, ALatticeRowOnAFaceGoesWithTheSolid) {
  // an obstacle whose face x = 0.425 carries the particles x = 0.425: within dx/4 of it
  Solver s(block_with_pier(0.425));
  EXPECT_EQ(s.removed_inside_walls(), 2u * 2u * 6u);  // x 0.425 and 0.475
}

TEST(SolidRegions, AnOpenMeshKeepsTheFluidOnTheSideItsNormalsFace) {
  // a pier open at its foot (the box's five faces above z = 0): inside it is solid, beside
  // it, past its corners and under a plate's edge is fluid
  std::vector<Tri> pier;
  for (const Tri& t : box_mesh(Vec3(0.4, 0.2, 0.0), Vec3(0.5, 0.3, 0.5)))
    if (!(t[0].z() == 0.0 && t[1].z() == 0.0 && t[2].z() == 0.0)) pier.push_back(t);
  ASSERT_EQ(pier.size(), 10u);
  SolidRegions solids;
  solids.add_open_mesh(pier, 0.3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 0.7);
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p(u(rng), u(rng), 0.45 * u(rng));
    EXPECT_EQ(solids.contains(p, 0.0), in_box(p, Vec3(0.4, 0.2, 0.0), Vec3(0.5, 0.3, 0.5), 0.0)) << p.transpose();
  }
  // a plate facing up (z = 0, normal +z): below it within its footprint is solid, not beside it
  SolidRegions plate;
  plate.add_open_mesh({{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}}, 0.2);
  EXPECT_TRUE(plate.contains(Vec3(0.5, 0.5, -0.1), 0.0));
  EXPECT_FALSE(plate.contains(Vec3(0.5, 0.5, 0.1), 0.0));
  EXPECT_FALSE(plate.contains(Vec3(1.1, 0.5, -0.1), 0.0));
  EXPECT_FALSE(plate.contains(Vec3(0.5, 0.5, -0.3), 0.0));  // beyond the reach
}
