// Unit tests of the immersed-boundary kernels and the markers on a sphere, no LAMMPS.

#include "delta_kernel.h"
#include "markers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace WETLB::IB;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(DeltaKernel, PartitionOfUnityFirstMomentAndConstantSquareSum)
{
  for (DeltaKernel k : {DeltaKernel::Roma3, DeltaKernel::Peskin4}) {
    const double c2 = k == DeltaKernel::Roma3 ? 0.5 : 0.375;
    for (double r0 = -1.0; r0 <= 1.0; r0 += 0.0137) {
      double s0 = 0.0, s1 = 0.0, s2 = 0.0;
      for (int j = -4; j <= 4; j++) {
        const double p = phi(k, r0 - j);
        s0 += p;
        s1 += (r0 - j) * p;
        s2 += p * p;
      }
      EXPECT_NEAR(s0, 1.0, 1e-14) << "r0 " << r0;
      EXPECT_NEAR(s1, 0.0, 1e-14) << "r0 " << r0;
      EXPECT_NEAR(s2, c2, 1e-14) << "r0 " << r0;
    }
  }
}

TEST(DeltaKernel, ContinuousWithCompactSupport)
{
  for (DeltaKernel k : {DeltaKernel::Roma3, DeltaKernel::Peskin4}) {
    const double w = kernel_support(k);
    EXPECT_NEAR(phi(k, w), 0.0, 1e-12);
    EXPECT_EQ(phi(k, w + 1e-9), 0.0);
    for (double r = 0.0; r < w; r += 0.001) {
      EXPECT_GE(phi(k, r), 0.0);
      EXPECT_NEAR(phi(k, r), phi(k, -r), 1e-15);
      EXPECT_LT(std::fabs(phi(k, r + 1e-7) - phi(k, r)), 1e-4) << "jump at " << r;
    }
  }
}

TEST(Markers, LieOnTheSphereWithEqualAreasAndNearUniformSpacing)
{
  for (double radius_in_dx : {4.0, 6.0, 8.0}) {
    const int n = marker_count(radius_in_dx, 1.0, 0.3);
    EXPECT_NEAR(n, 4 * kPi * (radius_in_dx - 0.3) * (radius_in_dx - 0.3), 0.5);
    const auto pts = unit_sphere_markers(n);
    double centroid[3] = {0, 0, 0};
    double min_nn = 1e30, max_nn = 0.0;
    for (int a = 0; a < n; a++) {
      const auto &p = pts[a];
      EXPECT_NEAR(p[0] * p[0] + p[1] * p[1] + p[2] * p[2], 1.0, 1e-14);
      for (int d = 0; d < 3; d++) centroid[d] += p[d] / n;
      double nn = 1e30;
      for (int b = 0; b < n; b++)
        if (b != a)
          nn = std::min(nn, std::hypot(p[0] - pts[b][0], p[1] - pts[b][1], p[2] - pts[b][2]));
      min_nn = std::min(min_nn, nn);
      max_nn = std::max(max_nn, nn);
    }
    for (double c : centroid) EXPECT_LT(std::fabs(c), 1.0 / n) << "markers not balanced";
    // spacing on the retracted sphere, in dx: about 1 for every marker
    const double scale = radius_in_dx - 0.3;
    std::printf("  R = %.0f dx: %d markers, nearest-neighbour spacing %.3f to %.3f dx\n",
                radius_in_dx, n, min_nn * scale, max_nn * scale);
    EXPECT_GT(min_nn * scale, 0.7) << "R = " << radius_in_dx;
    EXPECT_LT(max_nn * scale, 1.3) << "R = " << radius_in_dx;
  }
}
