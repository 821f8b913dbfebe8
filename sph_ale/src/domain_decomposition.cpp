#include "sph_ale/domain_decomposition.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace sph_ale {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

bool Box::contains(const Vec3& x, int dim) const {
  for (int d = 0; d < dim; ++d)
    if (x[d] < lo[d] || x[d] >= hi[d]) return false;
  return true;
}

double Box::distance(const Vec3& x, int dim) const {
  double s = 0.0;
  for (int d = 0; d < dim; ++d) {
    const double e = std::max({lo[d] - x[d], 0.0, x[d] - hi[d]});
    s += e * e;
  }
  return std::sqrt(s);
}

std::vector<Box> DomainDecomposition::regular_grid(MPI_Comm comm, int dim, const Vec3& lo, const Vec3& hi) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  int dims[3] = {0, 0, 0};
  MPI_Dims_create(size, dim, dims);
  if (dim == 2) dims[2] = 1;
  // the longest side of the domain gets the most ranks
  std::vector<int> axes(dim), counts(dims, dims + dim);
  for (int d = 0; d < dim; ++d) axes[d] = d;
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return hi[a] - lo[a] > hi[b] - lo[b]; });
  std::sort(counts.begin(), counts.end(), std::greater<int>());
  int n[3] = {1, 1, 1};
  for (int k = 0; k < dim; ++k) n[axes[k]] = counts[k];
  std::vector<Box> boxes;
  for (int r = 0; r < size; ++r) {
    const int c[3] = {r % n[0], (r / n[0]) % n[1], r / (n[0] * n[1])};
    Box b;
    for (int d = 0; d < 3; ++d) {
      const double w = (hi[d] - lo[d]) / n[d];
      b.lo[d] = c[d] == 0 ? -kInf : lo[d] + c[d] * w;
      b.hi[d] = c[d] == n[d] - 1 ? kInf : lo[d] + (c[d] + 1) * w;
    }
    boxes.push_back(b);
  }
  return boxes;
}

DomainDecomposition::DomainDecomposition(MPI_Comm comm, int dimension, std::vector<Box> boxes, double support)
    : comm_(comm), dim_(dimension), boxes_(std::move(boxes)), support_(support) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (static_cast<int>(boxes_.size()) != size_)
    throw std::invalid_argument("domain decomposition: " + std::to_string(boxes_.size()) + " boxes for " +
                                std::to_string(size_) + " ranks");
  // neighbours: boxes closer than a support (gap between boxes along every axis)
  const Box& mine = boxes_[rank_];
  for (int q = 0; q < size_; ++q) {
    if (q == rank_) continue;
    const Box& b = boxes_[q];
    double s = 0.0;
    for (int d = 0; d < dim_; ++d) {
      const double gap = std::max({b.lo[d] - mine.hi[d], mine.lo[d] - b.hi[d], 0.0});
      s += gap * gap;
    }
    if (std::sqrt(s) < support_) neighbours_.push_back(q);
  }
  halo_send_.resize(neighbours_.size());
  halo_recv_count_.resize(neighbours_.size());
}

void DomainDecomposition::keep_owned(Particles& P) const {
  P.remove_unless([&](std::size_t i) { return box().contains(P.x[i], dim_); });
}

