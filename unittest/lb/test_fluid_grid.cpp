// Unit tests of the D3Q19 block: streaming, conservation, walls, against analytic flows, no LAMMPS.

#include "fluid_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace WETLB::LB;

namespace {
constexpr double kPi = 3.14159265358979323846;
const double kZero[3] = {0, 0, 0};

void periodic_halos(FluidGrid &g)
{
  for (int d = 0; d < 3; d++) g.copy_periodic(d);
}

// walls on both z faces (u_top on the upper one), periodic in x and y
void channel_halos(FluidGrid &g, const double u_top[3])
{
  g.copy_periodic(0);
  g.copy_periodic(1);
  g.fill_wall(2, -1, kZero);
  g.fill_wall(2, +1, u_top);
}

double total_mass(const FluidGrid &g)
{
  double m = 0.0;
  for (int k = 0; k < g.size(2); k++)
    for (int j = 0; j < g.size(1); j++)
      for (int i = 0; i < g.size(0); i++) {
        double rho, u[3];
        g.node_moments(i, j, k, kZero, rho, u);
        m += rho;
      }
  return m;
}

// velocity profile u_x(z) of a channel driven by force fx, after nsteps
std::vector<double> channel_profile(CollisionOperator op, double tau, int nz, double fx,
                                    const double u_top[3], int nsteps)
{
  FluidGrid g(2, 2, nz);
  g.set_equilibrium(1.0, kZero);
  const auto p = CollisionParameters::make(op, tau);
  const double force[3] = {fx, 0, 0};
  for (int s = 0; s < nsteps; s++) {
    channel_halos(g, u_top);
    g.stream_collide(p, force);
  }
  std::vector<double> ux(nz);
  for (int k = 0; k < nz; k++) {
    double rho, u[3];
    g.node_moments(0, 0, k, force, rho, u);
    ux[k] = u[0];
  }
  return ux;
}
}    // namespace

TEST(FluidGrid, StreamingMovesPopulationsAlongTheirVelocity)
{
  FluidGrid g(5, 4, 3);
  for (int q = 0; q < D3Q19::Q; q++)
    for (std::size_t n = 0; n < g.nodes(); n++) g.set_f(q, n, 0.0);
  // a marker in every direction at one node; with tau = 1 BGK and zero velocity the collision is
  // not the identity, so stream a pure equilibrium marker instead: check the pull offsets alone
  const int i0 = 2, j0 = 1, k0 = 1;
  for (int q = 0; q < D3Q19::Q; q++) g.set_f(q, g.index(i0, j0, k0), 1.0 + q);
  periodic_halos(g);
  // BGK with tau -> infinity leaves the populations alone apart from streaming
  CollisionParameters p;
  p.op = CollisionOperator::BGK;
  p.omega_plus = p.omega_minus = 0.0;
  g.stream_collide(p, kZero);
  for (int q = 0; q < D3Q19::Q; q++) {
    const int *c = D3Q19::c[q];
    const int i = (i0 + c[0] + 5) % 5, j = (j0 + c[1] + 4) % 4, k = (k0 + c[2] + 3) % 3;
    EXPECT_EQ(g.f(q, g.index(i, j, k)), 1.0 + q) << "q = " << q;
  }
}

TEST(FluidGrid, PeriodicBoxConservesMassAndMomentum)
{
  FluidGrid g(8, 6, 5);
  for (int k = 0; k < 5; k++)
    for (int j = 0; j < 6; j++)
      for (int i = 0; i < 8; i++) {
        const double u[3] = {0.02 * std::sin(2 * kPi * j / 6), 0.01 * std::cos(2 * kPi * k / 5),
                             0.015 * std::sin(2 * kPi * i / 8)};
        g.set_equilibrium(i, j, k, 1.0 + 0.01 * std::cos(2 * kPi * i / 8), u);
      }
  const double force[3] = {1e-5, 0.0, -2e-5};
  for (CollisionOperator op :
       {CollisionOperator::BGK, CollisionOperator::TRT, CollisionOperator::Regularized}) {
    FluidGrid h = g;
    const auto p = CollisionParameters::make(op, 0.55);
    const double m0 = total_mass(h);
    double j0[3] = {0, 0, 0};
    auto momentum = [&](double j[3]) {
      j[0] = j[1] = j[2] = 0.0;
      for (int k = 0; k < 5; k++)
        for (int jj = 0; jj < 6; jj++)
          for (int i = 0; i < 8; i++)
            for (int q = 0; q < D3Q19::Q; q++)
              for (int d = 0; d < 3; d++) j[d] += h.f(q, h.index(i, jj, k)) * D3Q19::c[q][d];
    };
    momentum(j0);
    const int steps = 50;
    for (int s = 0; s < steps; s++) {
      periodic_halos(h);
      h.stream_collide(p, force);
    }
    double j1[3];
    momentum(j1);
    EXPECT_NEAR(total_mass(h), m0, 1e-12 * m0) << operator_name(op);
    for (int d = 0; d < 3; d++)
      EXPECT_NEAR(j1[d] - j0[d], steps * 240 * force[d], 1e-12)    // round-off of 1e6 sums
          << operator_name(op) << " " << d;
  }
}

