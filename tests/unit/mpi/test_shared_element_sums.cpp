// sph_ale::SharedElementSums under mpirun -np 3 (ctest: shared_element_sums_np3): element
// pressure sums completed over the ranks that hold an element, matched by key whatever
// the local numbering, identical bit for bit on every holder, skipped elements untouched.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include "sph_ale/shared_element_sums.hpp"

namespace {

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

// The part rank r holds of element `key` (irrational-looking, so that the order of the
// additions shows in the last bits).
double part_a(int r, std::uint64_t key) { return 0.1 * (r + 1) + 1e-3 * double(key) / 7.0; }
double part_b(int r, std::uint64_t key) { return 1.0 / (3.0 + r) + double(key) * 1e-6; }

// Which ranks hold which keys: 100, 101 all; 200 ranks 0 and 1; 300 ranks 1 and 2;
// 400 + r rank r only; 500 all, skipped on rank 1.
std::vector<std::uint64_t> keys_of(int r) {
  std::vector<std::uint64_t> k = {100, 101, 500, std::uint64_t(400 + r)};
  if (r <= 1) k.push_back(200);
  if (r >= 1) k.push_back(300);
  if (r == 2) std::reverse(k.begin(), k.end());  // local numbering differs between ranks
  return k;
}

std::vector<int> holders(std::uint64_t key) {
  if (key == 200) return {0, 1};
  if (key == 300) return {1, 2};
  if (key >= 400 && key < 500) return {int(key - 400)};
  return {0, 1, 2};
}

}  // namespace

TEST(SharedElementSums, SumsOverHoldersMatchedByKey) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 3) << "run under mpirun -np 3";
  const int me = rank();
  const std::vector<std::uint64_t> keys = keys_of(me);
  std::vector<char> skip(keys.size(), 0);
  std::vector<double> a(keys.size()), b(keys.size());
  for (std::size_t e = 0; e < keys.size(); ++e) {
    a[e] = part_a(me, keys[e]);
    b[e] = part_b(me, keys[e]);
    if (keys[e] == 500 && me == 1) skip[e] = 1;
  }
  sph_ale::SharedElementSums sums(MPI_COMM_WORLD);
  std::vector<int> partners;
  for (int q = 0; q < size; ++q) partners.push_back(q);  // itself is dropped
  sums.set_partners(partners);
  sums.sum(keys, skip, a.data(), b.data());
  sums.sum(keys, skip, a.data(), b.data());  // a second call reuses the key index: values
                                             // are sums again (of the first call's sums)

  for (std::size_t e = 0; e < keys.size(); ++e) {
    const std::uint64_t key = keys[e];
    if (key == 500 && me == 1) {  // skipped here: neither completed nor sent
      EXPECT_EQ(a[e], part_a(1, 500));
      continue;
    }
    std::vector<int> hold = holders(key);
    if (key == 500) hold = {0, 2};
    // first call: s = sum of the holders' parts; second call: every holder adds the
    // holders' s, in rank order
    double s_a = 0.0, s_b = 0.0;
    for (int r : hold) {
      s_a += part_a(r, key);
      s_b += part_b(r, key);
    }
    double t_a = 0.0, t_b = 0.0;
    for (std::size_t i = 0; i < hold.size(); ++i) {
      t_a += s_a;
      t_b += s_b;
    }
    EXPECT_EQ(a[e], t_a) << "key " << key << " on rank " << me;  // bit for bit: rank order
    EXPECT_EQ(b[e], t_b) << "key " << key << " on rank " << me;
  }
  // the value of the element every rank holds is the same on all of them
  const std::size_t e100 = std::find(keys.begin(), keys.end(), 100) - keys.begin();
  double mine = a[e100], lo = 0.0, hi = 0.0;
  MPI_Allreduce(&mine, &lo, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&mine, &hi, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_EQ(lo, hi);
}

TEST(SharedElementSums, DuplicateKeyIsALogicError) {
  sph_ale::SharedElementSums sums(MPI_COMM_WORLD);
  sums.set_partners({});
  std::vector<std::uint64_t> keys = {7, 7};
  std::vector<char> skip = {0, 0};
  double a[2] = {1, 2}, b[2] = {1, 1};
  EXPECT_THROW(sums.sum(keys, skip, a, b), std::logic_error);
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  // only rank 0 prints gtest's report (every rank runs and checks)
  if (rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS();
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return failed;
}
