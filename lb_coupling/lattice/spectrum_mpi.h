/* -*- c++ -*- ----------------------------------------------------------
   WETLB - kinetic-energy spectrum of a velocity field distributed over MPI ranks (FFTW's MPI
   interface). MPI and FFTW only: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_SPECTRUM_MPI_H
#define WETLB_LB_SPECTRUM_MPI_H

#include "spectrum.h"

#include <cstddef>
#include <mpi.h>
#include <vector>

namespace WETLB {
namespace LB {

  // The spectrum of EnergySpectrum (spectrum.h: the same modes, shells and normalization) for a
  // field whose nodes are spread over the ranks of a communicator in blocks, as fix lb/ibm holds
  // its fluid: each rank holds the nodes [offset[d], offset[d] + count[d]) of the global
  // n[0] x n[1] x n[2] lattice, the blocks tile the lattice (any decomposition; a block may be
  // empty).
  //
  // FFTW's MPI transform works on slabs of z planes: compute() sends each rank's block, plane by
  // plane, to the ranks whose slabs hold those planes (point to point, only to the ranks whose
  // slabs the block meets), each rank transforms its slab and bins its share of the modes into the
  // shells, and the shells are summed over the ranks (one allreduce of shells() doubles). Traffic
  // per rank and call: its block, 3 doubles per node, and FFTW's own transposes of the slab. At
  // most n[2] ranks hold planes; the others only send.
  class DistributedSpectrum {
   public:
    // collective over comm; throws std::invalid_argument for an empty lattice or a block outside it
    DistributedSpectrum(const int n[3], const double length[3], const int offset[3],
                        const int count[3], MPI_Comm comm);
    ~DistributedSpectrum();
    DistributedSpectrum(const DistributedSpectrum &) = delete;
    DistributedSpectrum &operator=(const DistributedSpectrum &) = delete;

    int shells() const { return layout_.shells(); }
    double dk() const { return layout_.dk(); }
    long modes(int s) const { return modes_[s]; }    // over the whole lattice, on every rank
    int slab_start() const { return slab_start_; }    // the z planes this rank transforms
    int slab_count() const { return slab_count_; }
    std::size_t bytes() const;    // the buffers this rank holds

    // collective: E_s (shells() values, the same on every rank) for the field whose block on this
    // rank is u: the 3 components of block node (i, j, k) at u[3 (i + count[0] (j + count[1] k))]
    void compute(const double *u, double *energy);

   private:
    // a transfer of whole z planes of one block: planes [z0, z0 + nz) of rank `rank`'s block
    struct Piece {
      int rank;
      int z0, nz;
      int offset[3], count[3];    // that block
      std::size_t at;             // the first value in the receive buffer (receives only)
    };
    int n_[3];
    ShellLayout layout_;
    int count_[3], offset_[3];
    int slab_start_, slab_count_;
    MPI_Comm comm_;
    std::vector<Piece> sends_, receives_;
    std::vector<double> received_;
    // per value of this rank's slab of the half spectrum: its shell and its weight
    std::vector<int> shell_;
    std::vector<unsigned char> weight_;
    std::vector<long> modes_;
    std::vector<double> partial_;
    void *data_;    // fftw_complex[alloc]: the slab, in place (real rows padded to 2 (n_x / 2 + 1))
    std::size_t alloc_;
    void *plan_;    // fftw_plan
  };

}    // namespace LB
}    // namespace WETLB

#endif
