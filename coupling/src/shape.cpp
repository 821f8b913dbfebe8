#include "coupling/shape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sph_ale/surface_elements.hpp"
#include "sph_ale/wall_geometry.hpp"

namespace coupling {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::vector<SurfacePatch> patches_of(const sph_ale::SurfaceElements& e) {
  std::vector<SurfacePatch> out;
  out.reserve(e.size());
  for (std::size_t b = 0; b < e.size(); ++b) out.push_back({e.x[b], e.n[b], e.area[b]});
  return out;
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b, Vec3& closest) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  closest = a + t * ab;
  return (p - closest).norm();
}

}  // namespace

// Circle (2D) or sphere (3D): one contact point, the centre, with the radius.
Shape round_shape(Shape::Kind kind, int dimension, double radius, double measure,
                  double inertia_over_mr2);

Shape Shape::circle(double radius) {
  return round_shape(Kind::Circle, 2, radius, std::numbers::pi * radius * radius, 0.5);
}

Shape Shape::sphere(double radius) {
  return round_shape(Kind::Sphere, 3, radius, 4.0 / 3.0 * std::numbers::pi * radius * radius * radius, 0.4);
}

Shape round_shape(Shape::Kind kind, int dimension, double radius, double measure,
                  double inertia_over_mr2) {
  if (!(radius > 0.0)) throw std::invalid_argument("radius " + num(radius) + " must be > 0");
  Shape s;
  s.kind_ = kind;
  s.dimension_ = dimension;
  s.radius_ = radius;
  s.points_ = {Vec3::Zero()};
  s.measure_ = measure;
  s.inertia_ = Mat3::Identity() * (inertia_over_mr2 * measure * radius * radius);
  s.bounding_radius_ = radius;
  s.min_extent_ = 2.0 * radius;
  return s;
}

Shape Shape::box(int dimension, const Vec3& edges) {
  for (int d = 0; d < dimension; ++d)
    if (!(edges[d] > 0.0)) throw std::invalid_argument("box edge " + num(edges[d]) + " must be > 0");
  if (dimension == 2) {
    const double a = 0.5 * edges.x(), b = 0.5 * edges.y();
    return polygon({Vec3(-a, -b, 0), Vec3(a, -b, 0), Vec3(a, b, 0), Vec3(-a, b, 0)}).first;
  }
  Shape s;
  s.kind_ = Kind::Box;
  s.dimension_ = 3;
  s.half_ = 0.5 * edges;
  const Vec3 h = s.half_;
  for (int k = 0; k < 8; ++k)
    s.points_.push_back(Vec3((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z()));
  s.measure_ = edges.x() * edges.y() * edges.z();
  const Vec3 e2 = edges.cwiseProduct(edges);
  s.inertia_ = (s.measure_ / 12.0) * Vec3(e2.y() + e2.z(), e2.x() + e2.z(), e2.x() + e2.y()).asDiagonal();
  s.bounding_radius_ = h.norm();
  s.min_extent_ = edges.minCoeff();
  return s;
}

std::pair<Shape, Vec3> Shape::polygon(const std::vector<Vec3>& world) {
  const std::size_t n = world.size();
  if (n < 3) throw std::invalid_argument("a polygon needs at least 3 points, got " + std::to_string(n));
  double a2 = 0.0;
  Vec3 c = Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& p = world[k];
    const Vec3& q = world[(k + 1) % n];
    const double cr = p.x() * q.y() - q.x() * p.y();
    a2 += cr;
    c += cr * (p + q);
  }
  if (!(std::abs(a2) > 1e-14)) throw std::invalid_argument("polygon has zero area");
  c /= 3.0 * a2;
  c.z() = 0.0;
  Shape s;
  s.kind_ = Kind::Polygon;
  s.dimension_ = 2;
  for (const Vec3& p : world) s.points_.push_back(Vec3(p.x() - c.x(), p.y() - c.y(), 0.0));
  if (a2 < 0) std::reverse(s.points_.begin(), s.points_.end());  // counter-clockwise
  double izz = 0.0, area2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& p = s.points_[k];
    const Vec3& q = s.points_[(k + 1) % n];
    const double cr = p.x() * q.y() - q.x() * p.y();
    area2 += cr;
    izz += cr * (p.x() * p.x() + p.x() * q.x() + q.x() * q.x() + p.y() * p.y() + p.y() * q.y() + q.y() * q.y());
  }
  s.measure_ = 0.5 * area2;
  s.inertia_ = Mat3::Identity() * (izz / 12.0);  // about the centroid (origin)
  double rmax = 0.0;
  for (const Vec3& p : s.points_) rmax = std::max(rmax, p.norm());
  s.bounding_radius_ = rmax;
  // smallest width over the edge directions (exact for convex polygons)
  double width = 1e300;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 t = (s.points_[(k + 1) % n] - s.points_[k]).normalized();
    const Vec3 nrm(t.y(), -t.x(), 0.0);
    double lo = 1e300, hi = -1e300;
    for (const Vec3& p : s.points_) { lo = std::min(lo, p.dot(nrm)); hi = std::max(hi, p.dot(nrm)); }
    width = std::min(width, hi - lo);
  }
  s.min_extent_ = width;
  return {s, c};
}

