// Dry body elements (sph_ale/dry_elements.hpp): a body's elements act on the fluid, and
// read its pressure, only where fluid particles stand in front of them.
#include <gtest/gtest.h>

#include <cmath>

#include "scene_builders.hpp"
#include "sph_ale/dry_elements.hpp"
#include "sph_ale/solver.hpp"
#include "sph_ale/wall_geometry.hpp"

using namespace sph_ale;

TEST(DryElements, ContactWeightOfOneParticle) {
  EXPECT_EQ(contact_weight(0.5, 0.0), 1.0);             // the first row of a lattice
  EXPECT_EQ(contact_weight(0.5, std::sqrt(0.5)), 1.0);  // a 3D lattice column, dx/sqrt(2) aside
  EXPECT_NEAR(contact_weight(1.0, 0.0), 0.5, 1e-15);    // a void of half a spacing: half wet
  EXPECT_EQ(contact_weight(1.25, 0.0), 0.0);            // a void of 3/4 dx: dry
  EXPECT_NEAR(contact_weight(0.5, 0.875), 0.5, 1e-15);
  EXPECT_EQ(contact_weight(0.5, 1.0), 0.0);
  EXPECT_EQ(contact_weight(-0.5, 0.0), 1.0);  // penetrated, or squeezed in a film: contact
  EXPECT_NEAR(contact_weight(-0.75, 0.0), 0.5, 1e-15);
  EXPECT_EQ(contact_weight(-1.0, 0.0), 0.0);  // a dx behind the plane: another face's
}

namespace {

// A 2D block of still fluid (top row at y = 0.375 m, dx 0.05 m) and a body's flat underside
// over x in [0.1, 0.4] at height y_face, moving down at 2 m/s; returns the vertical fluid
// force on the body after one evaluation and the largest vertical acceleration of a fluid
// particle.
std::pair<double, double> approaching_face(double y_face, bool dry_elements) {
  SimConfig c = test_scenes::free_block(2, 0.05, Vec3(0.5, 0.4, 0.0));
  c.dry_body_elements = dry_elements;
  Solver s(c);
  SurfaceElements& E = s.elements();
  const int body = E.add_owner("plate", /*is_body=*/true);
  add_segment(E, body, Vec3(0.1, y_face, 0.0), Vec3(0.4, y_face, 0.0), Vec3(0.0, -1.0, 0.0), 0.05,
              Vec3(0.0, -2.0, 0.0));
  s.evaluate();
  double fy = 0.0;
  for (std::size_t b = 0; b < E.size(); ++b) fy += E.force[b].y();
  double a = 0.0;
  const Particles& P = s.particles();
  for (std::size_t i = 0; i < P.size(); ++i) a = std::max(a, std::abs(P.dmom_dt[i].y() / P.m[i]));
  return {fy, a};
}

}  // namespace

TEST(DryElements, AFaceAboveTheFreeSurfaceDoesNotTouchTheFluid) {
  // 1.5 dx above the top row (a gap of one dx): dry, nothing exchanged
  const auto [f_dry, a_dry] = approaching_face(0.375 + 0.075, true);
  EXPECT_EQ(f_dry, 0.0);
  EXPECT_EQ(a_dry, 0.0);  // the block is still and at uniform pressure: no force at all
  // the earlier scheme: the fit makes the face a wall in contact with the top rows, which
  // receive the impact pressure rho c V (2 m/s against 20 m/s: 4e4 Pa) through the gap
  const auto [f_old, a_old] = approaching_face(0.375 + 0.075, false);
  EXPECT_GT(f_old, 0.3 * 1000.0 * 20.0 * 2.0 * 0.3);
  EXPECT_GT(a_old, 100.0);
}

TEST(DryElements, AFaceOnTheFluidReadsTheImpactPressure) {
  // at the lattice distance dx/2 from the top row: wet, the same with and without the model
  const auto [f_wet, a_wet] = approaching_face(0.4, true);
  const auto [f_old, a_old] = approaching_face(0.4, false);
  EXPECT_EQ(f_wet, f_old);
  EXPECT_EQ(a_wet, a_old);
  EXPECT_NEAR(f_wet, 1000.0 * 20.0 * 2.0 * 0.3, 0.2 * 1000.0 * 20.0 * 2.0 * 0.3);  // rho c V over 0.3 m
}
