// Conservation of the SPH-ALE scheme (DESIGN.md §2): pair fluxes are antisymmetric, so in
// free space total mass and momentum are conserved to round-off; in a closed box the
// fluid momentum changes exactly by minus the impulse the surface elements receive
// (paper eq. 4-5 use the same partial-Riemann values as the fluid fluxes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "scene_builders.hpp"
#include "sph_ale/rk3.hpp"
#include "sph_ale/solver.hpp"

using namespace sph_ale;

namespace {

SimConfig base_config(int dim, int order) {
  SimConfig c = test_scenes::free_block(dim, 0.05, dim == 2 ? Vec3(0.5, 0.4, 0.0) : Vec3(0.3, 0.3, 0.3));
  c.order = order;
  c.blocks[0].velocity = dim == 2 ? Vec3(0.7, -0.3, 0.0) : Vec3(0.5, -0.2, 0.3);
  return c;
}

// Perturb densities and velocities so every pair carries a flux.
void perturb(Solver& s, int dim) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Particles& P = s.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.m[i] *= 1.0 + 0.005 * d(rng);
    Vec3 du(d(rng), d(rng), dim == 3 ? d(rng) : 0.0);
    P.mom[i] += P.m[i] * 0.3 * du;
  }
}

// Records the RK3-weighted impulse on the walls: U3 = U0 + dt (L0 + L1 + 4 L2) / 6.
class ImpulseRecorder : public BoundaryMotion {
 public:
  Vec3 impulse = Vec3::Zero();
  void set_stage(double, int, SurfaceElements&) override {}
  void stage_loads(double, int, const SurfaceElements& el) override { stage_force_ = el.owner_forces()[0]; }
  void advance_stage(int stage, double dt) override {
    impulse += dt * sph_ale::rk3_rate_weight(static_cast<std::size_t>(stage)) * stage_force_;
  }
  void end_step(double, double, SurfaceElements&) override {}
  void restore_step_start(SurfaceElements&) override {}
  double max_element_speed() const override { return 0.0; }

 private:
  Vec3 stage_force_ = Vec3::Zero();
};

}  // namespace

