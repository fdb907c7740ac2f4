/* ----------------------------------------------------------------------
   WETLB - block of D3Q19 nodes: fused pull stream-collide, halos, walls
------------------------------------------------------------------------- */

#include "fluid_grid.h"

#include <utility>

namespace WETLB {
namespace LB {

  namespace {

    // the 5 directions that cross a face of dimension dim towards side (c[q][dim] == side)
    int crossing(int dim, int side, int q[5])
    {
      int n = 0;
      for (int k = 0; k < D3Q19::Q; k++)
        if (D3Q19::c[k][dim] == side) q[n++] = k;
      return n;
    }

    // One pass over a row for BGK and TRT: the 19 pulled populations of a node in registers, the loops
    // over directions unrolled at compile time, the loop over the row vectorized. The arithmetic is
    // that of collide<OP> (collision.h), which the tests compare it with. FIELD: the row's nodes add
    // their own force density field[c][i] to the uniform force.
    template <CollisionOperator OP, bool FIELD, typename Real>
    inline bool collide_row_fused(int nx, const Real *const src[D3Q19::Q],
                                  Real *const dst[D3Q19::Q], const double force[3],
                                  const double *const field[3], double wp, double wm,
                                  double usq_limit)
    {
      int bad = 0;
      constexpr int Q = D3Q19::Q;
      constexpr double shift = FluidGridT<Real>::kShift;
      const double *__restrict gx = field[0];
      const double *__restrict gy = field[1];
      const double *__restrict gz = field[2];
      const double sp = 1.0 - 0.5 * wp, sm = 1.0 - 0.5 * wm;
      const Real *__restrict s[Q];
      Real *__restrict d[Q];
#pragma GCC unroll 19
      for (int q = 0; q < Q; q++) {
        s[q] = src[q];
        d[q] = dst[q];
      }
#pragma GCC ivdep
      for (int i = 0; i < nx; i++) {
        double f[Q];
        const double fx = FIELD ? force[0] + gx[i] : force[0];
        const double fy = FIELD ? force[1] + gy[i] : force[1];
        const double fz = FIELD ? force[2] + gz[i] : force[2];
#pragma GCC unroll 19
        for (int q = 0; q < Q; q++) f[q] = static_cast<double>(s[q][i]) + shift * D3Q19::w[q];
        double rho = 0.0, jx = 0.0, jy = 0.0, jz = 0.0;
#pragma GCC unroll 19
        for (int q = 0; q < Q; q++) {
          rho += f[q];
          jx += D3Q19::c[q][0] * f[q];
          jy += D3Q19::c[q][1] * f[q];
          jz += D3Q19::c[q][2] * f[q];
        }
        const double inv = 1.0 / rho;
        const double ux = (jx + 0.5 * fx) * inv, uy = (jy + 0.5 * fy) * inv,
                     uz = (jz + 0.5 * fz) * inv;
        const double usq = ux * ux + uy * uy + uz * uz;
        const double uf = ux * fx + uy * fy + uz * fz;
        bad |= !(usq <= usq_limit);    // also true for NaN
        {
          const double w0 = D3Q19::w[0];
          const double feq = w0 * rho * (1.0 - 1.5 * usq);
          d[0][i] =
              static_cast<Real>(f[0] - wp * (f[0] - feq) + sp * w0 * (-3.0 * uf) - shift * w0);
        }
#pragma GCC unroll 9
        for (int q = 1; q < Q; q += 2) {
          const double cx = D3Q19::c[q][0], cy = D3Q19::c[q][1], cz = D3Q19::c[q][2];
          const double w = D3Q19::w[q];
          const double cf = cx * fx + cy * fy + cz * fz;
          const double cu = cx * ux + cy * uy + cz * uz;
          // equilibrium and source split into even and odd parts in c
          const double even_eq = w * rho * (1.0 + 4.5 * cu * cu - 1.5 * usq);
          const double odd_eq = w * rho * 3.0 * cu;
          const double even_src = w * (-3.0 * uf + 9.0 * cu * cf);
          const double odd_src = w * 3.0 * cf;
          const double fp = 0.5 * (f[q] + f[q + 1]), fm = 0.5 * (f[q] - f[q + 1]);
          const double dp = -wp * (fp - even_eq) + sp * even_src;
          const double dm = -wm * (fm - odd_eq) + sm * odd_src;
          d[q][i] = static_cast<Real>(f[q] + dp + dm - shift * w);
          d[q + 1][i] = static_cast<Real>(f[q + 1] + dp - dm - shift * w);
        }
      }
      return bad == 0;
    }

