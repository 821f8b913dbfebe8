// Film pressure between solids (sph_ale/film_pressure.hpp): a dry body element facing a
// wall within a support is topped up to the pressure of the body's nearest wetted element
// carried hydrostatically, and the wall element gets the opposite force.
#include <gtest/gtest.h>

#include "sph_ale/cell_grid.hpp"
#include "sph_ale/film_pressure.hpp"

namespace {

using sph_ale::Vec3;

constexpr double kSupport = 0.06, kRho = 1000.0;
const Vec3 kGravity(0.0, -9.81, 0.0);

struct Scene {
  sph_ale::SurfaceElements E;
  std::vector<double> weight, load;
  sph_ale::CellGrid grid;
  sph_ale::FilmPressureWorkspace work;
  std::size_t dry = 0, wet = 0, bed = 0;
};

// A body with a dry bottom element at height `gap` above a bed element and a wetted side
// element 0.05 m higher with Shepard pressure 5000 Pa.
Scene make(double gap, double dry_weight = 0.0, double dry_load = 0.0) {
  Scene s;
  const int bed = s.E.add_owner("bed");
  const int body = s.E.add_owner("square", /*is_body=*/true);
  s.bed = 0;
  s.E.add(Vec3(0.0, 0.0, 0.0), Vec3(0, 1, 0), 0.02, Vec3::Zero(), bed);
  s.dry = 1;
  s.E.add(Vec3(0.0, gap, 0.0), Vec3(0, -1, 0), 0.02, Vec3::Zero(), body);
  s.wet = 2;
  s.E.add(Vec3(0.05, gap + 0.05, 0.0), Vec3(1, 0, 0), 0.02, Vec3::Zero(), body);
  s.E.pressure_shepard = {0.0, 0.0, 5000.0};
  s.weight = {0.0, dry_weight, 1.0};
  s.load = {0.0, dry_load, 5000.0};
  for (std::size_t b = 0; b < s.E.size(); ++b) s.E.force[b] = -s.E.area[b] * s.load[b] * s.E.n[b];
  s.grid.configure(2, Vec3(-1, -1, -1), Vec3(1, 1, 1), kSupport);
  s.grid.build(s.E.x);
  return s;
}

}  // namespace

TEST(FilmPressure, DryElementFacingTheBedCarriesTheHydrostaticPressure) {
  Scene s = make(0.01);
  const auto stats = sph_ale::apply_film_pressure(s.E, s.weight, s.load, s.grid, kSupport, kRho, kGravity, s.work);
  const double p = 5000.0 + kRho * 9.81 * 0.05;  // 0.05 m below the wetted element
  EXPECT_EQ(stats.elements, 1u);
  EXPECT_NEAR(stats.max_pressure, p, 1e-9);
  EXPECT_NEAR(s.E.force[s.dry].y(), 0.02 * p, 1e-9);  // pushes the body up
  EXPECT_NEAR(s.E.force[s.bed].y(), -0.02 * p, 1e-9);  // and the bed down: a force between the solids
  EXPECT_NEAR((s.E.force[s.dry] + s.E.force[s.bed]).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.E.force[s.wet].x(), -0.02 * 5000.0, 1e-9);  // wetted elements keep their fluid load
}

TEST(FilmPressure, TopsUpWhatTheFewParticlesCarry) {
  // partly wet (N = 0.4: dryness 0.5) with 1000 Pa of fluid load already
  Scene s = make(0.01, 0.4, 1000.0);
  sph_ale::apply_film_pressure(s.E, s.weight, s.load, s.grid, kSupport, kRho, kGravity, s.work);
  const double p = 5000.0 + kRho * 9.81 * 0.05;
  EXPECT_NEAR(s.E.force[s.dry].y(), 0.02 * 1000.0 + 0.5 * 0.02 * (p - 1000.0), 1e-9);
}

TEST(FilmPressure, ResolvedGapsWetElementsAndBodiesOutOfTheWaterGetNothing) {
  {  // the bed beyond a support
    Scene s = make(0.07);
    EXPECT_EQ(sph_ale::apply_film_pressure(s.E, s.weight, s.load, s.grid, kSupport, kRho, kGravity, s.work).elements, 0u);
    EXPECT_EQ(s.E.force[s.bed], Vec3::Zero());
  }
  {  // fluid under the element
    Scene s = make(0.01, 1.0, 4000.0);
    EXPECT_EQ(sph_ale::apply_film_pressure(s.E, s.weight, s.load, s.grid, kSupport, kRho, kGravity, s.work).elements, 0u);
  }
  {  // no wetted element on the body
    Scene s = make(0.01);
    s.weight[s.wet] = 0.0;
    EXPECT_EQ(sph_ale::apply_film_pressure(s.E, s.weight, s.load, s.grid, kSupport, kRho, kGravity, s.work).elements, 0u);
  }
  {  // a wall that does not face the element (perpendicular)
    Scene s = make(0.01);
    s.E.n[s.bed] = Vec3(1, 0, 0);
    EXPECT_EQ(sph_ale::apply_film_pressure(s.E, s.weight, s.load, s.grid, kSupport, kRho, kGravity, s.work).elements, 0u);
  }
}

TEST(FilmPressure, SlightOverlapOfARestingContactStillCounts) {
  Scene s = make(-0.002);  // the body 2 mm into the bed
  EXPECT_EQ(sph_ale::apply_film_pressure(s.E, s.weight, s.load, s.grid, kSupport, kRho, kGravity, s.work).elements, 1u);
}

TEST(FilmPressure, NoFilmBetweenTwoBodies) {
  Scene s = make(0.01);
  s.E.owner[s.bed] = s.E.add_owner("other body", /*is_body=*/true);
  EXPECT_EQ(sph_ale::apply_film_pressure(s.E, s.weight, s.load, s.grid, kSupport, kRho, kGravity, s.work).elements, 0u);
  EXPECT_EQ(s.E.force[s.bed], Vec3::Zero());
}
