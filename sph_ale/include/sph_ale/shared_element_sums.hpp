// Element pressure sums (paper eq. 4) over MPI ranks that do not hold the same elements.
//
// An element's pressure P_b = sum_j 2 w_j P*_bj W_bj runs over every fluid particle within
// a kernel support of it, and those particles may belong to several ranks. When every rank
// holds every element (the standalone driver), an allreduce adds the ranks' parts. When
// ranks hold different sets (the LIGGGHTS fix: each rank has the spheres of its own and of
// its ghost atoms, and its own mesh triangles), each element carries a global key (the
// same on every rank that holds it) and its partial sums travel between partner ranks
// only: the ranks whose boxes are close enough to hold a common element. Every holder adds
// the parts in ascending rank order, so all holders get the same value bit for bit.
#pragma once
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace sph_ale {

class SharedElementSums {
 public:
  explicit SharedElementSums(MPI_Comm comm);

  // Ranks that may hold an element this rank holds (symmetric: q lists this rank when this
  // rank lists q). Collective in the sense that partners must agree.
  void set_partners(std::vector<int> partners);
  const std::vector<int>& partners() const { return partners_; }

  // keys[e] identifies element e across ranks (keys unique on a rank). Element e's parts
  // a[e], b[e] become the sums over all ranks holding it. Elements with skip[e] != 0 (no
  // surface: deactivated bodies) are neither sent nor completed. Called with the same
  // partners on every rank at the same time.
  void sum(const std::vector<std::uint64_t>& keys, const std::vector<char>& skip, double* a, double* b);

 private:
  struct Entry {
    std::uint64_t key;
    double a, b;
  };
  void rebuild_index(const std::vector<std::uint64_t>& keys);

  MPI_Comm comm_;
  int rank_ = 0;
  std::vector<int> partners_;
  std::vector<std::uint64_t> indexed_keys_;
  std::unordered_map<std::uint64_t, std::size_t> index_;
  std::vector<std::vector<Entry>> send_, recv_;
  std::vector<double> total_a_, total_b_;
};

}  // namespace sph_ale
