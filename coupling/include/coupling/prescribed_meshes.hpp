// Triangle-mesh walls whose nodes another code moves (LIGGGHTS `fix move/mesh` on a
// `fix mesh/surface`), seen by the fluid as moving boundaries (sph_ale::BoundaryMotion).
//
// Each triangle (a, b, c) is split into elements as a static mesh wall is
// (sph_ale::triangle_element_centres); an element keeps its coordinates (s, t) in its
// triangle, so with the nodes at time t
//   x_e = a + s (b - a) + t (c - a),  n_e = (b - a) x (c - a) / |...|,  u_e = dx_e/dt,
// where over an interval [t0, t1] every node moves linearly from where it was to where the
// outside code put it. Loads are reported per triangle (the sum over its elements).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "sph_ale/solver.hpp"

namespace coupling {

using Triangle = std::array<sph_ale::Vec3, 3>;

class PrescribedMeshes : public sph_ale::BoundaryMotion {
 public:
  // Appends the elements of a mesh (world coordinates; normals into the fluid by the
  // vertex order) as a new owner; returns the mesh's index.
  std::size_t add(sph_ale::SurfaceElements& elements, const std::string& name,
                  const std::vector<Triangle>& triangles, double dx);
  std::size_t size() const { return meshes_.size(); }
  int owner(std::size_t mesh) const { return meshes_[mesh].owner; }
  std::size_t triangle_count(std::size_t mesh) const { return meshes_[mesh].start.size(); }
  // The mesh's elements are [first_element, first_element + element_count); element j of
  // them lies in triangle element_triangle(mesh, j), the triangle's elements start at
  // triangle_first_element(mesh, tri) (relative to first_element).
  std::size_t first_element(std::size_t mesh) const { return meshes_[mesh].first; }
  std::size_t element_count(std::size_t mesh) const { return meshes_[mesh].elements.size(); }
  std::size_t element_triangle(std::size_t mesh, std::size_t j) const { return meshes_[mesh].elements[j].triangle; }
  std::size_t triangle_first_element(std::size_t mesh, std::size_t tri) const { return meshes_[mesh].tri_first[tri]; }

  // Mesh `mesh` moves to `end` (same triangles, same order) by t1; meshes not given an
  // interval stay where they are. Throws std::invalid_argument on a size mismatch.
  void begin_interval(double t0, double t1, std::size_t mesh, const std::vector<Triangle>& end,
                      sph_ale::SurfaceElements& elements);
  // Fluid load on each triangle of the mesh from the last evaluated stage, N.
  std::vector<sph_ale::Vec3> triangle_loads(std::size_t mesh, const sph_ale::SurfaceElements& elements) const;
  // A per-element quantity of the whole element set (e.g. Solver::element_mean_loads())
  // summed over each triangle of the mesh.
  std::vector<sph_ale::Vec3> triangle_sums(std::size_t mesh, const std::vector<sph_ale::Vec3>& per_element) const;

  // sph_ale::BoundaryMotion
  void set_stage(double t, int stage, sph_ale::SurfaceElements& elements) override;
  void stage_loads(double, int, const sph_ale::SurfaceElements&) override {}
  void advance_stage(int, double) override {}
  void end_step(double t, double dt, sph_ale::SurfaceElements& elements) override;
  void restore_step_start(sph_ale::SurfaceElements& elements) override;
  double max_element_speed() const override;

 private:
  struct Element {
    std::size_t triangle;
    double s, t;
  };
  struct Mesh {
    int owner = 0;
    std::size_t first = 0;  // first element
    std::vector<Element> elements;
    std::vector<std::size_t> tri_first;  // elements of triangle k: [tri_first[k], tri_first[k+1])
    std::vector<Triangle> start, end;
    double t0 = 0.0, t1 = 0.0;
    bool moving = false;
  };
  void place(Mesh& m, double t, sph_ale::SurfaceElements& elements) const;
  std::vector<Mesh> meshes_;
  double step_t_ = 0.0;
};

}  // namespace coupling
