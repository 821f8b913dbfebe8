// OpenMP threads of one rank when the run does not say (numerics.threads = 0 and no
// OMP_NUM_THREADS): the machine's cores shared among the ranks, so that mpirun -np N on N
// cores does not run N x N threads. Used by the standalone driver and the LIGGGHTS fix.
#pragma once
#include <omp.h>

#include <algorithm>
#include <cstdlib>

namespace sph_ale {

// `requested` if > 0; 0 (the OpenMP default) where OMP_NUM_THREADS is set; otherwise
// the cores per rank, at least 1.
inline int threads_per_rank(int requested, int ranks) {
  if (requested > 0 || std::getenv("OMP_NUM_THREADS")) return requested;
  return std::max(1, omp_get_num_procs() / std::max(1, ranks));
}

}  // namespace sph_ale
