/* ----------------------------------------------------------------------
   WETLB - block of D3Q19 nodes streamed in place (AA pattern): kernels, halos, walls
------------------------------------------------------------------------- */

#include "fluid_grid_aa.h"
#include "fused_rows.h"

namespace WETLB {
namespace LB {

  using detail::crossing;

  template <typename Real> FluidGridAA<Real>::FluidGridAA(int nx, int ny, int nz) : n_{nx, ny, nz}
  {
    nodes_ = static_cast<std::size_t>(nx + 2) * (ny + 2) * (nz + 2);
    f_.assign(D3Q19::Q * nodes_, Real(0));
    const long sx = 1, sy = nx + 2, sz = static_cast<long>(nx + 2) * (ny + 2);
    for (int q = 0; q < D3Q19::Q; q++)
      offset_[q] = -(D3Q19::c[q][0] * sx + D3Q19::c[q][1] * sy + D3Q19::c[q][2] * sz);
  }

  template <typename Real> std::size_t FluidGridAA<Real>::memory_bytes() const
  {
    return f_.size() * sizeof(Real) + field_bytes();
  }

  template <typename Real> void FluidGridAA<Real>::set_equilibrium(double rho, const double u[3])
  {
    for (int k = 0; k < n_[2]; k++)
      for (int j = 0; j < n_[1]; j++)
        for (int i = 0; i < n_[0]; i++) set_equilibrium(i, j, k, rho, u);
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
    bool ok = true;
    constexpr int Q = D3Q19::Q;
    const std::size_t stride = nodes_;
    const int nx = n_[0];
    const double wm = OP == CollisionOperator::TRT ? p.omega_minus : p.omega_plus;
    Real *f = f_.data();
    const Real *src[Q];
    Real *dst[Q];
    for (int k = 0; k < n_[2]; k++)
      for (int j = 0; j < n_[1]; j++) {
        const std::size_t row = index(0, j, k);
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
        const double *field[3] = {nullptr, nullptr, nullptr};
        const bool forced = FIELD && rows_[j + static_cast<std::size_t>(n_[1]) * k];
        if (forced)
          for (int c = 0; c < 3; c++) field[c] = field_[c].data() + row;
        ok &= detail::collide_row<OP, true, Real>(nx, src, dst, force, field, forced, p.omega_plus, wm,
                                            usq_limit);
      }
    return ok;
  }

  template <typename Real>
  bool FluidGridAA<Real>::stream_collide(const CollisionParameters &p, const double force[3],
                                         double usq_limit)
  {
    using Op = CollisionOperator;
    bool ok = true;
    const bool field = has_force_field();
    const bool push = parity_ == 0;
#define WETLB_AA_KERNEL(OP)                                          \
  ok = push ? (field ? kernel<OP, true, true>(p, force, usq_limit)   \
                     : kernel<OP, false, true>(p, force, usq_limit)) \
            : (field ? kernel<OP, true, false>(p, force, usq_limit)  \
                     : kernel<OP, false, false>(p, force, usq_limit))
    switch (p.op) {
      case Op::BGK:
        WETLB_AA_KERNEL(Op::BGK);
        break;
      case Op::TRT:
        WETLB_AA_KERNEL(Op::TRT);
        break;
      case Op::Regularized:
        WETLB_AA_KERNEL(Op::Regularized);
        break;
    }
#undef WETLB_AA_KERNEL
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

  template <typename Real> void FluidGridAA<Real>::face_range(int dim, int lo[3], int hi[3]) const
  {
    for (int d = 0; d < 3; d++) {
      lo[d] = d < dim ? -1 : 0;
      hi[d] = d < dim ? n_[d] + 1 : n_[d];    // exclusive
    }
  }

  template <typename Real> std::size_t FluidGridAA<Real>::face_values(int dim) const
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    std::size_t count = 5;
    for (int d = 0; d < 3; d++)
      if (d != dim) count *= hi[d] - lo[d];
    return count;
  }

