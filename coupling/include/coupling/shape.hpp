// Rigid-body shapes in body coordinates (origin at the centre of mass), with what the
// coupling needs from them: mass properties, the surface elements the fluid sees, the
// contact points of the hard-sphere model and a signed distance for body-body contacts.
//   2D: circle, polygon (any simple polygon; contacts treat it as convex)
//   3D: sphere, box, closed triangle mesh (STL; contacts treat it as convex)
// Mass properties (per unit density), about the centre of mass:
//   circle  A = pi r^2,          I_zz = A r^2 / 2
//   polygon A = 1/2 sum (x_i y_j - x_j y_i),  I_zz = 1/12 sum c_ij (x_i^2 + x_i x_j + x_j^2
//           + y_i^2 + y_i y_j + y_j^2) - A |x_c|^2   (c_ij the cross product of edge ij)
//   sphere  V = 4/3 pi r^3,      I = 2/5 V r^2
//   box     V = abc (edges),     I_xx = V (b^2 + c^2) / 12, ...
//   mesh    sum over tetrahedra (0, a, b, c): V = a.(b x c)/6, second moment
//           C = det[a b c]/120 A (1 + 1 1^T) A^T, A = [a b c]; I = tr(C) 1 - C (Tonon 2004)
// In 2D the inertia tensor is I_zz times the identity (only rotation about z is free).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "sph_ale/stl_reader.hpp"
#include "sph_ale/vec.hpp"

namespace coupling {

using sph_ale::Mat3;
using sph_ale::Vec3;

// One surface element in body coordinates: centre, outward unit normal, area (2D: length).
struct SurfacePatch {
  Vec3 x, n;
  double area;
};

class Shape {
 public:
  enum class Kind { Circle, Polygon, Sphere, Box, Mesh };

  // Constructors return the shape and, for shapes given in world coordinates (polygon,
  // mesh), the world position of their centre of mass. Throw std::invalid_argument with
  // a one-line message on degenerate input.
  static Shape circle(double radius);
  static Shape sphere(double radius);
  static Shape box(int dimension, const Vec3& edges);  // 2D: a rectangle polygon
  static std::pair<Shape, Vec3> polygon(const std::vector<Vec3>& world_points);
  static std::pair<Shape, Vec3> mesh(const sph_ale::TriangleMesh& world_mesh);

  Kind kind() const { return kind_; }
  int dimension() const { return dimension_; }
  double measure() const { return measure_; }              // area (2D) or volume (3D)
  const Mat3& inertia_per_density() const { return inertia_; }
  double bounding_radius() const { return bounding_radius_; }
  // Smallest extent across the shape (diameter, shortest edge, ...), for the "body
  // smaller than two dx" check.
  double min_extent() const { return min_extent_; }

  // Surface elements of size about dx with outward normals.
  std::vector<SurfacePatch> surface(double dx) const;

  // Contact points in body coordinates, each with a radius: a round shape is its centre
  // with the radius, a polygon or mesh its vertices with radius 0.
  const std::vector<Vec3>& contact_points() const { return points_; }
  double contact_radius() const { return radius_; }
  bool round() const { return kind_ == Kind::Circle || kind_ == Kind::Sphere; }

  // Signed distance from a point (body coordinates) to the surface, negative inside, and
  // the outward unit normal at the nearest surface point. Exact for circles, spheres,
  // boxes and polygons; for meshes the largest face-plane distance (exact inside a
  // convex mesh, a lower bound outside).
  std::pair<double, Vec3> signed_distance(const Vec3& p) const;

 private:
  friend Shape round_shape(Kind, int, double, double, double);
  Kind kind_ = Kind::Circle;
  int dimension_ = 2;
  double radius_ = 0.0;        // circle, sphere
  Vec3 half_ = Vec3::Zero();   // box half edges
  std::vector<Vec3> points_;   // contact points (vertices, or the centre)
  sph_ale::TriangleMesh mesh_; // mesh in body coordinates
  std::vector<Vec3> face_n_;   // mesh face normals
  double measure_ = 0.0;
  Mat3 inertia_ = Mat3::Zero();
  double bounding_radius_ = 0.0;
  double min_extent_ = 0.0;
};

}  // namespace coupling
