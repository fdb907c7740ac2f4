// Unit tests of the stability map's lookups (lb_coupling/lattice/stability_map.h), no LAMMPS.

#include "stability_map.h"

#include <gtest/gtest.h>

using namespace WETLB::LB;

TEST(StabilityMap, MeasuredPointsGiveTheirOwnVerdict)
{
  // every measured stable and unstable point of each table is found as such: the tables agree
  // with the monotonicity the lookup assumes
  for (auto op : {CollisionOperator::TRT, CollisionOperator::BGK, CollisionOperator::Regularized}) {
    std::size_t n = 0;
    const TaylorGreenRow *rows = taylor_green_rows(op, n);
    for (std::size_t i = 0; i < n; i++) {
      const TaylorGreenRow &r = rows[i];
      if (r.largest_stable_mach > 0.0) {
        EXPECT_EQ(taylor_green_lookup(op, r.tau_minus_half, r.largest_stable_mach).verdict,
                  MapVerdict::Stable)
            << operator_name(op) << " row " << i;
      }
      if (std::isfinite(r.smallest_unstable_mach)) {
        EXPECT_EQ(taylor_green_lookup(op, r.tau_minus_half, r.smallest_unstable_mach).verdict,
                  MapVerdict::Unstable)
            << operator_name(op) << " row " << i;
      }
    }
  }
}

TEST(StabilityMap, ViscosityOnlyHelps)
{
  // a point stable at a smaller tau is stable at a larger one; below the map is Outside
  EXPECT_EQ(taylor_green_lookup(CollisionOperator::BGK, 0.5, 0.1).verdict, MapVerdict::Stable);
  EXPECT_EQ(taylor_green_lookup(CollisionOperator::TRT, 5e-4, 0.1).verdict, MapVerdict::Unstable)
      << "TRT diverged at tau - 1/2 = 1e-3 from Ma 0.05, so at a smaller tau and larger Ma too";
  EXPECT_EQ(taylor_green_lookup(CollisionOperator::Regularized, 5e-3, 0.15).verdict,
            MapVerdict::Between);
  EXPECT_EQ(taylor_green_lookup(CollisionOperator::TRT, 1e-6, 0.01).verdict, MapVerdict::Outside);
}

TEST(StabilityMap, CouplingThresholdFallsWithTheDiameter)
{
  for (const CouplingRow &row : kCouplingThreshold)
    EXPECT_DOUBLE_EQ(coupling_threshold(row.diameter), row.threshold) << "d = " << row.diameter;
  double last = coupling_threshold(2.0);
  for (double d = 2.0; d <= 20.0; d += 0.5) {
    const double k = coupling_threshold(d);
    EXPECT_LE(k, last + 1e-15) << "d = " << d;
    last = k;
  }
}