// Sends N doubles per listed particle to each neighbour and receives theirs; pack(i, buf)
// writes particle i's values, unpack(neighbour index, count, buf) reads a neighbour's.
template <int N, class Pack, class Unpack>
void DomainDecomposition::exchange(const std::vector<std::vector<std::size_t>>& send_lists, Pack&& pack,
                                   Unpack&& unpack) {
  const std::size_t nn = neighbours_.size();
  std::vector<long long> send_n(nn), recv_n(nn);
  std::vector<MPI_Request> req;
  req.reserve(4 * nn);
  for (std::size_t k = 0; k < nn; ++k) {
    send_n[k] = static_cast<long long>(send_lists[k].size());
    req.emplace_back();
    MPI_Irecv(&recv_n[k], 1, MPI_LONG_LONG, neighbours_[k], 11, comm_, &req.back());
    req.emplace_back();
    MPI_Isend(&send_n[k], 1, MPI_LONG_LONG, neighbours_[k], 11, comm_, &req.back());
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
  req.clear();
  std::vector<std::vector<double>> sbuf(nn), rbuf(nn);
  for (std::size_t k = 0; k < nn; ++k) {
    sbuf[k].resize(N * send_lists[k].size());
    for (std::size_t j = 0; j < send_lists[k].size(); ++j) pack(send_lists[k][j], &sbuf[k][N * j]);
    rbuf[k].resize(N * recv_n[k]);
    req.emplace_back();
    MPI_Irecv(rbuf[k].data(), static_cast<int>(rbuf[k].size()), MPI_DOUBLE, neighbours_[k], 12, comm_, &req.back());
    req.emplace_back();
    MPI_Isend(sbuf[k].data(), static_cast<int>(sbuf[k].size()), MPI_DOUBLE, neighbours_[k], 12, comm_, &req.back());
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
  for (std::size_t k = 0; k < nn; ++k) unpack(k, static_cast<std::size_t>(recv_n[k]), rbuf[k].data());
}

namespace {
void pack_state(const Particles& P, std::size_t i, double* b) {
  for (int d = 0; d < 3; ++d) b[d] = P.x[i][d];
  b[3] = P.w[i];
  b[4] = P.m[i];
  for (int d = 0; d < 3; ++d) b[5 + d] = P.mom[i][d];
}
void unpack_state(Particles& P, std::size_t i, const double* b) {
  P.x[i] = Vec3(b[0], b[1], b[2]);
  P.w[i] = b[3];
  P.m[i] = b[4];
  P.mom[i] = Vec3(b[5], b[6], b[7]);
}
}  // namespace

void DomainDecomposition::migrate(Particles& P) {
  const std::size_t nn = neighbours_.size();
  std::vector<std::vector<std::size_t>> out(nn);
  std::vector<char> leaving(P.size(), 0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (box().contains(P.x[i], dim_)) continue;
    for (std::size_t k = 0; k < nn; ++k)
      if (boxes_[neighbours_[k]].contains(P.x[i], dim_)) {
        out[k].push_back(i);
        leaving[i] = 1;
        break;
      }
    // a particle in no neighbour's box stays (check_state reports it if it left the domain)
  }
  Particles arrived;
  exchange<8>(out, [&](std::size_t i, double* b) { pack_state(P, i, b); },
              [&](std::size_t, std::size_t count, const double* b) {
                const std::size_t n0 = arrived.size();
                arrived.resize(n0 + count);
                for (std::size_t j = 0; j < count; ++j) unpack_state(arrived, n0 + j, b + 8 * j);
              });
  std::size_t idx = 0;
  P.remove_unless([&](std::size_t) { return !leaving[idx++]; });
  const std::size_t n0 = P.size();
  P.resize(n0 + arrived.size());
  for (std::size_t j = 0; j < arrived.size(); ++j) {
    P.x[n0 + j] = arrived.x[j];
    P.w[n0 + j] = arrived.w[j];
    P.m[n0 + j] = arrived.m[j];
    P.mom[n0 + j] = arrived.mom[j];
  }
}

void DomainDecomposition::exchange_halo(Particles& P, std::size_t n_owned) {
  const std::size_t nn = neighbours_.size();
  for (std::size_t k = 0; k < nn; ++k) {
    halo_send_[k].clear();
    const Box& b = boxes_[neighbours_[k]];
    for (std::size_t i = 0; i < n_owned; ++i)
      if (b.distance(P.x[i], dim_) < support_) halo_send_[k].push_back(i);
  }
  P.resize(n_owned);
  exchange<8>(halo_send_, [&](std::size_t i, double* b) { pack_state(P, i, b); },
              [&](std::size_t k, std::size_t count, const double* b) {
                halo_recv_count_[k] = count;
                const std::size_t n0 = P.size();
                P.resize(n0 + count);
                for (std::size_t j = 0; j < count; ++j) unpack_state(P, n0 + j, b + 8 * j);
              });
}

void DomainDecomposition::exchange_halo_transport(Particles& P, std::size_t n_owned) {
  exchange_halo_vectors(P.u0, n_owned);
}

void DomainDecomposition::exchange_halo_vectors(std::vector<Vec3>& values, std::size_t n_owned) {
  std::size_t next = n_owned;
  exchange<3>(halo_send_,
              [&](std::size_t i, double* b) {
                for (int d = 0; d < 3; ++d) b[d] = values[i][d];
              },
              [&](std::size_t k, std::size_t count, const double* b) {
                if (count != halo_recv_count_[k]) throw std::logic_error("halo vectors: count mismatch");
                for (std::size_t j = 0; j < count; ++j, ++next) values[next] = Vec3(b[3 * j], b[3 * j + 1], b[3 * j + 2]);
              });
}

void DomainDecomposition::exchange_halo_scalars(std::vector<double>& values, std::size_t n_owned) {
  std::size_t next = n_owned;
  exchange<1>(halo_send_, [&](std::size_t i, double* b) { b[0] = values[i]; },
              [&](std::size_t k, std::size_t count, const double* b) {
                if (count != halo_recv_count_[k]) throw std::logic_error("halo scalars: count mismatch");
                for (std::size_t j = 0; j < count; ++j, ++next) values[next] = b[j];
              });
}

void DomainDecomposition::exchange_halo_gradients(Particles& P, std::vector<double>& p_spread,
                                                  std::vector<double>& u_spread, std::size_t n_owned) {
  constexpr int N = 3 + 9 + 2;
  std::size_t next = n_owned;
  exchange<N>(halo_send_,
              [&](std::size_t i, double* b) {
                for (int d = 0; d < 3; ++d) b[d] = P.grad_p[i][d];
                for (int r = 0; r < 3; ++r)
                  for (int c = 0; c < 3; ++c) b[3 + 3 * r + c] = P.grad_u[i](r, c);
                b[12] = p_spread[i];
                b[13] = u_spread[i];
              },
              [&](std::size_t k, std::size_t count, const double* b) {
                if (count != halo_recv_count_[k]) throw std::logic_error("halo gradients: count mismatch");
                for (std::size_t j = 0; j < count; ++j, ++next) {
                  const double* q = b + N * j;
                  P.grad_p[next] = Vec3(q[0], q[1], q[2]);
                  for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) P.grad_u[next](r, c) = q[3 + 3 * r + c];
                  p_spread[next] = q[12];
                  u_spread[next] = q[13];
                }
              });
}

std::optional<BlowUp> DomainDecomposition::agree(const std::optional<BlowUp>& local) const {
  int first = local ? rank_ : size_;
  MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm_);
  if (first == size_) return std::nullopt;
  BlowUp b = local ? *local : BlowUp{};
  double nums[4] = {double(b.step), b.time, double(b.particle), b.value};
  MPI_Bcast(nums, 4, MPI_DOUBLE, first, comm_);
  auto bcast_string = [&](std::string& text) {
    long long n = static_cast<long long>(text.size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, first, comm_);
    text.resize(static_cast<std::size_t>(n));
    MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, first, comm_);
  };
  bcast_string(b.quantity);
  bcast_string(b.message);
  b.step = static_cast<std::size_t>(nums[0]);
  b.time = nums[1];
  b.particle = static_cast<std::size_t>(nums[2]);
  b.value = nums[3];
  if (size_ > 1) b.message += " (rank " + std::to_string(first) + ")";
  return b;
}