TEST(FluidGrid, ShearWaveDecaysWithTheViscosity)
{
  // u_y = U sin(k x) decays as exp(-nu k^2 t); nu = cs2 (tau - 1/2)
  const int nx = 64;
  const double amplitude = 1e-3, k = 2 * kPi / nx;
  for (CollisionOperator op :
       {CollisionOperator::BGK, CollisionOperator::TRT, CollisionOperator::Regularized})
    for (double tau : {0.51, 0.8}) {
      FluidGrid g(nx, 1, 1);
      for (int i = 0; i < nx; i++) {
        const double u[3] = {0.0, amplitude * std::sin(k * (i + 0.5)), 0.0};
        g.set_equilibrium(i, 0, 0, 1.0, u);
      }
      const auto p = CollisionParameters::make(op, tau);
      const int steps = static_cast<int>(0.5 / (p.viscosity() * k * k));    // decay to ~exp(-0.5)
      auto amplitude_now = [&] {
        double s = 0.0;
        for (int i = 0; i < nx; i++) {
          double rho, u[3];
          g.node_moments(i, 0, 0, kZero, rho, u);
          s += u[1] * std::sin(k * (i + 0.5));
        }
        return 2.0 * s / nx;
      };
      // skip the initial transient of the non-equilibrium part, then fit
      for (int s = 0; s < 20; s++) {
        periodic_halos(g);
        g.stream_collide(p, kZero);
      }
      const double a0 = amplitude_now();
      for (int s = 0; s < steps; s++) {
        periodic_halos(g);
        g.stream_collide(p, kZero);
      }
      const double nu = -std::log(amplitude_now() / a0) / (k * k * steps);
      std::printf("  shear wave %s tau %.2f: nu/nu_expected - 1 = %.2e\n",
                  operator_name(op).c_str(), tau, nu / p.viscosity() - 1.0);
      EXPECT_NEAR(nu / p.viscosity(), 1.0, 0.01) << operator_name(op) << " tau " << tau;
    }
}

TEST(FluidGrid, PoiseuilleIsExactForTRTWithTheMagicParameter)
{
  // walls halfway between nodes: z_wall = 0 and H = nz; u(z) = F z (H - z) / (2 rho nu)
  const int nz = 16;
  const double fx = 1e-6;
  for (double tau : {0.6, 1.0, 2.0}) {
    const auto ux = channel_profile(CollisionOperator::TRT, tau, nz, fx, kZero, 40000);
    const double nu = D3Q19::cs2 * (tau - 0.5);
    double worst = 0.0;
    for (int k = 0; k < nz; k++) {
      const double z = k + 0.5;
      const double exact = fx * z * (nz - z) / (2.0 * nu);
      worst = std::max(worst, std::fabs(ux[k] - exact) / (fx * nz * nz / (8 * nu)));
    }
    std::printf("  Poiseuille TRT tau %.1f nz %d: max error / u_max = %.2e\n", tau, nz, worst);
    EXPECT_LT(worst, 1e-6) << "tau " << tau;
  }
}

