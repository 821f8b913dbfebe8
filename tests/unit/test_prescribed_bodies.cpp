// Bodies moved by another code (coupling/prescribed_bodies.hpp, used by the LIGGGHTS fix):
// the body follows the prescribed path, and the load handed back, mean force times the
// interval, is exactly the momentum the fluid lost to the body (closed tank of still water,
// exactly conservative boundary form).
#include <gtest/gtest.h>

#include "coupling/prescribed_bodies.hpp"
#include "scene_builders.hpp"
#include "sph_ale/solver.hpp"
#include "tank_recorder.hpp"

using namespace coupling;

TEST(PrescribedBodies, MeanLoadIsTheFluidsMomentumLoss) {
  sph_ale::SimConfig c = test_scenes::closed_tank_2d(0.02, Vec3(0.6, 0.4, 0), Vec3(0.6, 0.4, 0), Vec3(0.7, 0.5, 0));
  c.wall_min_pressure = 0.0;  // as the body scenes: walls and bodies push, do not pull
  sph_ale::Solver solver(c);

  PrescribedBodies bodies;
  Kinematics k;
  k.x = Vec3(0.2, 0.2, 0);
  bodies.add(solver.elements(), "disk", Shape::circle(0.05), c.dx, k);
  // fluid within dx/2 of the disk leaves, as the fix does (the lattice keeps dx/2 from walls)
  sph_ale::Particles& P = solver.particles();
  P.remove_unless([&](std::size_t i) { return (P.x[i] - k.x).norm() >= 0.05 + 0.5 * c.dx; });
  TankRecorder rec(bodies);
  solver.evaluate(&rec);

  const Vec3 velocity(0.5, 0.2, 0);
  const double interval = 2.5e-3;  // several fluid steps per interval
  const Vec3 p0 = solver.totals().momentum;
  Vec3 body_impulse = Vec3::Zero();
  double t = 0.0;
  for (int n = 0; n < 40; ++n) {
    Kinematics end = bodies.kinematics(0);
    end.x += velocity * interval;
    bodies.begin_interval(t, t + interval, {end}, solver.elements());
    int steps = 0;
    while (solver.time() < t + interval - 1e-15) {
      solver.step(0.0, t + interval - solver.time(), &rec);
      ++steps;
    }
    EXPECT_GE(steps, 2);
    t += interval;
    EXPECT_NEAR(bodies.interval_covered(), interval, 1e-15);
    body_impulse += interval * bodies.mean_load(0).force;
    EXPECT_LT((bodies.kinematics(0).x - end.x).norm(), 1e-12);  // it is where it was sent
    EXPECT_LT((bodies.kinematics(0).v - velocity).norm(), 1e-9);
  }
  const Vec3 p1 = solver.totals().momentum;
  std::printf("t %.3f s: fluid momentum change %.6g %.6g, body impulse %.6g %.6g, tank %.6g %.6g\n", t,
              (p1 - p0).x(), (p1 - p0).y(), body_impulse.x(), body_impulse.y(), rec.tank_impulse.x(),
              rec.tank_impulse.y());
  EXPECT_GT(body_impulse.norm(), 1e-3);  // the fluid did resist the motion
  EXPECT_EQ(solver.wall_penetrations(), 0u);
  // the fluid loses to the body and the tank exactly what they receive
  const Vec3 gravity_impulse = solver.totals().mass * c.gravity * t;
  EXPECT_LT(((p1 - p0) + body_impulse + rec.tank_impulse - gravity_impulse).norm(), 1e-10 * solver.totals().mass);
}

// A mesh wall moved by another code (coupling/prescribed_meshes.hpp): its elements follow
// the nodes linearly through the interval, with the nodes' velocity, the triangle's normal
// and an equal share of its area; per-triangle loads add up to the owner's force.
#include "coupling/prescribed_meshes.hpp"

TEST(PrescribedMeshes, ElementsFollowTheNodes) {
  sph_ale::SurfaceElements el;
  el.add_owner("tank");
  el.add(Vec3(9, 9, 9), Vec3(0, 0, 1), 1.0, Vec3::Zero(), 0);  // a wall element before the mesh
  PrescribedMeshes meshes;
  const std::vector<Triangle> plate = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)},
                                       {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}};
  const std::size_t m = meshes.add(el, "plate", plate, 0.25);
  const std::size_t n = el.size() - 1;
  EXPECT_EQ(n, 2u * 36u);  // longest edge sqrt 2: k = ceil(sqrt(2) / 0.25) = 6, k^2 each
  double area = 0.0;
  for (std::size_t e = 1; e < el.size(); ++e) area += el.area[e];
  EXPECT_NEAR(area, 1.0, 1e-12);
  const std::vector<Vec3> x_start(el.x.begin() + 1, el.x.end());

  // the plate is lifted by 0.1 m and tilted: node (1, 1, 0) rises by a further 0.2 m
  std::vector<Triangle> end = plate;
  for (auto& tri : end)
    for (auto& p : tri) p.z() += 0.1 + (p.x() == 1 && p.y() == 1 ? 0.2 : 0.0);
  meshes.begin_interval(1.0, 1.5, m, end, el);
  meshes.set_stage(1.25, 1, el);
  const std::vector<Vec3> x_mid(el.x.begin() + 1, el.x.end()), u_mid(el.u.begin() + 1, el.u.end());
  EXPECT_EQ(el.x[0], Vec3(9, 9, 9));  // other owners untouched
  EXPECT_NEAR(meshes.max_element_speed(), 0.6, 1e-12);
  meshes.end_step(1.5, 0.25, el);
  for (std::size_t e = 1; e < el.size(); ++e) {
    const Vec3& a = x_start[e - 1];
    const Vec3& b = el.x[e];
    EXPECT_LT((x_mid[e - 1] - 0.5 * (a + b)).norm(), 1e-12);  // linear in time
    EXPECT_LT((u_mid[e - 1] - (b - a) / 0.5).norm(), 1e-12);  // with the nodes' velocity
    EXPECT_NEAR(b.x(), a.x(), 1e-12);                         // nodes moved vertically only
    // on the end plate z = 0.1 + 0.2 * (share of node (1, 1)), between 0.1 and 0.3
    EXPECT_GT(b.z(), 0.1);
    EXPECT_LT(b.z(), 0.3);
    EXPECT_NEAR(el.n[e].norm(), 1.0, 1e-12);
    EXPECT_GT(el.n[e].z(), 0.9);
  }
  // an element's z on the end plate is exactly 0.1 + 0.2 * its barycentric weight of
  // node (1, 1): for the first triangle (0,0)-(1,0)-(1,1) that weight is y
  for (std::size_t e = 1; e < 1 + 36; ++e) EXPECT_NEAR(el.x[e].z(), 0.1 + 0.2 * el.x[e].y(), 1e-12);
  // loads per triangle add up to the owner's total
  for (std::size_t e = 0; e < el.size(); ++e) el.force[e] = Vec3(0.0, 0.0, double(e));
  const auto loads = meshes.triangle_loads(m, el);
  ASSERT_EQ(loads.size(), 2u);
  EXPECT_NEAR((loads[0] + loads[1]).z(), el.owner_forces()[1].z(), 1e-12);
}
