// Fluid-only throughput of the D3Q19 kernel (million lattice updates per second) on one core, beside
// the STREAM-triad bandwidth measured in the same run and the fraction of the bandwidth limit.
//   lb_kernel_bench [nx ny nz steps operator]      operator: bgk | trt | regularized
//   lb_kernel_bench --stream                       STREAM triad only (GB/s)

#include "fluid_grid.h"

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

double mlups(int nx, int ny, int nz, int steps, CollisionOperator op)
{
  FluidGrid g(nx, ny, nz);
  const double u0[3] = {0.01, 0.0, 0.0}, force[3] = {1e-6, 0.0, 0.0};
  g.set_equilibrium(1.0, u0);
  const auto p = CollisionParameters::make(op, 0.6);
  auto step = [&] {
    for (int d = 0; d < 3; d++) g.copy_periodic(d);
    g.stream_collide(p, force);
  };
  step();    // touch the memory once
  double halo = 0.0;
  const auto t0 = Clock::now();
  for (int s = 0; s < steps; s++) {
    const auto h0 = Clock::now();
    for (int d = 0; d < 3; d++) g.copy_periodic(d);
    halo += std::chrono::duration<double>(Clock::now() - h0).count();
    g.stream_collide(p, force);
  }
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
  // a cell update reads and writes 19 doubles: 304 bytes (456 with write-allocate)
  const double bytes = 2.0 * 19 * 8;
  std::printf("STREAM triad (1 core): %.1f GB/s; D3Q19 limit %.0f MLUPS at %g bytes per update\n",
              bandwidth, bandwidth * 1e9 / bytes / 1e6, bytes);
  std::printf("storage: %d doubles per node (two grids of 19)\n", 2 * 19);
  std::vector<std::vector<int>> grids = {{64, 64, 64, 40}, {128, 64, 64, 20}, {256, 128, 128, 5}};
  std::vector<CollisionOperator> ops = {CollisionOperator::TRT, CollisionOperator::BGK,
                                        CollisionOperator::Regularized};
  if (argc == 6) {
    grids = {{std::atoi(argv[1]), std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4])}};
    const std::string name = argv[5];
    ops = {name == "bgk"               ? CollisionOperator::BGK
               : name == "regularized" ? CollisionOperator::Regularized
                                       : CollisionOperator::TRT};
  }
  for (const auto &gsz : grids)
    for (CollisionOperator op : ops) {
      const double m = mlups(gsz[0], gsz[1], gsz[2], gsz[3], op);
      std::printf("%4d x %4d x %4d  %-12s %7.1f MLUPS  %5.1f %% of the bandwidth limit\n", gsz[0],
                  gsz[1], gsz[2], operator_name(op).c_str(), m,
                  100.0 * m * bytes / (bandwidth * 1e3));
    }
  return 0;
}
