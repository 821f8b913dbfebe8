#include "coupling/prescribed_meshes.hpp"

#include <algorithm>
#include <stdexcept>

#include "sph_ale/wall_geometry.hpp"

namespace coupling {

using sph_ale::Vec3;

std::size_t PrescribedMeshes::add(sph_ale::SurfaceElements& elements, const std::string& name,
                                  const std::vector<Triangle>& triangles, double dx) {
  Mesh m;
  m.owner = elements.add_owner(name);
  m.first = elements.size();
  m.start = m.end = triangles;
  m.tri_first.push_back(0);
  for (std::size_t k = 0; k < triangles.size(); ++k) {
    const Triangle& tri = triangles[k];
    const Vec3 e1 = tri[1] - tri[0], e2 = tri[2] - tri[0];
    const auto centres = sph_ale::triangle_element_centres(tri, dx);
    const double a = 0.5 * e1.cross(e2).norm() / double(centres.size());
    for (const auto& c : centres) {
      m.elements.push_back({k, c[0], c[1]});
      elements.add(tri[0] + c[0] * e1 + c[1] * e2, e1.cross(e2), a, Vec3::Zero(), m.owner);
    }
    m.tri_first.push_back(m.elements.size());
  }
  meshes_.push_back(std::move(m));
  return meshes_.size() - 1;
}

void PrescribedMeshes::begin_interval(double t0, double t1, std::size_t mesh, const std::vector<Triangle>& end,
                                      sph_ale::SurfaceElements& elements) {
  Mesh& m = meshes_.at(mesh);
  if (end.size() != m.start.size())
    throw std::invalid_argument("mesh '" + elements.owner_names[m.owner] + "' has " +
                                std::to_string(end.size()) + " triangles now, " +
                                std::to_string(m.start.size()) + " before");
  if (!(t1 > t0)) throw std::invalid_argument("mesh interval must have t1 > t0");
  m.start = m.end;
  m.end = end;
  m.t0 = t0;
  m.t1 = t1;
  m.moving = true;
  place(m, t0, elements);
}

void PrescribedMeshes::place(Mesh& m, double t, sph_ale::SurfaceElements& el) const {
  if (!m.moving) return;
  const double T = m.t1 - m.t0;
  const double f = std::clamp((t - m.t0) / T, 0.0, 1.0);
  for (std::size_t k = 0; k < m.start.size(); ++k) {
    Triangle now, vel;
    for (int v = 0; v < 3; ++v) {
      vel[v] = (m.end[k][v] - m.start[k][v]) / T;
      now[v] = m.start[k][v] + f * (m.end[k][v] - m.start[k][v]);
    }
    const Vec3 c = (now[1] - now[0]).cross(now[2] - now[0]);
    const Vec3 normal = c.normalized();
    const std::size_t first = m.tri_first[k], count = m.tri_first[k + 1] - first;
    const double area = 0.5 * c.norm() / double(count);
    for (std::size_t j = first; j < first + count; ++j) {
      const Element& q = m.elements[j];
      const std::size_t e = m.first + j;
      el.x[e] = now[0] + q.s * (now[1] - now[0]) + q.t * (now[2] - now[0]);
      el.u[e] = vel[0] + q.s * (vel[1] - vel[0]) + q.t * (vel[2] - vel[0]);
      el.n[e] = normal;
      el.area[e] = area;
    }
  }
}

std::vector<Vec3> PrescribedMeshes::triangle_loads(std::size_t mesh, const sph_ale::SurfaceElements& el) const {
  return triangle_sums(mesh, el.force);
}

std::vector<Vec3> PrescribedMeshes::triangle_sums(std::size_t mesh, const std::vector<Vec3>& per_element) const {
  const Mesh& m = meshes_.at(mesh);
  std::vector<Vec3> f(m.start.size(), Vec3::Zero());
  for (std::size_t j = 0; j < m.elements.size(); ++j) f[m.elements[j].triangle] += per_element.at(m.first + j);
  return f;
}

void PrescribedMeshes::set_stage(double t, int stage, sph_ale::SurfaceElements& elements) {
  if (stage == 0) step_t_ = t;
  for (Mesh& m : meshes_) place(m, t, elements);
}

void PrescribedMeshes::end_step(double t, double, sph_ale::SurfaceElements& elements) {
  for (Mesh& m : meshes_) place(m, t, elements);
}

void PrescribedMeshes::restore_step_start(sph_ale::SurfaceElements& elements) {
  for (Mesh& m : meshes_) place(m, step_t_, elements);
}

double PrescribedMeshes::max_element_speed() const {
  double v = 0.0;
  for (const Mesh& m : meshes_) {
    if (!m.moving) continue;
    const double T = m.t1 - m.t0;
    for (std::size_t k = 0; k < m.start.size(); ++k)
      for (int q = 0; q < 3; ++q) v = std::max(v, (m.end[k][q] - m.start[k][q]).norm() / T);
  }
  return v;
}

}  // namespace coupling
