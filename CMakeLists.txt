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
set(LAMMPS_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/.deps/lammps-src" CACHE PATH
    "LAMMPS source tree whose src/ provides the headers (scripts/setup-debian.sh fetches Debian's)")

find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(cmake/LAMMPSHeaders.cmake)

# Pure physics kernels: no LAMMPS, no MPI (enforced by linking nothing but Eigen)
add_library(wetlb_kernels STATIC
  src/collision/restitution.cpp
  src/collision/laws/restitution_linear.cpp
  src/collision/laws/restitution_exponential.cpp
  src/collision/laws/restitution_dry.cpp
  src/collision/laws/restitution_table.cpp
  src/collision/stereo_impact.cpp
  src/collision/contact_solver.cpp)
target_include_directories(wetlb_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/collision)
target_link_libraries(wetlb_kernels PUBLIC Eigen3::Eigen)
target_compile_options(wetlb_kernels PRIVATE -Wall -Wextra)

# Pure lattice-Boltzmann kernels: no LAMMPS, no MPI
add_library(wetlb_lb STATIC
  lb_coupling/lattice/collision.cpp
  lb_coupling/lattice/fluid_grid.cpp
  lb_coupling/lattice/fluid_grid_aa.cpp
  lb_coupling/ib/markers.cpp
  lb_coupling/ib/ib_coupling.cpp)
target_include_directories(wetlb_lb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling/lattice
                           ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling/ib)
target_compile_options(wetlb_lb PRIVATE -Wall -Wextra -O3)
if(WETLB_NATIVE)
  target_compile_options(wetlb_lb PRIVATE -march=native)
endif()

# LAMMPS styles (thin glue over the kernels)
set(WETLB_STYLE_SOURCES
  src/pair_wet_stereo.cpp
  src/fix_wall_wet_stereo.cpp
  src/fix_wet_stereo_collide.cpp
  src/fix_wet_stereo_collide_last.cpp
  src/compute_wet_stereo.cpp
  src/wetlb_styles.cpp
  src/wet_stereo_settings.cpp
  lb_coupling/fix_lb_ibm.cpp)
add_library(wetlb_styles STATIC ${WETLB_STYLE_SOURCES})
target_include_directories(wetlb_styles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling)
target_link_libraries(wetlb_styles PUBLIC wetlb_kernels wetlb_lb WETLB::lammps_headers MPI::MPI_CXX)
target_compile_options(wetlb_styles PRIVATE -Wall)

# Product 1: lmp, Debian's LAMMPS library with every WETLB style registered
add_executable(lmp src/main.cpp)
target_link_libraries(lmp PRIVATE wetlb_styles WETLB::lammps_library)

# Product 2: a plugin for LAMMPS builds with the PLUGIN package ("plugin load wetlbplugin.so")
add_library(wetlbplugin MODULE src/plugin.cpp ${WETLB_STYLE_SOURCES})
target_include_directories(wetlbplugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${CMAKE_CURRENT_SOURCE_DIR}/lb_coupling)
target_link_libraries(wetlbplugin PRIVATE wetlb_kernels wetlb_lb WETLB::lammps_headers MPI::MPI_CXX)
set_target_properties(wetlbplugin PROPERTIES PREFIX "" SUFFIX ".so")

# Product 3: liggghts, Debian's LIGGGHTS library with the collision styles (if libliggghts-dev is there)
include(cmake/LIGGGHTS.cmake)

if(WETLB_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(unittest)
endif()

# benchmarks (their figures are printed, never asserted)
add_executable(lb_kernel_bench bench/lb_kernel_bench.cpp)
target_link_libraries(lb_kernel_bench PRIVATE wetlb_lb)
target_compile_options(lb_kernel_bench PRIVATE -O3)
