// Unit tests of the calibrated retraction's lookup (lb_coupling/ib/retraction.h), no LAMMPS.

#include "retraction.h"

#include <cmath>

#include <gtest/gtest.h>

using namespace WETLB;
using namespace WETLB::IB;

TEST(CalibratedRetraction, MeasuredTausGiveTheirFit)
{
  for (const RetractionFit &f : kRetractionRegularized) {
    const CalibratedRetraction r = calibrated_retraction(LB::CollisionOperator::Regularized, f.tau);
    EXPECT_TRUE(r.available);
    EXPECT_TRUE(r.in_range);
    EXPECT_DOUBLE_EQ(r.r_inf, f.r_inf);
    EXPECT_DOUBLE_EQ(r.c, f.c);
  }
}

TEST(CalibratedRetraction, LinearInTauBetweenMeasuredTaus)
{
  const std::size_t n = sizeof(kRetractionRegularized) / sizeof(RetractionFit);
  for (std::size_t k = 1; k < n; k++) {
    const RetractionFit &a = kRetractionRegularized[k - 1], &b = kRetractionRegularized[k];
    const double tau = 0.25 * a.tau + 0.75 * b.tau;
    const CalibratedRetraction r = calibrated_retraction(LB::CollisionOperator::Regularized, tau);
    EXPECT_TRUE(r.in_range);
    EXPECT_NEAR(r.r_inf, 0.25 * a.r_inf + 0.75 * b.r_inf, 1e-14);
    EXPECT_NEAR(r.c, 0.25 * a.c + 0.75 * b.c, 1e-14);
  }
}

TEST(CalibratedRetraction, OutsideTheMeasuredTausTheNearestFitFlagged)
{
  const std::size_t n = sizeof(kRetractionRegularized) / sizeof(RetractionFit);
  const RetractionFit &lo = kRetractionRegularized[0], &hi = kRetractionRegularized[n - 1];
  const CalibratedRetraction below =
      calibrated_retraction(LB::CollisionOperator::Regularized, 0.5 * (0.5 + lo.tau));
  EXPECT_FALSE(below.in_range);
  EXPECT_DOUBLE_EQ(below.r_inf, lo.r_inf);
  const CalibratedRetraction above =
      calibrated_retraction(LB::CollisionOperator::Regularized, hi.tau + 1.0);
  EXPECT_FALSE(above.in_range);
  EXPECT_DOUBLE_EQ(above.c, hi.c);
  EXPECT_FALSE(calibrated_retraction(LB::CollisionOperator::BGK, 1.0).available);
  // a scene's tau a few per cent of tau - 1/2 beside a measured one is measured
  const CalibratedRetraction close =
      calibrated_retraction(LB::CollisionOperator::Regularized, lo.tau - 0.03 * (lo.tau - 0.5));
  EXPECT_TRUE(close.in_range);
  EXPECT_DOUBLE_EQ(close.r_inf, lo.r_inf);
}

TEST(CalibratedRetraction, TheSphereLooksLargerNearHalfAndOnCoarseLattices)
{
  // the measurements' trend, which the tables must keep: more retraction at smaller d/dx and
  // at smaller tau, and within the physical range (0, 1) dx over the measured diameters
  for (auto op : {LB::CollisionOperator::Regularized, LB::CollisionOperator::TRT}) {
    double previous_at_8 = 1e9;
    for (double tau : {0.5001, 0.505, 0.52, 0.55, 0.6, 0.8, 1.0, 1.5}) {
      const CalibratedRetraction r = calibrated_retraction(op, tau);
      const double at8 = r.r_inf + r.c / kCalibratedMinDiameter;
      const double at16 = r.r_inf + r.c / kCalibratedMaxDiameter;
      EXPECT_GT(at8, at16) << "tau " << tau;
      EXPECT_GT(at16, 0.0);
      EXPECT_LT(at8, 1.0);
      EXPECT_LE(at8, previous_at_8 + 1e-12) << "tau " << tau;
      previous_at_8 = at8;
    }
  }
}

TEST(CalibratedRetraction, ReynoldsBlendFromTheStokesFitToTheInertialRetraction)
{
  // the Stokes fit as measured up to kStokesReynolds (and when no Reynolds number is known)
  EXPECT_EQ(stokes_weight(0.0), 1.0);
  EXPECT_EQ(stokes_weight(kStokesReynolds), 1.0);
  EXPECT_EQ(stokes_weight(std::nan("")), 1.0);
  EXPECT_EQ(blended_retraction(0.7, 1.0, 8.0), 0.7);
  // 0.3 dx from kInertialReynolds on
  EXPECT_EQ(stokes_weight(kInertialReynolds), 0.0);
  EXPECT_EQ(stokes_weight(1e6), 0.0);
  EXPECT_EQ(blended_retraction(0.7, 1e6, 12.0), kInertialRetraction);
  EXPECT_EQ(blended_retraction(0.7, 1e6, 8.0), inertial_retraction(8.0));
  // linear in log Re between, continuous at both ends, monotone
  const double mid = std::sqrt(kStokesReynolds * kInertialReynolds);
  EXPECT_NEAR(stokes_weight(mid), 0.5, 1e-12);
  EXPECT_NEAR(blended_retraction(0.7, mid, 16.0), 0.5 * (0.7 + kInertialRetraction), 1e-12);
  EXPECT_NEAR(blended_retraction(0.7, mid, 8.0), 0.5 * (0.7 + inertial_retraction(8.0)), 1e-12);
  EXPECT_NEAR(stokes_weight(kStokesReynolds * (1.0 + 1e-9)), 1.0, 1e-8);
  EXPECT_NEAR(stokes_weight(kInertialReynolds * (1.0 - 1e-9)), 0.0, 1e-8);
  double previous = 1.0;
  for (double re = kStokesReynolds; re <= kInertialReynolds; re *= 1.05) {
    EXPECT_LE(stokes_weight(re), previous);
    previous = stokes_weight(re);
  }
}

TEST(CalibratedRetraction, InertialRetractionIsBreugemsFromTwelveDxAndLargerBelow)
{
  // 0.3 dx where the Re 200 runs converge (d >= 12 dx), exactly
  for (double d : {12.0, 16.0, 24.0, 1e6}) EXPECT_EQ(inertial_retraction(d), kInertialRetraction);
  // the fit at d = 8 dx: 0.425 dx (0.42 dx measured -0.14 % from the d = 16 dx run, Re 200)
  EXPECT_NEAR(inertial_retraction(8.0), 0.425, 1e-15);
  // continuous at 12 dx and decreasing with d below
  EXPECT_NEAR(inertial_retraction(12.0 * (1.0 - 1e-9)), kInertialRetraction, 1e-9);
  double previous = 1e9;
  for (double d = 4.0; d <= 12.0; d += 0.5) {
    EXPECT_LT(inertial_retraction(d), previous) << "d " << d;
    EXPECT_LT(inertial_retraction(d), 0.5 * d);    // inside the sphere
    previous = inertial_retraction(d);
  }
  // NaN: the resolved value, not NaN
  EXPECT_EQ(inertial_retraction(std::nan("")), kInertialRetraction);
}
