/* ----------------------------------------------------------------------
   WETLB - block of D3Q19 nodes streamed in place (AA pattern): kernels, halos, walls
------------------------------------------------------------------------- */

#include "fluid_grid_aa.h"
#include "fused_rows.h"
#include "walls.h"

namespace WETLB {
namespace LB {

  template <typename Real>
  FluidGridAA<Real>::FluidGridAA(int nx, int ny, int nz) : BlockStorage<Real>(nx, ny, nz)
  {
  }

  template <typename Real> std::size_t FluidGridAA<Real>::memory_bytes() const
  {
    return f_.size() * sizeof(Real) + this->field_bytes();
  }

  template <typename Real>
  void FluidGridAA<Real>::set_equilibrium(int i, int j, int k, double rho, const double u[3])
  {
    const std::size_t n = index(i, j, k);
    for (int q = 0; q < D3Q19::Q; q++)
      set_slot(post_slot(q), post_node(q, n), equilibrium(q, rho, u));
  }

  // One step over the rows. PUSH (parity 0, odd step): pull f_q(x) from slot opposite(q) of x - c_q,
  // push f*_q(x) to slot q of x + c_q. Otherwise (parity 1, even step): read slot q of x, write
  // f*_q(x) to slot opposite(q) of x. The row kernels are those of FluidGridT.
  template <typename Real>
  template <CollisionOperator OP, bool FIELD, bool PUSH>
  bool FluidGridAA<Real>::kernel(const CollisionParameters &p, const double force[3],
                                 double usq_limit)
  {
    constexpr int Q = D3Q19::Q;
    const std::size_t stride = nodes_;
    Real *f = f_.data();
    return this->template sweep<OP, FIELD, true>(
        p, force, usq_limit, [&](std::size_t row, const Real **src, Real **dst) {
          for (int q = 0; q < Q; q++) {
            const int opp = D3Q19::opposite[q];
            if (PUSH) {
              src[q] = f + opp * stride + row + offset_[q];
              dst[q] = f + q * stride + row - offset_[q];
            } else {
              src[q] = f + q * stride + row;
              dst[q] = f + opp * stride + row;
            }
          }
        });
  }

  template <typename Real>
  bool FluidGridAA<Real>::stream_collide(const CollisionParameters &p, const double force[3],
                                         double usq_limit)
  {
    const bool push = parity_ == 0;
    const bool ok = this->dispatch(p, [&](auto op, auto field) {
      constexpr CollisionOperator OP = decltype(op)::value;
      constexpr bool FIELD = decltype(field)::value;
      return push ? kernel<OP, FIELD, true>(p, force, usq_limit)
                  : kernel<OP, FIELD, false>(p, force, usq_limit);
    });
    parity_ ^= 1;
    return ok;
  }

  template <typename Real>
  void FluidGridAA<Real>::node_moments(int i, int j, int k, const double force[3], double &rho,
                                       double u[3]) const
  {
    double fl[D3Q19::Q];
    const std::size_t n = index(i, j, k);
    for (int q = 0; q < D3Q19::Q; q++) fl[q] = slot(post_slot(q), post_node(q, n));
    // post-collision populations: the velocity of the step is (sum f* c - F/2) / rho
    const double minus_force[3] = {-force[0], -force[1], -force[2]};
    moments(fl, minus_force, rho, u);
  }

  template <typename Real> double FluidGridAA<Real>::node_density(int i, int j, int k) const
  {
    const std::size_t n = index(i, j, k);
    double rho = 0.0;
    for (int q = 0; q < D3Q19::Q; q++) rho += slot(post_slot(q), post_node(q, n));
    return rho;
  }

  template <typename Real>
  void FluidGridAA<Real>::incoming_moments(int i, int j, int k, double &rho, double mom[3]) const
  {
    const std::size_t n = index(i, j, k);
    rho = mom[0] = mom[1] = mom[2] = 0.0;
    for (int q = 0; q < D3Q19::Q; q++) {
      const double g = slot(incoming_slot(q), incoming_node(q, n));
      rho += g;
      for (int d = 0; d < 3; d++) mom[d] += D3Q19::c[q][d] * g;
    }
  }

  template <typename Real>
  void FluidGridAA<Real>::shift_incoming(int i, int j, int k, const double du[3])
  {
    double rho, mom[3];
    incoming_moments(i, j, k, rho, mom);
    const double u[3] = {mom[0] / rho, mom[1] / rho, mom[2] / rho};
    const std::size_t n = index(i, j, k);
    for (int q = 0; q < D3Q19::Q; q++) {
      const int s = incoming_slot(q);
      const std::size_t node = incoming_node(q, n);
      set_slot(s, node, slot(s, node) + equilibrium_shift(q, rho, u, du));
    }
  }

  template <typename Real>
  void FluidGridAA<Real>::incoming_moments_span(int i0, int i1, int j, int k, double *rho,
                                                double *mom) const
  {
    // the 19 incoming populations of a node in registers, along the row
    const std::size_t first = index(i0, j, k);
    const Real *src[D3Q19::Q];
    double shift[D3Q19::Q];
    for (int q = 0; q < D3Q19::Q; q++) {
      const int s = incoming_slot(q);
      src[q] = f_.data() + s * nodes_ + incoming_node(q, first);
      shift[q] = kShift * D3Q19::w[s];
    }
    detail::moments_row<Real>(i1 - i0, src, shift, rho, mom);
  }

  template <typename Real>
  void FluidGridAA<Real>::prefetch_incoming_span(int i0, int i1, int j, int k) const
  {
    const std::size_t first = index(i0, j, k);
    for (int q = 0; q < D3Q19::Q; q++) {
      const Real *src = f_.data() + incoming_slot(q) * nodes_ + incoming_node(q, first);
      detail::prefetch_span(src, i1 - i0);
    }
  }

  // forward: interior layer, post-collision populations leaving (slot opposite(q)); reverse: halo
  // layer, populations pushed out through the face (slot q)
  template <typename Real> void FluidGridAA<Real>::pack_face(int dim, int side, void *buffer) const
  {
    const bool reverse = parity_ == 1;
    this->pack_layer(dim, reverse ? this->halo_layer(dim, side) : this->interior_layer(dim, side),
                     side, !reverse, buffer);
  }

  // forward: into the halo layer (slot opposite(q) of the entering q); reverse: into the interior
  // layer (slot q)
  template <typename Real>
  void FluidGridAA<Real>::unpack_halo(int dim, int side, const void *buffer)
  {
    const bool reverse = parity_ == 1;
    this->unpack_layer(dim, reverse ? this->interior_layer(dim, side) : this->halo_layer(dim, side),
                       -side, !reverse, buffer);
  }

  // forward (parity 0): the halo node g gets f*_q(g) (slot -q) = f*_{-q}(g + c_q) (slot q) + the
  // wall term; reverse (parity 1): f_q(x) = f*_{-q}(x) + the wall term, f*_{-q}(x) pushed into
  // slot -q of the wall's node x - c_q
  template <typename Real>
  void FluidGridAA<Real>::fill_wall(int dim, int side, const double u_wall[3], double rho_wall)
  {
    if (parity_ == 1)
      bounce_back_into_interior(*this, dim, side, u_wall, rho_wall);
    else
      bounce_back_into_halo(*this, dim, side, u_wall, rho_wall, true);
  }

  template class FluidGridAA<double>;
  template class FluidGridAA<float>;

}    // namespace LB
}    // namespace WETLB