  // forward: interior layer, post-collision populations leaving (slot opposite(q)); reverse: halo
  // layer, populations pushed out through the face (slot q)
  template <typename Real> void FluidGridAA<Real>::pack_face(int dim, int side, void *buffer) const
  {
    int lo[3], hi[3], qs[5];
    face_range(dim, lo, hi);
    const bool reverse = parity_ == 1;
    lo[dim] = reverse ? (side < 0 ? -1 : n_[dim]) : (side < 0 ? 0 : n_[dim] - 1);
    hi[dim] = lo[dim] + 1;
    const int nq = crossing(dim, side, qs);
    const int len = hi[0] - lo[0];
    Real *out = static_cast<Real *>(buffer);
    std::size_t m = 0;
    for (int a = 0; a < nq; a++) {
      const int s = reverse ? qs[a] : D3Q19::opposite[qs[a]];
      const Real *f = f_.data() + s * nodes_;
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++) {
          const Real *row = f + index(lo[0], j, k);
          for (int i = 0; i < len; i++) out[m++] = row[i];
        }
    }
  }

  // forward: into the halo layer (slot opposite(q) of the entering q); reverse: into the interior
  // layer (slot q)
  template <typename Real>
  void FluidGridAA<Real>::unpack_halo(int dim, int side, const void *buffer)
  {
    int lo[3], hi[3], qs[5];
    face_range(dim, lo, hi);
    const bool reverse = parity_ == 1;
    lo[dim] = reverse ? (side < 0 ? 0 : n_[dim] - 1) : (side < 0 ? -1 : n_[dim]);
    hi[dim] = lo[dim] + 1;
    const int nq = crossing(dim, -side, qs);
    const int len = hi[0] - lo[0];
    const Real *in = static_cast<const Real *>(buffer);
    std::size_t m = 0;
    for (int a = 0; a < nq; a++) {
      const int s = reverse ? qs[a] : D3Q19::opposite[qs[a]];
      Real *f = f_.data() + s * nodes_;
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++) {
          Real *row = f + index(lo[0], j, k);
          for (int i = 0; i < len; i++) row[i] = in[m++];
        }
    }
  }

  template <typename Real> void FluidGridAA<Real>::copy_periodic(int dim)
  {
    halo_buffer_.resize(face_values(dim));
    pack_face(dim, +1, halo_buffer_.data());    // what the upper neighbour (this block) needs
    unpack_halo(dim, -1, halo_buffer_.data());
    pack_face(dim, -1, halo_buffer_.data());
    unpack_halo(dim, +1, halo_buffer_.data());
  }

  template <typename Real>
  void FluidGridAA<Real>::fill_wall(int dim, int side, const double u_wall[3], double rho_wall)
  {
    const bool reverse = parity_ == 1;
    int lo[3], hi[3];
    for (int d = 0; d < 3; d++) {
      lo[d] = reverse ? 0 : -1;
      hi[d] = reverse ? n_[d] : n_[d] + 1;
    }
    if (reverse)
      lo[dim] = side < 0 ? 0 : n_[dim] - 1;    // the interior layer next to the wall
    else
      lo[dim] = side < 0 ? -1 : n_[dim];    // the wall's halo
    hi[dim] = lo[dim] + 1;
    for (int q = 0; q < D3Q19::Q; q++) {
      const int *c = D3Q19::c[q];
      if (c[dim] != -side) continue;    // only directions pointing from the wall into the block
      const int opp = D3Q19::opposite[q];
      // w_q = w_opp, so the shifted storage takes the same formula
      const double moving =
          6.0 * D3Q19::w[q] * rho_wall * (c[0] * u_wall[0] + c[1] * u_wall[1] + c[2] * u_wall[2]);
      Real *fq = f_.data() + q * nodes_;
      Real *fo = f_.data() + opp * nodes_;
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++)
          for (int i = lo[0]; i < hi[0]; i++) {
            if (reverse) {
              // f_q(x) = f*_{-q}(x) + moving, f*_{-q}(x) pushed into slot -q of x - c_q (the wall)
              const std::size_t x = index(i, j, k);
              fq[x] = static_cast<Real>(fo[x + offset_[q]] + moving);
            } else {
              // the halo node g: f*_q(g) (slot -q) = f*_{-q}(g + c_q) (slot q) + moving
              const int x = i + c[0], y = j + c[1], z = k + c[2];
              if (x < -1 || x > n_[0] || y < -1 || y > n_[1] || z < -1 || z > n_[2]) continue;
              fo[index(i, j, k)] = static_cast<Real>(fq[index(x, y, z)] + moving);
            }
          }
    }
  }

  template class FluidGridAA<double>;
  template class FluidGridAA<float>;

}    // namespace LB
}    // namespace WETLB
