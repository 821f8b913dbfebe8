// The fluid-solid exchange (DESIGN.md §3-4): body kinematics in, element loads and
// per-body force and torque out. Knows nothing of how bodies move (rigid_body.hpp here,
// LIGGGHTS atoms in the fix):
//   place():  x_b = x + R p_b,  n_b = R n_b0,  u_b = v + omega x (x_b - x)   (paper eq. 12)
//   loads():  F = sum_b F_b,    T = sum_b (x_b - x) x F_b                   (eq. 5, 11)
// where F_b = -s_b P_b n_b are the element loads the fluid solver computed.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "coupling/shape.hpp"
#include "sph_ale/surface_elements.hpp"
#include <Eigen/Geometry>

namespace coupling {

struct Kinematics {
  Vec3 x = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 v = Vec3::Zero();
  Vec3 omega = Vec3::Zero();
};

struct BodyLoad {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

class BodySurfaces {
 public:
  // Appends the body's elements (body coordinates) to `elements` as a new owner; returns
  // the body's index here.
  std::size_t add(sph_ale::SurfaceElements& elements, const std::string& name,
                  std::vector<SurfacePatch> patches, const Kinematics& k);

  void place(std::size_t body, const Kinematics& k, sph_ale::SurfaceElements& elements) const;
  // Gives the body's elements their areas again (after they were set to zero).
  void restore_areas(std::size_t body, sph_ale::SurfaceElements& elements) const;
  BodyLoad load(std::size_t body, const Vec3& centre, const sph_ale::SurfaceElements& elements) const;

  std::size_t size() const { return ranges_.size(); }
  std::size_t first_element(std::size_t body) const { return ranges_[body].first; }
  std::size_t element_count(std::size_t body) const { return ranges_[body].count; }
  int owner(std::size_t body) const { return ranges_[body].owner; }
  // True for elements that belong to no body here (walls).
  bool is_body_element(std::size_t element) const;

 private:
  struct Range {
    std::size_t first = 0, count = 0;
    int owner = 0;
    std::vector<SurfacePatch> patches;
  };
  std::vector<Range> ranges_;
};

}  // namespace coupling
