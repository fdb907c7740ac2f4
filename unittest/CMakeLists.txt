find_package(GTest REQUIRED)
include(GoogleTest)

# pure physics: links the kernels and GoogleTest only, no LAMMPS; one ctest test per TEST() of the
# sources (gtest_add_tests: known at configure time, so that the tiers below can label them)
add_executable(test_collision
  collision/test_restitution.cpp
  collision/test_stereo_impact.cpp
  collision/test_contact_solver.cpp
  collision/test_contact_coloring.cpp
  collision/test_long_sum.cpp)
target_link_libraries(test_collision PRIVATE wetlb_kernels GTest::gtest_main)
target_compile_options(test_collision PRIVATE ${WETLB_WARNINGS})
gtest_add_tests(TARGET test_collision TEST_PREFIX "unit.")

add_executable(test_lb lb/test_d3q19.cpp lb/test_fluid_grid.cpp lb/test_fluid_grid_aa.cpp lb/test_ib.cpp
               lb/test_halo_exchange.cpp
               lb/test_stability_map.cpp lb/test_retraction.cpp
               lb/test_ib_coupling.cpp)
target_link_libraries(test_lb PRIVATE wetlb_lb GTest::gtest_main)
target_compile_options(test_lb PRIVATE ${WETLB_WARNINGS})
gtest_add_tests(TARGET test_lb TEST_PREFIX "unit.")

add_executable(test_spectrum lb/test_spectrum.cpp)
target_link_libraries(test_spectrum PRIVATE wetlb_spectrum GTest::gtest_main)
gtest_add_tests(TARGET test_spectrum TEST_PREFIX "unit.")

# the distributed spectrum (FFTW MPI) against the serial one, on 1, 2 and 3 ranks
add_executable(test_spectrum_mpi lb/test_spectrum_mpi.cpp)
target_link_libraries(test_spectrum_mpi PRIVATE wetlb_spectrum_mpi GTest::gtest)
target_compile_options(test_spectrum_mpi PRIVATE ${WETLB_WARNINGS})
foreach(_np 1 2 3)
  add_test(NAME unit.DistributedSpectrum.np${_np}
           COMMAND ${MPIEXEC_EXECUTABLE} -np ${_np} --oversubscribe $<TARGET_FILE:test_spectrum_mpi>)
  # Open MPI refuses root unless told (CI runs as root)
  set_tests_properties(unit.DistributedSpectrum.np${_np} PROPERTIES PROCESSORS ${_np} TIMEOUT 120
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# the plugin: loaded with dlopen into a LAMMPS instance that does not link the styles
add_executable(test_plugin plugin/test_plugin.cpp)
target_link_libraries(test_plugin PRIVATE WETLB::lammps_headers WETLB::lammps_library GTest::gtest
                      ${CMAKE_DL_LIBS})
target_compile_definitions(test_plugin PRIVATE WETLB_PLUGIN_PATH="$<TARGET_FILE:wetlbplugin>")
add_dependencies(test_plugin wetlbplugin)
target_compile_options(test_plugin PRIVATE ${WETLB_WARNINGS})
add_test(NAME plugin.registers_every_style COMMAND test_plugin)

# LAMMPS through the built lmp: log-based regression cases and bad-input cases (regress.py)
if(EXISTS /usr/bin/python3)
  set(WETLB_PYTHON /usr/bin/python3)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(WETLB_PYTHON ${Python3_EXECUTABLE})
endif()
set(_regress ${CMAKE_CURRENT_SOURCE_DIR}/lammps/regress.py)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/lammps/regression.json _config)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/regression.json)
string(JSON _ncases LENGTH "${_config}" cases)
math(EXPR _last "${_ncases} - 1")
foreach(i RANGE ${_last})
  string(JSON _case MEMBER "${_config}" cases ${i})
  string(JSON _nnp LENGTH "${_config}" cases ${_case} np)
  math(EXPR _lastnp "${_nnp} - 1")
  foreach(k RANGE ${_lastnp})
    string(JSON _np GET "${_config}" cases ${_case} np ${k})
    add_test(NAME lammps.${_case}.np${_np}
             COMMAND ${WETLB_PYTHON} ${_regress} --lmp $<TARGET_FILE:lmp> --case ${_case} --np ${_np})
    set_tests_properties(lammps.${_case}.np${_np} PROPERTIES PROCESSORS ${_np} TIMEOUT 900)
  endforeach()
