// Fluid-only throughput of the D3Q19 kernel (million lattice updates per second) on one core, beside
// the STREAM-triad bandwidth measured in the same run and the fraction of the bandwidth limit.
//   lb_kernel_bench [nx ny nz steps operator [streaming]]   operator: bgk | trt | regularized,
//                                                           streaming: ab | aa (default both)
//   lb_kernel_bench --stream                       STREAM triad only (GB/s)

#include "fluid_grid.h"
#include "fluid_grid_aa.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace WETLB::LB;
using Clock = std::chrono::steady_clock;

namespace {

// STREAM triad a = b + s c over arrays much larger than the caches; bytes counted as in STREAM
// (3 x 8 per element: two reads, one write)
double stream_triad_gbs()
{
  const std::size_t n = 40u * 1000 * 1000;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  double best = 1e30;
  for (int rep = 0; rep < 5; rep++) {
    const auto t0 = Clock::now();
    const double s = 3.0 + rep;
    for (std::size_t i = 0; i < n; i++) a[i] = b[i] + s * c[i];
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  if (a[n / 2] < 0) std::printf("impossible\n");
  return 3.0 * 8.0 * n / best / 1e9;
}

// periodic halos, in the order the block's state calls for
void halos(FluidBlock &g)
{
  const bool reverse = g.reverse_exchange();
  for (int n = 0; n < 3; n++) g.copy_periodic(reverse ? 2 - n : n);
}

template <class Grid> double mlups(int nx, int ny, int nz, int steps, CollisionOperator op)
{
  Grid g(nx, ny, nz);
  const double u0[3] = {0.01, 0.0, 0.0}, force[3] = {1e-6, 0.0, 0.0};
  g.set_equilibrium(1.0, u0);
  const auto p = CollisionParameters::make(op, 0.6);
  double halo = 0.0;
  auto step = [&] {
    const auto h0 = Clock::now();
    if (g.exchange_before_step()) halos(g);
    const auto h1 = Clock::now();
    g.stream_collide(p, force);
    const auto h2 = Clock::now();
    if (g.exchange_after_step()) halos(g);
    halo += std::chrono::duration<double>(h1 - h0 + (Clock::now() - h2)).count();
  };
  step();    // touch the memory once
  step();
  halo = 0.0;
  const auto t0 = Clock::now();
  for (int s = 0; s < steps; s++) step();
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("  (halo exchange %.0f %% of the time)\n", 100.0 * halo / seconds);
  return static_cast<double>(g.interior_nodes()) * steps / seconds / 1e6;
}

}    // namespace

int main(int argc, char **argv)
{
  if (argc == 2 && std::string(argv[1]) == "--stream") {
    std::printf("%.3f\n", stream_triad_gbs());
    return 0;
  }
  const double bandwidth = stream_triad_gbs();
  // a cell update reads and writes 19 doubles: 304 bytes, plus the write-allocate of the second grid
  // for A/B (456)
  std::printf("STREAM triad (1 core): %.1f GB/s; D3Q19 limit %.0f MLUPS (A/B, 456 bytes per update "
              "with write-allocate), %.0f MLUPS (AA, 304 bytes)\n",
              bandwidth, bandwidth * 1e3 / 456.0, bandwidth * 1e3 / 304.0);
  std::printf("storage: 38 doubles per node (A/B, two grids of 19), 19 (AA)\n");
  std::vector<std::string> schemes = {"ab", "aa"};
  std::vector<std::vector<int>> grids = {{64, 64, 64, 40}, {128, 64, 64, 20}, {256, 128, 128, 5}};
  std::vector<CollisionOperator> ops = {CollisionOperator::TRT, CollisionOperator::BGK,
                                        CollisionOperator::Regularized};
  if (argc == 7) schemes = {argv[6]};
  if (argc == 6 || argc == 7) {
    grids = {{std::atoi(argv[1]), std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4])}};
    const std::string name = argv[5];
    ops = {name == "bgk"               ? CollisionOperator::BGK
               : name == "regularized" ? CollisionOperator::Regularized
                                       : CollisionOperator::TRT};
  }
  for (const auto &gsz : grids)
    for (CollisionOperator op : ops)
      for (const auto &scheme : schemes) {
        const bool aa = scheme == "aa";
        const double bytes = aa ? 304.0 : 456.0;
        const double m = aa ? mlups<FluidGridAA<double>>(gsz[0], gsz[1], gsz[2], gsz[3], op)
                            : mlups<FluidGrid>(gsz[0], gsz[1], gsz[2], gsz[3], op);
        std::printf("%4d x %4d x %4d  %-12s %s %7.1f MLUPS  %5.1f %% of the bandwidth limit "
                    "(%g bytes per update, %d per node)\n",
                    gsz[0], gsz[1], gsz[2], operator_name(op).c_str(), scheme.c_str(), m,
                    100.0 * m * bytes / (bandwidth * 1e3), bytes, aa ? 152 : 304);
      }
  return 0;
}
