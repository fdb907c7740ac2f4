/* ----------------------------------------------------------------------
   WETLB - block of D3Q19 nodes: fused pull stream-collide, halos, walls
------------------------------------------------------------------------- */

#include "fluid_grid.h"
#include "fused_rows.h"

#include <utility>

namespace WETLB {
namespace LB {

  using detail::crossing;

  template <typename Real> FluidGridT<Real>::FluidGridT(int nx, int ny, int nz) : n_{nx, ny, nz}
  {
    nodes_ = static_cast<std::size_t>(nx + 2) * (ny + 2) * (nz + 2);
    f_.assign(D3Q19::Q * nodes_, Real(0));
    next_.assign(D3Q19::Q * nodes_, Real(0));
    const long sx = 1, sy = nx + 2, sz = static_cast<long>(nx + 2) * (ny + 2);
    for (int q = 0; q < D3Q19::Q; q++)
      offset_[q] = -(D3Q19::c[q][0] * sx + D3Q19::c[q][1] * sy + D3Q19::c[q][2] * sz);
  }

  template <typename Real> void FluidGridT<Real>::set_equilibrium(double rho, const double u[3])
  {
    for (int k = 0; k < n_[2]; k++)
      for (int j = 0; j < n_[1]; j++)
        for (int i = 0; i < n_[0]; i++) set_equilibrium(i, j, k, rho, u);
  }

  template <typename Real>
  void FluidGridT<Real>::set_equilibrium(int i, int j, int k, double rho, const double u[3])
  {
    const std::size_t n = index(i, j, k);
    for (int q = 0; q < D3Q19::Q; q++) set_f(q, n, equilibrium(q, rho, u));
  }

  template <typename Real> std::size_t FluidGridT<Real>::memory_bytes() const
  {
    return (f_.size() + next_.size()) * sizeof(Real) + field_bytes();
  }

  void FluidBlock::enable_force_field()
  {
    if (has_force_field()) return;
    const std::size_t n = nodes();
    for (auto &c : field_) c.assign(n, 0.0);
    rows_.assign(static_cast<std::size_t>(size(1)) * size(2), 0);
  }

  template <typename Real>
  template <CollisionOperator OP, bool FIELD>
  bool FluidGridT<Real>::kernel(const CollisionParameters &p, const double force[3],
                                double usq_limit)
  {
    bool ok = true;
    constexpr int Q = D3Q19::Q;
    const std::size_t stride = nodes_;
    const int nx = n_[0];
    const double wm = OP == CollisionOperator::TRT ? p.omega_minus : p.omega_plus;
    const Real *src[Q];
    Real *dst[Q];
    for (int k = 0; k < n_[2]; k++)
      for (int j = 0; j < n_[1]; j++) {
        const std::size_t row = index(0, j, k);
        for (int q = 0; q < Q; q++) {
          src[q] = f_.data() + q * stride + row + offset_[q];
          dst[q] = next_.data() + q * stride + row;
        }
        const double *field[3] = {nullptr, nullptr, nullptr};
        const bool forced = FIELD && rows_[j + static_cast<std::size_t>(n_[1]) * k];
        if (forced)
          for (int c = 0; c < 3; c++) field[c] = field_[c].data() + row;
        ok &= detail::collide_row<OP, false, Real>(nx, src, dst, force, field, forced, p.omega_plus, wm,
                                            usq_limit);
      }
    return ok;
  }

  template <typename Real>
  bool FluidGridT<Real>::stream_collide(const CollisionParameters &p, const double force[3],
                                        double usq_limit)
  {
    bool ok = true;
    const bool field = has_force_field();
    switch (p.op) {
      case CollisionOperator::BGK:
        ok = field ? kernel<CollisionOperator::BGK, true>(p, force, usq_limit)
                   : kernel<CollisionOperator::BGK, false>(p, force, usq_limit);
        break;
      case CollisionOperator::TRT:
        ok = field ? kernel<CollisionOperator::TRT, true>(p, force, usq_limit)
                   : kernel<CollisionOperator::TRT, false>(p, force, usq_limit);
        break;
      case CollisionOperator::Regularized:
        ok = field ? kernel<CollisionOperator::Regularized, true>(p, force, usq_limit)
                   : kernel<CollisionOperator::Regularized, false>(p, force, usq_limit);
        break;
    }
    std::swap(f_, next_);
    return ok;
  }

  template <typename Real>
  void FluidGridT<Real>::node_moments(int i, int j, int k, const double force[3], double &rho,
                                      double u[3]) const
  {
    double fl[D3Q19::Q];
    const std::size_t n = index(i, j, k);
    for (int q = 0; q < D3Q19::Q; q++) fl[q] = f(q, n);
    // the grid holds post-collision populations, whose momentum already has the force of the step:
    // sum f* c = sum f c + F, so the velocity of the step is (sum f* c - F/2) / rho
    const double minus_force[3] = {-force[0], -force[1], -force[2]};
    moments(fl, minus_force, rho, u);
  }

  template <typename Real>
  void FluidGridT<Real>::incoming_moments(int i, int j, int k, double &rho, double mom[3]) const
  {
    // pull: f_q(x, t + 1) = f*_q(x - c_q, t)
    const long n = static_cast<long>(index(i, j, k));
    rho = mom[0] = mom[1] = mom[2] = 0.0;
    for (int q = 0; q < D3Q19::Q; q++) {
      const double g = f(q, static_cast<std::size_t>(n + offset_[q]));
      rho += g;
      for (int d = 0; d < 3; d++) mom[d] += D3Q19::c[q][d] * g;
    }
  }