void DomainDecomposition::sum(double* values, int count) const {
  MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, comm_);
}

void DomainDecomposition::min(double* values, int count) const {
  MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_MIN, comm_);
}

double DomainDecomposition::max(double value) const {
  MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return value;
}

long long DomainDecomposition::sum(long long value) const {
  MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  return value;
}

namespace {
// Concatenates every rank's values on rank 0 (to_all: on every rank) in rank order.
std::vector<double> concatenate(MPI_Comm comm, const std::vector<double>& mine, bool to_all) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(size), displs(size);
  if (to_all)
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  else
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::vector<double> all;
  if (to_all || rank == 0) {
    int total = 0;
    for (int r = 0; r < size; ++r) {
      displs[r] = total;
      total += counts[r];
    }
    all.resize(total);
  }
  if (to_all)
    MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, comm);
  else
    MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm);
  return all;
}
}  // namespace

std::vector<double> gather_to_root(MPI_Comm comm, const std::vector<double>& mine) {
  return concatenate(comm, mine, false);
}

std::vector<double> gather_to_all(MPI_Comm comm, const std::vector<double>& mine) {
  return concatenate(comm, mine, true);
}

Particles DomainDecomposition::gather(const Particles& P, std::size_t n_owned) const {
  // x, w, m, mom, u, rho, p: 3 + 1 + 1 + 3 + 3 + 1 + 1
  constexpr int N = 13;
  std::vector<double> mine(N * n_owned);
  for (std::size_t i = 0; i < n_owned; ++i) {
    double* b = &mine[N * i];
    pack_state(P, i, b);
    for (int d = 0; d < 3; ++d) b[8 + d] = P.u[i][d];
    b[11] = P.rho[i];
    b[12] = P.p[i];
  }
  const std::vector<double> all = gather_to_root(comm_, mine);
  Particles G;
  if (rank_ != 0) return G;
  G.resize(all.size() / N);
  for (std::size_t i = 0; i < G.size(); ++i) {
    const double* b = &all[N * i];
    unpack_state(G, i, b);
    G.u[i] = Vec3(b[8], b[9], b[10]);
    G.u0[i] = G.u[i];
    G.rho[i] = b[11];
    G.p[i] = b[12];
    G.c[i] = 0.0;
  }
  return G;
}

