// Cell-linked list (Hockney & Eastwood 1988): points are binned into cubic cells, sorted by
// cell with a counting sort; the points within reach * cell_size of a point lie in the
// (2 reach + 1)^d surrounding cells. Cells of half the search radius with reach 2 visit
// 6.25 radius^2 in 2D (15.6 radius^3 in 3D) instead of the 9 (27) of radius-sized cells.
// Rebuilt in O(N) without allocation once the buffers have grown: the solver's particle
// grid when its candidate pairs expire (solver.cpp, build_neighbours), the element grid
// every stage.
#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "sph_ale/vec.hpp"

namespace sph_ale {

class CellGrid {
 public:
  void configure(int dimension, const Vec3& lo, const Vec3& hi, double cell_size, int reach = 1);
  void build(const std::vector<Vec3>& points);

  // Calls f(index) for every point in the cells around position pos (superset of the
  // points within reach * cell_size).
  template <class F>
  void for_each_near(const Vec3& pos, F&& f) const {
    for_each_row_near(pos, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) f(sorted_[k]);
    });
  }
  // Calls f(index, d, r2) for every point within sqrt(radius2) of pos (d = point - pos,
  // r2 = |d|^2 < radius2), with radius2 <= (reach * cell_size)^2; reads the positions
  // from the grid's cell-sorted copy, so the scan over candidates is contiguous.
  // Dim = 2 skips the z components (zero in 2D: the same d and r2 to the last bit); the
  // solver's hot loop calls it with its dimension, other callers use the 3D form.
  template <int Dim = 3, class F>
  void for_each_within(const Vec3& pos, double radius2, F&& f) const {
    static_assert(Dim == 2 || Dim == 3);
    const double px = pos[0], py = pos[1], pz = pos[2];
    for_each_row_near(pos, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        const double dx = sorted_x_[k][0] - px, dy = sorted_x_[k][1] - py;
        const double dz = Dim == 3 ? sorted_x_[k][2] - pz : 0.0;
        const double r2 = Dim == 3 ? dx * dx + dy * dy + dz * dz : dx * dx + dy * dy;
        if (r2 < radius2) f(sorted_[k], Vec3(dx, dy, dz), r2);
      }
    });
  }
  // The points for_each_within<Dim> passes, except the point `skip` (the caller's own
  // particle), in the same order: their slots in the cell-sorted order (slot[], with room
  // for max_near() entries; read back with sorted()); returns their count. Every candidate
  // is written and the count advanced by the test's outcome, so the one candidate in two
  // that fails the distance test costs no mispredicted branch.
  template <int Dim>
  std::size_t collect_within(const Vec3& pos, double radius2, std::size_t skip, std::size_t* slot) const {
    static_assert(Dim == 2 || Dim == 3);
    const double px = pos[0], py = pos[1], pz = pos[2];
    std::size_t count = 0;
    for_each_row_near(pos, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        const double dx = sorted_x_[k][0] - px, dy = sorted_x_[k][1] - py;
        const double dz = Dim == 3 ? sorted_x_[k][2] - pz : 0.0;
        const double rr = Dim == 3 ? dx * dx + dy * dy + dz * dz : dx * dx + dy * dy;
        slot[count] = k;
        count += static_cast<std::size_t>((rr < radius2) & (sorted_[k] != skip));
      }
    });
    return count;
  }
  // An upper bound of the points for_each_near visits around any position, from the
  // fullest cell of the last build: (2 reach + 1)^d cells of at most that many points (O(1),
  // no scan of the rows; the solver sizes its list buffers with it).
  std::size_t max_near() const {
    std::size_t cells = 1;
    for (int d = 0; d < dimension_; ++d) cells *= static_cast<std::size_t>(2 * reach_ + 1);
    return cells * max_per_cell_;
  }

  double cell_size() const { return cell_size_; }
  // The point at position slot of the cell-sorted order. for_each_near visits points in
  // increasing slot order (rows of cells in increasing cell id), so a list filled by it is
  // sorted by slot.
  std::size_t sorted(std::size_t slot) const { return sorted_[slot]; }
  // The slot of point index (the inverse of sorted).
  std::size_t slot_of(std::size_t index) const { return slot_of_[index]; }

 private:
  // Calls row(begin, end) for each row of cells around pos: the points sorted_[begin, end)
  // (cells of one row are contiguous in the sorted order).
  template <class Row>
  void for_each_row_near(const Vec3& pos, Row&& row) const {
    const std::array<int, 3> c = cell_of(pos);
    const int zr = dimension_ == 3 ? reach_ : 0;
    const int x0 = c[0] > reach_ ? c[0] - reach_ : 0;
    const int x1 = c[0] + reach_ < dims_[0] ? c[0] + reach_ : dims_[0] - 1;
    for (int dz = -zr; dz <= zr; ++dz) {
      const int cz = c[2] + dz;
      if (cz < 0 || cz >= dims_[2]) continue;
      for (int dy = -reach_; dy <= reach_; ++dy) {
        const int cy = c[1] + dy;
        if (cy < 0 || cy >= dims_[1]) continue;
        const int first = (cz * dims_[1] + cy) * dims_[0];
        row(start_[first + x0], start_[first + x1 + 1]);
      }
    }
  }
  std::array<int, 3> cell_of(const Vec3& pos) const {
    std::array<int, 3> c{0, 0, 0};
    for (int d = 0; d < 3; ++d) {
      int k = static_cast<int>((pos[d] - lo_[d]) * inv_cell_);
      if (k < 0) k = 0;
      if (k >= dims_[d]) k = dims_[d] - 1;
      c[d] = k;
    }
    return c;
  }

  int dimension_ = 2;
  int reach_ = 1;
  Vec3 lo_ = Vec3::Zero();
  double cell_size_ = 1.0, inv_cell_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::size_t max_per_cell_ = 0;  // points in the fullest cell of the last build
  std::vector<std::size_t> start_;   // size ncells + 1
  std::vector<std::size_t> sorted_;  // point indices sorted by cell
  std::vector<Vec3> sorted_x_;       // their positions, in the same order
  std::vector<std::size_t> slot_of_; // slot of each point (inverse of sorted_)
  std::vector<int> cell_index_;      // cell of each point
  std::vector<std::size_t> cursor_;  // counting-sort cursors (capacity reused)
};

}  // namespace sph_ale
