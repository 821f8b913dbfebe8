// Rigid bodies and the fluid-solid exchange (coupling/): mass properties of the shapes,
// torque-free rotation, impulses, and conservation of the total momentum of fluid plus
// body in a closed tank (issue 3: it changes only by gravity and the wall impulses).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "coupling/body_system.hpp"
#include "coupling/shape.hpp"
#include "scene_builders.hpp"
#include "sph_ale/rk3.hpp"
#include "sph_ale/solver.hpp"
#include "tank_recorder.hpp"

using namespace coupling;
using sph_ale::SimConfig;

namespace {

sph_ale::TriangleMesh cube_mesh(const Vec3& lo, const Vec3& hi) {
  // 12 outward triangles of an axis-aligned box
  sph_ale::TriangleMesh m;
  auto corner = [&](int k) {
    return Vec3((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
  };
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({corner(f[0]), corner(f[1]), corner(f[2])});
    m.triangles.push_back({corner(f[0]), corner(f[2]), corner(f[3])});
  }
  return m;
}

}  // namespace

TEST(Shapes, MassPropertiesMatchClosedForms) {
  // rectangle 0.4 x 0.2 as a polygon: I_zz = A (a^2 + b^2) / 12
  const auto [rect, c] = Shape::polygon({Vec3(1, 1, 0), Vec3(1.4, 1, 0), Vec3(1.4, 1.2, 0), Vec3(1, 1.2, 0)});
  EXPECT_NEAR(rect.measure(), 0.08, 1e-14);
  EXPECT_NEAR(rect.inertia_per_density()(2, 2), 0.08 * (0.16 + 0.04) / 12.0, 1e-14);
  EXPECT_TRUE(c.isApprox(Vec3(1.2, 1.1, 0), 1e-14));
  // clockwise input gives the same
  const auto [cw, c2] = Shape::polygon({Vec3(1, 1, 0), Vec3(1, 1.2, 0), Vec3(1.4, 1.2, 0), Vec3(1.4, 1, 0)});
  EXPECT_NEAR(cw.measure(), 0.08, 1e-14);
  EXPECT_NEAR(cw.min_extent(), 0.2, 1e-14);
  // a closed mesh of a box equals the analytic box
  const Vec3 edges(0.3, 0.2, 0.1);
  const auto [mesh, cm] = Shape::mesh(cube_mesh(Vec3(1, 2, 3), Vec3(1, 2, 3) + edges));
  const Shape box = Shape::box(3, edges);
  EXPECT_NEAR(mesh.measure(), box.measure(), 1e-14);
  EXPECT_TRUE(mesh.inertia_per_density().isApprox(box.inertia_per_density(), 1e-9))
      << mesh.inertia_per_density() << "\nvs\n" << box.inertia_per_density();
  EXPECT_TRUE(cm.isApprox(Vec3(1, 2, 3) + 0.5 * edges, 1e-14));
  // circle and sphere
  EXPECT_NEAR(Shape::circle(0.1).inertia_per_density()(2, 2), std::numbers::pi * 1e-4 / 2.0, 1e-16);
  EXPECT_NEAR(Shape::sphere(0.1).measure(), 4.0 / 3.0 * std::numbers::pi * 1e-3, 1e-16);
}

TEST(Shapes, SurfaceElementsCloseTheSurface) {
  // sum of s_b n_b over a closed surface vanishes; sum of s_b = perimeter / area
  for (const Shape& s : {Shape::circle(0.1), Shape::sphere(0.1), Shape::box(3, Vec3(0.3, 0.2, 0.1)),
                         Shape::box(2, Vec3(0.3, 0.2, 0.0))}) {
    Vec3 sum = Vec3::Zero();
    double area = 0.0;
    for (const SurfacePatch& p : s.surface(0.01)) { sum += p.area * p.n; area += p.area; }
    EXPECT_LT(sum.norm(), 1e-3 * area);
  }
  double perimeter = 0.0;
  for (const SurfacePatch& p : Shape::circle(0.1).surface(0.01)) perimeter += p.area;
  EXPECT_NEAR(perimeter, 2.0 * std::numbers::pi * 0.1, 1e-12);
}

TEST(Shapes, SignedDistance) {
  const Shape box = Shape::box(3, Vec3(2, 2, 2));
  EXPECT_NEAR(box.signed_distance(Vec3(0.5, 0, 0)).first, -0.5, 1e-14);
  EXPECT_NEAR(box.signed_distance(Vec3(2, 0, 0)).first, 1.0, 1e-14);
  EXPECT_TRUE(box.signed_distance(Vec3(0, 0.9, 0)).second.isApprox(Vec3::UnitY()));
  const auto [sq, c] = Shape::polygon({Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)});
  EXPECT_NEAR(sq.signed_distance(Vec3(0.2, 0.9, 0)).first, -0.1, 1e-14);
  EXPECT_TRUE(sq.signed_distance(Vec3(0.2, 0.9, 0)).second.isApprox(Vec3::UnitY()));
  EXPECT_NEAR(sq.signed_distance(Vec3(2, 2, 0)).first, std::sqrt(2.0), 1e-14);
}

TEST(RigidBody, TorqueFreeRotationConservesAngularMomentumAndEnergy) {
  RigidBody b("b", Shape::box(3, Vec3(0.3, 0.2, 0.1)), 2.0, 3);
  b.set_angular_velocity(Vec3(1.0, 5.0, 0.2));  // near the unstable middle axis
  const Vec3 L0 = b.state().L;
  const double E0 = b.kinetic_energy();
  const double dt = 1e-3;
  for (int k = 0; k < 2000; ++k) {
    const BodyState y0 = b.state();
    for (const auto& s : sph_ale::kSSPRK3) {
      const BodyState f = b.derivative(Vec3::Zero(), Vec3::Zero());
      b.state() = RigidBody::combine(y0, s.a0, b.state(), f, s.a1, dt);
    }
  }
  EXPECT_LT((b.state().L - L0).norm(), 1e-12 * L0.norm());  // dL/dt = 0 exactly
  EXPECT_NEAR(b.kinetic_energy(), E0, 1e-4 * E0);            // third order in dt
  EXPECT_NEAR(b.state().q.norm(), 1.0, 1e-14);
}

