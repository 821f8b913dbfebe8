#include "sph_ale/solid_regions.hpp"

#include <algorithm>
#include <cmath>

namespace sph_ale {

void SolidRegions::add_box(const Vec3& min, const Vec3& max, int dimension) {
  boxes_.push_back({min, max, dimension});
}

void SolidRegions::add_polygon(const std::vector<Vec3>& points) { polygons_.push_back(points); }

SolidRegions::Mesh SolidRegions::make_mesh(const std::vector<std::array<Vec3, 3>>& triangles) {
  Mesh m{triangles, triangles[0][0], triangles[0][0]};
  for (const auto& t : triangles)
    for (const Vec3& v : t) {
      m.lo = m.lo.cwiseMin(v);
      m.hi = m.hi.cwiseMax(v);
    }
  return m;
}

void SolidRegions::add_closed_mesh(const std::vector<std::array<Vec3, 3>>& triangles) {
  if (triangles.empty()) return;
  meshes_.push_back(make_mesh(triangles));
}

void SolidRegions::add_open_mesh(const std::vector<std::array<Vec3, 3>>& triangles, double reach) {
  if (triangles.empty()) return;
  Mesh m = make_mesh(triangles);
  m.reach = reach;
  m.closed = false;
  meshes_.push_back(std::move(m));
}

namespace {

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

// Does the ray p + s r (s > 0) cross the triangle? (Moller-Trumbore)
bool ray_crosses(const Vec3& p, const Vec3& r, const std::array<Vec3, 3>& t) {
  const Vec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
  const Vec3 q = r.cross(e2);
  const double det = e1.dot(q);
  if (std::abs(det) < 1e-300) return false;
  const Vec3 s = p - t[0];
  const double u = s.dot(q) / det;
  if (u < 0.0 || u > 1.0) return false;
  const Vec3 w = s.cross(e1);
  const double v = r.dot(w) / det;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(w) / det > 0.0;
}

// The projection of p onto the triangle's plane, if it falls inside the triangle.
bool projects_inside(const Vec3& p, const std::array<Vec3, 3>& t, const Vec3& n, double a2, Vec3& q) {
  q = p - n * (n.dot(p - t[0]) / a2);
  for (int e = 0; e < 3; ++e)
    if ((t[(e + 1) % 3] - t[e]).cross(q - t[e]).dot(n) < 0.0) return false;
  return true;
}

}  // namespace

double distance_to_triangle(const Vec3& p, const std::array<Vec3, 3>& t) {
  const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
  const double a2 = n.squaredNorm();
  Vec3 q;
  if (a2 > 0.0 && projects_inside(p, t, n, a2, q)) return (p - q).norm();
  return std::min({distance_to_segment(p, t[0], t[1]), distance_to_segment(p, t[1], t[2]),
                   distance_to_segment(p, t[2], t[0])});
}

bool SolidRegions::contains(const Vec3& p, double margin) const {
  for (const Box& b : boxes_) {
    bool in = true;
    for (int d = 0; d < b.dimension && in; ++d) in = p[d] > b.min[d] - margin && p[d] < b.max[d] + margin;
    if (in) return true;
  }
  for (const auto& poly : polygons_) {
    bool in = false;  // crossing number of a ray along +x
    const std::size_t n = poly.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vec3& a = poly[i];
      const Vec3& b = poly[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
        in = !in;
      if (distance_to_segment(p, a, b) < margin) return true;
    }
    if (in) return true;
  }
  // skewed so that it meets no edge or vertex of an axis-aligned mesh on a lattice
  const Vec3 ray = Vec3(0.5773, 0.6314, 0.5180).normalized();
  for (const Mesh& m : meshes_) {
    const double pad = std::max(margin, m.reach);
    if ((p.array() < m.lo.array() - pad).any() || (p.array() > m.hi.array() + pad).any()) continue;
    if (!m.closed) {
      if (behind_nearest_facet(m, p, margin)) return true;
      continue;
    }
    int crossings = 0;
    for (const auto& t : m.triangles) {
      if (distance_to_triangle(p, t) < margin) return true;
      crossings += ray_crosses(p, ray, t);
    }
    if (crossings % 2 == 1) return true;
  }
  return false;
}

bool SolidRegions::behind_nearest_facet(const Mesh& m, const Vec3& p, double margin) {
  double nearest = m.reach;
  bool behind = false;
  for (const auto& t : m.triangles) {
    const double dist = distance_to_triangle(p, t);
    if (dist < margin) return true;
    if (dist >= nearest) continue;
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
    const double a2 = n.squaredNorm();
    Vec3 q;
    if (!(a2 > 0.0) || !projects_inside(p, t, n, a2, q)) continue;  // nearest on an edge: no side
    nearest = dist;
    behind = n.dot(p - t[0]) < 0.0;
  }
  return behind;
}

}  // namespace sph_ale
