#!/usr/bin/env bash
# The unit tests (pure physics, no LAMMPS) and a few short lmp cases, built with AddressSanitizer and
# UndefinedBehaviorSanitizer (cmake -D WETLB_SANITIZE=ON) in build-sanitize/. Any report aborts the
# process and fails its test. Run after scripts/build.sh (it needs the set-up machine): the unit
# tests, then short lmp cases (walls, oblique impacts, pairs across processor boundaries, the fluid
# on 2 ranks and its restart (MPI-IO), a coupled collision across the processor boundary, the
# order of fixes, bad input).
# The configure, the -O1 instrumented build and the runs took 6.1 CPU-minutes when measured (3-5
# minutes on 2 idle cores); no report.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$here/build-sanitize"
jobs=$(nproc)

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DWETLB_SANITIZE=ON -DWETLB_NATIVE=OFF
cmake --build "$build" -j "$jobs" --target test_collision test_lb test_spectrum test_spectrum_mpi lmp

# detect_leaks=0: Open MPI (mpirun's ranks) leaks by design at MPI_Init/MPI_Finalize, and Debian's
# uninstrumented liblammps allocates through it, so LeakSanitizer would fail every lmp run on
# memory that is not ours; the unit tests (no MPI) run with leak detection on.
# halt_on_error/abort_on_error: a report ends the run with a nonzero status.
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
cd "$build"
ctest --output-on-failure -j "$jobs" -R '^unit\.' -E '^unit\.DistributedSpectrum'
# the collision styles (wall, oblique, pairs across processor boundaries), the fluid on 2 ranks, and
# spheres coupled to the fluid colliding across the processor boundary; the distributed spectrum's
# unit test (MPI)
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=0
ctest --output-on-failure -j "$jobs" \
  -R '^(unit\.DistributedSpectrum\.np[23]|lammps\.(wall_rebound\.np1|oblique\.np1|cradle\.np2|lb_poiseuille\.np2|ib_pair_collision\.np2|lb_restart\.np2|fluid_gap\.np1|fix_order\.np1)|error\.(overlap|lb_mach|order_force_after_integrator))$'
