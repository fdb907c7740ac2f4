// Kinetic-energy spectrum (EnergySpectrum): shells, single Fourier modes, Parseval
#include "spectrum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

using WETLB::LB::EnergySpectrum;

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Field {
  int n[3];
  double length[3];
  std::vector<double> u;
  Field(int nx, int ny, int nz, double dx) :
      n{nx, ny, nz}, length{nx * dx, ny * dx, nz * dx},
      u(3 * static_cast<std::size_t>(nx) * ny * nz)
  {
  }
  std::size_t nodes() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  double &at(int c, int i, int j, int k)
  {
    return u[c * nodes() + i +
             static_cast<std::size_t>(n[0]) * (j + static_cast<std::size_t>(n[1]) * k)];
  }
  // node centres x = (i + 1/2) dx, as in fix lb/ibm
  double x(int d, int i) const { return (i + 0.5) * length[d] / n[d]; }
  double mean_energy() const
  {
    double e = 0.0;
    for (double v : u) e += 0.5 * v * v;
    return e / nodes();
  }
};

std::vector<double> spectrum_of(Field &f, EnergySpectrum &spectrum)
{
  std::vector<double> e(spectrum.shells());
  spectrum.compute(f.u.data(), e.data());
  return e;
}
}    // namespace

TEST(EnergySpectrum, ShellsReachTheNyquistWavenumberOfTheLongestSide)
{
  const int n[3] = {32, 16, 2};
  const double length[3] = {32.0, 16.0, 2.0};
  EnergySpectrum spectrum(n, length);
  EXPECT_EQ(spectrum.shells(), 17) << "shells 0 .. n_max / 2";
  EXPECT_NEAR(spectrum.dk(), 2.0 * kPi / 32.0, 1e-15) << "dk = 2 pi / L_max";
  EXPECT_EQ(EnergySpectrum::shell_count(n, length), spectrum.shells());
  const int mean[3] = {0, 0, 0}, first[3] = {1, 0, 0}, y1[3] = {0, 1, 0}, diag[3] = {1, 1, 0};
  EXPECT_EQ(spectrum.shell_of(mean), 0);
  EXPECT_EQ(spectrum.shell_of(first), 1);
  EXPECT_EQ(spectrum.shell_of(y1), 2) << "k_y = 2 pi / 16 = 2 dk";
  EXPECT_EQ(spectrum.shell_of(diag), 2) << "|k| = sqrt(5) dk rounds to 2";
  const int corner[3] = {16, 8, 1};
  EXPECT_EQ(spectrum.shell_of(corner), 16) << "modes beyond the cut-off go to the last shell";
  long total = 0;
  for (int s = 0; s < spectrum.shells(); s++) total += spectrum.modes(s);
  EXPECT_EQ(total, 32L * 16 * 2) << "every mode of the full spectrum in one shell";
  EXPECT_EQ(spectrum.modes(0), 1);
  EXPECT_EQ(spectrum.modes(1), 2) << "m = (+-1, 0, 0)";
}

TEST(EnergySpectrum, SingleNodeIsOneShell)
{
  const int n[3] = {1, 1, 1};
  const double length[3] = {1.0, 1.0, 1.0};
  EnergySpectrum spectrum(n, length);
  ASSERT_EQ(spectrum.shells(), 1);
  const double u[3] = {1.0, 2.0, 2.0};
  double e = 0.0;
  spectrum.compute(u, &e);
  EXPECT_NEAR(e, 4.5, 1e-14);
}

TEST(EnergySpectrum, UniformFlowIsTheMeanFlowShell)
{
  Field f(16, 8, 4, 0.5);
  for (std::size_t n = 0; n < f.nodes(); n++) f.u[n] = 0.3;
  EnergySpectrum spectrum(f.n, f.length);
  const auto e = spectrum_of(f, spectrum);
  EXPECT_NEAR(e[0], 0.5 * 0.09, 1e-15);
  for (int s = 1; s < spectrum.shells(); s++) EXPECT_NEAR(e[s], 0.0, 1e-15) << "shell " << s;
  EXPECT_EQ(EnergySpectrum::last_shell_share(e.data(), spectrum.shells()), 0.0)
      << "no fluctuation: no pile-up";
}

