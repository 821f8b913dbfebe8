// Domain decomposition of the fluid over MPI ranks (DESIGN.md §5, "MPI"): each rank owns
// the particles inside its box and sees, as halo particles appended after its own, the
// particles of other ranks within one kernel support of its box. Exchanges are between
// neighbouring ranks only (ranks whose boxes are within a support of each other): no
// global gather of particle data in a step. Global reductions are scalars (time step,
// blow-up flag, totals) and the element pressure sums (eq. 4), which every rank needs for
// the loads on walls and bodies that it holds (all of them).
//
// The boxes tile space: the standalone driver uses a regular grid over the domain
// (regular_grid), the LIGGGHTS fix LIGGGHTS' own sub-boxes. Boxes at the edge of the
// grid extend to infinity outwards, so every point has an owner.
#pragma once
#include <mpi.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sph_ale/blowup.hpp"
#include "sph_ale/particles.hpp"
#include "sph_ale/surface_elements.hpp"
#include "sph_ale/vec.hpp"

namespace sph_ale {

struct Box {
  Vec3 lo, hi;
  bool contains(const Vec3& x, int dim) const;
  double distance(const Vec3& x, int dim) const;  // 0 inside
};

class DomainDecomposition {
 public:
  // boxes[r] is rank r's box; comm's size must equal boxes.size(). support: the kernel
  // support 2h (halo width).
  DomainDecomposition(MPI_Comm comm, int dimension, std::vector<Box> boxes, double support);

  // A regular grid of comm's size over [lo, hi] (MPI_Dims_create), outer faces open.
  static std::vector<Box> regular_grid(MPI_Comm comm, int dimension, const Vec3& lo, const Vec3& hi);

  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }
  const Box& box() const { return boxes_[rank_]; }
  const std::vector<int>& neighbours() const { return neighbours_; }

  // Keeps the particles of P inside this rank's box (the same set created on every rank).
  void keep_owned(Particles& P) const;
  // Sends the evolved state (x, w, m, mom) of owned particles that left this box to their
  // owners and appends the ones received. P holds owned particles only (no halo).
  void migrate(Particles& P);
  // Appends halo copies (x, w, m, mom) of the neighbours' particles near this box to P,
  // after its n_owned owned particles; remembers who sent what for the gradients.
  void exchange_halo(Particles& P, std::size_t n_owned);
  // Transport velocities u0 of the halo particles from their owners (when they differ from u).
  void exchange_halo_transport(Particles& P, std::size_t n_owned);
  // Any per-particle vector (values[0, n_owned) owned, the halo after them, in the order of
  // the last exchange_halo): the halo's entries from their owners.
  void exchange_halo_vectors(std::vector<Vec3>& values, std::size_t n_owned);
  void exchange_halo_scalars(std::vector<double>& values, std::size_t n_owned);
  // Fills the halo's MUSCL gradients and spreads from their owners (same order as the
  // last exchange_halo).
  void exchange_halo_gradients(Particles& P, std::vector<double>& p_spread,
                               std::vector<double>& u_spread, std::size_t n_owned);

  // A blow-up found on any rank, the same on every rank: the one of the lowest rank with one.
  std::optional<BlowUp> agree(const std::optional<BlowUp>& local) const;

  void sum(double* values, int count) const;
  void min(double* values, int count) const;  // element-wise minimum over the ranks
  double max(double value) const;
  long long sum(long long value) const;
  // The all-ranks particle set gathered on rank 0 (output frames only); others get empty.
  Particles gather(const Particles& P, std::size_t n_owned) const;
  // All ranks' elements E on rank 0 (others get none), in rank order, without owner names
  // (the owner numbers are kept as given). For output frames.
  SurfaceElements gather(const SurfaceElements& E) const;

 private:
  template <int N, class Pack, class Unpack>
  void exchange(const std::vector<std::vector<std::size_t>>& send_lists, Pack&& pack, Unpack&& unpack);

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1, dim_ = 3;
  std::vector<Box> boxes_;
  double support_ = 0.0;
  std::vector<int> neighbours_;
  std::vector<std::vector<std::size_t>> halo_send_;  // per neighbour: owned indices sent
  std::vector<std::size_t> halo_recv_count_;          // per neighbour
};

// Every rank's values concatenated on rank 0 in rank order (empty elsewhere); collective.
std::vector<double> gather_to_root(MPI_Comm comm, const std::vector<double>& mine);
// The same on every rank (set-up data only: a global gather).
std::vector<double> gather_to_all(MPI_Comm comm, const std::vector<double>& mine);

// MPI_Init when launched by mpirun (Open MPI or PMIx environment), nothing otherwise;
// returns true when MPI is running with more than one rank.
bool mpi_launched();
// This process's rank in MPI_COMM_WORLD (0 when MPI is not running).
int mpi_rank();
// MPI_Finalize if MPI_Init was called.
void mpi_finalize();

}  // namespace sph_ale