endforeach()
string(JSON _nerr LENGTH "${_config}" errors)
math(EXPR _last "${_nerr} - 1")
foreach(i RANGE ${_last})
  string(JSON _err MEMBER "${_config}" errors ${i})
  add_test(NAME error.${_err} COMMAND ${WETLB_PYTHON} ${_regress} --lmp $<TARGET_FILE:lmp> --error ${_err})
  set_tests_properties(error.${_err} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()

# the collision cases on LIGGGHTS (build/liggghts), against the same reference logs; registered
# whether or not LIGGGHTS is installed, and skipped (exit code 77) when build/liggghts is absent
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/lammps/liggghts.json _lig)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/liggghts.json)
string(JSON _nlig LENGTH "${_lig}" cases)
math(EXPR _last "${_nlig} - 1")
foreach(i RANGE ${_last})
  string(JSON _case MEMBER "${_lig}" cases ${i})
  string(JSON _nnp LENGTH "${_lig}" cases ${_case} np)
  math(EXPR _lastnp "${_nnp} - 1")
  foreach(k RANGE ${_lastnp})
    string(JSON _np GET "${_lig}" cases ${_case} np ${k})
    add_test(NAME liggghts.${_case}.np${_np}
             COMMAND ${WETLB_PYTHON} ${_regress} --host liggghts --lmp ${CMAKE_BINARY_DIR}/liggghts
                     --case ${_case} --np ${_np})
    set_tests_properties(liggghts.${_case}.np${_np} PROPERTIES PROCESSORS ${_np} TIMEOUT 900
                         SKIP_RETURN_CODE 77)
  endforeach()
endforeach()

add_test(NAME lammps.lb_poiseuille_convergence
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lb_convergence.py --lmp $<TARGET_FILE:lmp>)
set_tests_properties(lammps.lb_poiseuille_convergence PROPERTIES TIMEOUT 600)
add_test(NAME lammps.lb_vtk
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lb_vtk.py --lmp $<TARGET_FILE:lmp>)
set_tests_properties(lammps.lb_vtk PROPERTIES PROCESSORS 2 TIMEOUT 300)
add_test(NAME lammps.lb_ranks
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lb_ranks.py --lmp $<TARGET_FILE:lmp>)
set_tests_properties(lammps.lb_ranks PROPERTIES PROCESSORS 2 TIMEOUT 300)
# compute lb/spectrum: a decaying Taylor-Green vortex against its analytic energy, the pile-up
# warning on a noisy field, the same spectrum on 1 and 2 ranks
add_test(NAME lammps.lb_spectrum
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lb_spectrum.py --lmp $<TARGET_FILE:lmp>)
set_tests_properties(lammps.lb_spectrum PROPERTIES PROCESSORS 2 TIMEOUT 300)
# the restart companion file: every fault (missing, truncated, stale, another lattice, precision
# or streaming) an ERROR naming the file and what differs; a run killed after write_restart
# resumes bitwise; a run killed while writing it leaves the previous one intact
add_test(NAME lammps.lb_restart_faults
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lb_restart_faults.py --lmp $<TARGET_FILE:lmp>)
set_tests_properties(lammps.lb_restart_faults PROPERTIES PROCESSORS 2 TIMEOUT 600)
# restart on another number of ranks and processor grid: written on 2, read on 1, 3 and 4, the
# fluid and the spheres bitwise those of the straight run on 1 rank
add_test(NAME lammps.lb_restart_ranks
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lb_restart_ranks.py --lmp $<TARGET_FILE:lmp>)
set_tests_properties(lammps.lb_restart_ranks PROPERTIES PROCESSORS 2 TIMEOUT 600)
# the fluid example: start-up of Poiseuille flow against the series solution, read back from VTK
add_test(NAME examples.fluid_channel
         COMMAND ${CMAKE_COMMAND} -E env WETLB_OUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/fluid_channel
                 ${CMAKE_SOURCE_DIR}/examples/fluid/run.sh 2 $<TARGET_FILE:lmp> --check 6.25e-4)
