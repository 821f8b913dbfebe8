// liggghts-sph: the stock LIGGGHTS 3.8 (libliggghts) with the project's styles (fix
// sph/ale) registered. Used exactly like `liggghts`: liggghts-sph -in in.case [-var ...],
// also under mpirun. This is LIGGGHTS' own main(); the styles come from the interposed
// Modify constructor in modify_interposer.cpp, linked into this executable.
#include <mpi.h>

#include "input.h"
#include "lammps.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  auto* lammps = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  lammps->input->file();
  delete lammps;
  MPI_Finalize();
  return 0;
}
