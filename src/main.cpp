/* ----------------------------------------------------------------------
   WETLB - lmp: the installed LAMMPS library with every WETLB style registered.
   Takes LAMMPS's own command-line options (-in, -var, -log, -screen, ...).

   An ERROR ends the run as LAMMPS's own lmp ends it: LAMMPS built with exceptions (every release
   since 2023; Debian 12's is not) prints the message and throws, and the exception ends the
   process here (exit status 1, MPI finalized; MPI_Abort for an error on one rank).
------------------------------------------------------------------------- */

#include "exceptions.h"
#include "input.h"
#include "lammps.h"
#include "wetlb_styles.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

using namespace LAMMPS_NS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  try {
    auto *lammps = new LAMMPS(argc, argv, MPI_COMM_WORLD);
    WETLB::register_styles(lammps);
    lammps->input->file();
    delete lammps;
  } catch (LAMMPSAbortException &) {
    // Error::one: the other ranks may be anywhere
    MPI_Abort(MPI_COMM_WORLD, 1);
  } catch (LAMMPSException &) {
    // Error::all: every rank is here, the message printed
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Finalize();
    exit(1);
  } catch (std::exception &e) {
    fprintf(stderr, "ERROR: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
