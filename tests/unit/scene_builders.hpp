// Test helper: the small scenes several unit tests build (a block of fluid in free space,
// a closed 2D tank), so that each test states only what differs.
#pragma once
#include <string>

#include "sph_ale/config.hpp"

namespace test_scenes {

// A block of fluid from the origin to `block_max` at rest in free space: no gravity, no
// walls, c0 = 20 m/s, uniform pressure (not hydrostatic); the domain [-1, 2] on every
// axis (z = 0 in 2D).
inline sph_ale::SimConfig free_block(int dimension, double dx, const sph_ale::Vec3& block_max) {
  sph_ale::SimConfig c;
  c.dimension = dimension;
  c.dx = dx;
  c.c0 = 20.0;
  c.gravity = sph_ale::Vec3::Zero();
  c.domain_min = sph_ale::Vec3::Constant(-1.0);
  c.domain_max = sph_ale::Vec3::Constant(2.0);
  if (dimension == 2) c.domain_min.z() = c.domain_max.z() = 0.0;
  sph_ale::FluidBlockSpec b;
  b.min = sph_ale::Vec3::Zero();
  b.max = block_max;
  b.hydrostatic = false;
  c.blocks.push_back(b);
  return c;
}

// A 2D box wall named "tank" from the origin to `tank_max`, water (under gravity) from the
// origin to `water_max`, c0 = 20 m/s, the exactly conservative boundary form (wall
// renormalisation off), the domain 0.1 m beyond the tank below and to the left.
inline sph_ale::SimConfig closed_tank_2d(double dx, const sph_ale::Vec3& water_max, const sph_ale::Vec3& tank_max,
                                         const sph_ale::Vec3& domain_max) {
  sph_ale::SimConfig c;
  c.dimension = 2;
  c.dx = dx;
  c.c0 = 20.0;
  c.wall_renormalisation = false;
  c.domain_min = sph_ale::Vec3(-0.1, -0.1, 0.0);
  c.domain_max = domain_max;
  sph_ale::FluidBlockSpec fb;
  fb.min = sph_ale::Vec3::Zero();
  fb.max = water_max;
  c.blocks.push_back(fb);
  sph_ale::WallSpec w;
  w.name = "tank";
  w.min = sph_ale::Vec3::Zero();
  w.max = tank_max;
  c.walls.push_back(w);
  return c;
}

}  // namespace test_scenes
