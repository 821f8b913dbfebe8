// STL triangle meshes (ASCII or binary). Vertex order gives the facet normal by the
// right-hand rule; the stored facet normals of the file are ignored.
#pragma once
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph_ale/vec.hpp"

namespace sph_ale {

struct TriangleMesh {
  std::vector<std::array<Vec3, 3>> triangles;
  double area() const;
  // True when every edge is shared by exactly two triangles (vertices matched to 1e-9 of
  // the mesh size).
  bool is_closed() const;
  // Enclosed volume by the divergence theorem (positive for outward-oriented facets).
  double signed_volume() const;
};

struct StlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws StlError naming the file and the problem (missing, truncated, malformed,
// degenerate facets, non-finite coordinates).
TriangleMesh read_stl(const std::string& path);

}  // namespace sph_ale
