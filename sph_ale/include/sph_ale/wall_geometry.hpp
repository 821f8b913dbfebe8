// Discretisation of wall shapes into surface elements of size about dx (DESIGN.md §3):
// segments in 2D, rectangles and sub-divided triangles in 3D. Normals point into the fluid.
#pragma once
#include <array>
#include <vector>

#include "sph_ale/stl_reader.hpp"
#include "sph_ale/surface_elements.hpp"

namespace sph_ale {

// Straight segment a -> b in the x-y plane, elements of length <= about dx.
void add_segment(SurfaceElements& el, int owner, const Vec3& a, const Vec3& b,
                 const Vec3& normal, double dx, const Vec3& velocity);

// Parallelogram origin + s e1 + t e2 (s, t in [0, 1]) in 3D, n1 x n2 elements of size about dx.
void add_rectangle(SurfaceElements& el, int owner, const Vec3& origin, const Vec3& e1,
                   const Vec3& e2, const Vec3& normal, double dx, const Vec3& velocity);

// Axis-aligned box. open_faces (size 6 or empty) marks faces -x,+x,-y,+y,-z,+z without
// elements. fluid_inside: normals point into the box (a tank), else out of it (obstacle).
void add_box(SurfaceElements& el, int owner, int dimension, const Vec3& lo, const Vec3& hi,
             bool fluid_inside, const std::vector<bool>& open_faces, double dx,
             const Vec3& velocity);

// Closed polygon in 2D (either orientation).
void add_polygon(SurfaceElements& el, int owner, const std::vector<Vec3>& points,
                 bool fluid_inside, double dx, const Vec3& velocity);

// The centres of the k^2 similar triangles a facet splits into, k = ceil(longest edge /
// dx), as coordinates (s, t) of p = a + s (b - a) + t (c - a); each has 1/k^2 of the area.
std::vector<std::array<double, 2>> triangle_element_centres(const std::array<Vec3, 3>& tri, double dx);

// Triangle mesh in 3D: each facet is split into k^2 similar triangles, k = ceil(edge/dx).
// Facet normals follow the vertex order (outward for a solid); fluid_inside flips them.
void add_triangle_mesh(SurfaceElements& el, int owner, const TriangleMesh& mesh,
                       bool fluid_inside, double dx, const Vec3& velocity);

}  // namespace sph_ale
