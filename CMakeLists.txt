# WETLB: wet stereomechanical collisions and an immersed-boundary lattice-Boltzmann fluid for LAMMPS
cmake_minimum_required(VERSION 3.16)
project(WETLB VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WETLB_ENABLE_TESTS "Build the unit and regression tests" ON)
option(WETLB_NATIVE "Compile the lattice-Boltzmann kernels for this machine's CPU (-march=native)" ON)
option(WETLB_SANITIZE "Instrument every target with AddressSanitizer and UndefinedBehaviorSanitizer \
(any report aborts: -fno-sanitize-recover); for the tests, not for production" OFF)
# -O1 (over the build type's and the kernels' -O3): instrumented -O3 of the Eigen-heavy kernels
# compiles several times slower for no more findings
# -fno-math-errno: std::sqrt need not set errno (no argument of the kernels is negative), so that
# loops of square roots vectorize (IEEE square roots in every lane: the same bits)
set(WETLB_OPT -O3 -fno-math-errno)
if(WETLB_SANITIZE)
  set(WETLB_OPT -O1)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g -O1)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
option(WETLB_WERROR "Turn the warnings of the project's own code (-Wall -Wextra) into errors" OFF)
set(WETLB_WARNINGS -Wall -Wextra)
if(WETLB_WERROR)
  list(APPEND WETLB_WARNINGS -Werror)
endif()
set(LAMMPS_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/.deps/lammps-src" CACHE PATH
    "LAMMPS source tree whose src/ provides the headers (scripts/setup-debian.sh fetches Debian's)")

find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
include(cmake/LAMMPSHeaders.cmake)

# Pure physics kernels: no LAMMPS, no MPI (enforced by linking nothing but Eigen)
add_library(wetlb_kernels STATIC
  src/collision/restitution.cpp
  src/collision/laws/restitution_linear.cpp
  src/collision/laws/restitution_exponential.cpp
  src/collision/laws/restitution_dry.cpp
  src/collision/laws/restitution_table.cpp
  src/collision/stereo_impact.cpp
  src/collision/contact_solver.cpp
  src/collision/contact_coloring.cpp)
target_include_directories(wetlb_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/collision)
target_link_libraries(wetlb_kernels PUBLIC Eigen3::Eigen)
target_compile_options(wetlb_kernels PRIVATE ${WETLB_WARNINGS})

# Pure lattice-Boltzmann kernels: no LAMMPS, no MPI
add_library(wetlb_lb STATIC
  lb_coupling/lattice/block_storage.cpp
  lb_coupling/lattice/collision.cpp
  lb_coupling/lattice/fluid_grid.cpp
  lb_coupling/lattice/fluid_grid_aa.cpp
  lb_coupling/lattice/halo_exchange.cpp
  lb_coupling/lattice/walls.cpp
  lb_coupling/ib/markers.cpp
  lb_coupling/ib/ib_window.cpp
  lb_coupling/ib/ib_rasterize.cpp
  lb_coupling/ib/ib_impulse.cpp
  lb_coupling/ib/ib_forcing.cpp
  lb_coupling/ib/ib_inner.cpp
  lb_coupling/ib/solid_fraction.cpp)
