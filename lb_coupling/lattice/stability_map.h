/* -*- c++ -*- ----------------------------------------------------------
   WETLB - the stability map measured by bench/stability_map.py (doc/stability.md), as the set-up
   report of fix lb/ibm consults it: pure, no LAMMPS header
------------------------------------------------------------------------- */

#ifndef WETLB_LB_STABILITY_MAP_H
#define WETLB_LB_STABILITY_MAP_H

#include "collision.h"

#include <cmath>
#include <cstddef>
#include <limits>

namespace WETLB {
namespace LB {

  // One row of the Taylor-Green map: at this tau - 1/2, the largest lattice Mach number
  // U / c_s that stayed stable and the smallest that did not (0 and infinity: none measured). The
  // map is two-dimensional: the grid Reynolds number U dx / nu = 3 U / (tau - 1/2) alone does not
  // decide (BGK was stable at tau - 1/2 = 5e-5 and Ma 0.2, grid Re 6930, and diverged at 1e-4 and
  // Ma 0.29, grid Re 5020).
  struct TaylorGreenRow {
    double tau_minus_half, largest_stable_mach, smallest_unstable_mach;
  };

  inline constexpr double kNone = std::numeric_limits<double>::infinity();

  // bench/stability_map.py --mode quick (bench/results/stability_map_quick.json): a 2D
  // Taylor-Green vortex on 32 x 32 x 2 nodes, lattice Mach number 0.05, 0.1, 0.2 and 0.29, 20
  // turnovers N / U (or until the energy fell to e^-6); unstable = stopped by the NaN / Mach guard.
  // A longer run can diverge later: lb_spectrum.py's BGK vortex at tau - 1/2 = 3e-5, Ma 0.17
  // diverges after 20.5 turnovers.
  inline constexpr TaylorGreenRow kTaylorGreenTRT[] = {
      {5e-5, 0.0, 0.05}, {1e-4, 0.0, 0.05}, {1e-3, 0.0, 0.05},
      {1e-2, 0.29, kNone}, {1e-1, 0.29, kNone}, {1.0, 0.29, kNone}};
  inline constexpr TaylorGreenRow kTaylorGreenBGK[] = {
      {5e-5, 0.2, 0.29}, {1e-4, 0.2, 0.29}, {1e-3, 0.29, kNone},
      {1e-2, 0.29, kNone}, {1e-1, 0.29, kNone}, {1.0, 0.29, kNone}};
  inline constexpr TaylorGreenRow kTaylorGreenRegularized[] = {
      {5e-5, 0.1, 0.2}, {1e-4, 0.1, 0.2}, {1e-3, 0.1, 0.2},
      {1e-2, 0.29, kNone}, {1e-1, 0.29, kNone}, {1.0, 0.29, kNone}};

  enum class MapVerdict {
    Stable,      // at or below the largest stable Mach number of a row at a smaller tau
    Unstable,    // at or above the smallest unstable Mach number of a row at a larger tau
    Between,     // between the two: not measured
    Outside      // tau - 1/2 below the map
  };

  struct MapLookup {
    MapVerdict verdict;
    TaylorGreenRow row;    // the row the verdict rests on
  };

  inline const TaylorGreenRow *taylor_green_rows(CollisionOperator op, std::size_t &n)
  {
    n = 6;
    if (op == CollisionOperator::BGK) return kTaylorGreenBGK;
    if (op == CollisionOperator::Regularized) return kTaylorGreenRegularized;
    return kTaylorGreenTRT;
  }

  // Viscosity only makes a flow more stable and speed less so: a stable point at a smaller
  // tau - 1/2 and the same or a larger Mach number, or an unstable point at a larger tau - 1/2 and
  // the same or a smaller Mach number, decides; otherwise the point lies between measured ones.
  inline MapLookup taylor_green_lookup(CollisionOperator op, double tau_minus_half, double mach)
  {
    std::size_t n = 0;
    const TaylorGreenRow *rows = taylor_green_rows(op, n);
    if (tau_minus_half < rows[0].tau_minus_half) return {MapVerdict::Outside, rows[0]};
    for (std::size_t i = 0; i < n; i++)
      if (rows[i].tau_minus_half <= tau_minus_half && mach <= rows[i].largest_stable_mach)
        return {MapVerdict::Stable, rows[i]};
    for (std::size_t i = n; i-- > 0;)
      if (rows[i].tau_minus_half >= tau_minus_half && mach >= rows[i].smallest_unstable_mach)
        return {MapVerdict::Unstable, rows[i]};
    std::size_t below = 0;
    for (std::size_t i = 0; i < n; i++)
      if (rows[i].tau_minus_half <= tau_minus_half) below = i;
    return {MapVerdict::Between, rows[below]};
  }

  // The coupling of one sphere with TRT (bench/stability_map.py sphere case and runs with an
  // explicit virtual_mass, tau - 1/2 = 0.01, Re_t 70 to 210, 300-550 lattice steps): stable in every
  // measured case when r + C_v (density ratio plus the virtual-mass coefficient) reaches this
  // threshold at d dx; interpolated linearly in dx / d between the measured diameters. Measured:
  // d = 4 unstable at 3.5, stable at 3.7 (r 0.3) and 4.3; d = 6 unstable at 3.17, stable at 3.3
  // (r 0.3) and 3.5; d = 8 unstable at 3.0 (r 1, set moving at Ma 0.1), stable at 2.8 (r 0.3 and
  // 0.5), 3.17 (r 1.17) and 3.5 (r 1 with C_v 2.5); d = 12 stable from 2.3. The threshold is not
  // one number for every r: it is the sum above which no measured sphere diverged. BGK and the
  // regularized operator kept every measured sphere stable (Ma 0.1, C_v by density ratio, tau - 1/2
  // down to 1e-4 for d >= 6), and so did TRT at tau - 1/2 = 1; kCouplingStableTau bounds the
  // unmeasured range above 0.01. Measured with retraction 0.3: the calibrated retraction (fix
  // lb/ibm's default; a smaller shell of dragged fluid) was stable one step of C_v lower in every
  // case of ib_validation.py stability, so for it the thresholds err on the safe side.
  struct CouplingRow {
    double diameter, threshold;
  };
  inline constexpr CouplingRow kCouplingThreshold[] = {
      {4.0, 4.3}, {6.0, 3.5}, {8.0, 3.5}, {12.0, 2.3}};
  inline constexpr double kCouplingStableTau = 0.1;

  inline double coupling_threshold(double diameter)
  {
    constexpr std::size_t n = sizeof(kCouplingThreshold) / sizeof(kCouplingThreshold[0]);
    if (diameter <= kCouplingThreshold[0].diameter) return kCouplingThreshold[0].threshold;
    for (std::size_t i = 1; i < n; i++)
      if (diameter <= kCouplingThreshold[i].diameter) {
        const CouplingRow &a = kCouplingThreshold[i - 1], &b = kCouplingThreshold[i];
        const double s = (1.0 / diameter - 1.0 / a.diameter) / (1.0 / b.diameter - 1.0 / a.diameter);
        return a.threshold + s * (b.threshold - a.threshold);
      }
    return kCouplingThreshold[n - 1].threshold;
  }

}    // namespace LB
}    // namespace WETLB

#endif
