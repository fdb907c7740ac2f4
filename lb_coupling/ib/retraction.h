/* -*- c++ -*- ----------------------------------------------------------
   WETLB - the marker retraction calibrated on the drag of a simple cubic array (fix lb/ibm
   `retraction calibrated`): pure, no LAMMPS header
------------------------------------------------------------------------- */

#ifndef WETLB_IB_RETRACTION_H
#define WETLB_IB_RETRACTION_H

#include "collision.h"

#include <cmath>
#include <cstddef>

namespace WETLB {
namespace IB {

  // The diffuse interface makes an immersed-boundary sphere look larger than its radius, by an
  // amount that falls as dx / d and grows as tau approaches 1/2. bench/calibrate_radius.py finds,
  // per operator, tau and d/dx, the retraction r_d* at which a simple cubic array at solid fraction
  // 0.064 has the drag of Zick & Homsy (1982), K = 2.810 (Roma3 kernel, 2 direct-forcing passes),
  // and fits r_d* = r_inf + c dx / d at each tau (bench/results/calibrate_radius.json).
  struct RetractionFit {
    double tau, r_inf, c;
  };

  // the fits, in increasing tau. Measured r_d* (dx) at d/dx = 7.94 / 11.91 / 15.88, Stokes flow
  // (Re = U d / nu about 0.006):
  //   regularized  tau 0.503: 0.741 (d = 7.94 only: 4.3e5 steps per point; the slope c is tau
  //                0.52's), tau 0.52: 0.628 / 0.537, tau 0.6: 0.570 / 0.498 / 0.462,
  //                tau 1: 0.433 / 0.392 / 0.369, tau 1.3: 0.356 / 0.324 / 0.306,
  //                tau 1.7: 0.265 / 0.244 / 0.231;
  //   trt          tau 0.6: 0.497 / 0.439, tau 1: 0.458 / 0.413 / 0.389, tau 1.3: 0.433 /
  //                0.395 / 0.372, tau 1.7: 0.403 / 0.371 / 0.350 (magic 3/16).
  // The sphere looks larger as tau approaches 1/2, by up to 0.74 dx at d = 8 dx. Linear in tau
  // between the fits: tau 1.3, measured after the fits at 1 and 1.7, was within 0.0055 dx of
  // their interpolation (0.0054 at d = 7.9, regularized; 0.3 % of the drag) and 0.001 dx (trt).
  inline constexpr RetractionFit kRetractionRegularized[] = {
      {0.503, 0.4700, 2.1534}, {0.52, 0.3564, 2.1534}, {0.6, 0.3540, 1.7165},
      {1.0, 0.3056, 1.0178},   {1.3, 0.2576, 0.7842},  {1.7, 0.1969, 0.5458}};
  inline constexpr RetractionFit kRetractionTRT[] = {
      {0.6, 0.3231, 1.3789}, {1.0, 0.3207, 1.0907}, {1.3, 0.3130, 0.9569}, {1.7, 0.2999, 0.8199}};

  // the measured range: diameters, and the fits' taus (above)
  inline constexpr double kCalibratedMinDiameter = 7.9, kCalibratedMaxDiameter = 15.9;
  // the fits are Stokes flow's: above Re 92 they are blended towards the inertial retraction
  // (below)

  // Above Stokes flow the calibrated retraction takes out more than the interface adds. Settling
  // from rest in the same periodic box (bench/speed_vs_error.py --part materials, regularized,
  // tau 0.503-0.512; doc/speed_vs_error.md), U against the converged run of the same sphere:
  //   Re 92 (Teflon)  the Stokes fit +0.65 % at d = 8 dx against 10 dx (converged), 0.3 dx -8.4 %;
  //   Re 200 (probe)  0.3 dx converged (d = 12 / 16 dx within 0.1 %), -2.8 % at d = 8; the Stokes
  //                   fit +6.7 / +7.3 / +5.8 % at d = 8 / 10 / 12;
  //   Re 311 (steel)  0.3 dx 0.973 / 1.014 / 1.005 of Abraham's law at d = 8 / 12 / 16; the Stokes
  //                   fit 1.060 / 1.084 / 1.074 at d = 8 / 10 / 12.
  // So the fit holds to Re 92 and the inertial retraction r_in (below) from Re 200; between them
  // the retraction goes from one to the other linearly in log Re: r_d = r_in + w (r_cal - r_in),
  // w = 1 at Re <= kStokesReynolds, 0 at Re >= kInertialReynolds. Re = U d / nu of the sphere: fix
  // lb/ibm's reynolds keyword (the terminal Re), else that of umax.
  inline constexpr double kStokesReynolds = 92.0;
  inline constexpr double kInertialReynolds = 200.0;