# the same bits in a vectorized loop's body and remainder (see the file)
set_source_files_properties(lb_coupling/ib/solid_fraction.cpp PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
target_include_directories(wetlb_lb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling/lattice
                           ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling/ib)
target_compile_options(wetlb_lb PRIVATE ${WETLB_WARNINGS} ${WETLB_OPT})
if(WETLB_NATIVE)
  target_compile_options(wetlb_lb PRIVATE -march=native)
endif()

# Kinetic-energy spectrum of the fluid (FFTW3, double precision): no LAMMPS, no MPI
add_library(wetlb_spectrum STATIC lb_coupling/lattice/spectrum.cpp)
target_include_directories(wetlb_spectrum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling/lattice)
target_link_libraries(wetlb_spectrum PUBLIC PkgConfig::FFTW3)
target_compile_options(wetlb_spectrum PRIVATE -Wall -Wextra -O3)

# The same spectrum of a field spread over MPI ranks (FFTW's MPI interface, Debian's
# libfftw3-mpi-dev: no pkg-config file, so found by name): MPI, no LAMMPS
find_path(FFTW3_MPI_INCLUDE_DIR fftw3-mpi.h HINTS ${FFTW3_INCLUDE_DIRS})
find_library(FFTW3_MPI_LIBRARY fftw3_mpi HINTS ${FFTW3_LIBRARY_DIRS})
if(NOT FFTW3_MPI_INCLUDE_DIR OR NOT FFTW3_MPI_LIBRARY)
  message(FATAL_ERROR "FFTW's MPI interface not found (fftw3-mpi.h, libfftw3_mpi): "
                      "apt-get install libfftw3-mpi-dev")
endif()
add_library(wetlb_spectrum_mpi STATIC lb_coupling/lattice/spectrum_mpi.cpp)
target_include_directories(wetlb_spectrum_mpi PUBLIC ${FFTW3_MPI_INCLUDE_DIR})
target_link_libraries(wetlb_spectrum_mpi PUBLIC wetlb_spectrum ${FFTW3_MPI_LIBRARY} MPI::MPI_CXX)
target_compile_options(wetlb_spectrum_mpi PRIVATE ${WETLB_WARNINGS} -O3)

# LAMMPS styles (thin glue over the kernels)
set(WETLB_STYLE_SOURCES
  src/pair_wet_stereo.cpp
  src/fix_wall_wet_stereo.cpp
  src/fix_wet_stereo_collide.cpp
  src/fix_wet_stereo_collide_distributed.cpp
  src/compute_wet_stereo.cpp
  src/wetlb_styles.cpp
  src/wet_stereo_settings.cpp
  lb_coupling/fix_lb_ibm.cpp
  lb_coupling/fix_lb_ibm_args.cpp
  lb_coupling/fix_lb_ibm_coupling.cpp
  lb_coupling/fix_lb_ibm_exchange.cpp
  lb_coupling/fix_lb_ibm_output.cpp
  lb_coupling/fix_lb_ibm_restart.cpp
  lb_coupling/compute_lb_spectrum.cpp)
add_library(wetlb_styles STATIC ${WETLB_STYLE_SOURCES})
target_include_directories(wetlb_styles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling)
target_link_libraries(wetlb_styles PUBLIC wetlb_kernels wetlb_lb wetlb_spectrum_mpi WETLB::lammps_headers
                      MPI::MPI_CXX)
target_compile_options(wetlb_styles PRIVATE ${WETLB_WARNINGS})

# Product 1: lmp, Debian's LAMMPS library with every WETLB style registered
add_executable(lmp src/main.cpp)
target_link_libraries(lmp PRIVATE wetlb_styles WETLB::lammps_library)
target_compile_options(lmp PRIVATE ${WETLB_WARNINGS})

# Product 2: a plugin for LAMMPS builds with the PLUGIN package ("plugin load wetlbplugin.so")
add_library(wetlbplugin MODULE src/plugin.cpp ${WETLB_STYLE_SOURCES})
target_include_directories(wetlbplugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling)
target_link_libraries(wetlbplugin PRIVATE wetlb_kernels wetlb_lb wetlb_spectrum_mpi WETLB::lammps_headers
                      MPI::MPI_CXX)
set_target_properties(wetlbplugin PROPERTIES PREFIX "" SUFFIX ".so")
target_compile_options(wetlbplugin PRIVATE ${WETLB_WARNINGS})

# Product 3: liggghts, Debian's LIGGGHTS library with the collision styles (if libliggghts-dev is there)
include(cmake/LIGGGHTS.cmake)

if(WETLB_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(unittest)
endif()

# benchmarks (their figures are printed, never asserted)
add_executable(lb_kernel_bench bench/lb_kernel_bench.cpp)
target_link_libraries(lb_kernel_bench PRIVATE wetlb_lb)
target_compile_options(lb_kernel_bench PRIVATE ${WETLB_WARNINGS} ${WETLB_OPT})
add_executable(contact_colors bench/contact_colors.cpp)
target_link_libraries(contact_colors PRIVATE wetlb_kernels)
target_compile_options(contact_colors PRIVATE ${WETLB_WARNINGS})
add_executable(ib_kernel_bench bench/ib_kernel_bench.cpp)
target_link_libraries(ib_kernel_bench PRIVATE wetlb_lb)
target_compile_options(ib_kernel_bench PRIVATE ${WETLB_WARNINGS} ${WETLB_OPT})