    // The regularized operator along a row in two passes: the moments up to second order of the
    // pulled populations (every direction in registers), then each pair of opposite directions from
    // the equilibrium, the Hermite projection of the non-equilibrium part and the source.
    template <bool FIELD, typename Real>
    bool collide_row_regularized(int nx, const Real *const src[D3Q19::Q], Real *const dst[D3Q19::Q],
                                 const double force[3], const double *const field[3],
                                 double omega, double *work, double usq_limit)
    {
      int bad = 0;
      constexpr int Q = D3Q19::Q;
      constexpr double shift = FluidGridT<Real>::kShift;
      const double sp = 1.0 - 0.5 * omega;
      double *__restrict rho = work;
      double *__restrict ux = rho + nx;
      double *__restrict uy = ux + nx;
      double *__restrict uz = uy + nx;
      double *__restrict pxx = uz + nx;
      double *__restrict pyy = pxx + nx;
      double *__restrict pzz = pyy + nx;
      double *__restrict pxy = pzz + nx;
      double *__restrict pxz = pxy + nx;
      double *__restrict pyz = pxz + nx;
      double *__restrict usq = pyz + nx;
      double *__restrict uf = usq + nx;
      double *__restrict trace = uf + nx;
      double *__restrict gx = trace + nx;    // the force of each node
      double *__restrict gy = gx + nx;
      double *__restrict gz = gy + nx;
      for (int i = 0; i < nx; i++) {
        gx[i] = FIELD ? force[0] + field[0][i] : force[0];
        gy[i] = FIELD ? force[1] + field[1][i] : force[1];
        gz[i] = FIELD ? force[2] + field[2][i] : force[2];
      }
      const Real *__restrict s[Q];
      for (int q = 0; q < Q; q++) s[q] = src[q];
      for (int i = 0; i < nx; i++) {
        double r = 0.0, x = 0.0, y = 0.0, z = 0.0, xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0,
               yz = 0.0;
#pragma GCC unroll 19
        for (int q = 0; q < Q; q++) {
          const double g = static_cast<double>(s[q][i]) + shift * D3Q19::w[q];
          const int cx = D3Q19::c[q][0], cy = D3Q19::c[q][1], cz = D3Q19::c[q][2];
          r += g;
          x += cx * g;
          y += cy * g;
          z += cz * g;
          xx += cx * cx * g;
          yy += cy * cy * g;
          zz += cz * cz * g;
          xy += cx * cy * g;
          xz += cx * cz * g;
          yz += cy * cz * g;
        }
        const double inv = 1.0 / r;
        const double fx = gx[i], fy = gy[i], fz = gz[i];
        const double u = (x + 0.5 * fx) * inv, v = (y + 0.5 * fy) * inv, w = (z + 0.5 * fz) * inv;
        rho[i] = r;
        ux[i] = u;
        uy[i] = v;
        uz[i] = w;
        usq[i] = u * u + v * v + w * w;
        uf[i] = u * fx + v * fy + w * fz;
        bad |= !(usq[i] <= usq_limit);
        // Pi_neq = Pi - rho cs2 I - rho u u
        pxx[i] = xx - r * (D3Q19::cs2 + u * u);
        pyy[i] = yy - r * (D3Q19::cs2 + v * v);
        pzz[i] = zz - r * (D3Q19::cs2 + w * w);
        pxy[i] = xy - r * u * v;
        pxz[i] = xz - r * u * w;
        pyz[i] = yz - r * v * w;
        trace[i] = pxx[i] + pyy[i] + pzz[i];
      }
      {
        Real *__restrict d0 = dst[0];
        const double w0 = D3Q19::w[0];
        for (int i = 0; i < nx; i++) {
          const double feq = w0 * rho[i] * (1.0 - 1.5 * usq[i]);
          d0[i] = static_cast<Real>(feq + (1.0 - omega) * w0 * (-4.5 * D3Q19::cs2 * trace[i]) +
                                    sp * w0 * (-3.0 * uf[i]) - shift * w0);
        }
      }
      for (int q = 1; q < Q; q += 2) {
        Real *__restrict dq = dst[q];
        Real *__restrict dr = dst[q + 1];
        const double cx = D3Q19::c[q][0], cy = D3Q19::c[q][1], cz = D3Q19::c[q][2];
        const double w = D3Q19::w[q];
        const double c2[6] = {cx * cx, cy * cy, cz * cz, 2 * cx * cy, 2 * cx * cz, 2 * cy * cz};
        for (int i = 0; i < nx; i++) {
          const double cf = cx * gx[i] + cy * gy[i] + cz * gz[i];
          const double cu = cx * ux[i] + cy * uy[i] + cz * uz[i];
          const double even_eq = w * rho[i] * (1.0 + 4.5 * cu * cu - 1.5 * usq[i]);
          const double odd_eq = w * rho[i] * 3.0 * cu;
          const double even_src = w * (-3.0 * uf[i] + 9.0 * cu * cf);
          const double odd_src = w * 3.0 * cf;
          const double qpi = c2[0] * pxx[i] + c2[1] * pyy[i] + c2[2] * pzz[i] + c2[3] * pxy[i] +
              c2[4] * pxz[i] + c2[5] * pyz[i] - D3Q19::cs2 * trace[i];
          // first-order part of f - f_eq, 3 w c . (j - rho u) = -3/2 w c . F: the momentum changes by F
          const double even_neq = (1.0 - omega) * w * 4.5 * qpi;
          const double odd_neq = (1.0 - omega) * w * (-1.5 * cf);
          dq[i] = static_cast<Real>(even_eq + odd_eq + even_neq + odd_neq +
                                    sp * (even_src + odd_src) - shift * w);
          dr[i] = static_cast<Real>(even_eq - odd_eq + even_neq - odd_neq +
                                    sp * (even_src - odd_src) - shift * w);
        }
      }
      return bad == 0;
    }

  }    // namespace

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
    if (OP == CollisionOperator::Regularized) work_.resize(16 * static_cast<std::size_t>(nx));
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
        if constexpr (OP == CollisionOperator::Regularized) {
          if (forced)
            ok &= collide_row_regularized<true, Real>(nx, src, dst, force, field, p.omega_plus,
                                                      work_.data(), usq_limit);
          else
            ok &= collide_row_regularized<false, Real>(nx, src, dst, force, field, p.omega_plus,
                                                       work_.data(), usq_limit);
        } else {
          if (forced)
            ok &= collide_row_fused<OP, true, Real>(nx, src, dst, force, field, p.omega_plus, wm,
                                                    usq_limit);
          else
            ok &= collide_row_fused<OP, false, Real>(nx, src, dst, force, field, p.omega_plus, wm,
                                                     usq_limit);
        }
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
  void FluidGridT<Real>::incoming_moments_span(int i0, int i1, int j, int k, double *rho,
                                               double *mom) const
  {
    // the 19 pulled populations of a node in registers, as in the fused kernel
    constexpr int Q = D3Q19::Q;
    const int n = i1 - i0;
    const long first = static_cast<long>(index(i0, j, k));
    const Real *__restrict src[Q];
#pragma GCC unroll 19
    for (int q = 0; q < Q; q++) src[q] = f_.data() + q * nodes_ + first + offset_[q];
    for (int i = 0; i < n; i++) {
      double r = 0.0, x = 0.0, y = 0.0, z = 0.0;
#pragma GCC unroll 19
      for (int q = 0; q < Q; q++) {
        const double g = static_cast<double>(src[q][i]) + kShift * D3Q19::w[q];
        r += g;
        x += D3Q19::c[q][0] * g;
        y += D3Q19::c[q][1] * g;
        z += D3Q19::c[q][2] * g;
      }
      rho[i] = r;
      mom[3 * i] = x;
      mom[3 * i + 1] = y;
      mom[3 * i + 2] = z;
    }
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
