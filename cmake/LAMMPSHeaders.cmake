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