std::pair<Shape, Vec3> Shape::mesh(const sph_ale::TriangleMesh& world) {
  if (world.triangles.empty()) throw std::invalid_argument("mesh has no triangles");
  if (!world.is_closed()) throw std::invalid_argument("mesh is not closed (every edge must join two triangles)");
  const double vol = world.signed_volume();
  if (!(vol > 0.0))
    throw std::invalid_argument(vol < 0.0 ? "mesh is inside out (facet normals point inwards, signed volume " + num(vol) + ")"
                                          : "mesh encloses no volume");
  // volume, centroid and second moment about the origin, by tetrahedra (0, a, b, c)
  double V = 0.0;
  Vec3 m1 = Vec3::Zero();
  Mat3 C = Mat3::Zero();
  Mat3 canonical;
  canonical << 2, 1, 1, 1, 2, 1, 1, 1, 2;
  canonical /= 120.0;
  for (const auto& t : world.triangles) {
    Mat3 A;
    A.col(0) = t[0]; A.col(1) = t[1]; A.col(2) = t[2];
    const double det = A.determinant();
    V += det / 6.0;
    m1 += det / 24.0 * (t[0] + t[1] + t[2]);
    C += det * A * canonical * A.transpose();
  }
  const Vec3 c = m1 / V;
  C -= V * c * c.transpose();
  Shape s;
  s.kind_ = Kind::Mesh;
  s.dimension_ = 3;
  s.measure_ = V;
  s.inertia_ = C.trace() * Mat3::Identity() - C;
  double rmax = 0.0;
  for (auto t : world.triangles) {
    for (Vec3& v : t) { v -= c; rmax = std::max(rmax, v.norm()); }
    s.mesh_.triangles.push_back(t);
    s.face_n_.push_back((t[1] - t[0]).cross(t[2] - t[0]).normalized());
    for (const Vec3& v : t)
      if (std::none_of(s.points_.begin(), s.points_.end(), [&](const Vec3& p) { return (p - v).norm() < 1e-12; }))
        s.points_.push_back(v);
  }
  s.bounding_radius_ = rmax;
  // thickness: smallest extent along the face normals (exact for convex meshes)
  double width = 1e300;
  for (const Vec3& nrm : s.face_n_) {
    double lo = 1e300, hi = -1e300;
    for (const Vec3& p : s.points_) { lo = std::min(lo, p.dot(nrm)); hi = std::max(hi, p.dot(nrm)); }
    width = std::min(width, hi - lo);
  }
  s.min_extent_ = width;
  return {s, c};
}