TEST(FluidGrid, PoiseuilleConvergesAtSecondOrderForBGK)
{
  const double tau = 1.2;
  double previous = 0.0;
  for (int nz : {8, 16, 32}) {
    const double nu = D3Q19::cs2 * (tau - 0.5);
    const double umax = 1e-3, fx = 8 * nu * umax / (nz * nz);
    const auto ux = channel_profile(CollisionOperator::BGK, tau, nz, fx, kZero, 8 * nz * nz * 10);
    double err2 = 0.0, norm2 = 0.0;
    for (int k = 0; k < nz; k++) {
      const double z = k + 0.5;
      const double exact = fx * z * (nz - z) / (2.0 * nu);
      err2 += (ux[k] - exact) * (ux[k] - exact);
      norm2 += exact * exact;
    }
    const double err = std::sqrt(err2 / norm2);
    std::printf("  Poiseuille BGK tau %.1f nz %d: L2 error %.3e\n", tau, nz, err);
    if (previous > 0.0) {
      EXPECT_NEAR(previous / err, 4.0, 0.4) << "nz " << nz;
    }
    previous = err;
  }
}

TEST(FluidGrid, CouetteFlowIsLinear)
{
  const int nz = 12;
  const double u_top[3] = {0.01, 0.0, 0.0};
  for (CollisionOperator op :
       {CollisionOperator::BGK, CollisionOperator::TRT, CollisionOperator::Regularized}) {
    const auto ux = channel_profile(op, 0.9, nz, 0.0, u_top, 20000);
    for (int k = 0; k < nz; k++)
      EXPECT_NEAR(ux[k], u_top[0] * (k + 0.5) / nz, 1e-9) << operator_name(op) << " k " << k;
  }
}

TEST(FluidGrid, RegularizedStaysStableWhereBGKAndTRTFail)
{
  // Taylor-Green vortex at a grid Reynolds number u0 L / nu ~ 2.4e4 (u0 = 0.1, L = 24, tau = 0.5003):
  // BGK and TRT blow up within the run, the regularized operator keeps a finite, decaying energy
  const int n = 24;
  const double u0 = 0.1, k = 2 * kPi / n, tau = 0.5003;
  auto energy_after = [&](CollisionOperator op, int steps) {
    FluidGrid g(n, n, n);
    for (int z = 0; z < n; z++)
      for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
          const double X = k * (x + 0.5), Y = k * (y + 0.5), Z = k * (z + 0.5);
          const double u[3] = {u0 * std::sin(X) * std::cos(Y) * std::cos(Z),
                               -u0 * std::cos(X) * std::sin(Y) * std::cos(Z), 0.0};
          g.set_equilibrium(x, y, z, 1.0, u);
        }
    const auto p = CollisionParameters::make(op, tau);
    for (int s = 0; s < steps; s++) {
      periodic_halos(g);
      g.stream_collide(p, kZero);
    }
    double e = 0.0;
    for (int z = 0; z < n; z++)
      for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
          double rho, u[3];
          g.node_moments(x, y, z, kZero, rho, u);
          e += 0.5 * rho * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        }
    return e;
  };
  const double e0 = energy_after(CollisionOperator::Regularized, 0);
  const int steps = 1500;
  const double e_reg = energy_after(CollisionOperator::Regularized, steps);
  const double e_bgk = energy_after(CollisionOperator::BGK, steps);
  const double e_trt = energy_after(CollisionOperator::TRT, steps);
  std::printf("  Taylor-Green, tau %.4f, %d steps: E/E0 regularized %.4g, bgk %.4g, trt %.4g\n",
              tau, steps, e_reg / e0, e_bgk / e0, e_trt / e0);
  EXPECT_TRUE(std::isfinite(e_reg));
  EXPECT_LT(e_reg, e0);
  EXPECT_FALSE(std::isfinite(e_bgk) && e_bgk < e0) << "BGK did not fail here";
  EXPECT_FALSE(std::isfinite(e_trt) && e_trt < e0) << "TRT did not fail here";
}

namespace {
template <typename Real> double kernel_vs_reference(CollisionOperator op)
{
  // random populations near equilibrium on a periodic block: one fused stream-collide against the
  // node-by-node reference, pull f_q(x - c_q) then collide<OP> (collision.h)
  const int nx = 7, ny = 5, nz = 4;
  FluidGridT<Real> g(nx, ny, nz);
  std::mt19937 gen(17);
  std::uniform_real_distribution<> noise(-0.02, 0.02);
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        const double u[3] = {noise(gen), noise(gen), noise(gen)};
        g.set_equilibrium(i, j, k, 1.0 + noise(gen), u);
        for (int q = 0; q < D3Q19::Q; q++) {
          const std::size_t n = g.index(i, j, k);
          g.set_f(q, n, g.f(q, n) * (1.0 + noise(gen)));
        }
      }
  for (int d = 0; d < 3; d++) g.copy_periodic(d);
  const double force[3] = {2e-5, -1e-5, 3e-5};
  const auto p = CollisionParameters::make(op, 0.62);
  std::vector<double> expected;
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        double f[D3Q19::Q], rho, u[3];
        for (int q = 0; q < D3Q19::Q; q++) {
          const int *c = D3Q19::c[q];
          f[q] = g.f(q, g.index(i - c[0], j - c[1], k - c[2]));
        }
        collide(op, f, force, p, rho, u);
        expected.insert(expected.end(), f, f + D3Q19::Q);
      }
  g.stream_collide(p, force);
  double worst = 0.0;
  std::size_t m = 0;
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++)
        for (int q = 0; q < D3Q19::Q; q++, m++)
          worst = std::max(worst, std::fabs(g.f(q, g.index(i, j, k)) - expected[m]) / D3Q19::w[q]);
  return worst;
}
}    // namespace