set_tests_properties(examples.fluid_channel PROPERTIES PROCESSORS 2 TIMEOUT 300)
# wet collisions inside the fluid: rebound against the law and approach against Brenner
add_test(NAME examples.wet_rebound
         COMMAND ${WETLB_PYTHON} ${CMAKE_SOURCE_DIR}/examples/coupling/wet_rebound.py
                 --lmp $<TARGET_FILE:lmp> --set test --no-plot
                 --out ${CMAKE_CURRENT_BINARY_DIR}/wet_rebound)
set_tests_properties(examples.wet_rebound PROPERTIES PROCESSORS 2 TIMEOUT 900)
# the planner's predicted wall time for the 64-sphere scene, and its scaling by the machine probe
add_test(NAME tools.plan_scene
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_plan_scene.py)
set_tests_properties(tools.plan_scene PROPERTIES TIMEOUT 60)
# every argument and keyword value of every style spoilt (negative, zero, nan, inf, 1e999, missing,
# extra): an ERROR, never a crash, a hang or silent acceptance (bad_input_sweep.py, the table there)
add_test(NAME error.bad_input_sweep
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/bad_input_sweep.py
                 --lmp $<TARGET_FILE:lmp> --jobs 2)
set_tests_properties(error.bad_input_sweep PROPERTIES PROCESSORS 2 TIMEOUT 900)
# validation of the immersed-boundary coupling against published and analytic numbers
foreach(_case zick_homsy torque shear stability settling)
  add_test(NAME ib.${_case}
           COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/ib_validation.py
                   --lmp $<TARGET_FILE:lmp> ${_case})
  set_tests_properties(ib.${_case} PROPERTIES PROCESSORS 2 TIMEOUT 900)
endforeach()
# the calibrated retraction (fitted on phi 0.064 alone): phi 0.064 and 0.216 within 2 % at d/dx 8, 12
add_test(NAME ib.zick_homsy_calibrated
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/ib_validation.py
                 --lmp $<TARGET_FILE:lmp> zick_homsy --retraction calibrated)
