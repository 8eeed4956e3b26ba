// lmp_mcdem: Debian's lmp with the styles of this folder. It reads its input exactly as lmp does
// (the same LAMMPS constructor takes -in, -log, -var and the other switches), after entering the
// styles in the instance's maps: Debian's LAMMPS has no plugin loader.
#include "lammps/mcdem_styles.h"

#include "input.h"
#include "lammps.h"

#include <mpi.h>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  mcdem::lammps::register_styles(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
}
