/* -*- c++ -*- ----------------------------------------------------------
   WETLB - the fused D3Q19 row kernels (pull populations of a row, collide, write), shared by the
   A/B grid (fluid_grid.cpp) and the in-place AA grid (fluid_grid_aa.cpp), so that both do the same
   operations in the same order, and BlockStorage's sweep over the rows and operator dispatch that
   call them. Internal to the lattice library; no LAMMPS or MPI header.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_FUSED_ROWS_H
#define WETLB_LB_FUSED_ROWS_H

#include "block_storage.h"

#include <cstring>
#include <type_traits>
#include <utility>

namespace WETLB {
namespace LB {
  namespace detail {

    // The kernels take a source and a destination pointer per direction. For the A/B grid they
    // point into two arrays and are declared __restrict (INPLACE false). The AA grid passes
    // pointers into one array where the source of direction q and the destination of another
    // direction address the same value, always of the same node i; __restrict would be undefined
    // behaviour there, so its in-place variant (INPLACE true) declares plain pointers. The loop
    // over the row keeps its ivdep in both: no location is touched by two nodes (two iterations of
    // a row, or two rows) in one step, so there is no dependence between iterations, and within an
    // iteration every store of node i depends on all 19 loads of node i (through the density), so
    // the loads come first.
    template <typename T, bool INPLACE>
    using RowPointer = std::conditional_t<INPLACE, T *, T *__restrict>;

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
    template <CollisionOperator OP, bool FIELD, bool INPLACE, typename Real>
    inline bool collide_row_fused(int nx, const Real *const src[D3Q19::Q],
                                  Real *const dst[D3Q19::Q], const double force[3],
                                  const double *const field[3], double wp, double wm,
                                  double usq_limit)
    {
      int bad = 0;
      constexpr int Q = D3Q19::Q;
      constexpr double shift = BlockStorage<Real>::kShift;
      const double *__restrict gx = field[0];
      const double *__restrict gy = field[1];
      const double *__restrict gz = field[2];
      const double sp = 1.0 - 0.5 * wp, sm = 1.0 - 0.5 * wm;
      RowPointer<const Real, INPLACE> s[Q];
      RowPointer<Real, INPLACE> d[Q];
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

    // Compile-time sums over the components of a lattice velocity (coefficients -1, 0 or 1): the
    // terms with a zero coefficient are left out of the code, as the compiler may not drop a
    // product by 0.0 itself (0 * x is not 0 for an infinite or NaN x).
    template <int C> [[gnu::always_inline]] inline void acc(double &s, double x)
    {
      static_assert(C >= -1 && C <= 1, "coefficient -1, 0 or 1");
      if constexpr (C > 0) s += x;
      else if constexpr (C < 0) s -= x;
    }
    // s + A x + B y + C z
    template <int A, int B, int C>
    [[gnu::always_inline]] inline double add_dot(double s, double x, double y, double z)
    {
      acc<A>(s, x);
      acc<B>(s, y);
      acc<C>(s, z);
      return s;
    }
    // A x + B y + C z, not all of A, B, C zero
    template <int A, int B, int C> [[gnu::always_inline]] inline double dot(double x, double y, double z)
    {
      static_assert(A != 0 || B != 0 || C != 0, "a moving direction");
      if constexpr (A != 0) return add_dot<0, B, C>(A * x, x, y, z);
      else if constexpr (B != 0) return add_dot<0, 0, C>(B * y, x, y, z);
      else return C * z;
    }

    // What the regularized operator needs of a node to write a pair of opposite directions
    struct RegularizedNode {
      double a;                  // rho (1 - 3/2 u.u) - 3 (1 - omega/2) u.F - shift
      double h;                  // 9/2 rho
      double ux, uy, uz;         // velocity (with the half-force shift)
      double fx, fy, fz;         // force
      double jx, jy, jz;         // j + F
      double xf, yf, zf;         // (1 - omega) 9/2 Q_q : Pi_neq for the faces (c = x, y, z) ...
      double xye, xze, yze;      // ... the diagonal part for the edges (xy, xz, yz) ...
      double xy2, xz2, yz2;      // ... and (1 - omega) 9/2 2 Pi_neq_ab for their off-diagonal part
    };

    // (1 - omega) 9/2 Q_q : Pi_neq = (1 - omega) 9/2 (sum_ab c_a c_b Pi_ab - cs2 tr Pi) of the
    // direction c = (X, Y, Z)
    template <int X, int Y, int Z>
    [[gnu::always_inline]] inline double qpi(const RegularizedNode &n)
    {
      constexpr int xx = X * X, yy = Y * Y, zz = Z * Z;
      double diag;
      if constexpr (xx && yy && !zz) diag = n.xye;
      else if constexpr (xx && zz && !yy) diag = n.xze;
      else if constexpr (yy && zz && !xx) diag = n.yze;
      else if constexpr (xx && !yy && !zz) diag = n.xf;
      else if constexpr (yy && !xx && !zz) diag = n.yf;
      else {
        static_assert(zz && !xx && !yy, "a D3Q19 direction");
        diag = n.zf;
      }
      return add_dot<X * Y, X * Z, Y * Z>(diag, n.xy2, n.xz2, n.yz2);
    }

    // Directions q and q + 1 (opposite) of the regularized operator, split into parts even and odd
    // in c. collide<Regularized> (collision.h) writes
    //   f*_q = f_eq + (1 - omega) w_q (9/2 Q_q : Pi_neq - 3/2 c_q . F) + (1 - omega/2) S_q,
    //   S_q = w_q [3 (c_q - u) + 9 (c_q . u) c_q] . F;
    // its even part is w_q [rho (1 - 3/2 u.u) - 3 (1 - omega/2) u.F + 9/2 rho (c.u)^2
    //   + 9 (1 - omega/2) (c.u)(c.F) + (1 - omega) 9/2 Q_q : Pi_neq],
    // its odd part w_q [3 rho c.u + (3 (1 - omega/2) - 3/2 (1 - omega)) c.F] = 3 w_q c.(j + F)
    // (rho u = j + F/2): the momentum changes by exactly F.
    template <int q>
    [[gnu::always_inline]] inline void regularized_pair(const RegularizedNode &n, double k9,
                                                       double out[D3Q19::Q])
    {
      constexpr int cx = D3Q19::c[q][0], cy = D3Q19::c[q][1], cz = D3Q19::c[q][2];
      static_assert(D3Q19::opposite[q] == q + 1, "pairs q, q + 1");
      constexpr double w = D3Q19::w[q], w3 = 3.0 * D3Q19::w[q];
      const double cu = dot<cx, cy, cz>(n.ux, n.uy, n.uz);
      const double cf = dot<cx, cy, cz>(n.fx, n.fy, n.fz);
      const double cj = dot<cx, cy, cz>(n.jx, n.jy, n.jz);
      const double even = w * (n.a + cu * (n.h * cu + k9 * cf) + qpi<cx, cy, cz>(n));
      const double odd = w3 * cj;
      out[q] = even + odd;
      out[q + 1] = even - odd;
    }

    template <std::size_t... k>
    [[gnu::always_inline]] inline void regularized_pairs(const RegularizedNode &n, double k9,
                                                        double out[D3Q19::Q],
                                                        std::index_sequence<k...>)
    {
      (regularized_pair<2 * k + 1>(n, k9, out), ...);
    }

    // Moments up to second order of the 19 populations f, from the sums fp and differences fm of
    // the 9 pairs of opposite directions: rho, j, and Pi = sum_q f_q c_q c_q (xx yy zz xy xz yz)
    template <std::size_t... k>
    [[gnu::always_inline]] inline void pair_moments(const double f[D3Q19::Q], double &rho,
                                                    double j[3], double pi[6],
                                                    std::index_sequence<k...>)
    {
      const double fp[] = {(f[2 * k + 1] + f[2 * k + 2])...};
      const double fm[] = {(f[2 * k + 1] - f[2 * k + 2])...};
      // each sum starts from -0.0, which the compiler drops (-0.0 + x is x for every x)
      rho = f[0];
      j[0] = j[1] = j[2] = -0.0;
      for (int d = 0; d < 6; d++) pi[d] = -0.0;
      ((rho += fp[k]), ...);
      (acc<D3Q19::c[2 * k + 1][0]>(j[0], fm[k]), ...);
      (acc<D3Q19::c[2 * k + 1][1]>(j[1], fm[k]), ...);
      (acc<D3Q19::c[2 * k + 1][2]>(j[2], fm[k]), ...);
      (acc<D3Q19::c[2 * k + 1][0] * D3Q19::c[2 * k + 1][0]>(pi[0], fp[k]), ...);
      (acc<D3Q19::c[2 * k + 1][1] * D3Q19::c[2 * k + 1][1]>(pi[1], fp[k]), ...);
      (acc<D3Q19::c[2 * k + 1][2] * D3Q19::c[2 * k + 1][2]>(pi[2], fp[k]), ...);
      (acc<D3Q19::c[2 * k + 1][0] * D3Q19::c[2 * k + 1][1]>(pi[3], fp[k]), ...);
      (acc<D3Q19::c[2 * k + 1][0] * D3Q19::c[2 * k + 1][2]>(pi[4], fp[k]), ...);
      (acc<D3Q19::c[2 * k + 1][1] * D3Q19::c[2 * k + 1][2]>(pi[5], fp[k]), ...);
    }

    // The regularized operator along a row in one pass, as collide_row_fused: the 19 pulled
    // populations of a node in registers, their moments up to second order from the sums and
    // differences of opposite pairs, the non-equilibrium stress Pi_neq = Pi - rho (cs2 I + u u)
    // (the second moment of the second-order equilibrium, exact on D3Q19, with the velocity
    // u = (j + F/2)/rho of Guo's forcing, as collide<Regularized>), then each pair of opposite
    // directions from its even and odd parts. The terms of every sum over the components of a
    // lattice velocity are chosen at compile time. FIELD: the row's nodes add their own force
    // density field[c][i] to the uniform force.
    template <bool FIELD, bool INPLACE, typename Real>
    inline bool collide_row_regularized(int nx, const Real *const src[D3Q19::Q],
                                        Real *const dst[D3Q19::Q], const double force[3],
                                        const double *const field[3], double omega,
                                        double usq_limit)
    {
      int bad = 0;
      constexpr int Q = D3Q19::Q;
      constexpr double shift = BlockStorage<Real>::kShift;
      constexpr double cs2 = D3Q19::cs2, w0 = D3Q19::w[0];
      const double *__restrict gx = field[0];
      const double *__restrict gy = field[1];
      const double *__restrict gz = field[2];
      const double sp = 1.0 - 0.5 * omega;
      const double k3 = 3.0 * sp, k9 = 9.0 * sp;
      // w_q / (2 cs^4) = 9/2 w_q
      const double m = 4.5 * (1.0 - omega), m2 = 2.0 * m, mt = -cs2 * m;
      RowPointer<const Real, INPLACE> s[Q];
      RowPointer<Real, INPLACE> d[Q];
#pragma GCC unroll 19
      for (int q = 0; q < Q; q++) {
        s[q] = src[q];
        d[q] = dst[q];
      }
#pragma GCC ivdep
      for (int i = 0; i < nx; i++) {
        double f[Q], out[Q], rho, j[3], pi[6];
        RegularizedNode n;
        n.fx = FIELD ? force[0] + gx[i] : force[0];
        n.fy = FIELD ? force[1] + gy[i] : force[1];
        n.fz = FIELD ? force[2] + gz[i] : force[2];
#pragma GCC unroll 19
        for (int q = 0; q < Q; q++) {
          f[q] = static_cast<double>(s[q][i]);
          if constexpr (shift != 0.0) f[q] += shift * D3Q19::w[q];
        }
        pair_moments(f, rho, j, pi, std::make_index_sequence<9>());
        const double inv = 1.0 / rho;
        const double ux = (j[0] + 0.5 * n.fx) * inv, uy = (j[1] + 0.5 * n.fy) * inv,
                     uz = (j[2] + 0.5 * n.fz) * inv;
        const double usq = ux * ux + uy * uy + uz * uz;
        const double uf = ux * n.fx + uy * n.fy + uz * n.fz;
        bad |= !(usq <= usq_limit);    // also true for NaN
        // Pi_neq = Pi - rho cs2 I - rho u u
        const double pxx = pi[0] - rho * (cs2 + ux * ux), pyy = pi[1] - rho * (cs2 + uy * uy),
                     pzz = pi[2] - rho * (cs2 + uz * uz);
        const double pxy = pi[3] - rho * ux * uy, pxz = pi[4] - rho * ux * uz,
                     pyz = pi[5] - rho * uy * uz;
        const double t = mt * (pxx + pyy + pzz);    // (1 - omega) 9/2 (-cs2 tr Pi_neq)
        const double mxx = m * pxx, myy = m * pyy, mzz = m * pzz;
        n.a = rho * (1.0 - 1.5 * usq) - k3 * uf - shift;
        n.h = 4.5 * rho;
        n.ux = ux;
        n.uy = uy;
        n.uz = uz;
        n.jx = j[0] + n.fx;
        n.jy = j[1] + n.fy;
        n.jz = j[2] + n.fz;
        n.xf = mxx + t;
        n.yf = myy + t;
        n.zf = mzz + t;
        n.xye = (mxx + myy) + t;
        n.xze = (mxx + mzz) + t;
        n.yze = (myy + mzz) + t;
        n.xy2 = m2 * pxy;
        n.xz2 = m2 * pxz;
        n.yz2 = m2 * pyz;
        // rest direction: Q_0 : Pi_neq = -cs2 tr Pi_neq, no odd part
        out[0] = w0 * (n.a + t);
        regularized_pairs(n, k9, out, std::make_index_sequence<9>());
#pragma GCC unroll 19
        for (int q = 0; q < Q; q++) d[q][i] = static_cast<Real>(out[q]);
      }
      return bad == 0;
    }

    // One row of the kernel of either grid: the operator OP, with the row's per-node force field
    // when the row is flagged (forced), else the uniform force only. wm: the odd rate (TRT).
    // INPLACE: src and dst alias (AA), see RowPointer.
    template <CollisionOperator OP, bool INPLACE, typename Real>
    inline bool collide_row(int nx, const Real *const src[D3Q19::Q], Real *const dst[D3Q19::Q],
                            const double force[3], const double *const field[3], bool forced,
                            double wp, double wm, double usq_limit)
    {
      if constexpr (OP == CollisionOperator::Regularized) {
        return forced ? collide_row_regularized<true, INPLACE, Real>(nx, src, dst, force, field,
                                                                     wp, usq_limit)
                      : collide_row_regularized<false, INPLACE, Real>(nx, src, dst, force, field,
                                                                      wp, usq_limit);
      } else {
        return forced ? collide_row_fused<OP, true, INPLACE, Real>(nx, src, dst, force, field, wp,
                                                                   wm, usq_limit)
                      : collide_row_fused<OP, false, INPLACE, Real>(nx, src, dst, force, field,
                                                                    wp, wm, usq_limit);
      }
    }

    // the cache lines of n values from p on, for reading soon
    template <typename Real> inline void prefetch_span(const Real *p, int n)
    {
      constexpr std::size_t kLine = 64;
      const char *first = reinterpret_cast<const char *>(p);
      const char *last = reinterpret_cast<const char *>(p + n);
      for (const char *line = first; line < last; line += kLine) __builtin_prefetch(line);
      if (n > 0) __builtin_prefetch(last - 1);
    }

    // x += c g for a lattice velocity component c of -1, 0 or 1 (g and x doubles or lanes of them)
    template <typename T> inline void add_velocity_term(int c, const T &g, T &x)
    {
      if (c > 0)
        x += g;
      else if (c < 0)
        x -= g;
    }

    // Density and momentum of the 19 populations src[q][i] (+ shift[q]) of each node of a row of n:
    // the streamed populations the next collision sees, for the immersed boundary.
    template <typename Real>
    inline void moments_row(int n, const Real *const src[D3Q19::Q], const double shift[D3Q19::Q],
                            double *rho, double *mom)
    {
      constexpr int Q = D3Q19::Q;
      // four nodes at a time as lanes: lane by lane the same additions in the same order as the
      // scalar loop below (which takes the rest of the row), so the same bits, with four chains of
      // 19 dependent additions in flight instead of one
      typedef double Lanes __attribute__((vector_size(4 * sizeof(double))));
      typedef Real RealLanes __attribute__((vector_size(4 * sizeof(Real))));
      int i = 0;
      for (; i + 4 <= n; i += 4) {
        Lanes r = {0.0, 0.0, 0.0, 0.0}, x = r, y = r, z = r;
#pragma GCC unroll 19
        for (int q = 0; q < Q; q++) {
          RealLanes v;
          std::memcpy(&v, src[q] + i, sizeof v);
          const Lanes g = __builtin_convertvector(v, Lanes) + shift[q];
          r += g;
          add_velocity_term(D3Q19::c[q][0], g, x);
          add_velocity_term(D3Q19::c[q][1], g, y);
          add_velocity_term(D3Q19::c[q][2], g, z);
        }
        std::memcpy(rho + i, &r, sizeof r);
        for (int l = 0; l < 4; l++) {
          mom[3 * (i + l)] = x[l];
          mom[3 * (i + l) + 1] = y[l];
          mom[3 * (i + l) + 2] = z[l];
        }
      }
      for (; i < n; i++) {
        double r = 0.0, x = 0.0, y = 0.0, z = 0.0;
#pragma GCC unroll 19
        for (int q = 0; q < Q; q++) {
          // x += c g term by term with c = 0, +1, -1 known: the same bits as the products for
          // finite g (x + 0 g = x, x is never -0), without the products by zero
          const double g = static_cast<double>(src[q][i]) + shift[q];
          r += g;
          add_velocity_term(D3Q19::c[q][0], g, x);
          add_velocity_term(D3Q19::c[q][1], g, y);
          add_velocity_term(D3Q19::c[q][2], g, z);
        }
        rho[i] = r;
        mom[3 * i] = x;
        mom[3 * i + 1] = y;
        mom[3 * i + 2] = z;
      }
    }

  }    // namespace detail

  template <typename Real>
  template <CollisionOperator OP, bool FIELD, bool INPLACE, class Rows>
  bool BlockStorage<Real>::sweep(const CollisionParameters &p, const double force[3],
                                 double usq_limit, Rows &&rows)
  {
    bool ok = true;
    constexpr int Q = D3Q19::Q;
    const int nx = n_[0];
    const double wm = OP == CollisionOperator::TRT ? p.omega_minus : p.omega_plus;
    const Real *src[Q];
    Real *dst[Q];
    for (int k = 0; k < n_[2]; k++)
      for (int j = 0; j < n_[1]; j++) {
        const std::size_t row = index(0, j, k);
        rows(row, src, dst);
        const double *field[3] = {nullptr, nullptr, nullptr};
        const bool forced = FIELD && field_.rows()[j + static_cast<std::size_t>(n_[1]) * k];
        if (forced)
          for (int c = 0; c < 3; c++) field[c] = field_.component(c) + row;
        ok &= detail::collide_row<OP, INPLACE, Real>(nx, src, dst, force, field, forced,
                                                     p.omega_plus, wm, usq_limit);
      }
    return ok;
  }

  template <typename Real>
  template <class Kernel>
  bool BlockStorage<Real>::dispatch(const CollisionParameters &p, Kernel &&kernel) const
  {
    using Op = CollisionOperator;
    const bool field = has_force_field();
    auto with = [&](auto op) {
      return field ? kernel(op, std::true_type{}) : kernel(op, std::false_type{});
    };
    switch (p.op) {
      case Op::BGK:
        return with(std::integral_constant<Op, Op::BGK>{});
      case Op::TRT:
        return with(std::integral_constant<Op, Op::TRT>{});
      case Op::Regularized:
        return with(std::integral_constant<Op, Op::Regularized>{});
    }
    return true;
  }

}    // namespace LB
}    // namespace WETLB

#endif