  template <typename Real>
  void FluidGridT<Real>::shift_incoming(int i, int j, int k, const double du[3])
  {
    double rho, mom[3];
    incoming_moments(i, j, k, rho, mom);
    const double u[3] = {mom[0] / rho, mom[1] / rho, mom[2] / rho};
    const long n = static_cast<long>(index(i, j, k));
    for (int q = 0; q < D3Q19::Q; q++) {
      const auto src = static_cast<std::size_t>(n + offset_[q]);
      set_f(q, src, f(q, src) + equilibrium_shift(q, rho, u, du));
    }
  }

  template <typename Real>
  void FluidGridT<Real>::incoming_moments_span(int i0, int i1, int j, int k, double *rho,
                                               double *mom) const
  {
    // the 19 pulled populations of a node in registers, as in the fused kernel
    const long first = static_cast<long>(index(i0, j, k));
    const Real *src[D3Q19::Q];
    double shift[D3Q19::Q];
    for (int q = 0; q < D3Q19::Q; q++) {
      src[q] = f_.data() + q * nodes_ + first + offset_[q];
      shift[q] = kShift * D3Q19::w[q];
    }
    detail::moments_row<Real>(i1 - i0, src, shift, rho, mom);
  }

  template <typename Real> double FluidGridT<Real>::node_density(int i, int j, int k) const
  {
    const std::size_t n = index(i, j, k);
    double rho = 0.0;
    for (int q = 0; q < D3Q19::Q; q++) rho += f(q, n);
    return rho;
  }

  template <typename Real> void FluidGridT<Real>::face_range(int dim, int lo[3], int hi[3]) const
  {
    for (int d = 0; d < 3; d++) {
      lo[d] = d < dim ? -1 : 0;
      hi[d] = d < dim ? n_[d] + 1 : n_[d];    // exclusive
    }
  }

  template <typename Real> std::size_t FluidGridT<Real>::face_values(int dim) const
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    std::size_t count = 5;
    for (int d = 0; d < 3; d++)
      if (d != dim) count *= hi[d] - lo[d];
    return count;
  }

  template <typename Real> void FluidGridT<Real>::pack_face(int dim, int side, void *buffer) const
  {
    int lo[3], hi[3], qs[5];
    face_range(dim, lo, hi);
    lo[dim] = side < 0 ? 0 : n_[dim] - 1;
    hi[dim] = lo[dim] + 1;
    const int nq = crossing(dim, side, qs);
    const int len = hi[0] - lo[0];
    Real *out = static_cast<Real *>(buffer);
    std::size_t m = 0;
    for (int a = 0; a < nq; a++) {
      const Real *f = f_.data() + qs[a] * nodes_;
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++) {
          const Real *row = f + index(lo[0], j, k);
          for (int i = 0; i < len; i++) out[m++] = row[i];
        }
    }
  }

  template <typename Real> void FluidGridT<Real>::unpack_halo(int dim, int side, const void *buffer)
  {
    int lo[3], hi[3], qs[5];
    face_range(dim, lo, hi);
    lo[dim] = side < 0 ? -1 : n_[dim];
    hi[dim] = lo[dim] + 1;
    const int nq = crossing(dim, -side, qs);
    const int len = hi[0] - lo[0];
    const Real *in = static_cast<const Real *>(buffer);
    std::size_t m = 0;
    for (int a = 0; a < nq; a++) {
      Real *f = f_.data() + qs[a] * nodes_;
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++) {
          Real *row = f + index(lo[0], j, k);
          for (int i = 0; i < len; i++) row[i] = in[m++];
        }
    }
  }

  template <typename Real> void FluidGridT<Real>::copy_periodic(int dim)
  {
    halo_buffer_.resize(face_values(dim));
    pack_face(dim, +1, halo_buffer_.data());    // leaving the top enters at the bottom
    unpack_halo(dim, -1, halo_buffer_.data());
    pack_face(dim, -1, halo_buffer_.data());
    unpack_halo(dim, +1, halo_buffer_.data());
  }

  template <typename Real>
  void FluidGridT<Real>::fill_wall(int dim, int side, const double u_wall[3], double rho_wall)
  {
    int lo[3], hi[3];
    for (int d = 0; d < 3; d++) {
      lo[d] = -1;
      hi[d] = n_[d] + 1;
    }
    lo[dim] = side < 0 ? -1 : n_[dim];
    hi[dim] = lo[dim] + 1;
    for (int q = 0; q < D3Q19::Q; q++) {
      const int *c = D3Q19::c[q];
      if (c[dim] != -side) continue;    // only directions pointing from the wall into the block
      const int opp = D3Q19::opposite[q];
      // w_q = w_opp, so the shifted storage takes the same formula
      const double moving =
          6.0 * D3Q19::w[q] * rho_wall * (c[0] * u_wall[0] + c[1] * u_wall[1] + c[2] * u_wall[2]);
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++)
          for (int i = lo[0]; i < hi[0]; i++) {
            const int x = i + c[0], y = j + c[1], z = k + c[2];
            if (x < -1 || x > n_[0] || y < -1 || y > n_[1] || z < -1 || z > n_[2]) continue;
            f_[q * nodes_ + index(i, j, k)] =
                static_cast<Real>(f_[opp * nodes_ + index(x, y, z)] + moving);
          }
    }
  }

  template class FluidGridT<double>;
  template class FluidGridT<float>;

}    // namespace LB
}    // namespace WETLB
