// The immersed-boundary coupling on one core without LAMMPS or MPI, phase by phase: a periodic
// n^3 AA block (TRT, double) with 64 spheres of diameter d in a 4 x 4 x 4 array (the case of
// bench/ib_benchmark.py), moving slowly so that their windows change, for a number of lattice steps.
// Prints milliseconds per lattice step of the fluid step and of each phase of the coupling (begin:
// the window and markers; the direct-forcing passes; accumulate: the force field and the sums;
// loads), the best of the repeats, and a checksum of the loads (the same build must print the same
// bits, whatever is changed for speed).
//   ib_kernel_bench [d steps repeats iterations kernel(roma3|peskin4) per_dim]
// per_dim: spheres along each dimension (default 4: 64 spheres; 1: one sphere in a 2 d box, whose
// data stay in cache)

#include "fluid_grid_aa.h"
#include "ib_coupling.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace WETLB;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

void periodic_halos(LB::FluidBlock &g, bool reverse)
{
  for (int n = 0; n < 3; n++) g.copy_periodic(reverse ? 2 - n : n);
}

}    // namespace

int main(int argc, char **argv)
{
  const double d = argc > 1 ? std::atof(argv[1]) : 12.0;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  IB::CouplingOptions options;
  options.iterations = argc > 4 ? std::atoi(argv[4]) : 2;
  if (argc > 5 && std::string(argv[5]) == "peskin4") options.kernel = IB::DeltaKernel::Peskin4;
  const int per_dim = argc > 6 ? std::atoi(argv[6]) : 4;
  const double spacing = 2.0 * d;
  const int n = static_cast<int>(per_dim * spacing);
  const int global[3] = {n, n, n}, lo[3] = {0, 0, 0};
  const bool periodic[3] = {true, true, true};

  LB::FluidGridAA<double> grid(n, n, n);
  const double u0[3] = {0.0, 0.0, 0.0}, force[3] = {0.0, 0.0, 0.0};
  grid.set_equilibrium(1.0, u0);
  IB::Coupler coupler(global, periodic, lo, global, options);
  const auto params = LB::CollisionParameters::make(LB::CollisionOperator::TRT, 1.0);
  std::vector<IB::Sphere> spheres;
  for (int k = 0; k < per_dim; k++)
    for (int j = 0; j < per_dim; j++)
      for (int i = 0; i < per_dim; i++) {
        IB::Sphere s{static_cast<long>(spheres.size() + 1),
                     {(i + 0.5) * spacing + 0.13 * j, (j + 0.5) * spacing + 0.11 * k,
                      (k + 0.5) * spacing},
                     {1e-3 * (i - 1.5), 2e-3, -1e-2},
                     {0.0, 1e-4 * (k - 1.5), 0.0},
                     0.5 * d};
        spheres.push_back(s);
      }
  std::printf("periodic %d^3 block, %zu spheres of d = %g dx, %d direct-forcing passes, %s, %d steps "
              "x %d repeats (best)\n",
              n, spheres.size(), d, options.iterations,
              options.kernel == IB::DeltaKernel::Roma3 ? "roma3" : "peskin4", steps, repeats);
  double best[6] = {1e30, 1e30, 1e30, 1e30, 1e30, 1e30};
  double checksum = 0.0;
  std::size_t markers = 0;
  std::vector<double> f, t, no_jumps(6 * spheres.size(), 0.0);
  for (int rep = 0; rep < repeats; rep++) {
    double time[6] = {0, 0, 0, 0, 0, 0};
    for (int step = 0; step < steps; step++) {
      if (grid.exchange_before_step()) periodic_halos(grid, grid.reverse_exchange());
      const auto t0 = Clock::now();
      coupler.begin(spheres, grid, force);
      coupler.impulse_flow(no_jumps, grid);
      const auto t1 = Clock::now();
      for (int it = 0; it < options.iterations; it++) {
        // the window halo, as fix lb/ibm exchanges it: only faces some stencil reads
        for (int dim = 0; dim < 3; dim++)
          if (coupler.face_needed(dim, -1) || coupler.face_needed(dim, +1))
            coupler.copy_periodic(dim);
        coupler.iterate(grid);
      }
      const auto t2 = Clock::now();
      coupler.accumulate();
      const auto t3 = Clock::now();
      coupler.loads(f, t);
      const auto t4 = Clock::now();
      grid.stream_collide(params, force);
      if (grid.exchange_after_step()) periodic_halos(grid, grid.reverse_exchange());
      const auto t5 = Clock::now();
      time[0] += seconds(t0, t1), time[1] += seconds(t1, t2), time[2] += seconds(t2, t3);
      time[3] += seconds(t3, t4), time[4] += seconds(t4, t5), time[5] += seconds(t0, t4);
      markers = coupler.markers();
      for (std::size_t s = 0; s < spheres.size(); s++) {
        checksum += f[3 * s] + 2 * f[3 * s + 1] + 3 * f[3 * s + 2] + t[3 * s] + t[3 * s + 1];
        for (int e = 0; e < 3; e++) spheres[s].x[e] += spheres[s].v[e];
      }
    }
    for (int p = 0; p < 6; p++) best[p] = std::min(best[p], 1e3 * time[p] / steps);
  }
  const char *names[6] = {"begin", "passes", "accumulate", "loads", "fluid step", "coupling"};
  for (int p = 0; p < 6; p++) std::printf("  %-11s %8.2f ms per lattice step\n", names[p], best[p]);
  std::printf("  coupling / fluid step %.2f; %.3f us per marker per pass; %zu markers\n",
              best[5] / best[4], 1e3 * best[1] / (options.iterations * markers), markers);
  std::printf("  checksum of the loads %.17g\n", checksum);
  return 0;
}
