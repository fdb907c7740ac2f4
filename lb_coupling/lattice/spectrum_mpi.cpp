/* ----------------------------------------------------------------------
   WETLB - kinetic-energy spectrum of a velocity field distributed over MPI ranks (FFTW MPI)
------------------------------------------------------------------------- */

#include "spectrum_mpi.h"

#include <algorithm>
#include <climits>
#include <fftw3-mpi.h>
#include <new>
#include <stdexcept>

namespace WETLB {
namespace LB {

  namespace {
    constexpr int kTag = 7301;
    constexpr int kBlockInts = 8;    // offset[3], count[3], slab start, slab count
  }    // namespace

  DistributedSpectrum::DistributedSpectrum(const int n[3], const double length[3],
                                           const int offset[3], const int count[3],
                                           MPI_Comm comm) :
      layout_(n, length), comm_(MPI_COMM_NULL), data_(nullptr), alloc_(0), plan_(nullptr)
  {
    for (int d = 0; d < 3; d++) {
      n_[d] = n[d];
      offset_[d] = offset[d];
      count_[d] = count[d];
      if (count[d] < 0 || offset[d] < 0 || offset[d] + count[d] > n[d])
        throw std::invalid_argument("DistributedSpectrum: the block lies outside the lattice");
    }
    const int hx = n[0] / 2 + 1;
    MPI_Comm_dup(comm, &comm_);
    fftw_mpi_init();    // idempotent

    // FFTW's row-major order, the slowest index first: (n_z, n_y, n_x / 2 + 1) complex values,
    // distributed in slabs of z planes
    ptrdiff_t local_n = 0, local_start = 0;
    const ptrdiff_t alloc = fftw_mpi_local_size_3d(n[2], n[1], hx, comm_, &local_n, &local_start);
    slab_start_ = static_cast<int>(local_start);
    slab_count_ = static_cast<int>(local_n);
    alloc_ = std::max<std::size_t>(1, static_cast<std::size_t>(alloc));
    data_ = fftw_alloc_complex(alloc_);
    if (!data_) throw std::bad_alloc();
    plan_ = fftw_mpi_plan_dft_r2c_3d(n[2], n[1], n[0], static_cast<double *>(data_),
                                     static_cast<fftw_complex *>(data_), comm_, FFTW_ESTIMATE);
    if (!plan_) {
      fftw_free(data_);
      MPI_Comm_free(&comm_);
      throw std::runtime_error("DistributedSpectrum: FFTW could not make a plan");
    }

    // who sends which planes to whom: every rank's block and slab
    int nprocs = 1, me = 0;
    MPI_Comm_size(comm_, &nprocs);
    MPI_Comm_rank(comm_, &me);
    const int mine[kBlockInts] = {offset[0], offset[1], offset[2], count[0],
                                  count[1],  count[2],  slab_start_, slab_count_};
    std::vector<int> all(static_cast<std::size_t>(kBlockInts) * nprocs);
    MPI_Allgather(mine, kBlockInts, MPI_INT, all.data(), kBlockInts, MPI_INT, comm_);
    std::size_t at = 0;
    for (int p = 0; p < nprocs; p++) {
      const int *b = &all[static_cast<std::size_t>(kBlockInts) * p];
      // planes of my block in p's slab
      if (count[0] > 0 && count[1] > 0) {
        const int z0 = std::max(offset[2], b[6]), z1 = std::min(offset[2] + count[2], b[6] + b[7]);
        if (z1 > z0)
          sends_.push_back({p, z0, z1 - z0, {offset[0], offset[1], offset[2]},
                            {count[0], count[1], count[2]}, 0});
      }
      // planes of p's block in my slab
      if (b[3] > 0 && b[4] > 0) {
        const int z0 = std::max(b[2], slab_start_),
                  z1 = std::min(b[2] + b[5], slab_start_ + slab_count_);
        if (z1 > z0) {
          receives_.push_back({p, z0, z1 - z0, {b[0], b[1], b[2]}, {b[3], b[4], b[5]}, at});
          at += 3 * static_cast<std::size_t>(b[3]) * b[4] * (z1 - z0);
        }
      }
    }
    // every transfer's count in an int, decided alike on every rank
    int too_large = 0;
    for (const auto *pieces : {&sends_, &receives_})
      for (const Piece &piece : *pieces)
        if (3.0 * piece.count[0] * piece.count[1] * piece.nz > static_cast<double>(INT_MAX))
          too_large = 1;
    MPI_Allreduce(MPI_IN_PLACE, &too_large, 1, MPI_INT, MPI_MAX, comm_);
    if (too_large) {
      fftw_destroy_plan(static_cast<fftw_plan>(plan_));
      fftw_free(data_);
      MPI_Comm_free(&comm_);
      throw std::invalid_argument(
          "DistributedSpectrum: the planes one rank sends another exceed an MPI count");
    }
    received_.assign(at, 0.0);

    // this rank's share of the half spectrum: shells and weights, and the modes of every shell
    const std::size_t half = static_cast<std::size_t>(slab_count_) * n[1] * hx;
    shell_.resize(half);
    weight_.resize(half);
    std::vector<long> modes(layout_.shells(), 0);
    for (int k = 0; k < slab_count_; k++)
      for (int j = 0; j < n[1]; j++)
        for (int i = 0; i < hx; i++) {
          const int m[3] = {i, ShellLayout::signed_index(j, n[1]),
                            ShellLayout::signed_index(slab_start_ + k, n[2])};
          const std::size_t h =
              static_cast<std::size_t>(i) + hx * (j + static_cast<std::size_t>(n[1]) * k);
          shell_[h] = layout_.shell_of(m);
          weight_[h] = ShellLayout::r2c_weight(i, n[0]);
          modes[shell_[h]] += weight_[h];
        }
    modes_.assign(layout_.shells(), 0);
    MPI_Allreduce(modes.data(), modes_.data(), layout_.shells(), MPI_LONG, MPI_SUM, comm_);
    partial_.assign(layout_.shells(), 0.0);
  }

