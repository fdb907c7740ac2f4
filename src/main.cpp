/* ----------------------------------------------------------------------
   WETLB - lmp: the installed LAMMPS library with every WETLB style registered.
   Takes LAMMPS's own command-line options (-in, -var, -log, -screen, ...).
------------------------------------------------------------------------- */

#include "input.h"
#include "lammps.h"
#include "wetlb_styles.h"

#include <mpi.h>

using namespace LAMMPS_NS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  auto *lammps = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  WETLB::register_styles(lammps);
  lammps->input->file();
  delete lammps;
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
