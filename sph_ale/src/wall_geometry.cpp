#include "sph_ale/wall_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace sph_ale {
namespace {
int divisions(double length, double dx) {
  return std::max(1, static_cast<int>(std::lround(length / dx)));
}

}  // namespace

void add_rectangle(SurfaceElements& el, int owner, const Vec3& origin, const Vec3& e1,
                   const Vec3& e2, const Vec3& normal, double dx, const Vec3& velocity) {
  const int n1 = divisions(e1.norm(), dx);
  const int n2 = divisions(e2.norm(), dx);
  const double a = e1.norm() * e2.norm() / (n1 * n2);
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j)
      el.add(origin + (i + 0.5) / n1 * e1 + (j + 0.5) / n2 * e2, normal, a, velocity, owner);
}

void add_segment(SurfaceElements& el, int owner, const Vec3& a, const Vec3& b,
                 const Vec3& normal, double dx, const Vec3& velocity) {
  const Vec3 t = b - a;
  const int n = divisions(t.norm(), dx);
  const double len = t.norm() / n;
  for (int k = 0; k < n; ++k) el.add(a + (k + 0.5) / n * t, normal, len, velocity, owner);
}

void add_box(SurfaceElements& el, int owner, int dimension, const Vec3& lo, const Vec3& hi,
             bool fluid_inside, const std::vector<bool>& open_faces, double dx,
             const Vec3& velocity) {
  const double s = fluid_inside ? 1.0 : -1.0;
  auto open = [&](int f) { return !open_faces.empty() && open_faces[f]; };
  if (dimension == 2) {
    const Vec3 p00(lo.x(), lo.y(), 0), p10(hi.x(), lo.y(), 0), p01(lo.x(), hi.y(), 0),
        p11(hi.x(), hi.y(), 0);
    if (!open(0)) add_segment(el, owner, p00, p01, s * Vec3::UnitX(), dx, velocity);
    if (!open(1)) add_segment(el, owner, p10, p11, -s * Vec3::UnitX(), dx, velocity);
    if (!open(2)) add_segment(el, owner, p00, p10, s * Vec3::UnitY(), dx, velocity);
    if (!open(3)) add_segment(el, owner, p01, p11, -s * Vec3::UnitY(), dx, velocity);
    return;
  }
  const Vec3 d = hi - lo;
  const Vec3 ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
  if (!open(0)) add_rectangle(el, owner, lo, ey, ez, s * Vec3::UnitX(), dx, velocity);
  if (!open(1)) add_rectangle(el, owner, lo + ex, ey, ez, -s * Vec3::UnitX(), dx, velocity);
  if (!open(2)) add_rectangle(el, owner, lo, ex, ez, s * Vec3::UnitY(), dx, velocity);
  if (!open(3)) add_rectangle(el, owner, lo + ey, ex, ez, -s * Vec3::UnitY(), dx, velocity);
  if (!open(4)) add_rectangle(el, owner, lo, ex, ey, s * Vec3::UnitZ(), dx, velocity);
  if (!open(5)) add_rectangle(el, owner, lo + ez, ex, ey, -s * Vec3::UnitZ(), dx, velocity);
}

void add_polygon(SurfaceElements& el, int owner, const std::vector<Vec3>& points,
                 bool fluid_inside, double dx, const Vec3& velocity) {
  const std::size_t n = points.size();
  double area2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = points[k];
    const Vec3& b = points[(k + 1) % n];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  const double orient = area2 > 0 ? 1.0 : -1.0;  // +1 counter-clockwise
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = points[k];
    const Vec3& b = points[(k + 1) % n];
    const Vec3 t = (b - a).normalized();
    Vec3 outward = orient * Vec3(t.y(), -t.x(), 0.0);
    add_segment(el, owner, a, b, fluid_inside ? -outward : outward, dx, velocity);
  }
}

std::vector<std::array<double, 2>> triangle_element_centres(const std::array<Vec3, 3>& tri, double dx) {
  const Vec3 e1 = tri[1] - tri[0], e2 = tri[2] - tri[0];
  const double longest = std::max({e1.norm(), e2.norm(), (tri[2] - tri[1]).norm()});
  const int k = std::max(1, static_cast<int>(std::ceil(longest / dx - 1e-9)));
  std::vector<std::array<double, 2>> st;
  st.reserve(static_cast<std::size_t>(k) * k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; i + j < k; ++j) {
      st.push_back({(i + 1.0 / 3.0) / k, (j + 1.0 / 3.0) / k});  // upright triangle
      if (i + j < k - 1) st.push_back({(i + 2.0 / 3.0) / k, (j + 2.0 / 3.0) / k});
    }
  return st;
}

void add_triangle_mesh(SurfaceElements& el, int owner, const TriangleMesh& mesh,
                       bool fluid_inside, double dx, const Vec3& velocity) {
  for (const auto& tri : mesh.triangles) {
    const Vec3 e1 = tri[1] - tri[0], e2 = tri[2] - tri[0];
    Vec3 normal = e1.cross(e2).normalized();
    if (fluid_inside) normal = -normal;
    const auto centres = triangle_element_centres(tri, dx);
    const double a = 0.5 * e1.cross(e2).norm() / double(centres.size());
    for (const auto& c : centres) el.add(tri[0] + c[0] * e1 + c[1] * e2, normal, a, velocity, owner);
  }
}

}  // namespace sph_ale
