#include "coupling/body_surfaces.hpp"

#include <stdexcept>

namespace coupling {

std::size_t BodySurfaces::add(sph_ale::SurfaceElements& e, const std::string& name,
                              std::vector<SurfacePatch> patches, const Kinematics& k) {
  if (!ranges_.empty() && ranges_.back().first + ranges_.back().count != e.size())
    throw std::logic_error("body elements must be appended after all walls, contiguously");
  Range r;
  r.owner = e.add_owner(name, /*is_body=*/true);
  r.first = e.size();
  r.count = patches.size();
  for (const SurfacePatch& p : patches) e.add(Vec3::Zero(), p.n, p.area, Vec3::Zero(), r.owner);
  r.patches = std::move(patches);
  ranges_.push_back(std::move(r));
  place(ranges_.size() - 1, k, e);
  return ranges_.size() - 1;
}

void BodySurfaces::place(std::size_t body, const Kinematics& k, sph_ale::SurfaceElements& e) const {
  const Range& r = ranges_[body];
  const Mat3 R = k.q.toRotationMatrix();
  for (std::size_t j = 0; j < r.count; ++j) {
    const std::size_t b = r.first + j;
    const Vec3 arm = R * r.patches[j].x;
    e.x[b] = k.x + arm;
    e.n[b] = R * r.patches[j].n;
    e.u[b] = k.v + k.omega.cross(arm);
  }
}

void BodySurfaces::restore_areas(std::size_t body, sph_ale::SurfaceElements& e) const {
  const Range& r = ranges_[body];
  for (std::size_t j = 0; j < r.count; ++j) e.area[r.first + j] = r.patches[j].area;
}

BodyLoad BodySurfaces::load(std::size_t body, const Vec3& centre, const sph_ale::SurfaceElements& e) const {
  const Range& r = ranges_[body];
  BodyLoad l;
  for (std::size_t b = r.first; b < r.first + r.count; ++b) {
    l.force += e.force[b];
    l.torque += (e.x[b] - centre).cross(e.force[b]);
  }
  return l;
}

bool BodySurfaces::is_body_element(std::size_t element) const {
  return !ranges_.empty() && element >= ranges_.front().first;
}

}  // namespace coupling
