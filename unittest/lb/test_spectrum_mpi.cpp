// DistributedSpectrum (FFTW MPI) against the serial EnergySpectrum: the same shells, modes and
// energies to round-off for any decomposition of the lattice into blocks, uneven and empty blocks
// included. Run under mpirun with 1, 2 and 3 ranks (unittest/CMakeLists.txt).
#include "spectrum.h"
#include "spectrum_mpi.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <mpi.h>
#include <random>
#include <vector>

using WETLB::LB::DistributedSpectrum;
using WETLB::LB::EnergySpectrum;

namespace {
int rank_count()
{
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}
int my_rank()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

// n split into `parts` uneven pieces: piece p gets [cut(p), cut(p + 1))
int cut(int p, int parts, int n)
{
  // weights 1, 2, 3, ...: uneven on purpose; pieces may be empty when n < parts
  const long total = static_cast<long>(parts) * (parts + 1) / 2;
  const long below = static_cast<long>(p) * (p + 1) / 2;
  return static_cast<int>(below * n / total);
}

// the whole field, the same on every rank (one seed), component-major as EnergySpectrum takes it
std::vector<double> random_field(const int n[3], unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> u(3 * static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (double &v : u) v = uniform(rng);
  return u;
}

// the spectrum of the field on the ranks, the lattice cut into grid[0] x grid[1] x grid[2] blocks
// (grid's product = the number of ranks), against the serial one
void expect_same_spectrum(const int n[3], const double length[3], const int grid[3],
                          unsigned seed)
{
  const std::vector<double> u = random_field(n, seed);
  const int me = my_rank();
  const int g[3] = {me % grid[0], (me / grid[0]) % grid[1], me / (grid[0] * grid[1])};
  int offset[3], count[3];
  for (int d = 0; d < 3; d++) {
    offset[d] = cut(g[d], grid[d], n[d]);
    count[d] = cut(g[d] + 1, grid[d], n[d]) - offset[d];
  }
  const std::size_t nodes = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  std::vector<double> block(3 * static_cast<std::size_t>(count[0]) * count[1] * count[2]);
  std::size_t m = 0;
  for (int k = 0; k < count[2]; k++)
    for (int j = 0; j < count[1]; j++)
      for (int i = 0; i < count[0]; i++)
        for (int c = 0; c < 3; c++, m++) {
          const std::size_t node = (offset[0] + i) +
              static_cast<std::size_t>(n[0]) *
                  ((offset[1] + j) + static_cast<std::size_t>(n[1]) * (offset[2] + k));
          block[m] = u[c * nodes + node];
        }

  EnergySpectrum serial(n, length);
  std::vector<double> expected(serial.shells());
  std::vector<double> copy(u);
  serial.compute(copy.data(), expected.data());

  DistributedSpectrum spectrum(n, length, offset, count, MPI_COMM_WORLD);
  ASSERT_EQ(spectrum.shells(), serial.shells());
  EXPECT_EQ(spectrum.dk(), serial.dk());
  std::vector<double> e(spectrum.shells());
  spectrum.compute(block.data(), e.data());
  double total = 0.0;
  for (double v : expected) total += v;
  for (int s = 0; s < spectrum.shells(); s++) {
    EXPECT_EQ(spectrum.modes(s), serial.modes(s)) << "shell " << s;
    // round-off of two transforms that differ in their order of operations
    EXPECT_NEAR(e[s], expected[s], 1e-14 * total)
        << n[0] << " x " << n[1] << " x " << n[2] << " on " << grid[0] << " x " << grid[1]
        << " x " << grid[2] << ", shell " << s;
  }
  // a second call on the same plan and buffers gives the same bits
  std::vector<double> again(spectrum.shells());
  spectrum.compute(block.data(), again.data());
  EXPECT_EQ(again, e);
}
}    // namespace

TEST(DistributedSpectrum, EqualsTheSerialSpectrumForEveryDecomposition)
{
  const int p = rank_count();
  const int shapes[][3] = {{16, 16, 16}, {15, 8, 7}, {33, 4, 2}, {8, 6, 1}, {7, 1, 5}};
  // every way of cutting the ranks into a grid: along x, along y, along z, and mixed
  std::vector<std::array<int, 3>> grids;
  for (int a = 1; a <= p; a++)
    for (int b = 1; a * b <= p; b++)
      if (p % (a * b) == 0) grids.push_back({a, b, p / (a * b)});
  unsigned seed = 3;
  for (const auto &n : shapes)
    for (const auto &grid : grids) {
      const double length[3] = {0.1 * n[0], 0.1 * n[1], 0.1 * n[2]};
      expect_same_spectrum(n, length, grid.data(), seed++);
    }
}

// a single Fourier mode split across the ranks lands in its shell with U^2 / 4 (spectrum.h)
TEST(DistributedSpectrum, SingleModeAcrossBlocksIsInItsShell)
{
  const int p = rank_count();
  const int n[3] = {12, 10, 18};
  const double length[3] = {12.0, 10.0, 18.0};
  const int me = my_rank();
  int offset[3] = {0, 0, cut(me, p, n[2])}, count[3] = {n[0], n[1], cut(me + 1, p, n[2]) - offset[2]};
  std::vector<double> block(3 * static_cast<std::size_t>(count[0]) * count[1] * count[2], 0.0);
  const double amplitude = 0.3, kPi = 3.14159265358979323846;
  std::size_t m = 0;
  for (int k = 0; k < count[2]; k++)
    for (int j = 0; j < count[1]; j++)
      for (int i = 0; i < count[0]; i++, m += 3)
        block[m] = amplitude * std::sin(2.0 * kPi * 3 * (offset[2] + k + 0.5) / n[2]);
  DistributedSpectrum spectrum(n, length, offset, count, MPI_COMM_WORLD);
  std::vector<double> e(spectrum.shells());
  spectrum.compute(block.data(), e.data());
  // u_x varies along z with m_z = 3: |k| = 2 pi 3 / 18 = 2 pi / 6 = 3 dk (dk = 2 pi / 18)
  for (int s = 0; s < spectrum.shells(); s++)
    EXPECT_NEAR(e[s], s == 3 ? 0.25 * amplitude * amplitude : 0.0, 1e-15) << "shell " << s;
}

TEST(DistributedSpectrum, RejectsABlockOutsideTheLattice)
{
  const int n[3] = {4, 4, 4}, offset[3] = {0, 0, 2}, count[3] = {4, 4, 3};
  const double length[3] = {1.0, 1.0, 1.0};
  EXPECT_THROW(DistributedSpectrum(n, length, offset, count, MPI_COMM_WORLD),
               std::invalid_argument);
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  // one rank reports; every rank runs every test (the transforms are collective)
  if (my_rank() != 0) {
    auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS();
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return failed;
}
