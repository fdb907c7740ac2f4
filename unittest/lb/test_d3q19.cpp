// Unit tests of the D3Q19 lattice and the collision operators, no LAMMPS.

#include "collision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace WETLB::LB;
using L = D3Q19;

namespace {
double delta(int a, int b)
{
  return a == b ? 1.0 : 0.0;
}
const CollisionOperator kOperators[] = {CollisionOperator::BGK, CollisionOperator::TRT,
                                        CollisionOperator::Regularized};

void collide_with(CollisionOperator op, double f[L::Q], const double force[3],
                  const CollisionParameters &p)
{
  double rho, u[3];
  collide(op, f, force, p, rho, u);
}
}    // namespace

TEST(D3Q19, WeightsSumToOneAndOppositesPair)
{
  double sum = 0.0;
  for (int q = 0; q < L::Q; q++) {
    sum += L::w[q];
    const int r = L::opposite[q];
    EXPECT_EQ(L::opposite[r], q);
    EXPECT_EQ(L::w[r], L::w[q]);
    for (int d = 0; d < 3; d++) EXPECT_EQ(L::c[r][d], -L::c[q][d]) << "q = " << q;
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
}

TEST(D3Q19, MomentsAreIsotropicToFourthOrder)
{
  for (int a = 0; a < 3; a++) {
    double m1 = 0.0;
    for (int q = 0; q < L::Q; q++) m1 += L::w[q] * L::c[q][a];
    EXPECT_NEAR(m1, 0.0, 1e-15);
    for (int b = 0; b < 3; b++) {
      double m2 = 0.0;
      for (int q = 0; q < L::Q; q++) m2 += L::w[q] * L::c[q][a] * L::c[q][b];
      EXPECT_NEAR(m2, L::cs2 * delta(a, b), 1e-15) << a << b;
      for (int c = 0; c < 3; c++) {
        double m3 = 0.0;
        for (int q = 0; q < L::Q; q++) m3 += L::w[q] * L::c[q][a] * L::c[q][b] * L::c[q][c];
        EXPECT_NEAR(m3, 0.0, 1e-15);
        for (int d = 0; d < 3; d++) {
          double m4 = 0.0;
          for (int q = 0; q < L::Q; q++)
            m4 += L::w[q] * L::c[q][a] * L::c[q][b] * L::c[q][c] * L::c[q][d];
          const double expected = L::cs2 * L::cs2 *
              (delta(a, b) * delta(c, d) + delta(a, c) * delta(b, d) + delta(a, d) * delta(b, c));
          EXPECT_NEAR(m4, expected, 1e-15) << a << b << c << d;
        }
      }
    }
  }
}

TEST(Equilibrium, HasTheHydrodynamicMoments)
{
  const double rho = 1.07, u[3] = {0.05, -0.02, 0.03};
  double m0 = 0.0, m1[3] = {0, 0, 0}, m2[3][3] = {};
  for (int q = 0; q < L::Q; q++) {
    const double f = equilibrium(q, rho, u);
    m0 += f;
    for (int a = 0; a < 3; a++) {
      m1[a] += f * L::c[q][a];
      for (int b = 0; b < 3; b++) m2[a][b] += f * L::c[q][a] * L::c[q][b];
    }
  }
  EXPECT_NEAR(m0, rho, 1e-15);
  for (int a = 0; a < 3; a++) {
    EXPECT_NEAR(m1[a], rho * u[a], 1e-15);
    for (int b = 0; b < 3; b++)
      EXPECT_NEAR(m2[a][b], rho * L::cs2 * delta(a, b) + rho * u[a] * u[b], 1e-15);
  }
}

TEST(Collision, ConservesMassAndMomentumAndKeepsEquilibrium)
{
  std::mt19937 gen(3);
  std::uniform_real_distribution<> noise(-0.01, 0.01);
  const double zero[3] = {0, 0, 0};
  for (CollisionOperator op : kOperators) {
    const auto p = CollisionParameters::make(op, 0.53);
    double f[L::Q], rho0 = 0.0, j0[3] = {0, 0, 0};
    const double u[3] = {0.04, 0.01, -0.03};
    for (int q = 0; q < L::Q; q++) {
      f[q] = equilibrium(q, 1.0, u) * (1.0 + noise(gen));
      rho0 += f[q];
      for (int d = 0; d < 3; d++) j0[d] += f[q] * L::c[q][d];
    }
    collide_with(op, f, zero, p);
    double rho = 0.0, j[3] = {0, 0, 0};
    for (int q = 0; q < L::Q; q++) {
      rho += f[q];
      for (int d = 0; d < 3; d++) j[d] += f[q] * L::c[q][d];
    }
    EXPECT_NEAR(rho, rho0, 1e-15) << operator_name(op);
    for (int d = 0; d < 3; d++) EXPECT_NEAR(j[d], j0[d], 1e-15) << operator_name(op);

    double g[L::Q];
    for (int q = 0; q < L::Q; q++) g[q] = equilibrium(q, 1.02, u);
    collide_with(op, g, zero, p);
    for (int q = 0; q < L::Q; q++)
      EXPECT_NEAR(g[q], equilibrium(q, 1.02, u), 1e-16) << operator_name(op) << " q " << q;
  }
}

TEST(Collision, GuoForcingChangesMomentumByTheForce)
{
  const double force[3] = {1e-4, -2e-5, 3e-5};
  for (CollisionOperator op : kOperators)
    for (double tau : {0.5005, 0.6, 1.0, 2.5}) {
      const auto p = CollisionParameters::make(op, tau);
      const double u[3] = {0.02, 0.0, -0.01};
      double f[L::Q], j0[3] = {0, 0, 0}, rho0 = 0.0;
      for (int q = 0; q < L::Q; q++) {
        f[q] = equilibrium(q, 0.98, u) + 1e-4 * L::w[q] * L::c[q][0] * L::c[q][1];
        rho0 += f[q];
        for (int d = 0; d < 3; d++) j0[d] += f[q] * L::c[q][d];
      }
      collide_with(op, f, force, p);
      double j[3] = {0, 0, 0}, rho = 0.0;
      for (int q = 0; q < L::Q; q++) {
        rho += f[q];
        for (int d = 0; d < 3; d++) j[d] += f[q] * L::c[q][d];
      }
      EXPECT_NEAR(rho, rho0, 1e-15);
      for (int d = 0; d < 3; d++)
        EXPECT_NEAR(j[d] - j0[d], force[d], 1e-15)    // round-off of sums of O(0.02) terms
            << operator_name(op) << " tau " << tau;
    }
}

TEST(Collision, TRTMagicParameter)
{
  const auto p = CollisionParameters::make(CollisionOperator::TRT, 0.8, kMagicTRT);
  EXPECT_NEAR((1.0 / p.omega_plus - 0.5) * (1.0 / p.omega_minus - 0.5), 3.0 / 16.0, 1e-15);
  EXPECT_NEAR(p.viscosity(), (0.8 - 0.5) / 3.0, 1e-15);
}