SurfaceElements DomainDecomposition::gather(const SurfaceElements& E) const {
  // x, n, area, u, owner, pressure, pressure_shepard, force: 3 + 3 + 1 + 3 + 1 + 1 + 1 + 3
  constexpr int N = 16;
  std::vector<double> mine(N * E.size());
  for (std::size_t e = 0; e < E.size(); ++e) {
    double* b = &mine[N * e];
    for (int d = 0; d < 3; ++d) {
      b[d] = E.x[e][d];
      b[3 + d] = E.n[e][d];
      b[7 + d] = E.u[e][d];
      b[13 + d] = E.force[e][d];
    }
    b[6] = E.area[e];
    b[10] = E.owner[e];
    b[11] = E.pressure[e];
    b[12] = E.pressure_shepard[e];
  }
  const std::vector<double> all = gather_to_root(comm_, mine);
  SurfaceElements G;
  for (std::size_t e = 0; e < all.size() / N; ++e) {
    const double* b = &all[N * e];
    G.add(Vec3(b[0], b[1], b[2]), Vec3(b[3], b[4], b[5]), b[6], Vec3(b[7], b[8], b[9]), static_cast<int>(b[10]));
    G.pressure.back() = b[11];
    G.pressure_shepard.back() = b[12];
    G.force.back() = Vec3(b[13], b[14], b[15]);
  }
  return G;
}

bool mpi_launched() {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") ||
                        std::getenv("PMI_RANK");
  if (!launched) return false;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) MPI_Init(nullptr, nullptr);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size > 1;
}

int mpi_rank() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (!initialised || finalised) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

void mpi_finalize() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Finalize();
}

}  // namespace sph_ale
