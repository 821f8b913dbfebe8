// Where the fluid cannot start: the solid side of obstacles.
//
// A fluid block fills its box on the lattice whatever walls cross it. The particles that land
// inside a solid obstacle, or within dx/4 of its surface (a lattice row on the face itself),
// are taken out before the run, so that a user draws the water and the obstacles independently
// (a pier standing in a channel, a cover on it). The solids:
//   - a box or polygon wall with fluid_inside = false: its interior;
//   - a closed triangle mesh with the fluid outside (outward normals): the points from which a
//     ray crosses an odd number of facets (Jordan's parity; the ray's direction is skewed so
//     that it meets no edge of an axis-aligned mesh);
//   - an open triangle mesh (a pier standing on a bed, open at its foot): the points behind
//     their nearest facet, (p - x_f) . n_f < 0, where that facet's nearest point lies inside
//     it (not on an edge) and within `reach`: the fluid starts on the side the normals face.
// A tank (fluid_inside = true) has no inside and removes nothing.
#pragma once
#include <array>
#include <vector>

#include "sph_ale/vec.hpp"

namespace sph_ale {

class SolidRegions {
 public:
  void add_box(const Vec3& min, const Vec3& max, int dimension);
  void add_polygon(const std::vector<Vec3>& points);  // 2D, closed by its last edge
  void add_closed_mesh(const std::vector<std::array<Vec3, 3>>& triangles);
  void add_open_mesh(const std::vector<std::array<Vec3, 3>>& triangles, double reach);
  bool empty() const { return boxes_.empty() && polygons_.empty() && meshes_.empty(); }

  // True when p lies inside one of the solids or within `margin` of its surface.
  bool contains(const Vec3& p, double margin) const;

 private:
  struct Box {
    Vec3 min, max;
    int dimension;
  };
  struct Mesh {
    std::vector<std::array<Vec3, 3>> triangles;
    Vec3 lo, hi;         // bounding box
    double reach = 0.0;  // open meshes: how far behind a facet a point is solid
    bool closed = true;
  };
  static Mesh make_mesh(const std::vector<std::array<Vec3, 3>>& triangles);
  static bool behind_nearest_facet(const Mesh& m, const Vec3& p, double margin);
  std::vector<Box> boxes_;
  std::vector<std::vector<Vec3>> polygons_;
  std::vector<Mesh> meshes_;
};

// Distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
double distance_to_triangle(const Vec3& p, const std::array<Vec3, 3>& t);

}  // namespace sph_ale
