#include "sph_ale/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sph_ale {

void CellGrid::configure(int dimension, const Vec3& lo, const Vec3& hi, double cell_size, int reach) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("CellGrid: cell size must be positive");
  if (reach < 1) throw std::invalid_argument("CellGrid: reach must be at least 1 cell");
  dimension_ = dimension;
  reach_ = reach;
  lo_ = lo;
  cell_size_ = cell_size;
  inv_cell_ = 1.0 / cell_size;
  for (int d = 0; d < 3; ++d) {
    if (d >= dimension) {
      dims_[d] = 1;
      continue;
    }
    const double n = std::ceil((hi[d] - lo[d]) * inv_cell_);
    if (n > 1e7) throw std::invalid_argument("CellGrid: too many cells (domain / support)");
    dims_[d] = std::max(1, static_cast<int>(n));
  }
  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  if (ncell > 200'000'000) throw std::invalid_argument("CellGrid: too many cells");
  start_.assign(ncell + 1, 0);
}

void CellGrid::build(const std::vector<Vec3>& points) {
  const std::size_t n = points.size();
  cell_index_.resize(n);
  sorted_.resize(n);
  sorted_x_.resize(n);
  slot_of_.resize(n);
  std::fill(start_.begin(), start_.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = cell_of(points[i]);
    const int id = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
    cell_index_[i] = id;
    ++start_[id + 1];
  }
  max_per_cell_ = 0;
  for (std::size_t k = 1; k < start_.size(); ++k) {
    max_per_cell_ = std::max(max_per_cell_, start_[k]);
    start_[k] += start_[k - 1];
  }
  // stable counting sort: cursor_ holds the next free slot of each cell
  cursor_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t slot = cursor_[cell_index_[i]]++;
    sorted_[slot] = i;
    slot_of_[i] = slot;
    sorted_x_[slot] = points[i];
  }
}

}  // namespace sph_ale
