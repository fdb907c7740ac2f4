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

#include "transfer.h"

#include <random>
#include <vector>

namespace {
// a periodic-free test field on an n^3 block, nodes 0..n-1
struct TestField {
  int n;
  std::vector<double> v;
  explicit TestField(int n_) : n(n_), v(3 * n_ * n_ * n_, 0.0) {}
  std::size_t at(int i, int j, int k, int d) const { return 3 * ((k * n + j) * n + i) + d; }
  double value(int i, int j, int k, int d) const { return v[at(i, j, k, d)]; }
  void add(int i, int j, int k, int d, double x) { v[at(i, j, k, d)] += x; }
};
}    // namespace

TEST(Transfer, InterpolatesLinearFieldsExactly)
{
  std::mt19937 gen(5);
  std::uniform_real_distribution<> pos(4.0, 8.0);
  for (DeltaKernel kernel : {DeltaKernel::Roma3, DeltaKernel::Peskin4}) {
    TestField u(12);
    // u = a + B x at the node positions x = i + 1/2
    const double a[3] = {0.3, -0.1, 0.2};
    const double b[3][3] = {{0.01, 0.02, -0.03}, {0.0, 0.05, 0.01}, {-0.02, 0.0, 0.04}};
    for (int k = 0; k < 12; k++)
      for (int j = 0; j < 12; j++)
        for (int i = 0; i < 12; i++) {
          const double x[3] = {i + 0.5, j + 0.5, k + 0.5};
          for (int d = 0; d < 3; d++)
            u.add(i, j, k, d, a[d] + b[d][0] * x[0] + b[d][1] * x[1] + b[d][2] * x[2]);
        }
    for (int trial = 0; trial < 50; trial++) {
      const double x[3] = {pos(gen), pos(gen), pos(gen)};
      double got[3];
      interpolate(u, kernel, x, got);
      for (int d = 0; d < 3; d++)
        EXPECT_NEAR(got[d], a[d] + b[d][0] * x[0] + b[d][1] * x[1] + b[d][2] * x[2], 1e-13);
    }
  }
}

TEST(Transfer, SpreadingConservesForceAndTorqueAndIsTheAdjointOfInterpolation)
{
  std::mt19937 gen(6);
  std::uniform_real_distribution<> pos(4.0, 8.0), val(-1.0, 1.0);
  for (DeltaKernel kernel : {DeltaKernel::Roma3, DeltaKernel::Peskin4}) {
    for (int trial = 0; trial < 20; trial++) {
      TestField f(12), u(12);
      for (double &x : u.v) x = val(gen);
      const double x[3] = {pos(gen), pos(gen), pos(gen)};
      const double force[3] = {val(gen), val(gen), val(gen)};
      const double volume = 0.7;
      spread(f, kernel, x, force, volume);
      double total[3] = {0, 0, 0}, torque[3] = {0, 0, 0}, pairing = 0.0;
      for (int k = 0; k < 12; k++)
        for (int j = 0; j < 12; j++)
          for (int i = 0; i < 12; i++) {
            const double r[3] = {i + 0.5, j + 0.5, k + 0.5};
            const double g[3] = {f.value(i, j, k, 0), f.value(i, j, k, 1), f.value(i, j, k, 2)};
            for (int d = 0; d < 3; d++) {
              total[d] += g[d];
              pairing += g[d] * u.value(i, j, k, d);
            }
            torque[0] += r[1] * g[2] - r[2] * g[1];
            torque[1] += r[2] * g[0] - r[0] * g[2];
            torque[2] += r[0] * g[1] - r[1] * g[0];
          }
      const double expected_torque[3] = {x[1] * force[2] - x[2] * force[1],
                                         x[2] * force[0] - x[0] * force[2],
                                         x[0] * force[1] - x[1] * force[0]};
      double interp[3];
      interpolate(u, kernel, x, interp);
      for (int d = 0; d < 3; d++) {
        EXPECT_NEAR(total[d], force[d] * volume, 1e-14);
        EXPECT_NEAR(torque[d], expected_torque[d] * volume, 1e-12);
      }
      EXPECT_NEAR(pairing,
                  volume * (force[0] * interp[0] + force[1] * interp[1] + force[2] * interp[2]),
                  1e-13);
    }
  }
}
