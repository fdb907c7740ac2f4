/* ----------------------------------------------------------------------
   WETLB - immersed-boundary coupling: the velocity window of a Coupler (its records, set up by
   the constructor) and the exchange of its halo between the direct-forcing passes; the bytes the
   coupler holds.
------------------------------------------------------------------------- */

#include "ib_coupling.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace WETLB {
namespace IB {

  Coupler::Coupler(const int global_n[3], const bool periodic[3], const int lo[3], const int n[3],
                   const CouplingOptions &options) :
      options_(options)
  {
    halo_ = options.kernel == DeltaKernel::Roma3 ? 2 : 3;
    points_ = options.kernel == DeltaKernel::Roma3 ? 3 : 4;
    for (int d = 0; d < 3; d++) {
      global_[d] = global_n[d];
      periodic_[d] = periodic[d];
      lo_[d] = lo[d];
      n_[d] = n[d];
      wn_[d] = n[d] + 2 * halo_;
    }
    const std::size_t size = static_cast<std::size_t>(wn_[0]) * wn_[1] * wn_[2];
    if (size > max_window_nodes())
      throw std::length_error("IB::Coupler: the velocity window of the block exceeds " +
                              std::to_string(max_window_nodes()) + " nodes");
    window_.resize(kRecord * size);
    claim_.assign(size, 0);
    for (std::size_t w = 0; w < size; w++) {
      double *r = &window_[kRecord * w];
      std::fill(r, r + kRecord, 0.0);
      r[kHalfInvRho] = 0.5;
      r[kRho] = 1.0;
    }
  }

  std::size_t Coupler::memory_bytes() const
  {
    return (window_.capacity() + span_rho_.capacity() + span_mom_.capacity() + span_dx_.capacity() +
            shell_[0].capacity() + shell_[1].capacity() + shell_[2].capacity() +
            shell_[3].capacity() + stencil_x_.capacity() + stencil_r_.capacity() +
            stencil_w_.capacity()) *
        sizeof(double) +
        stencil_first_.capacity() * sizeof(long) + markers_.capacity() * sizeof(Marker) +
        boxes_.capacity() * sizeof(Box) +
        (rows_.capacity() + previous_rows_.capacity() + sorted_rows_.capacity()) * sizeof(Row) +
        (row_start_.capacity() + first_row_.capacity() + sphere_rows_.capacity() +
         chunk_.capacity()) *
        sizeof(std::size_t) +
        stored_.capacity() + isolated_.capacity() + contained_.capacity() + span_whole_.capacity() +
        claim_.capacity() * sizeof(std::uint32_t) + first_marker_.capacity() * sizeof(std::size_t) +
        spheres_.capacity() * sizeof(Sphere) + sums_.capacity() * sizeof(ExactSum);
  }

  void Coupler::face_range(int dim, int lo[3], int hi[3]) const
  {
    for (int d = 0; d < 3; d++) {
      lo[d] = d < dim ? -halo_ : 0;
      hi[d] = d < dim ? n_[d] + halo_ : n_[d];
    }
  }

  std::size_t Coupler::face_values(int dim) const
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    std::size_t count = 3 * static_cast<std::size_t>(halo_);
    for (int d = 0; d < 3; d++)
      if (d != dim) count *= hi[d] - lo[d];
    return count;
  }

  void Coupler::pack_face(int dim, int side, double *buffer) const
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    lo[dim] = side < 0 ? 0 : n_[dim] - halo_;
    hi[dim] = lo[dim] + halo_;
    std::size_t m = 0;
    for (int c = 0; c < 3; c++)
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++)
          for (int i = lo[0]; i < hi[0]; i++) buffer[m++] = window_[kRecord * windex(i, j, k) + c];
  }

  void Coupler::unpack_halo(int dim, int side, const double *buffer)
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    lo[dim] = side < 0 ? -halo_ : n_[dim];
    hi[dim] = lo[dim] + halo_;
    std::size_t m = 0;
    for (int c = 0; c < 3; c++)
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++)
          for (int i = lo[0]; i < hi[0]; i++) window_[kRecord * windex(i, j, k) + c] = buffer[m++];
  }

  void Coupler::copy_periodic(int dim)
  {
    std::vector<double> buffer(face_values(dim));
    pack_face(dim, +1, buffer.data());
    unpack_halo(dim, -1, buffer.data());
    pack_face(dim, -1, buffer.data());
    unpack_halo(dim, +1, buffer.data());
  }

}    // namespace IB
}    // namespace WETLB
