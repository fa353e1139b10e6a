find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# Tests of the OSMesa backend itself, or of anet run --gl osmesa: the label
# osmesa. A build without OSMesa (ANET_OSMESA=OFF, or not found) still runs
# them, and they say so first thing ("this build of anet has no OSMesa":
# anet's own refusal of --gl osmesa, or test_render --osmesa's skip line):
# ctest then reports them as skipped, never as passed (tests/egl_only.sh
# checks that those are the only ones skipped). Every other test runs on the
# build's default backend, EGL in such a build.
function(anet_osmesa_tests)
  foreach(t ${ARGN})
    set_property(TEST ${t} APPEND PROPERTY LABELS osmesa)
    if(NOT ANET_HAVE_OSMESA)
      set_tests_properties(${t} PROPERTIES SKIP_REGULAR_EXPRESSION "this build of anet has no OSMesa")
    endif()
  endforeach()
endfunction()

# A cmocka unit/physics test: tests/<name>.c, linked with the core library.
function(anet_unit_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE anet_core PkgConfig::CMOCKA)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()

anet_unit_test(test_lattice)
anet_unit_test(test_switching)
anet_unit_test(test_scene)
anet_unit_test(test_hessian)
anet_unit_test(test_physics)
anet_unit_test(test_threads)
anet_unit_test(test_observables)
anet_unit_test(test_stats)
anet_unit_test(test_study)
anet_unit_test(test_run)
anet_unit_test(test_resume)
anet_unit_test(test_png)
anet_unit_test(test_render)
anet_unit_test(test_raster)
anet_unit_test(test_compare)
anet_unit_test(test_snapshot)
target_link_libraries(test_snapshot PRIVATE PkgConfig::LIBAV)
anet_unit_test(test_movie)
target_link_libraries(test_movie PRIVATE PkgConfig::LIBAV)
anet_unit_test(test_h5md)
target_link_libraries(test_h5md PRIVATE hdf5::hdf5)
# H5MD files read by h5py, independently of the C code (tests/h5md_check.py):
# the metadata and values, a SWMR reader while tests/h5md_writer appends, a
# writer killed between appends and resumed. Debian's python3-h5py is for
# the system's python3, which a python3 first on PATH (pyenv, a venv) may
# not be: the first of them that imports h5py runs it.
add_executable(h5md_writer h5md_writer.c)
target_link_libraries(h5md_writer PRIVATE anet_core)
find_program(ANET_PYTHON3 python3)
set(ANET_H5PY_PYTHON "")
foreach(py ${ANET_PYTHON3} /usr/bin/python3)
  if(NOT ANET_H5PY_PYTHON AND EXISTS "${py}")
    execute_process(COMMAND ${py} -c "import h5py, numpy" RESULT_VARIABLE rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(ANET_H5PY_PYTHON ${py})
    endif()
  endif()
endforeach()
find_program(ANET_H5CLEAR h5clear)
find_program(ANET_H5DUMP h5dump)
if(ANET_H5PY_PYTHON)
  add_test(NAME h5md_check
    COMMAND ${ANET_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/h5md_check.py
            $<TARGET_FILE:h5md_writer> ${CMAKE_CURRENT_BINARY_DIR}/h5md_check
            "$<$<BOOL:${ANET_H5CLEAR}>:${ANET_H5CLEAR}>" "$<$<BOOL:${ANET_H5DUMP}>:${ANET_H5DUMP}>")
  set_tests_properties(h5md_check PROPERTIES TIMEOUT 120)
  if(NOT ANET_H5CLEAR OR NOT ANET_H5DUMP)
    message(WARNING "anet: no h5clear/h5dump: the test h5md_check skips its HDF5 tool checks "
                    "(scripts/install-deps.sh --test installs hdf5-tools)")
  endif()
else()
  message(WARNING "anet: no python3 with h5py: the test h5md_check is not built "
                  "(scripts/install-deps.sh --test installs python3-h5py)")
endif()
# The renderer when Mesa offers no 3.3 core context: a clear error, no crash.
add_test(NAME test_render_no_context COMMAND test_render --no-context)
# The OSMesa backend's own cases and EGL drawn against OSMesa.
add_test(NAME test_render_osmesa COMMAND test_render --osmesa)
set_tests_properties(test_render_osmesa PROPERTIES TIMEOUT 300)
anet_osmesa_tests(test_render_osmesa)

# The layers (docs/architecture.md): no file of src/ includes a higher
# layer; and the check names a file that does (tests/layers/bad).
add_test(NAME layers COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/layers.sh ${PROJECT_SOURCE_DIR}/src)
add_test(NAME layers_names_a_violation
  COMMAND sh -c "out=$(sh \"$0\" \"$1\"); rc=$?; printf '%s\\n' \"$out\"; [ $rc = 1 ] && printf '%s\\n' \"$out\" | grep -q 'up.h:2: the core layer includes sim/'"
          ${CMAKE_CURRENT_SOURCE_DIR}/layers.sh ${CMAKE_CURRENT_SOURCE_DIR}/layers/bad)

# The whole suite again, built with ASan and UBSan (tests/sanitizers.sh):
# not inside a sanitized build itself.
option(ANET_SANITIZED "This build is the sanitizers test's own" OFF)
if(NOT ANET_SANITIZED)
  add_test(NAME sanitizers
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers.sh ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/sanitized)
  set_tests_properties(sanitizers PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE
                       ENVIRONMENT ANET_OSMESA=${ANET_OSMESA})
endif()

# A short movie, two snapshots and a network heat map drawn by one anet run
# under valgrind's memcheck (tests/valgrind.sh): no invalid access, no
# uninitialised value, nothing lost but what Mesa loses itself (OSMesa, or
# EGL's driver in a build without OSMesa: tests/valgrind.supp), on the
# build's default backend. valgrind comes with scripts/install-deps.sh --test;
# not in the sanitized build (memcheck cannot run ASan's binaries).
find_program(ANET_VALGRIND valgrind)
if(NOT ANET_SANITIZED)
  if(ANET_VALGRIND)
    add_test(NAME valgrind
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/valgrind.sh $<TARGET_FILE:anet> ${ANET_VALGRIND}
              ${CMAKE_CURRENT_BINARY_DIR}/valgrind)
    set_tests_properties(valgrind PROPERTIES TIMEOUT 300)
  else()
    message(WARNING "anet: no valgrind: the test valgrind is not built "
                    "(scripts/install-deps.sh --test installs it)")
  endif()
endif()

# Command-line tests: tests/cli/expect.sh NAME EXIT REGEX -- ARGS...
# runs `anet ARGS...` and checks its exit code and that stderr+stdout match REGEX.
function(anet_cli_test name code regex)
  add_test(NAME cli_${name}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh $<TARGET_FILE:anet> ${code} "${regex}"
            ${ARGN}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.cmake)

# The physics again on the portable kernel, so a machine with AVX-512 also
# checks the path every other machine takes.
add_test(NAME test_physics_portable COMMAND test_physics)
set_tests_properties(test_physics_portable PROPERTIES ENVIRONMENT ANET_KERNEL=portable TIMEOUT 300)
add_test(NAME test_run_portable COMMAND test_run)
set_tests_properties(test_run_portable PROPERTIES ENVIRONMENT ANET_KERNEL=portable TIMEOUT 300)

include(${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_tests.cmake)

# In the sanitized build (tests/sanitizers.sh): the tests that load Mesa's
# EGL driver or run under mpirun run without leak checks. The driver and
# OpenMPI's components are unloaded at their end, so their allocations have
# no module name LeakSanitizer could suppress (tests/lsan.supp suppresses
# OSMesa's and OpenMPI's libraries by name; llvmpipe's driver loses 112
# bytes in its first draw, tests/valgrind.supp). Address and
# undefined-behaviour checks stay on for them. In a build without OSMesa,
# EGL draws every picture, so that is every test that draws one; their leak
# checks are in the test valgrind (a movie, snapshots and a heat map through
# EGL, its suppressions naming the driver) and, where OSMesa exists, in the
# sanitized build with it.
if(ANET_SANITIZED)
  set(egl_tests test_render test_render_osmesa cli_golden_egl cli_sweep_mpi cli_figure_mpi)
  if(NOT ANET_HAVE_OSMESA)
    list(APPEND egl_tests test_snapshot cli_scene_mov1_active_core_quick cli_sweep
         cli_sweep_scene_defects cli_interrupt cli_render cli_resume cli_movie_fidelity
         cli_golden_tiny cli_golden_recoloured_link cli_golden_moved_links cli_golden_missing
         golden_report_chromium golden_threads_identical golden_compare_files
         cli_golden_portable_kernel cli_golden_deterministic cli_golden_softpipe cli_golden_exact
         cli_bench_render
         cli_timing_line cli_scene_stochasticity_core_quick cli_scene_defects_core_quick
         cli_scene_defects_core_picture cli_scene_stochasticity_core_picture
         cli_golden_tiny_pixelmatch cli_figure_steady cli_figure_pictures cli_figure_samples
         cli_figure_movies)
  endif()
  foreach(t ${egl_tests})
    if(TEST ${t})
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
  endforeach()
endif()