TEST(RigidBody, LocksHoldTheirVelocity) {
  RigidBody b("wedge", Shape::box(2, Vec3(0.5, 0.3, 0)), 241.0, 2);
  b.lock(0);
  b.lock(5);
  b.state().v = Vec3(0.0, -6.15, 0.0);
  const BodyState f = b.derivative(Vec3(100.0, 200.0, 0.0), Vec3(0, 0, 50.0));
  EXPECT_EQ(f.v.x(), 0.0);
  EXPECT_NEAR(f.v.y(), 200.0 / 241.0, 1e-14);
  EXPECT_EQ(f.L.z(), 0.0);
  b.apply_impulse(Vec3(1.0, 1.0, 0.0), b.state().x + Vec3(0.2, 0, 0));
  EXPECT_EQ(b.state().v.x(), 0.0);
  EXPECT_EQ(b.omega().norm(), 0.0);
}

// release_time (BodySpec): held, a body is immovable (no acceleration, no impulse moves it)
// whatever its own locks; released, its own locks return with the velocity it was given.
TEST(RigidBody, HeldUntilItsReleaseTime) {
  RigidBody b("block", Shape::box(2, Vec3(0.12, 0.06, 0)), 3.6, 2);
  b.lock(0);  // its own lock: x held at the given velocity
  b.hold_until(2.0, Vec3(0.3, 0.1, 0.0), Vec3(0, 0, 1.5));
  EXPECT_TRUE(b.held());
  EXPECT_EQ(b.state().v.norm(), 0.0);
  const BodyState f = b.derivative(Vec3(100.0, 200.0, 0.0), Vec3(0, 0, 50.0));
  EXPECT_EQ(f.v.norm(), 0.0);
  EXPECT_EQ(f.L.norm(), 0.0);
  EXPECT_EQ(f.x.norm(), 0.0);
  b.apply_impulse(Vec3(1.0, 1.0, 0.0), b.state().x + Vec3(0.05, 0, 0));
  EXPECT_EQ(b.state().v.norm(), 0.0);
  EXPECT_EQ(b.omega().norm(), 0.0);
  EXPECT_EQ(b.inverse_mass().norm(), 0.0);  // infinite mass for contacts
  EXPECT_FALSE(b.release_if_due(1.999));
  EXPECT_TRUE(b.release_if_due(2.0));
  EXPECT_FALSE(b.held());
  EXPECT_EQ(b.state().v, Vec3(0.3, 0.1, 0.0));
  EXPECT_NEAR(b.omega().z(), 1.5, 1e-12);
  const BodyState g = b.derivative(Vec3(100.0, 200.0, 0.0), Vec3(0, 0, 50.0));
  EXPECT_EQ(g.v.x(), 0.0);  // its own lock is back
  EXPECT_NEAR(g.v.y(), 200.0 / 3.6, 1e-12);
  EXPECT_NE(g.L.z(), 0.0);
  EXPECT_FALSE(b.release_if_due(3.0));  // once
}

// A square dropped into a closed tank of water: the total momentum of fluid plus body
// changes by the gravity impulse plus the impulse of the tank walls on the fluid (RK3
// weighted over the stages, as the solver integrates it). With the exactly conservative
// boundary form (wall renormalisation off) the balance holds to round-off.
TEST(Coupling, FluidPlusBodyMomentumChangesOnlyByGravityAndWalls) {
  const SimConfig c = test_scenes::closed_tank_2d(0.02, Vec3(0.6, 0.3, 0), Vec3(0.6, 0.7, 0), Vec3(0.7, 0.8, 0));
  sph_ale::Solver solver(c);
  BodiesConfig bc;
  BodySpec sq;
  sq.kind = BodySpec::Kind::Box;
  sq.name = "square";
  sq.size = Vec3(0.1, 0.1, 0);
  sq.position = Vec3(0.3, 0.36, 0);
  sq.angle_deg = 20.0;
  sq.density = 700.0;
  sq.velocity = Vec3(0.3, -1.0, 0);
  bc.bodies.push_back(sq);
  BodySystem system(2, c.gravity, bc.contact, c.dx);
  for (RigidBody& b : make_bodies(bc, 2)) system.add(std::move(b));
  system.attach(solver.elements(), c.dx);
  TankRecorder rec(system);
  const RigidBody& body = system.bodies()[0];
  const Vec3 p0 = solver.totals().momentum + body.mass() * body.state().v;
  const double total_mass = solver.totals().mass + body.mass();
  double t = 0.0;
  for (int k = 0; k < 300; ++k) t += solver.step(0.0, 1e300, &rec);
  const Vec3 p1 = solver.totals().momentum + body.mass() * body.state().v;
  const Vec3 expected = total_mass * c.gravity * t - rec.tank_impulse;  // the tank load is on the tank
  std::printf("t = %.4f s, body y %.4f, momentum change %.6g %.6g, gravity + walls %.6g %.6g\n", t,
              body.state().x.y(), (p1 - p0).x(), (p1 - p0).y(), expected.x(), expected.y());
  EXPECT_LT(body.state().x.y(), 0.34);           // it entered the water
  EXPECT_GT(system.fluid_loads()[0].force.norm(), 1.0);
  EXPECT_LT(((p1 - p0) - expected).norm(), 1e-10 * total_mass);
}
