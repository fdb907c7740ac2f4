/* -*- c++ -*- ----------------------------------------------------------
   WETLB - regularized delta kernels of the immersed-boundary method, in lattice units (x / dx).
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_IB_DELTA_KERNEL_H
#define WETLB_IB_DELTA_KERNEL_H

#include <cmath>

namespace WETLB {
namespace IB {

  enum class DeltaKernel {
    Roma3,     // Roma, Peskin & Berger 1999: 3-point, support |r| < 3/2
    Peskin4    // Peskin 2002: 4-point, support |r| < 2
  };

  // half-width of the support, in lattice spacings
  inline double kernel_support(DeltaKernel k)
  {
    return k == DeltaKernel::Roma3 ? 1.5 : 2.0;
  }

  // One-dimensional kernel phi(r), r in lattice spacings. Both satisfy, for every shift r0,
  //   sum_j phi(r0 - j) = 1,   sum_j (r0 - j) phi(r0 - j) = 0,   sum_j phi(r0 - j)^2 = C
  // with C = 1/2 (Roma3) and 3/8 (Peskin4): interpolation and spreading conserve force and torque to
  // first order, and the kernel weight of a marker does not depend on where it sits in a cell.
  // phi_lanes: w[i] = phi(r[i]) for n arguments, without branches (both pieces computed, from
  // square roots of arguments clamped at 0 - the identity where a piece is selected - and one
  // selected), so that the compiler takes several arguments per instruction.
  inline void phi_lanes(DeltaKernel k, int n, const double *r, double *w)
  {
    // max(v, 0) as one instruction (std::fmax is a library call for its NaN rules)
    auto clamp0 = [](double v) { return v > 0.0 ? v : 0.0; };
    if (k == DeltaKernel::Roma3)
      for (int i = 0; i < n; i++) {
        const double a = std::fabs(r[i]);
        const double inner = (1.0 + std::sqrt(clamp0(1.0 - 3.0 * a * a))) / 3.0;
        const double outer =
            (5.0 - 3.0 * a - std::sqrt(clamp0(1.0 - 3.0 * (1.0 - a) * (1.0 - a)))) / 6.0;
        w[i] = a <= 0.5 ? inner : a <= 1.5 ? outer : 0.0;
      }
    else
      for (int i = 0; i < n; i++) {
        const double a = std::fabs(r[i]);
        const double inner =
            (3.0 - 2.0 * a + std::sqrt(clamp0(1.0 + 4.0 * a - 4.0 * a * a))) / 8.0;
        const double outer =
            (5.0 - 2.0 * a - std::sqrt(clamp0(-7.0 + 12.0 * a - 4.0 * a * a))) / 8.0;
        w[i] = a <= 1.0 ? inner : a <= 2.0 ? outer : 0.0;
      }
  }

  inline double phi(DeltaKernel k, double r)
  {
    double w;
    phi_lanes(k, 1, &r, &w);
    return w;
  }

}    // namespace IB
}    // namespace WETLB

#endif
