// Cell-linked list (Hockney & Eastwood 1988): points are binned into cubic cells of side
// >= the kernel support, sorted by cell with a counting sort; the neighbours of a point lie
// in the 3^d surrounding cells. Rebuilt every stage in O(N) without allocation once the
// buffers have grown to size.
#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "sph_ale/vec.hpp"

namespace sph_ale {

class CellGrid {
 public:
  void configure(int dimension, const Vec3& lo, const Vec3& hi, double cell_size);
  void build(const std::vector<Vec3>& points);

  // Calls f(index) for every point in the cells around position pos (superset of the
  // points within cell_size).
  template <class F>
  void for_each_near(const Vec3& pos, F&& f) const {
    const std::array<int, 3> c = cell_of(pos);
    const int zr = dimension_ == 3 ? 1 : 0;
    for (int dz = -zr; dz <= zr; ++dz) {
      const int cz = c[2] + dz;
      if (cz < 0 || cz >= dims_[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int cy = c[1] + dy;
        if (cy < 0 || cy >= dims_[1]) continue;
        const int row = (cz * dims_[1] + cy) * dims_[0];
        const int x0 = c[0] > 0 ? c[0] - 1 : 0;
        const int x1 = c[0] + 1 < dims_[0] ? c[0] + 1 : dims_[0] - 1;
        // cells of one row are contiguous in the sorted order
        const std::size_t begin = start_[row + x0];
        const std::size_t end = start_[row + x1 + 1];
        for (std::size_t k = begin; k < end; ++k) f(sorted_[k]);
      }
    }
  }

  double cell_size() const { return cell_size_; }

 private:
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
  Vec3 lo_ = Vec3::Zero();
  double cell_size_ = 1.0, inv_cell_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::size_t> start_;   // size ncells + 1
  std::vector<std::size_t> sorted_;  // point indices sorted by cell
  std::vector<int> cell_index_;      // cell of each point
  std::vector<std::size_t> cursor_;  // counting-sort cursors (capacity reused)
};

}  // namespace sph_ale
