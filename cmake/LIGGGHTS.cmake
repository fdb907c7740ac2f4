# build/liggghts: the collision styles on Debian's LIGGGHTS library (libliggghts-dev 3.8.0), built
# when its headers and library are present. The same style sources as build/lmp, compiled with
# WETLB_HOST_LIGGGHTS against LIGGGHTS's headers (src/wetlb_host.h maps the host differences);
# fix lb/ibm is not part of it.

option(WETLB_LIGGGHTS "Build build/liggghts when Debian's libliggghts-dev is installed" ON)
set(WETLB_HAVE_LIGGGHTS OFF)
if(WETLB_LIGGGHTS)
  find_path(LIGGGHTS_INCLUDE_DIR NAMES lammps.h fix_wall_gran.h PATH_SUFFIXES liggghts)
  find_library(LIGGGHTS_LIBRARY NAMES liggghts)
  if(LIGGGHTS_INCLUDE_DIR AND LIGGGHTS_LIBRARY AND EXISTS "${LIGGGHTS_INCLUDE_DIR}/fix_wall_gran.h")
    set(WETLB_HAVE_LIGGGHTS ON)
    message(STATUS "LIGGGHTS: headers ${LIGGGHTS_INCLUDE_DIR}, library ${LIGGGHTS_LIBRARY}")
  else()
    message(STATUS "LIGGGHTS not found (install libliggghts-dev): build/liggghts is not built")
  endif()
endif()

if(WETLB_HAVE_LIGGGHTS)
  add_library(wetlb_styles_liggghts STATIC
    src/pair_wet_stereo.cpp
    src/fix_wall_wet_stereo.cpp
    src/fix_wet_stereo_collide.cpp
    src/fix_wet_stereo_collide_distributed.cpp
    src/compute_wet_stereo.cpp
    src/wet_stereo_settings.cpp)
  target_compile_definitions(wetlb_styles_liggghts PUBLIC WETLB_HOST_LIGGGHTS LAMMPS_SMALLBIG)
  target_include_directories(wetlb_styles_liggghts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                             ${LIGGGHTS_INCLUDE_DIR})
  target_link_libraries(wetlb_styles_liggghts PUBLIC wetlb_kernels MPI::MPI_CXX)
  target_compile_options(wetlb_styles_liggghts PRIVATE -Wall)

  add_executable(liggghts src/liggghts_main.cpp)
  target_link_libraries(liggghts PRIVATE wetlb_styles_liggghts ${LIGGGHTS_LIBRARY})
endif()
