// Unit tests of the restitution laws and the impact Stokes number (seed paper Eqs. 2-4), no LAMMPS.

#include "restitution.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace WETLB::Collision;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(WetRestitution, IsZeroBelowCriticalStokes)
{
  const auto law = RestitutionLaw::linear(10.0);
  EXPECT_EQ(law(0.97, 0.0), 0.0);
  EXPECT_EQ(law(0.97, 5.0), 0.0);
  EXPECT_EQ(law(0.97, 10.0), 0.0) << "St = St_c is the onset of rebound: e = 0";
  EXPECT_GT(law(0.97, 10.0 * (1.0 + 1e-12)), 0.0);
}

TEST(WetRestitution, LinearLawMatchesEquation2)
{
  const auto law = RestitutionLaw::linear(10.0);
  for (double st : {10.5, 20.0, 100.0, 1e3, 1e6})
    EXPECT_NEAR(law(0.97, st), 0.97 * (1.0 - 10.0 / st), 1e-15) << "St = " << st;
  EXPECT_NEAR(law(0.97, 1e12), 0.97, 1e-10) << "dry limit at large St";
}

TEST(WetRestitution, ExponentialLawOfLegendre)
{
  const auto law = RestitutionLaw::exponential();
  EXPECT_EQ(law.exponent(), 35.0);
  EXPECT_NEAR(law(0.9, 35.0), 0.9 * std::exp(-1.0), 1e-15);
  EXPECT_EQ(law(0.9, 0.0), 0.0);
  EXPECT_LT(law(0.9, 1.0), 1e-15);
}

TEST(WetRestitution, DryLawIgnoresStokes)
{
  const auto law = RestitutionLaw::dry();
  EXPECT_EQ(law(0.8, 0.0), 0.8);
  EXPECT_EQ(law(0.8, 1e-3), 0.8);
  EXPECT_EQ(law(0.8, 1e9), 0.8);
}

TEST(WetRestitution, MonotoneInStokes)
{
  for (const auto &law : {RestitutionLaw::linear(10.0), RestitutionLaw::exponential(35.0)}) {
    double prev = 0.0;
    for (double st = 0.1; st < 1e5; st *= 1.3) {
      const double e = law(0.97, st);
      EXPECT_GE(e, prev) << law.name() << " St = " << st;
      EXPECT_LE(e, 0.97);
      prev = e;
    }
  }
}

TEST(StokesNumber, Equation3EqualsEquation4ForSpheres)
{
  // two spheres of different size and density; Re built on particle 1 and velocity scale U
  const double mu = 0.05748, rho_f = 1208.0;    // 80 % glycerine (Table 1)
  const double r1 = 0.635e-2, r2 = 1.27e-2, rho1 = 7830.0, rho2 = 1208.0;
  const double m1 = 4.0 / 3.0 * kPi * r1 * r1 * r1 * rho1;
  const double m2 = 4.0 / 3.0 * kPi * r2 * r2 * r2 * rho2;
  const double u_scale = 0.37, un = 0.8;
  const double st3 = stokes_number(reduced(m1, m2), un * u_scale, reduced(r1, r2), mu);
  const double re = rho_f * u_scale * 2.0 * r1 / mu;
  const double st4 = stokes_number_dimensionless(re, un, rho1 / rho_f, r1 / r2, m1 / m2);
  EXPECT_NEAR(st3 / st4, 1.0, 1e-13);
}

TEST(StokesNumber, WallLimitReproducesTable1)
{
  // Table 1 of the seed paper: St = Re (rho_p/rho)/9 for the settling sphere against a wall
  // (Eq. 4 with U_n = 1 and the radius and mass ratios zero); reference values ../shared/reference/
  struct Row {
    double rho_p, re, st;
  };
  const Row rows[] = {{1410.0, 31.4648, 4.0811},
                      {2160.0, 91.7935, 18.2388},
                      {7830.0, 311.1846, 224.1352},
                      {8530.0, 330.5544, 259.3714}};
  const double mu = 0.05748, rho_f = 1208.0, d = 1.27e-2;
  for (const Row &row : rows) {
    const double st4 = stokes_number_dimensionless(row.re, 1.0, row.rho_p / rho_f, 0.0, 0.0);
    EXPECT_NEAR(st4 / row.st, 1.0, 1e-4) << "rho_p = " << row.rho_p;
    // the same through Eq. 3 with the terminal velocity U = Re mu/(rho d), m* = m, R* = R
    const double u = row.re * mu / (rho_f * d);
    const double m = kPi / 6.0 * d * d * d * row.rho_p;
    const double st3 = stokes_number(reduced(m, INFINITY), u, reduced(d / 2, INFINITY), mu);
    EXPECT_NEAR(st3 / row.st, 1.0, 1e-4) << "rho_p = " << row.rho_p;
  }
}

TEST(StokesNumber, ReducedIsExactForAWall)
{
  EXPECT_EQ(reduced(3.0, INFINITY), 3.0);
  EXPECT_NEAR(reduced(2.0, 2.0), 1.0, 1e-16);
}