std::vector<SurfacePatch> Shape::surface(double dx) const {
  sph_ale::SurfaceElements e;
  const Vec3 zero = Vec3::Zero();
  switch (kind_) {
    case Kind::Circle: {
      const int n = std::max(8, static_cast<int>(std::ceil(2.0 * std::numbers::pi * radius_ / dx)));
      const double len = 2.0 * std::numbers::pi * radius_ / n;
      std::vector<SurfacePatch> out;
      for (int k = 0; k < n; ++k) {
        const double a = 2.0 * std::numbers::pi * (k + 0.5) / n;
        const Vec3 nrm(std::cos(a), std::sin(a), 0.0);
        out.push_back({radius_ * nrm, nrm, len});
      }
      return out;
    }
    case Kind::Sphere: {
      // Fibonacci lattice: N nearly equal areas 4 pi r^2 / N of side about dx
      const double area = 4.0 * std::numbers::pi * radius_ * radius_;
      const int n = std::max(20, static_cast<int>(std::ceil(area / (dx * dx))));
      const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
      std::vector<SurfacePatch> out;
      for (int k = 0; k < n; ++k) {
        const double z = 1.0 - 2.0 * (k + 0.5) / n;
        const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        const Vec3 nrm(r * std::cos(golden * k), r * std::sin(golden * k), z);
        out.push_back({radius_ * nrm, nrm, area / n});
      }
      return out;
    }
    case Kind::Polygon:
      sph_ale::add_polygon(e, 0, points_, false, dx, zero);
      return patches_of(e);
    case Kind::Box:
      sph_ale::add_box(e, 0, 3, -half_, half_, false, {}, dx, zero);
      return patches_of(e);
    case Kind::Mesh:
      sph_ale::add_triangle_mesh(e, 0, mesh_, false, dx, zero);
      return patches_of(e);
  }
  return {};
}

std::pair<double, Vec3> Shape::signed_distance(const Vec3& p) const {
  switch (kind_) {
    case Kind::Circle:
    case Kind::Sphere: {
      Vec3 q = p;
      if (kind_ == Kind::Circle) q.z() = 0.0;
      const double r = q.norm();
      return {r - radius_, r > 0 ? Vec3(q / r) : Vec3(Vec3::UnitY())};
    }
    case Kind::Box: {
      const Vec3 q = p.cwiseAbs() - half_;
      const Vec3 sgn(p.x() < 0 ? -1 : 1, p.y() < 0 ? -1 : 1, p.z() < 0 ? -1 : 1);
      const Vec3 out = q.cwiseMax(0.0);
      if (out.norm() > 0.0) return {out.norm(), sgn.cwiseProduct(out).normalized()};
      int axis = 0;
      q.maxCoeff(&axis);
      Vec3 nrm = Vec3::Zero();
      nrm[axis] = sgn[axis];
      return {q[axis], nrm};
    }
    case Kind::Polygon: {
      const std::size_t n = points_.size();
      double best = 1e300;
      Vec3 closest = Vec3::Zero(), edge_n = Vec3::UnitY();
      bool inside = false;
      const Vec3 q(p.x(), p.y(), 0.0);
      for (std::size_t k = 0, j = n - 1; k < n; j = k++) {
        const Vec3& a = points_[j];
        const Vec3& b = points_[k];
        if (((a.y() > q.y()) != (b.y() > q.y())) &&
            (q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()))
          inside = !inside;
        Vec3 c;
        const double d = segment_distance(q, a, b, c);
        if (d < best) {
          best = d;
          closest = c;
          const Vec3 t = (b - a).normalized();
          edge_n = Vec3(t.y(), -t.x(), 0.0);  // outward for counter-clockwise order
        }
      }
      Vec3 nrm = best > 1e-14 ? Vec3((inside ? closest - q : q - closest) / best) : edge_n;
      return {inside ? -best : best, nrm};
    }
    case Kind::Mesh: {
      double best = -1e300;
      Vec3 nrm = Vec3::UnitZ();
      for (std::size_t f = 0; f < face_n_.size(); ++f) {
        const double d = (p - mesh_.triangles[f][0]).dot(face_n_[f]);
        if (d > best) { best = d; nrm = face_n_[f]; }
      }
      return {best, nrm};
    }
  }
  return {1e300, Vec3::UnitZ()};
}

}  // namespace coupling
