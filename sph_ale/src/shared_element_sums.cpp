#include "sph_ale/shared_element_sums.hpp"

#include <algorithm>
#include <stdexcept>

namespace sph_ale {

SharedElementSums::SharedElementSums(MPI_Comm comm) : comm_(comm) { MPI_Comm_rank(comm_, &rank_); }

void SharedElementSums::set_partners(std::vector<int> partners) {
  std::sort(partners.begin(), partners.end());
  partners.erase(std::unique(partners.begin(), partners.end()), partners.end());
  partners.erase(std::remove(partners.begin(), partners.end(), rank_), partners.end());
  partners_ = std::move(partners);
  send_.assign(partners_.size(), {});
  recv_.assign(partners_.size(), {});
}

void SharedElementSums::rebuild_index(const std::vector<std::uint64_t>& keys) {
  if (keys == indexed_keys_) return;
  indexed_keys_ = keys;
  index_.clear();
  index_.reserve(keys.size());
  for (std::size_t e = 0; e < keys.size(); ++e)
    if (!index_.emplace(keys[e], e).second)
      throw std::logic_error("shared element sums: duplicate element key " + std::to_string(keys[e]));
}

void SharedElementSums::sum(const std::vector<std::uint64_t>& keys, const std::vector<char>& skip, double* a,
                            double* b) {
  const std::size_t n = keys.size();
  if (skip.size() != n) throw std::logic_error("shared element sums: keys and skip flags differ in size");
  rebuild_index(keys);
  const std::size_t np = partners_.size();
  // only elements some particle here touched carry a part (b is the kernel-weight sum)
  for (std::size_t k = 0; k < np; ++k) {
    send_[k].clear();
    for (std::size_t e = 0; e < n; ++e)
      if (!skip[e] && b[e] != 0.0) send_[k].push_back({keys[e], a[e], b[e]});
  }
  std::vector<long long> send_n(np), recv_n(np);
  std::vector<MPI_Request> req;
  req.reserve(2 * np);
  for (std::size_t k = 0; k < np; ++k) {
    send_n[k] = static_cast<long long>(send_[k].size());
    req.emplace_back();
    MPI_Irecv(&recv_n[k], 1, MPI_LONG_LONG, partners_[k], 21, comm_, &req.back());
    req.emplace_back();
    MPI_Isend(&send_n[k], 1, MPI_LONG_LONG, partners_[k], 21, comm_, &req.back());
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
  req.clear();
  for (std::size_t k = 0; k < np; ++k) {
    recv_[k].resize(static_cast<std::size_t>(recv_n[k]));
    req.emplace_back();
    MPI_Irecv(recv_[k].data(), static_cast<int>(recv_[k].size() * sizeof(Entry)), MPI_BYTE, partners_[k], 22,
              comm_, &req.back());
    req.emplace_back();
    MPI_Isend(send_[k].data(), static_cast<int>(send_[k].size() * sizeof(Entry)), MPI_BYTE, partners_[k], 22,
              comm_, &req.back());
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);

  // parts added in ascending rank order, this rank's own in its place
  total_a_.assign(n, 0.0);
  total_b_.assign(n, 0.0);
  auto add_own = [&] {
    for (std::size_t e = 0; e < n; ++e) {
      total_a_[e] += a[e];
      total_b_[e] += b[e];
    }
  };
  bool own_added = false;
  for (std::size_t k = 0; k < np; ++k) {
    if (!own_added && partners_[k] > rank_) {
      add_own();
      own_added = true;
    }
    for (const Entry& x : recv_[k]) {
      auto it = index_.find(x.key);
      if (it == index_.end() || skip[it->second]) continue;  // not held here (or no surface)
      total_a_[it->second] += x.a;
      total_b_[it->second] += x.b;
    }
  }
  if (!own_added) add_own();
  std::copy(total_a_.begin(), total_a_.end(), a);
  std::copy(total_b_.begin(), total_b_.end(), b);
}

}  // namespace sph_ale