class FreeSpaceConservation : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(FreeSpaceConservation, MassAndMomentumToRoundOff) {
  const auto [dim, order] = GetParam();
  Solver s(base_config(dim, order));
  perturb(s, dim);
  const FluidTotals t0 = s.totals();
  for (int k = 0; k < 30; ++k) s.step();
  const FluidTotals t1 = s.totals();
  // Round-off: each step sums O(N * neighbours) terms of size |p| ~ 1e4; relative 1e-12
  // is the bound and leaves three orders of margin over the measured ~1e-15.
  EXPECT_LT(std::abs(t1.mass - t0.mass) / t0.mass, 1e-12);
  const double scale = t0.mass * 1.0;  // momentum scale: mass times 1 m/s
  EXPECT_LT((t1.momentum - t0.momentum).norm() / scale, 1e-12);
  EXPECT_GT(t1.kinetic_energy, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Orders, FreeSpaceConservation,
                         ::testing::Values(std::make_tuple(2, 1), std::make_tuple(2, 2),
                                           std::make_tuple(3, 2)));

// numerics.constant_mass (Zhang, Hu & Adams 2017): every particle keeps its mass to
// round-off, total momentum to round-off, and the Riemann volume fluxes move volume between
// particles without creating any: on the perturbed block the total volume changes as with
// the ALE mass fluxes (the transport term is the same), measured below.
TEST(FreeSpaceConservation, ConstantMassKeepsEachParticleMass) {
  for (int dim : {2, 3}) {
    SimConfig c = base_config(dim, 2);
    Solver vila(c);
    c.constant_mass = true;
    Solver fixed(c);
    perturb(vila, dim);
    perturb(fixed, dim);
    const std::vector<double> m0 = fixed.particles().m;
    const FluidTotals t0 = fixed.totals();
    double v0 = 0.0;
    for (double w : fixed.particles().w) v0 += w;
    for (int k = 0; k < 30; ++k) {
      vila.step();
      fixed.step();
    }
    const FluidTotals t1 = fixed.totals();
    // (the RK3 stages form a0 m + a1 m with a0 + a1 = 1: round-off only)
    for (std::size_t i = 0; i < m0.size(); ++i)
      ASSERT_LT(std::abs(fixed.particles().m[i] / m0[i] - 1.0), 1e-14) << "particle " << i;
    EXPECT_LT((t1.momentum - t0.momentum).norm() / (t0.mass * 1.0), 1e-12);
    double v_fixed = 0.0, v_vila = 0.0;
    for (double w : fixed.particles().w) v_fixed += w;
    for (double w : vila.particles().w) v_vila += w;
    std::printf("%dD total volume change: constant mass %.3e, ALE mass fluxes %.3e\n", dim, v_fixed / v0 - 1.0,
                v_vila / v0 - 1.0);
    // the Riemann volume fluxes cancel pairwise: the totals differ only by the slightly
    // different states (measured 4.2e-6 in 2D, 6e-7 in 3D, against changes of 1e-5 / 1.2e-4)
    EXPECT_NEAR(v_fixed / v0, v_vila / v0, 2e-5);
    // and the masses do move under the ALE fluxes (the test would not see a no-op)
    double moved = 0.0;
    for (std::size_t i = 0; i < m0.size(); ++i) moved = std::max(moved, std::abs(vila.particles().m[i] / m0[i] - 1.0));
    EXPECT_GT(moved, 1e-6);
  }
}

struct ClosedBoxRun {
  double mass_change;  // relative
  Vec3 momentum_change;
  Vec3 wall_impulse;
  double mass;
  Vec3 solver_impulse;  // Solver::element_impulse() summed over the elements
  double impulse_time, elapsed;
};

// base_config's fluid block in a closed box (perturb() sets the flow).
SimConfig closed_box_config(int dim, bool wall_renormalisation) {
  SimConfig c = base_config(dim, 2);
  c.wall_renormalisation = wall_renormalisation;
  WallSpec w;
  w.name = "box";
  w.min = Vec3::Zero();
  w.max = dim == 2 ? Vec3(0.6, 0.6, 0.0) : Vec3(0.4, 0.4, 0.4);
  c.walls.push_back(w);
  return c;
}

// A perturbed fluid block in a closed box, 40 steps, with the RK3-weighted wall impulse.
ClosedBoxRun run_closed_box(int dim, bool wall_renormalisation) {
  Solver s(closed_box_config(dim, wall_renormalisation));
  perturb(s, dim);
  ImpulseRecorder rec;
  const FluidTotals t0 = s.totals();
  for (int k = 0; k < 40; ++k) s.step(0.0, 1e300, &rec);
  const FluidTotals t1 = s.totals();
  Vec3 solver_impulse = Vec3::Zero();
  for (const Vec3& j : s.element_impulse()) solver_impulse += j;
  return {std::abs(t1.mass - t0.mass) / t0.mass, t1.momentum - t0.momentum, rec.impulse, t0.mass,
          solver_impulse, s.element_impulse_time(), s.time()};
}

TEST(ClosedBoxConservation, FluidMomentumChangeEqualsWallImpulse) {
  for (int dim : {2, 3}) {
    const ClosedBoxRun r = run_closed_box(dim, false);  // the exactly conservative form
    EXPECT_LT(r.mass_change, 1e-12) << "dim " << dim;
    // the fluid hits the walls: the change is far from round-off...
    EXPECT_GT(r.momentum_change.norm(), 1e-3 * r.mass);
    // ...and is balanced exactly by the impulse on the walls (action = reaction)
    EXPECT_LT((r.momentum_change + r.wall_impulse).norm() / r.mass, 1e-12) << "dim " << dim;
    // the solver's own per-element impulse (the mean loads of the output frames) is the same
    EXPECT_LT((r.solver_impulse - r.wall_impulse).norm() / r.mass, 1e-13) << "dim " << dim;
    EXPECT_DOUBLE_EQ(r.impulse_time, r.elapsed);
  }
}

// A step discarded after a blow-up (Solver::restore_step_start) takes its impulse back out
// of the mean loads: the accumulator and its span are those of the step's start.
TEST(ClosedBoxConservation, DiscardedStepLeavesNoElementImpulse) {
  Solver s(closed_box_config(2, true));
  perturb(s, 2);
  for (int k = 0; k < 10; ++k) s.step(0.0, 1e300);
  const std::vector<Vec3> before = s.element_impulse();
  const double span = s.element_impulse_time();
  s.step(0.0, 1e300);
  double moved = 0.0;
  for (std::size_t b = 0; b < before.size(); ++b) moved += (s.element_impulse()[b] - before[b]).norm();
  ASSERT_GT(moved, 0.0);  // the step did load the walls
  s.restore_step_start();
  ASSERT_EQ(s.element_impulse().size(), before.size());
  for (std::size_t b = 0; b < before.size(); ++b)
    EXPECT_EQ(s.element_impulse()[b], before[b]) << "element " << b;
  EXPECT_EQ(s.element_impulse_time(), span);
}

// With the wall renormalisation on (the default), the momentum given to particles beside
// walls is T_i^-1 times the conservative flux and the wall loads use the local pressure,
// so the exchange with the walls is no longer exact. This characterises the gap on a
// violent case (random velocities of 0.3 m/s against the walls, 40 steps): measured
// 7.4 % (2D) and 7.2 % (3D) of the fluid momentum change (3D 6.1 % without
// numerics.free_surface_images, the default since 2026-12-17; 8.0 / 11.3 % before the mirror
// images at the walls' edges, docs/validation.md). The bound, 15 %, is a
// regression guard; the hydrostatic tests check that the loads are right at rest, and
// numerics.wall_renormalisation = false restores the exact exchange (test above).
TEST(ClosedBoxConservation, WallRenormalisationImbalanceIsBounded) {
  for (int dim : {2, 3}) {
    const ClosedBoxRun r = run_closed_box(dim, true);
    EXPECT_LT(r.mass_change, 1e-12) << "dim " << dim;
    const double imbalance = (r.momentum_change + r.wall_impulse).norm() / r.momentum_change.norm();
    std::printf("dim %d: momentum change %.4g, imbalance %.4g of it\n", dim,
                r.momentum_change.norm(), imbalance);
    EXPECT_LT(imbalance, 0.15) << "dim " << dim;
  }
}

TEST(FluidTotals, ParticleMassSpreadRelativeToTheMean) {
  Solver s(base_config(2, 2));
  Particles& P = s.particles();
  const FluidTotals lattice = s.totals();
  EXPECT_LT(lattice.mass_std_over_mean, 1e-12);  // a free block: every particle rho0 dx^2
  EXPECT_NEAR(lattice.mass_min_over_mean, 1.0, 1e-12);
  // half the particles at 1.5 m, half at 0.5 m: mean m, std 0.5 m, min 0.5, max 1.5
  const double m = P.m[0];
  const std::size_t n = P.size() - P.size() % 2;
  P.resize(n);
  for (std::size_t i = 0; i < n; ++i) P.m[i] = (i % 2 ? 1.5 : 0.5) * m;
  const FluidTotals t = s.totals();
  EXPECT_EQ(t.particles, static_cast<double>(n));
  EXPECT_NEAR(t.mass_std_over_mean, 0.5, 1e-12);
  EXPECT_NEAR(t.mass_min_over_mean, 0.5, 1e-12);
  EXPECT_NEAR(t.mass_max_over_mean, 1.5, 1e-12);
}
