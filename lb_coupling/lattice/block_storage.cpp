/* ----------------------------------------------------------------------
   WETLB - the storage and face packing the two D3Q19 grids share
------------------------------------------------------------------------- */

#include "block_storage.h"
#include "fused_rows.h"

namespace WETLB {
namespace LB {

  using detail::crossing;

  template <typename Real>
  BlockStorage<Real>::BlockStorage(int nx, int ny, int nz) : n_{nx, ny, nz}
  {
    nodes_ = static_cast<std::size_t>(nx + 2) * (ny + 2) * (nz + 2);
    f_.assign(D3Q19::Q * nodes_, Real(0));
    const long sx = 1, sy = nx + 2, sz = static_cast<long>(nx + 2) * (ny + 2);
    for (int q = 0; q < D3Q19::Q; q++)
      offset_[q] = -(D3Q19::c[q][0] * sx + D3Q19::c[q][1] * sy + D3Q19::c[q][2] * sz);
  }

  template <typename Real> void BlockStorage<Real>::set_equilibrium(double rho, const double u[3])
  {
    for (int k = 0; k < n_[2]; k++)
      for (int j = 0; j < n_[1]; j++)
        for (int i = 0; i < n_[0]; i++) set_equilibrium(i, j, k, rho, u);
  }

  template <typename Real> void BlockStorage<Real>::face_range(int dim, int lo[3], int hi[3]) const
  {
    for (int d = 0; d < 3; d++) {
      lo[d] = d < dim ? -1 : 0;
      hi[d] = d < dim ? n_[d] + 1 : n_[d];    // exclusive
    }
  }

  template <typename Real> std::size_t BlockStorage<Real>::face_values(int dim) const
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    std::size_t count = 5;
    for (int d = 0; d < 3; d++)
      if (d != dim) count *= hi[d] - lo[d];
    return count;
  }

  template <typename Real>
  void BlockStorage<Real>::pack_layer(int dim, int layer, int toward, bool opposite,
                                      void *buffer) const
  {
    int lo[3], hi[3], qs[5];
    face_range(dim, lo, hi);
    lo[dim] = layer;
    hi[dim] = lo[dim] + 1;
    const int nq = crossing(dim, toward, qs);
    const int len = hi[0] - lo[0];
    Real *out = static_cast<Real *>(buffer);
    std::size_t m = 0;
    for (int a = 0; a < nq; a++) {
      const Real *f = slot_data(opposite ? D3Q19::opposite[qs[a]] : qs[a]);
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++) {
          const Real *row = f + index(lo[0], j, k);
          for (int i = 0; i < len; i++) out[m++] = row[i];
        }
    }
  }

  template <typename Real>
  void BlockStorage<Real>::unpack_layer(int dim, int layer, int toward, bool opposite,
                                        const void *buffer)
  {
    int lo[3], hi[3], qs[5];
    face_range(dim, lo, hi);
    lo[dim] = layer;
    hi[dim] = lo[dim] + 1;
    const int nq = crossing(dim, toward, qs);
    const int len = hi[0] - lo[0];
    const Real *in = static_cast<const Real *>(buffer);
    std::size_t m = 0;
    for (int a = 0; a < nq; a++) {
      Real *f = slot_data(opposite ? D3Q19::opposite[qs[a]] : qs[a]);
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++) {
          Real *row = f + index(lo[0], j, k);
          for (int i = 0; i < len; i++) row[i] = in[m++];
        }
    }
  }

  template <typename Real> void BlockStorage<Real>::copy_periodic(int dim)
  {
    halo_buffer_.resize(face_values(dim));
    pack_face(dim, +1, halo_buffer_.data());    // leaving the top enters at the bottom
    unpack_halo(dim, -1, halo_buffer_.data());
    pack_face(dim, -1, halo_buffer_.data());
    unpack_halo(dim, +1, halo_buffer_.data());
  }

  template class BlockStorage<double>;
  template class BlockStorage<float>;

}    // namespace LB
}    // namespace WETLB