  // The inertial retraction r_in(d): 0.3 dx (Breugem 2012) from d = 12 dx on, where the Re 200
  // runs with it are converged (d = 12 / 16 dx within 0.1 %); below, where the boundary layer
  // (about d / sqrt(Re) thick: 0.6 dx at d = 8 dx, Re 200) is thinner than the kernel, the
  // interface adds more drag and 0.3 dx leaves d = 8 dx 2.5-2.8 % slow (Re 200, steel, brass).
  //   r_in = 0.3 + kInertialRetractionSlope (12 dx / d - 1) dx   for d < 12 dx,
  // the slope fitted on the Re 200 probe at d = 8 dx alone (0.42 dx there: U -0.14 % from the
  // d = 16 dx run; 0.3 dx: -2.8 %). Not fitted: steel / brass 0.999 / 1.001 of Abraham's law at
  // d = 8, Re 200 +0.62 % at d = 10; at d = 6 dx, below the calibrated range, it does not hold
  // (Re 200 -7.0 %; doc/speed_vs_error.md, materials).
  inline constexpr double kInertialRetraction = 0.3;
  inline constexpr double kInertialResolvedDiameter = 12.0;
  inline constexpr double kInertialRetractionSlope = 0.25;
  inline double inertial_retraction(double d)
  {
    if (!(d < kInertialResolvedDiameter)) return kInertialRetraction;
    return kInertialRetraction + kInertialRetractionSlope * (kInertialResolvedDiameter / d - 1.0);
  }

  // w of the blend at the sphere Reynolds number re (1: the Stokes calibration, 0: the inertial
  // retraction)
  inline double stokes_weight(double re)
  {
    if (!(re > kStokesReynolds)) return 1.0;    // a NaN or no umax: the calibration as measured
    if (re >= kInertialReynolds) return 0.0;
    return std::log(kInertialReynolds / re) / std::log(kInertialReynolds / kStokesReynolds);
  }

  // the blended retraction of a sphere of diameter d (dx) whose calibrated retraction is r_cal
  // (dx) at Reynolds re
  inline double blended_retraction(double r_cal, double re, double d)
  {
    const double w = stokes_weight(re);
    if (w == 1.0) return r_cal;    // the Stokes fit's bits where it holds
    const double r_in = inertial_retraction(d);
    return r_in + w * (r_cal - r_in);
  }

  struct CalibratedRetraction {
    bool available;    // the operator has a calibration
    bool in_range;     // tau within the measured taus, or within 5 % of tau - 1/2 of the nearest
                       // (outside: the nearest fit, not extrapolated)
    double r_inf, c;   // r_d = r_inf + c dx / d
  };

  // the fit at this tau, interpolated linearly in tau between the measured ones
  inline CalibratedRetraction calibrated_retraction(LB::CollisionOperator op, double tau)
  {
    const RetractionFit *fits = nullptr;
    std::size_t n = 0;
    if (op == LB::CollisionOperator::Regularized) {
      fits = kRetractionRegularized;
      n = sizeof(kRetractionRegularized) / sizeof(RetractionFit);
    } else if (op == LB::CollisionOperator::TRT) {
      fits = kRetractionTRT;
      n = sizeof(kRetractionTRT) / sizeof(RetractionFit);
    }
    if (n == 0) return {false, false, 0.0, 0.0};
    // within 5 % of tau - 1/2 of the end of the measured range counts as measured
    const auto near = [](double t, double end) {
      return std::fabs(t - end) <= 0.05 * (end - 0.5);
    };
    if (tau <= fits[0].tau) return {true, near(tau, fits[0].tau), fits[0].r_inf, fits[0].c};
    if (tau >= fits[n - 1].tau)
      return {true, near(tau, fits[n - 1].tau), fits[n - 1].r_inf, fits[n - 1].c};
    std::size_t k = 1;
    while (fits[k].tau < tau) k++;
    const RetractionFit &a = fits[k - 1], &b = fits[k];
    const double s = (tau - a.tau) / (b.tau - a.tau);
    return {true, true, a.r_inf + s * (b.r_inf - a.r_inf), a.c + s * (b.c - a.c)};
  }

}    // namespace IB
}    // namespace WETLB

#endif