set_tests_properties(ib.zick_homsy_calibrated PROPERTIES PROCESSORS 2 TIMEOUT 900)
# a light sphere (density ratio 0.3, d = 8 dx, virtual mass by density ratio) rising to the lid:
# stable, its terminal velocity against Abraham's law, at rest under the lid (one rank)
add_test(NAME ib.rising
         COMMAND ${WETLB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/ib_validation.py
                 --lmp $<TARGET_FILE:lmp> rising)
set_tests_properties(ib.rising PROPERTIES TIMEOUT 600)
# 64 steel spheres settling into a bed inside the fluid, the first 20000 steps (0.92 s) of
# bench/bed64_fluid.py (1e5 there): overlap, no creep over the last quarter, the fluid's energy
# decaying, its mass (one rank; about 80 s of CPU, most of it while the spheres collide)
add_test(NAME lammps.bed64_fluid
         COMMAND ${WETLB_PYTHON} ${CMAKE_SOURCE_DIR}/bench/bed64_fluid.py --lmp $<TARGET_FILE:lmp>
                 --steps 20000 --check --short)
set_tests_properties(lammps.bed64_fluid PROPERTIES TIMEOUT 900)

# The styles as a plugin in the host LAMMPS's own lmp (plugin load), where that LAMMPS has the
# PLUGIN package (not Debian 12's): a collision case and a coupled case through regress.py --plugin,
# and a plugin built for another LAMMPS (WETLB_FOREIGN_PLUGIN, e.g. the Debian 12 build's) refused
# with a message instead of a crash
find_program(WETLB_HOST_LMP lmp HINTS "${LAMMPS_DIR}/../../../bin" NO_DEFAULT_PATH)
if(WETLB_HOST_LMP)
  execute_process(COMMAND ${WETLB_HOST_LMP} -h OUTPUT_VARIABLE _host_help ERROR_QUIET)
  if(_host_help MATCHES "PLUGIN")
    message(STATUS "Plugin tests with ${WETLB_HOST_LMP}")
    foreach(_run wall_rebound.1 oblique.1 cradle.2 ib_pair_collision.1 ib_pair_collision.2)
      string(REPLACE "." ";" _run ${_run})
      list(GET _run 0 _case)
      list(GET _run 1 _np)
      add_test(NAME plugin.${_case}.np${_np}
               COMMAND ${WETLB_PYTHON} ${_regress} --lmp ${WETLB_HOST_LMP}
                       --plugin $<TARGET_FILE:wetlbplugin> --case ${_case} --np ${_np})
      set_tests_properties(plugin.${_case}.np${_np} PROPERTIES PROCESSORS ${_np} TIMEOUT 300)
    endforeach()
    set(WETLB_FOREIGN_PLUGIN "" CACHE FILEPATH
        "a wetlbplugin.so built for another LAMMPS, which the host lmp must refuse (test)")
    if(WETLB_FOREIGN_PLUGIN)
      add_test(NAME plugin.foreign_lammps_refused
               COMMAND ${WETLB_PYTHON} ${_regress} --lmp ${WETLB_HOST_LMP}
                       --plugin ${WETLB_FOREIGN_PLUGIN} --error plugin_foreign_lammps)
      set_tests_properties(plugin.foreign_lammps_refused PROPERTIES TIMEOUT 120)
    endif()
  endif()
endif()

# Test tiers, as ctest labels (ctest -L NAME): unit (the pure physics, no LAMMPS); quick (the unit
# tests and at least one short case of every style, the fluid-coupled path and the plugin: the
# loop while changing code, under 3 minutes on 2 cores); regression (every other LAMMPS, LIGGGHTS
# and bad-input case); validation (published and analytic numbers, the scenes, the examples);
# slow (the long runs: benchmarks with their checks). run-tests.sh runs them all.
set(WETLB_QUICK_TESTS
    plugin.registers_every_style tools.plan_scene
    lammps.wall_rebound.np1 lammps.oblique.np1 lammps.cradle.np2 lammps.periodic_pair.np2
    lammps.resting_output.np2 lammps.dry64.np2 lammps.fix_order.np2 lammps.fix_order_walls.np1
    lammps.wall_rebound_table_restart.np1 lammps.restart64.np2
    lammps.lb_poiseuille.np2 lammps.lb_shear_wave.np1 lammps.lb_couette_aa.np2 lammps.lb_restart.np2
    lammps.lb_vtk lammps.lb_spectrum
    lammps.ib_pair_collision.np2 lammps.ib_coupled_ranks.np2 lammps.ib_pair_collision_restart.np2
    lammps.fluid_gap.np1 lammps.ib_wall_rest.np1 lammps.minimal.np2
    lammps.lb_time_step_advice.np1
    error.overlap error.lb_mach error.pair_coeff_missing error.wall_periodic error.lb_spectrum_no_fix
    plugin.wall_rebound.np1 plugin.ib_pair_collision.np2 plugin.foreign_lammps_refused)
set(WETLB_VALIDATION_TESTS
    lammps.lb_poiseuille_convergence examples.fluid_channel examples.wet_rebound
    ib.zick_homsy ib.torque ib.shear ib.stability ib.settling ib.zick_homsy_calibrated ib.rising)
set(WETLB_SLOW_TESTS lammps.bed64_fluid)
get_property(_tests DIRECTORY PROPERTY TESTS)
foreach(_t IN LISTS _tests)
  if(_t MATCHES "^unit\\.")
    set(_label unit quick)
  elseif(_t IN_LIST WETLB_QUICK_TESTS)
    set(_label quick)
  elseif(_t IN_LIST WETLB_VALIDATION_TESTS OR _t MATCHES "^lammps\\.scene_")
    set(_label validation)
  elseif(_t IN_LIST WETLB_SLOW_TESTS)
    set(_label slow)
  else()
    set(_label regression)
  endif()
  set_property(TEST ${_t} APPEND PROPERTY LABELS ${_label})
endforeach()
