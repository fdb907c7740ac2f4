/* ----------------------------------------------------------------------
   WETLB - block of D3Q19 nodes: fused pull stream-collide, halos, walls
------------------------------------------------------------------------- */

#include "fluid_grid.h"
#include "fused_rows.h"
#include "walls.h"

#include <utility>

namespace WETLB {
namespace LB {

  template <typename Real>
  FluidGridT<Real>::FluidGridT(int nx, int ny, int nz) : BlockStorage<Real>(nx, ny, nz)
  {
    next_.assign(D3Q19::Q * nodes_, Real(0));
  }

  template <typename Real>
  void FluidGridT<Real>::set_equilibrium(int i, int j, int k, double rho, const double u[3])
  {
    const std::size_t n = index(i, j, k);
    for (int q = 0; q < D3Q19::Q; q++) set_f(q, n, equilibrium(q, rho, u));
  }

  template <typename Real> std::size_t FluidGridT<Real>::memory_bytes() const
  {
    return (f_.size() + next_.size()) * sizeof(Real) + this->field_bytes();
  }

  template <typename Real>
  template <CollisionOperator OP, bool FIELD>
  bool FluidGridT<Real>::kernel(const CollisionParameters &p, const double force[3],
                                double usq_limit)
  {
    constexpr int Q = D3Q19::Q;
    const std::size_t stride = nodes_;
    return this->template sweep<OP, FIELD, false>(
        p, force, usq_limit, [&](std::size_t row, const Real **src, Real **dst) {
          for (int q = 0; q < Q; q++) {
            src[q] = f_.data() + q * stride + row + offset_[q];
            dst[q] = next_.data() + q * stride + row;
          }
        });
  }

  template <typename Real>
  bool FluidGridT<Real>::stream_collide(const CollisionParameters &p, const double force[3],
                                        double usq_limit)
  {
    const bool ok = this->dispatch(p, [&](auto op, auto field) {
      return kernel<decltype(op)::value, decltype(field)::value>(p, force, usq_limit);
    });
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
  void FluidGridT<Real>::prefetch_incoming_span(int i0, int i1, int j, int k) const
  {
    const long first = static_cast<long>(index(i0, j, k));
    for (int q = 0; q < D3Q19::Q; q++)
      detail::prefetch_span(f_.data() + q * nodes_ + first + offset_[q], i1 - i0);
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

  template <typename Real> void FluidGridT<Real>::pack_face(int dim, int side, void *buffer) const
  {
    this->pack_layer(dim, this->interior_layer(dim, side), side, false, buffer);
  }

  template <typename Real> void FluidGridT<Real>::unpack_halo(int dim, int side, const void *buffer)
  {
    this->unpack_layer(dim, this->halo_layer(dim, side), -side, false, buffer);
  }

  template <typename Real>
  void FluidGridT<Real>::fill_wall(int dim, int side, const double u_wall[3], double rho_wall)
  {
    bounce_back_into_halo(*this, dim, side, u_wall, rho_wall, false);
  }

  template class FluidGridT<double>;
  template class FluidGridT<float>;

}    // namespace LB
}    // namespace WETLB
