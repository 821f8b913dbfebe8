// Cell-linked list (cell_grid.hpp): for_each_within finds exactly the points a brute-force
// search finds, in 2D and 3D, with support-sized cells (reach 1) and half-support cells
// (reach 2, the solver's particle grid), including points outside the configured box
// (clamped into the boundary cells); max_near bounds the candidates everywhere (the solver
// sizes its list buffers with it); the 2D form gives the same points, d and r2; and
// collect_within (the solver's branch-free form) gives for_each_within's points but the
// skipped one, in the same order.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "sph_ale/cell_grid.hpp"

namespace {

using sph_ale::Vec3;

void check_against_brute_force(int dim, int reach) {
  const double support = 0.3;
  std::mt19937 rng(42 + dim * 10 + reach);
  std::uniform_real_distribution<double> u(-0.2, 2.2);  // some points outside [0, 2]^d
  std::vector<Vec3> pts(800);
  for (auto& p : pts) p = Vec3(u(rng), u(rng), dim == 3 ? u(rng) : 0.0);
  sph_ale::CellGrid grid;
  grid.configure(dim, Vec3::Zero(), Vec3::Constant(2.0), support / reach, reach);
  grid.build(pts);
  const double r2max = support * support;
  for (std::size_t i = 0; i < pts.size(); i += 7) {
    std::vector<std::size_t> found, expected;
    std::size_t visited = 0;
    grid.for_each_near(pts[i], [&](std::size_t) { ++visited; });
    grid.for_each_within(pts[i], r2max, [&](std::size_t j, const Vec3& d, double r2) {
      found.push_back(j);
      EXPECT_NEAR((d - (pts[j] - pts[i])).norm(), 0.0, 1e-15);
      EXPECT_NEAR(r2, d.squaredNorm(), 1e-15);
    });
    for (std::size_t j = 0; j < pts.size(); ++j)
      if ((pts[j] - pts[i]).squaredNorm() < r2max) expected.push_back(j);
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, expected) << "point " << i << " dim " << dim << " reach " << reach;
    if (dim == 2) {  // the 2D form finds the same points with the same d and r2, bit for bit
      std::vector<std::size_t> found2;
      grid.for_each_within<2>(pts[i], r2max, [&](std::size_t j, const Vec3& d, double r2) {
        found2.push_back(j);
        EXPECT_EQ(d, pts[j] - pts[i]);
        EXPECT_EQ(r2, d.squaredNorm());
      });
      std::sort(found2.begin(), found2.end());
      EXPECT_EQ(found2, found);
    }
    // the branch-free form: the same sequence without point i
    std::vector<std::size_t> slots(grid.max_near());
    std::vector<std::size_t> sequence;
    const auto record = [&](std::size_t j, const Vec3&, double) {
      if (j != i) sequence.push_back(j);
    };
    std::size_t count = 0;
    if (dim == 2) {
      grid.for_each_within<2>(pts[i], r2max, record);
      count = grid.collect_within<2>(pts[i], r2max, i, slots.data());
    } else {
      grid.for_each_within<3>(pts[i], r2max, record);
      count = grid.collect_within<3>(pts[i], r2max, i, slots.data());
    }
    ASSERT_EQ(count, sequence.size()) << "point " << i << " dim " << dim << " reach " << reach;
    for (std::size_t k = 0; k < count; ++k) EXPECT_EQ(grid.sorted(slots[k]), sequence[k]);
    EXPECT_LE(visited, grid.max_near());
    EXPECT_GE(visited, found.size());
  }
}

TEST(CellGrid, WithinMatchesBruteForce2D) {
  check_against_brute_force(2, 1);
  check_against_brute_force(2, 2);
}

TEST(CellGrid, WithinMatchesBruteForce3D) {
  check_against_brute_force(3, 1);
  check_against_brute_force(3, 2);
}

TEST(CellGrid, RejectsBadConfiguration) {
  sph_ale::CellGrid grid;
  EXPECT_THROW(grid.configure(2, Vec3::Zero(), Vec3::Ones(), 0.0), std::invalid_argument);
  EXPECT_THROW(grid.configure(2, Vec3::Zero(), Vec3::Ones(), 0.1, 0), std::invalid_argument);
}

}  // namespace
