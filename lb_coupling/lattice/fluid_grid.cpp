/* ----------------------------------------------------------------------
   WETLB - block of D3Q19 nodes: fused pull stream-collide, halos, walls
------------------------------------------------------------------------- */

#include "fluid_grid.h"

#include <utility>

namespace WETLB {
namespace LB {

FluidGrid::FluidGrid(int nx, int ny, int nz) : n_{nx, ny, nz}
{
  nodes_ = static_cast<std::size_t>(nx + 2) * (ny + 2) * (nz + 2);
  f_.assign(D3Q19::Q * nodes_, 0.0);
  next_.assign(D3Q19::Q * nodes_, 0.0);
  const long sx = 1, sy = nx + 2, sz = static_cast<long>(nx + 2) * (ny + 2);
  for (int q = 0; q < D3Q19::Q; q++)
    offset_[q] = -(D3Q19::c[q][0] * sx + D3Q19::c[q][1] * sy + D3Q19::c[q][2] * sz);
}

void FluidGrid::set_equilibrium(double rho, const double u[3])
{
  for (int k = 0; k < n_[2]; k++)
    for (int j = 0; j < n_[1]; j++)
      for (int i = 0; i < n_[0]; i++) set_equilibrium(i, j, k, rho, u);
}

void FluidGrid::set_equilibrium(int i, int j, int k, double rho, const double u[3])
{
  const std::size_t n = index(i, j, k);
  for (int q = 0; q < D3Q19::Q; q++) f_[q * nodes_ + n] = equilibrium(q, rho, u);
}

namespace {
// moments of one row of nodes
struct Row {
  const double *rho, *ux, *uy, *uz, *usq, *uf;
  const double *pxx, *pyy, *pzz, *pxy, *pxz, *pyz, *trace;    // Pi_neq (regularized only)
};

// density, momentum and (if wanted) second moment of the pulled populations along a row, in one
// pass with every direction in registers (the velocities are compile-time constants)
template <bool kSecondMoment>
inline void row_moments(int nx, const double *const src[D3Q19::Q], double *__restrict rho,
                        double *__restrict jx, double *__restrict jy, double *__restrict jz,
                        double *__restrict pxx, double *__restrict pyy, double *__restrict pzz,
                        double *__restrict pxy, double *__restrict pxz, double *__restrict pyz)
{
  const double *__restrict s[D3Q19::Q];
  for (int q = 0; q < D3Q19::Q; q++) s[q] = src[q];
  for (int i = 0; i < nx; i++) {
    double r = 0.0, x = 0.0, y = 0.0, z = 0.0;
    double xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0;
#pragma GCC unroll 19
    for (int q = 0; q < D3Q19::Q; q++) {
      const double g = s[q][i];
      const int cx = D3Q19::c[q][0], cy = D3Q19::c[q][1], cz = D3Q19::c[q][2];
      r += g;
      x += cx * g;
      y += cy * g;
      z += cz * g;
      if constexpr (kSecondMoment) {
        xx += cx * cx * g;
        yy += cy * cy * g;
        zz += cz * cz * g;
        xy += cx * cy * g;
        xz += cx * cz * g;
        yz += cy * cz * g;
      }
    }
    rho[i] = r;
    jx[i] = x;
    jy[i] = y;
    jz[i] = z;
    if constexpr (kSecondMoment) {
      pxx[i] = xx;
      pyy[i] = yy;
      pzz[i] = zz;
      pxy[i] = xy;
      pxz[i] = xz;
      pyz[i] = yz;
    }
  }
}

// post-collision populations of the directions q and q + 1 (opposite) along a row
template <CollisionOperator OP>
inline void collide_pair(int nx, int q, const double *__restrict sq, const double *__restrict sr,
                         double *__restrict dq, double *__restrict dr, const Row &m,
                         const double force[3], double wp, double wm)
{
  const double cx = D3Q19::c[q][0], cy = D3Q19::c[q][1], cz = D3Q19::c[q][2];
  const double w = D3Q19::w[q];
  const double cf = cx * force[0] + cy * force[1] + cz * force[2];
  const double sp = 1.0 - 0.5 * wp, sm = 1.0 - 0.5 * wm;
  const double c2[6] = {cx * cx, cy * cy, cz * cz, 2 * cx * cy, 2 * cx * cz, 2 * cy * cz};
  const double *__restrict rho = m.rho;
  const double *__restrict ux = m.ux;
  const double *__restrict uy = m.uy;
  const double *__restrict uz = m.uz;
  const double *__restrict usq = m.usq;
  const double *__restrict uf = m.uf;
  for (int i = 0; i < nx; i++) {
    const double cu = cx * ux[i] + cy * uy[i] + cz * uz[i];
    // equilibrium and source split into even and odd parts in c
    const double even_eq = w * rho[i] * (1.0 + 4.5 * cu * cu - 1.5 * usq[i]);
    const double odd_eq = w * rho[i] * 3.0 * cu;
    const double even_src = w * (-3.0 * uf[i] + 9.0 * cu * cf);
    const double odd_src = w * 3.0 * cf;
    if constexpr (OP == CollisionOperator::Regularized) {
      const double qpi = c2[0] * m.pxx[i] + c2[1] * m.pyy[i] + c2[2] * m.pzz[i] + c2[3] * m.pxy[i] +
          c2[4] * m.pxz[i] + c2[5] * m.pyz[i] - D3Q19::cs2 * m.trace[i];
      const double even_neq = (1.0 - wp) * w * 4.5 * qpi;
      const double odd_neq = (1.0 - wp) * w * (-1.5 * cf);
      dq[i] = even_eq + odd_eq + even_neq + odd_neq + sp * (even_src + odd_src);
      dr[i] = even_eq - odd_eq + even_neq - odd_neq + sp * (even_src - odd_src);
    } else {
      const double fp = 0.5 * (sq[i] + sr[i]), fm = 0.5 * (sq[i] - sr[i]);
      const double dp = -wp * (fp - even_eq) + sp * even_src;
      const double dm = -wm * (fm - odd_eq) + sm * odd_src;
      dq[i] = sq[i] + dp + dm;
      dr[i] = sr[i] + dp - dm;
    }
  }
}
}    // namespace

// One pass over a row for BGK and TRT: the 19 pulled populations of a node in registers, the loops
// over directions unrolled at compile time, the loop over the row vectorized.
template <CollisionOperator OP>
inline void collide_row_fused(int nx, const double *const src[D3Q19::Q],
                              double *const dst[D3Q19::Q], const double force[3], double wp,
                              double wm)
{
  constexpr int Q = D3Q19::Q;
  const double fx = force[0], fy = force[1], fz = force[2];
  const double sp = 1.0 - 0.5 * wp, sm = 1.0 - 0.5 * wm;
  const double *__restrict s[Q];
  double *__restrict d[Q];
#pragma GCC unroll 19
  for (int q = 0; q < Q; q++) {
    s[q] = src[q];
    d[q] = dst[q];
  }
#pragma GCC ivdep
  for (int i = 0; i < nx; i++) {
    double f[Q];
#pragma GCC unroll 19
    for (int q = 0; q < Q; q++) f[q] = s[q][i];
    double rho = 0.0, jx = 0.0, jy = 0.0, jz = 0.0;
#pragma GCC unroll 19
    for (int q = 0; q < Q; q++) {
      rho += f[q];
      jx += D3Q19::c[q][0] * f[q];
      jy += D3Q19::c[q][1] * f[q];
      jz += D3Q19::c[q][2] * f[q];
    }
    const double inv = 1.0 / rho;
    const double ux = (jx + 0.5 * fx) * inv, uy = (jy + 0.5 * fy) * inv, uz = (jz + 0.5 * fz) * inv;
    const double usq = ux * ux + uy * uy + uz * uz;
    const double uf = ux * fx + uy * fy + uz * fz;
    {
      const double w0 = D3Q19::w[0];
      const double feq = w0 * rho * (1.0 - 1.5 * usq);
      d[0][i] = f[0] - wp * (f[0] - feq) + sp * w0 * (-3.0 * uf);
    }
#pragma GCC unroll 9
    for (int q = 1; q < Q; q += 2) {
      const double cx = D3Q19::c[q][0], cy = D3Q19::c[q][1], cz = D3Q19::c[q][2];
      const double w = D3Q19::w[q];
      const double cf = cx * fx + cy * fy + cz * fz;
      const double cu = cx * ux + cy * uy + cz * uz;
      const double even_eq = w * rho * (1.0 + 4.5 * cu * cu - 1.5 * usq);
      const double odd_eq = w * rho * 3.0 * cu;
      const double even_src = w * (-3.0 * uf + 9.0 * cu * cf);
      const double odd_src = w * 3.0 * cf;
      const double fp = 0.5 * (f[q] + f[q + 1]), fm = 0.5 * (f[q] - f[q + 1]);
      const double dp = -wp * (fp - even_eq) + sp * even_src;
      const double dm = -wm * (fm - odd_eq) + sm * odd_src;
      d[q][i] = f[q] + dp + dm;
      d[q + 1][i] = f[q + 1] + dp - dm;
    }
  }
}

// The fused kernel works on one row of nodes (along x) at a time, with the loop over the row
// innermost so that the compiler vectorizes it: first the moments of the pulled populations
// (density, momentum and, for the regularized operator, the second moment), then the collision of
// each pair of opposite directions. The arithmetic is that of collide<OP> (collision.h), which the
// tests compare it with.
template <CollisionOperator OP>
void FluidGrid::kernel(const CollisionParameters &p, const double force[3])
{
  constexpr int Q = D3Q19::Q;
  constexpr bool kSecondMoment = OP == CollisionOperator::Regularized;
  const std::size_t stride = nodes_;
  const int nx = n_[0];
  work_.resize(13 * static_cast<std::size_t>(nx));
  double *__restrict rho = work_.data();
  double *__restrict ux = rho + nx;
  double *__restrict uy = ux + nx;
  double *__restrict uz = uy + nx;
  double *__restrict pxx = uz + nx;
  double *__restrict pyy = uz + 2 * nx;
  double *__restrict pzz = uz + 3 * nx;
  double *__restrict pxy = uz + 4 * nx;
  double *__restrict pxz = uz + 5 * nx;
  double *__restrict pyz = uz + 6 * nx;
  double *__restrict usq = uz + 7 * nx;
  double *__restrict uf = uz + 8 * nx;
  double *__restrict trace = uz + 9 * nx;
  const double fx = force[0], fy = force[1], fz = force[2];
  const double wp = p.omega_plus;
  const double wm = OP == CollisionOperator::TRT ? p.omega_minus : p.omega_plus;
  const double sp = 1.0 - 0.5 * wp;

  if constexpr (OP != CollisionOperator::Regularized) {
    for (int k = 0; k < n_[2]; k++)
      for (int j = 0; j < n_[1]; j++) {
        const std::size_t row = index(0, j, k);
        const double *src[Q];
        double *dst[Q];
        for (int q = 0; q < Q; q++) {
          src[q] = f_.data() + q * stride + row + offset_[q];
          dst[q] = next_.data() + q * stride + row;
        }
        collide_row_fused<OP>(nx, src, dst, force, wp, wm);
      }
    return;
  }

  for (int k = 0; k < n_[2]; k++)
    for (int j = 0; j < n_[1]; j++) {
      const std::size_t row = index(0, j, k);
      const double *__restrict s0 = f_.data() + row + offset_[0];
      const double *src[Q];
      for (int q = 0; q < Q; q++) src[q] = f_.data() + q * stride + row + offset_[q];
      row_moments<kSecondMoment>(nx, src, rho, ux, uy, uz, pxx, pyy, pzz, pxy, pxz, pyz);
      for (int i = 0; i < nx; i++) {
        const double inv = 1.0 / rho[i];
        ux[i] = (ux[i] + 0.5 * fx) * inv;
        uy[i] = (uy[i] + 0.5 * fy) * inv;
        uz[i] = (uz[i] + 0.5 * fz) * inv;
        usq[i] = ux[i] * ux[i] + uy[i] * uy[i] + uz[i] * uz[i];
        uf[i] = ux[i] * fx + uy[i] * fy + uz[i] * fz;
      }
      if constexpr (kSecondMoment)
        for (int i = 0; i < nx; i++) {
          // Pi_neq = Pi - rho cs2 I - rho u u
          const double r = rho[i];
          pxx[i] -= r * (D3Q19::cs2 + ux[i] * ux[i]);
          pyy[i] -= r * (D3Q19::cs2 + uy[i] * uy[i]);
          pzz[i] -= r * (D3Q19::cs2 + uz[i] * uz[i]);
          pxy[i] -= r * ux[i] * uy[i];
          pxz[i] -= r * ux[i] * uz[i];
          pyz[i] -= r * uy[i] * uz[i];
          trace[i] = pxx[i] + pyy[i] + pzz[i];
        }

      // rest population
      {
        double *__restrict d0 = next_.data() + row;
        const double w0 = D3Q19::w[0];
        for (int i = 0; i < nx; i++) {
          const double feq = w0 * rho[i] * (1.0 - 1.5 * usq[i]);
          const double src = w0 * (-3.0 * uf[i]);
          if constexpr (OP == CollisionOperator::Regularized)
            d0[i] = feq + (1.0 - wp) * w0 * (-4.5 * D3Q19::cs2 * trace[i]) + sp * src;
          else
            d0[i] = s0[i] - wp * (s0[i] - feq) + sp * src;
        }
      }
      // pairs of opposite directions q, q + 1
      for (int q = 1; q < Q; q += 2) {
        const int r = q + 1;
        Row row_data{rho, ux, uy, uz, usq, uf, pxx, pyy, pzz, pxy, pxz, pyz, trace};
        collide_pair<OP>(nx, q, f_.data() + q * stride + row + offset_[q],
                         f_.data() + r * stride + row + offset_[r], next_.data() + q * stride + row,
                         next_.data() + r * stride + row, row_data, force, wp, wm);
      }
    }
}

void FluidGrid::stream_collide(const CollisionParameters &p, const double force[3])
{
  switch (p.op) {
    case CollisionOperator::BGK:
      kernel<CollisionOperator::BGK>(p, force);
      break;
    case CollisionOperator::TRT:
      kernel<CollisionOperator::TRT>(p, force);
      break;
    case CollisionOperator::Regularized:
      kernel<CollisionOperator::Regularized>(p, force);
      break;
  }
  std::swap(f_, next_);
}

void FluidGrid::node_moments(int i, int j, int k, const double force[3], double &rho,
                             double u[3]) const
{
  double fl[D3Q19::Q];
  const std::size_t n = index(i, j, k);
  for (int q = 0; q < D3Q19::Q; q++) fl[q] = f_[q * nodes_ + n];
  // the grid holds post-collision populations, whose momentum already has the force of the step:
  // sum f* c = sum f c + F, so the velocity of the step is (sum f* c - F/2) / rho
  const double minus_force[3] = {-force[0], -force[1], -force[2]};
  moments(fl, minus_force, rho, u);
}

void FluidGrid::face_range(int dim, int lo[3], int hi[3]) const
{
  for (int d = 0; d < 3; d++) {
    lo[d] = d < dim ? -1 : 0;
    hi[d] = d < dim ? n_[d] + 1 : n_[d];    // exclusive
  }
}

// the 5 directions that cross a face of dimension dim towards side (c[q][dim] == side)
namespace {
int crossing(int dim, int side, int q[5])
{
  int n = 0;
  for (int k = 0; k < D3Q19::Q; k++)
    if (D3Q19::c[k][dim] == side) q[n++] = k;
  return n;
}
}    // namespace

std::size_t FluidGrid::face_values(int dim) const
{
  int lo[3], hi[3];
  face_range(dim, lo, hi);
  std::size_t count = 5;
  for (int d = 0; d < 3; d++)
    if (d != dim) count *= hi[d] - lo[d];
  return count;
}

// the layer next to the face (dim, side), populations leaving through it
void FluidGrid::pack_face(int dim, int side, double *buffer) const
{
  int lo[3], hi[3], qs[5];
  face_range(dim, lo, hi);
  lo[dim] = side < 0 ? 0 : n_[dim] - 1;
  hi[dim] = lo[dim] + 1;
  const int nq = crossing(dim, side, qs);
  const int len = hi[0] - lo[0];
  std::size_t m = 0;
  for (int a = 0; a < nq; a++) {
    const double *f = f_.data() + qs[a] * nodes_;
    for (int k = lo[2]; k < hi[2]; k++)
      for (int j = lo[1]; j < hi[1]; j++) {
        const double *row = f + index(lo[0], j, k);
        for (int i = 0; i < len; i++) buffer[m++] = row[i];
      }
  }
}

// the halo layer at (dim, side), populations entering through that face
void FluidGrid::unpack_halo(int dim, int side, const double *buffer)
{
  int lo[3], hi[3], qs[5];
  face_range(dim, lo, hi);
  lo[dim] = side < 0 ? -1 : n_[dim];
  hi[dim] = lo[dim] + 1;
  const int nq = crossing(dim, -side, qs);
  const int len = hi[0] - lo[0];
  std::size_t m = 0;
  for (int a = 0; a < nq; a++) {
    double *f = f_.data() + qs[a] * nodes_;
    for (int k = lo[2]; k < hi[2]; k++)
      for (int j = lo[1]; j < hi[1]; j++) {
        double *row = f + index(lo[0], j, k);
        for (int i = 0; i < len; i++) row[i] = buffer[m++];
      }
  }
}

void FluidGrid::copy_periodic(int dim)
{
  halo_buffer_.resize(face_values(dim));
  pack_face(dim, +1, halo_buffer_.data());    // leaving the top enters at the bottom
  unpack_halo(dim, -1, halo_buffer_.data());
  pack_face(dim, -1, halo_buffer_.data());
  unpack_halo(dim, +1, halo_buffer_.data());
}

void FluidGrid::fill_wall(int dim, int side, const double u_wall[3], double rho_wall)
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
    const double moving = 6.0 * D3Q19::w[q] * rho_wall *
        (c[0] * u_wall[0] + c[1] * u_wall[1] + c[2] * u_wall[2]);
    for (int k = lo[2]; k < hi[2]; k++)
      for (int j = lo[1]; j < hi[1]; j++)
        for (int i = lo[0]; i < hi[0]; i++) {
          const int x = i + c[0], y = j + c[1], z = k + c[2];
          if (x < -1 || x > n_[0] || y < -1 || y > n_[1] || z < -1 || z > n_[2]) continue;
          f_[q * nodes_ + index(i, j, k)] = f_[opp * nodes_ + index(x, y, z)] + moving;
        }
  }
}

}    // namespace LB
}    // namespace WETLB