  DistributedSpectrum::~DistributedSpectrum()
  {
    fftw_destroy_plan(static_cast<fftw_plan>(plan_));
    fftw_free(data_);
    if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
  }

  std::size_t DistributedSpectrum::bytes() const
  {
    return sizeof(double) * (2 * alloc_ + received_.size() + partial_.size()) +
        shell_.size() * (sizeof(int) + 1);
  }

  void DistributedSpectrum::compute(const double *u, double *energy)
  {
    // the planes of the blocks to the slabs: a block's z planes are contiguous in u
    std::vector<MPI_Request> requests(sends_.size() + receives_.size());
    std::size_t r = 0;
    for (const Piece &piece : receives_)
      MPI_Irecv(received_.data() + piece.at, 3 * piece.count[0] * piece.count[1] * piece.nz,
                MPI_DOUBLE, piece.rank, kTag, comm_, &requests[r++]);
    const std::size_t plane = 3 * static_cast<std::size_t>(count_[0]) * count_[1];
    for (const Piece &piece : sends_)
      MPI_Isend(u + plane * (piece.z0 - offset_[2]), static_cast<int>(plane) * piece.nz,
                MPI_DOUBLE, piece.rank, kTag, comm_, &requests[r++]);
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);

    const int hx = n_[0] / 2 + 1;
    const std::size_t row = 2 * static_cast<std::size_t>(hx);    // padded real row
    double *real = static_cast<double *>(data_);
    const fftw_complex *out = static_cast<const fftw_complex *>(data_);
    std::fill(partial_.begin(), partial_.end(), 0.0);
    for (int c = 0; c < 3; c++) {
      for (const Piece &piece : receives_) {
        const double *v = received_.data() + piece.at + c;
        for (int k = 0; k < piece.nz; k++)
          for (int j = 0; j < piece.count[1]; j++) {
            double *dst = real +
                row * (static_cast<std::size_t>(piece.offset[1] + j) +
                       static_cast<std::size_t>(n_[1]) * (piece.z0 - slab_start_ + k)) +
                piece.offset[0];
            for (int i = 0; i < piece.count[0]; i++, v += 3) dst[i] = *v;
          }
      }
      fftw_execute(static_cast<fftw_plan>(plan_));
      for (std::size_t h = 0; h < shell_.size(); h++)
        partial_[shell_[h]] += weight_[h] * (out[h][0] * out[h][0] + out[h][1] * out[h][1]);
    }
    MPI_Allreduce(partial_.data(), energy, layout_.shells(), MPI_DOUBLE, MPI_SUM, comm_);
    // Parseval, as in EnergySpectrum::compute
    const double nodes = static_cast<double>(n_[0]) * n_[1] * n_[2];
    const double norm = 0.5 / (nodes * nodes);
    for (int s = 0; s < layout_.shells(); s++) energy[s] *= norm;
  }

}    // namespace LB
}    // namespace WETLB
