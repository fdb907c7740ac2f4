# Headers and library of LAMMPS.
# Debian's liblammps-dev ships LAMMPSConfig.cmake and the library, but an incomplete header set (no fmt/,
# no neigh_request.h, ...). The headers therefore come from the matching source tree in
# LAMMPS_SOURCE_DIR, and only the library from the installed package. A user with their own LAMMPS
# build points LAMMPS_SOURCE_DIR at its tree and LAMMPS_DIR (or CMAKE_PREFIX_PATH) at its install.

find_package(LAMMPS REQUIRED)

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/pointers.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/fmt/format.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} has no src/pointers.h and src/fmt/: "
                      "run scripts/setup-debian.sh or pass -D LAMMPS_SOURCE_DIR=<lammps tree>")
endif()

# The headers must be those of the library's version: compare version.h with LAMMPSConfigVersion
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/version.h" _lmp_version_line REGEX "define LAMMPS_VERSION")
string(REGEX REPLACE ".*\"([0-9]+) ([A-Za-z]+) ([0-9]+)\".*" "\\1;\\2;\\3" _lmp_date "${_lmp_version_line}")
list(GET _lmp_date 0 _day)
list(GET _lmp_date 1 _month)
list(GET _lmp_date 2 _year)
set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
list(FIND _months "${_month}" _imonth)
math(EXPR _imonth "${_imonth} + 1")
if(_imonth LESS 10)
  set(_imonth "0${_imonth}")
endif()
if(_day LESS 10)
  set(_day "0${_day}")
endif()
set(WETLB_LAMMPS_SOURCE_VERSION "${_year}${_imonth}${_day}")
if(NOT WETLB_LAMMPS_SOURCE_VERSION STREQUAL LAMMPS_VERSION)
  message(FATAL_ERROR "LAMMPS headers in ${LAMMPS_SOURCE_DIR} are version ${WETLB_LAMMPS_SOURCE_VERSION} "
                      "but the library found is ${LAMMPS_VERSION}")
endif()
message(STATUS "LAMMPS ${LAMMPS_VERSION}: headers from ${LAMMPS_SOURCE_DIR}/src")

# headers only, with the library's compile definitions (LAMMPS_SMALLBIG etc.)
add_library(WETLB::lammps_headers INTERFACE IMPORTED)
get_target_property(_lmp_defs LAMMPS::lammps INTERFACE_COMPILE_DEFINITIONS)
set_target_properties(WETLB::lammps_headers PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${LAMMPS_SOURCE_DIR}/src"
  INTERFACE_COMPILE_DEFINITIONS "${_lmp_defs}")

# the shared library without the installed (incomplete) include directory
get_target_property(_lmp_configs LAMMPS::lammps IMPORTED_CONFIGURATIONS)
list(GET _lmp_configs 0 _lmp_config)
get_target_property(_lmp_location LAMMPS::lammps IMPORTED_LOCATION_${_lmp_config})
add_library(WETLB::lammps_library INTERFACE IMPORTED)
set_target_properties(WETLB::lammps_library PROPERTIES INTERFACE_LINK_LIBRARIES "${_lmp_location};MPI::MPI_CXX")
message(STATUS "LAMMPS library: ${_lmp_location}")

# The LAMMPS API the host layer (src/wetlb_host.h) speaks: the headers have no version macro, so
# the release date of version.h is passed on, and each API that changed in 2022 is tested here
# against the headers themselves (compiled, not linked).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_INCLUDES "${LAMMPS_SOURCE_DIR}/src" ${MPI_CXX_INCLUDE_DIRS})
set(CMAKE_REQUIRED_DEFINITIONS)
if(NOT _lmp_defs)
  set(_lmp_defs)
endif()
foreach(_def IN LISTS _lmp_defs)
  list(APPEND CMAKE_REQUIRED_DEFINITIONS "-D${_def}")
endforeach()
set(CMAKE_REQUIRED_QUIET ON)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
# tested anew at every configure: the same build folder may be pointed at another LAMMPS
unset(WETLB_LAMMPS_ADD_REQUEST CACHE)
unset(WETLB_LAMMPS_FORWARD_COMM_FIX CACHE)
# 24 Mar 2022 on: neighbor->add_request(pair, NeighConst::REQ_FULL); before, neighbor->request and
# the public flags of NeighRequest
check_cxx_source_compiles([=[
#include "neighbor.h"
void request(LAMMPS_NS::Neighbor *n, LAMMPS_NS::Pair *p) { n->add_request(p, LAMMPS_NS::NeighConst::REQ_FULL); }
]=] WETLB_LAMMPS_ADD_REQUEST)
# before 2022: comm->forward_comm_fix(fix); since, comm->forward_comm(fix)
check_cxx_source_compiles([=[
#include "comm.h"
void forward(LAMMPS_NS::Comm *c, LAMMPS_NS::Fix *f) { c->forward_comm_fix(f); }
]=] WETLB_LAMMPS_FORWARD_COMM_FIX)
unset(CMAKE_TRY_COMPILE_TARGET_TYPE)
unset(CMAKE_REQUIRED_INCLUDES)
unset(CMAKE_REQUIRED_DEFINITIONS)
unset(CMAKE_REQUIRED_QUIET)
set(_lmp_api WETLB_LAMMPS_VERSION=${WETLB_LAMMPS_SOURCE_VERSION})
foreach(_api WETLB_LAMMPS_ADD_REQUEST WETLB_LAMMPS_FORWARD_COMM_FIX)
  if(${_api})
    list(APPEND _lmp_api ${_api}=1)
  else()
    list(APPEND _lmp_api ${_api}=0)
  endif()
endforeach()
set_property(TARGET WETLB::lammps_headers APPEND PROPERTY INTERFACE_COMPILE_DEFINITIONS ${_lmp_api})
message(STATUS "LAMMPS API: ${_lmp_api}")