// u_y = U sin(2 pi m x / L): one pair of modes +-m in shell m, with energy U^2 / 4 = <u^2> / 2
TEST(EnergySpectrum, SingleFourierModeLandsInItsShellWithItsEnergy)
{
  const double amplitude = 0.7;
  for (int m : {1, 3, 7, 16}) {
    Field f(32, 8, 4, 1e-3);
    for (int k = 0; k < 4; k++)
      for (int j = 0; j < 8; j++)
        for (int i = 0; i < 32; i++)
          f.at(1, i, j, k) = amplitude * std::sin(2.0 * kPi * m * f.x(0, i) / f.length[0]);
    EnergySpectrum spectrum(f.n, f.length);
    const auto e = spectrum_of(f, spectrum);
    // at the Nyquist index 16 the node-centred sine is the alternating +-U (cos of the lattice):
    // its energy is U^2 / 2 rather than U^2 / 4
    const double expected = m == 16 ? 0.5 * amplitude * amplitude : 0.25 * amplitude * amplitude;
    for (int s = 0; s < spectrum.shells(); s++)
      EXPECT_NEAR(e[s], s == m ? expected : 0.0, 1e-14) << "mode " << m << ", shell " << s;
    EXPECT_NEAR(EnergySpectrum::last_shell_share(e.data(), spectrum.shells()), m == 16 ? 1.0 : 0.0,
                1e-13);
  }
}

// the 2D Taylor-Green vortex u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky): the four modes
// (+-1, +-1) at |k| = sqrt(2) dk, shell 1, with energy <|u|^2> / 2 = U^2 / 4
TEST(EnergySpectrum, TaylorGreenVortexIsInTheLowestShell)
{
  const double amplitude = 0.05;
  Field f(24, 24, 2, 1.0);
  const double k = 2.0 * kPi / 24.0;
  for (int kk = 0; kk < 2; kk++)
    for (int j = 0; j < 24; j++)
      for (int i = 0; i < 24; i++) {
        f.at(0, i, j, kk) = amplitude * std::sin(k * f.x(0, i)) * std::cos(k * f.x(1, j));
        f.at(1, i, j, kk) = -amplitude * std::cos(k * f.x(0, i)) * std::sin(k * f.x(1, j));
      }
  EnergySpectrum spectrum(f.n, f.length);
  const auto e = spectrum_of(f, spectrum);
  EXPECT_NEAR(e[1], 0.25 * amplitude * amplitude, 1e-16);
  for (int s = 0; s < spectrum.shells(); s++) {
    if (s != 1) { EXPECT_NEAR(e[s], 0.0, 1e-17) << "shell " << s; }
  }
}

// an oblique mode u_z = U cos(k.x + phase), m = (2, -3, 1) on 16^3 nodes: |k| = sqrt(14) dk, shell 4
TEST(EnergySpectrum, ObliqueModeLandsInTheShellOfItsWavenumber)
{
  const double amplitude = 0.2, phase = 0.4;
  Field f(16, 16, 16, 0.25);
  const int m[3] = {2, -3, 1};
  for (int k = 0; k < 16; k++)
    for (int j = 0; j < 16; j++)
      for (int i = 0; i < 16; i++) {
        double arg = phase;
        const int idx[3] = {i, j, k};
        for (int d = 0; d < 3; d++) arg += 2.0 * kPi * m[d] * f.x(d, idx[d]) / f.length[d];
        f.at(2, i, j, k) = amplitude * std::cos(arg);
      }
  EnergySpectrum spectrum(f.n, f.length);
  ASSERT_EQ(spectrum.shell_of(m), 4);
  const auto e = spectrum_of(f, spectrum);
  for (int s = 0; s < spectrum.shells(); s++)
    EXPECT_NEAR(e[s], s == 4 ? 0.25 * amplitude * amplitude : 0.0, 1e-15) << "shell " << s;
}

// Parseval: the shells sum to <|u|^2> / 2 for any field, odd and even sizes
TEST(EnergySpectrum, ParsevalHoldsToRoundOffForRandomFields)
{
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const int sizes[][3] = {{16, 16, 16}, {15, 8, 3}, {7, 1, 5}, {2, 2, 2}, {33, 4, 1}};
  for (const auto &n : sizes) {
    Field f(n[0], n[1], n[2], 0.1);
    for (double &v : f.u) v = uniform(rng);
    EnergySpectrum spectrum(f.n, f.length);
    const auto e = spectrum_of(f, spectrum);
    const double sum = std::accumulate(e.begin(), e.end(), 0.0), exact = f.mean_energy();
    EXPECT_NEAR(sum / exact, 1.0, 1e-13) << n[0] << " x " << n[1] << " x " << n[2];
    for (double es : e) EXPECT_GE(es, 0.0);
    // white noise spreads over the shells like their modes: every shell gets some
    EXPECT_GT(EnergySpectrum::last_shell_share(e.data(), spectrum.shells()), 0.0);
  }
}

TEST(EnergySpectrum, RejectsEmptyLattices)
{
  const int n[3] = {4, 0, 4};
  const double length[3] = {1.0, 1.0, 1.0};
  EXPECT_THROW(EnergySpectrum(n, length), std::invalid_argument);
  const int ok[3] = {4, 4, 4};
  const double zero[3] = {1.0, 0.0, 1.0};
  EXPECT_THROW(EnergySpectrum(ok, zero), std::invalid_argument);
}