TEST(FluidGrid, FusedKernelEqualsTheNodeReference)
{
  for (CollisionOperator op :
       {CollisionOperator::BGK, CollisionOperator::TRT, CollisionOperator::Regularized}) {
    const double d = kernel_vs_reference<double>(op), s = kernel_vs_reference<float>(op);
    std::printf("  fused kernel vs collide<%s>: double %.2e, single %.2e (relative to w_q)\n",
                operator_name(op).c_str(), d, s);
    EXPECT_LT(d, 1e-14) << operator_name(op);
    // single precision: the storage rounding of f - w_q (relative 6e-8 of values ~ 0.02 w_q)
    EXPECT_LT(s, 1e-8) << operator_name(op);
  }
}

// A force given node by node through the force field is the same physics as the uniform force: a
// field equal to F on every row reproduces the uniform-force run bitwise (0 + F = F), for the three
// operators; a field on a few rows changes only what it must and conserves mass.
TEST(FluidGrid, ForceFieldEqualsUniformForce)
{
  const double force[3] = {2e-5, -1e-5, 3e-5};
  for (auto op : {CollisionOperator::BGK, CollisionOperator::TRT, CollisionOperator::Regularized}) {
    const auto p = CollisionParameters::make(op, 0.8);
    FluidGrid a(6, 5, 4), b(6, 5, 4);
    a.set_equilibrium(1.0, kZero);
    b.set_equilibrium(1.0, kZero);
    b.enable_force_field();
    for (int k = 0; k < 4; k++)
      for (int j = 0; j < 5; j++) {
        b.forced_rows()[j + 5 * k] = 1;
        for (int i = 0; i < 6; i++)
          for (int c = 0; c < 3; c++) b.force_field(c)[b.index(i, j, k)] = force[c];
      }
    for (int s = 0; s < 20; s++) {
      periodic_halos(a);
      periodic_halos(b);
      a.stream_collide(p, force);
      b.stream_collide(p, kZero);
    }
    for (int q = 0; q < D3Q19::Q; q++)
      for (std::size_t n = 0; n < a.nodes(); n++)
        ASSERT_EQ(a.f(q, n), b.f(q, n)) << operator_name(op) << " q " << q;
  }
}

// The moments of the streamed populations are what the next collision sees: with no force the
// collision conserves them, so incoming_moments before a step equals node_moments after it.
TEST(FluidGrid, IncomingMomentsAreThoseOfTheNextCollision)
{
  FluidGrid g(5, 4, 3);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 4; j++)
      for (int i = 0; i < 5; i++) {
        const double v[3] = {u(gen), u(gen), u(gen)};
        g.set_equilibrium(i, j, k, 1.0 + u(gen), v);
      }
  const auto p = CollisionParameters::make(CollisionOperator::TRT, 0.7);
  periodic_halos(g);
  double before[5 * 4 * 3][4];
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 4; j++)
      for (int i = 0; i < 5; i++) {
        double *m = before[i + 5 * (j + 4 * k)];
        g.incoming_moments(i, j, k, m[0], m + 1);
      }
  g.stream_collide(p, kZero);
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 4; j++)
      for (int i = 0; i < 5; i++) {
        const double *m = before[i + 5 * (j + 4 * k)];
        double rho, v[3];
        g.node_moments(i, j, k, kZero, rho, v);
        EXPECT_NEAR(rho, m[0], 1e-15);
        for (int d = 0; d < 3; d++) EXPECT_NEAR(rho * v[d], m[1 + d], 1e-15);
      }
}
