/* -*- c++ -*- ----------------------------------------------------------
   WETLB - the fused D3Q19 row kernels (pull populations of a row, collide, write), shared by the
   A/B grid (fluid_grid.cpp) and the in-place AA grid (fluid_grid_aa.cpp), so that both do the same
   operations in the same order. Internal to the lattice library; no LAMMPS or MPI header.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_FUSED_ROWS_H
#define WETLB_LB_FUSED_ROWS_H

#include "fluid_grid.h"

namespace WETLB {
namespace LB {
  namespace detail {

    // The kernels take a source and a destination pointer per direction and declare them
    // __restrict. The AA grid passes pointers into one array where the source of direction q and
    // the destination of another direction address the same value, always of the same node i:
    // every store of node i depends on all 19 loads of node i (through the density), so the loads
    // come first whatever the compiler schedules, and no location is touched by two nodes (two
    // iterations of a row, or two rows) in one step, so no reordering across nodes can change a
    // result.

    // the 5 directions that cross a face of dimension dim towards side (c[q][dim] == side)
    inline int crossing(int dim, int side, int q[5])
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

    // One row of the kernel of either grid: the operator OP, with the row's per-node force field
    // when the row is flagged (forced), else the uniform force only. wm: the odd rate (TRT).
    template <CollisionOperator OP, typename Real>
    inline bool collide_row(int nx, const Real *const src[D3Q19::Q], Real *const dst[D3Q19::Q],
                            const double force[3], const double *const field[3], bool forced,
                            double wp, double wm, double *work, double usq_limit)
    {
      if constexpr (OP == CollisionOperator::Regularized) {
        return forced ? collide_row_regularized<true, Real>(nx, src, dst, force, field, wp, work,
                                                            usq_limit)
                      : collide_row_regularized<false, Real>(nx, src, dst, force, field, wp, work,
                                                             usq_limit);
      } else {
        (void) work;
        return forced ? collide_row_fused<OP, true, Real>(nx, src, dst, force, field, wp, wm,
                                                          usq_limit)
                      : collide_row_fused<OP, false, Real>(nx, src, dst, force, field, wp, wm,
                                                           usq_limit);
      }
    }

    // Density and momentum of the 19 populations src[q][i] (+ shift[q]) of each node of a row of n:
    // the streamed populations the next collision sees, for the immersed boundary.
    template <typename Real>
    inline void moments_row(int n, const Real *const src[D3Q19::Q], const double shift[D3Q19::Q],
                            double *rho, double *mom)
    {
      constexpr int Q = D3Q19::Q;
      for (int i = 0; i < n; i++) {
        double r = 0.0, x = 0.0, y = 0.0, z = 0.0;
#pragma GCC unroll 19
        for (int q = 0; q < Q; q++) {
          const double g = static_cast<double>(src[q][i]) + shift[q];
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

  }    // namespace detail
}    // namespace LB
}    // namespace WETLB

#endif
