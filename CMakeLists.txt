cmake_minimum_required(VERSION 3.18)
project(anet VERSION 0.1.0 LANGUAGES C)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
# Strict ISO C11 (not gnu11): GCC then keeps -ffp-contract=off, so the
# vectorised kernels round exactly like the scalar ones on every x86-64 ISA.
set(CMAKE_C_EXTENSIONS OFF)
option(ANET_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra)
# No errno from sqrt and no trapping assumptions, so the force loops vectorise;
# neither changes a single rounding.
add_compile_options(-fno-math-errno -fno-trapping-math)
if(ANET_WERROR)
  add_compile_options(-Werror)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O3")

find_package(GSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBCONFIG REQUIRED IMPORTED_TARGET libconfig)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
# zlib (Debian's zlib1g-dev): the checkpoints' CRC-32.
find_package(ZLIB REQUIRED)
# HDF5's C library (Debian's serial libhdf5-dev): the H5MD trajectories
# (src/io/h5md.c). FindHDF5 defines hdf5::hdf5 from CMake 3.19 on.
find_package(HDF5 REQUIRED COMPONENTS C)
if(HDF5_IS_PARALLEL)
  message(WARNING "anet: HDF5 ${HDF5_VERSION} is a parallel build; anet writes its H5MD files serially")
endif()
if(NOT TARGET hdf5::hdf5)
  add_library(hdf5::hdf5 INTERFACE IMPORTED)
  set_target_properties(hdf5::hdf5 PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${HDF5_C_INCLUDE_DIRS}"
    INTERFACE_COMPILE_DEFINITIONS "${HDF5_C_DEFINITIONS}"
    INTERFACE_LINK_LIBRARIES "${HDF5_C_LIBRARIES}")
endif()
find_package(Freetype REQUIRED)
# OSMesa (Debian 12's libosmesa6-dev), one of the two GL backends. Mesa 25.1
# removed it, so it is optional: ANET_OSMESA=AUTO (the default) uses it when
# pkg-config finds it, ON requires it, OFF does not even look for it. Without
# it, EGL is the only backend and the default (docs/rendering.md).
set(ANET_OSMESA AUTO CACHE STRING "OSMesa GL backend: AUTO (used when found), ON (required) or OFF")
set_property(CACHE ANET_OSMESA PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${ANET_OSMESA}" anet_osmesa_mode)
if(anet_osmesa_mode MATCHES "^(ON|YES|TRUE|Y|1)$")
  set(anet_osmesa_mode ON)
elseif(anet_osmesa_mode MATCHES "^(OFF|NO|FALSE|N|0)$")
  set(anet_osmesa_mode OFF)
elseif(NOT anet_osmesa_mode STREQUAL "AUTO")
  message(FATAL_ERROR "anet: ANET_OSMESA=${ANET_OSMESA}: must be AUTO, ON or OFF")
endif()
set(ANET_HAVE_OSMESA OFF)
if(anet_osmesa_mode STREQUAL "OFF")
  set(ANET_OSMESA_ABSENT "it was configured with -DANET_OSMESA=OFF")
else()
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    set(ANET_HAVE_OSMESA ON)
  elseif(anet_osmesa_mode STREQUAL "ON")
    message(FATAL_ERROR "anet: ANET_OSMESA=ON, but pkg-config finds no osmesa (Debian 12: "
                        "libosmesa6-dev; Mesa 25.1 and later have none): install it, or "
                        "configure with -DANET_OSMESA=AUTO or OFF for a build with EGL alone")
  else()
    set(ANET_OSMESA_ABSENT "OSMesa (pkg-config osmesa) was not found when it was configured")
  endif()
endif()
if(ANET_HAVE_OSMESA)
  message(STATUS "anet: GL backends: osmesa (the default), egl")
else()
  message(STATUS "anet: GL backends: egl only, the default (no OSMesa: ${ANET_OSMESA_ABSENT})")
endif()
# EGL (libglvnd's libEGL, Debian libegl-dev) for the surfaceless backend.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
# OpenMPI (Debian's libopenmpi-dev), optional: anet sweep under mpirun.
find_package(MPI COMPONENTS C)

# GLSL shaders and the study's scene files embedded into the binary
# (cmake/embed_text.cmake), so anet never reads them at run time.
set(ANET_SHADERS links.vert links.frag nodes.vert nodes.frag faces.vert faces.frag tris.vert
                  tris.frag shade.vert shade.frag)
list(TRANSFORM ANET_SHADERS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/shaders/
     OUTPUT_VARIABLE ANET_SHADER_FILES)
list(JOIN ANET_SHADERS "," ANET_SHADERS_CSV)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/anet_shaders.c
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/shaders
          -DFILES=${ANET_SHADERS_CSV} -DPREFIX=anet_shader_ -DHEADER=render/shaders.h
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/anet_shaders.c
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${ANET_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)
# `anet figure` writes the scenes of its parts from these (scenes/*.scene
# and scenes/study/*.scene, by their paths under scenes/).
file(GLOB ANET_SCENE_NAMES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/scenes CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.scene ${CMAKE_CURRENT_SOURCE_DIR}/scenes/study/*.scene)
list(SORT ANET_SCENE_NAMES)
list(TRANSFORM ANET_SCENE_NAMES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/scenes/
     OUTPUT_VARIABLE ANET_SCENE_FILES)
list(JOIN ANET_SCENE_NAMES "," ANET_SCENES_CSV)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/anet_scenes.c
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/scenes
          -DFILES=${ANET_SCENES_CSV} -DPREFIX=anet_scene_file_ -DHEADER=study/figure.h
          -DTABLE=anet_study_scene_files -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/anet_scenes.c
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${ANET_SCENE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the scene files"
  VERBATIM)

add_library(anet_core STATIC
  src/core/status.c
  src/core/error.c
  src/core/rng.c
  src/core/stats.c
  src/core/blob.c
  src/core/team.c
  src/scene/schema.c
  src/scene/fmt.c
  src/scene/diag.c
  src/scene/parse.c
  src/scene/validate.c
  src/scene/checks.c
  src/scene/set.c
  src/scene/load.c
  src/scene/write.c
  src/scene/protocol.c
  src/scene/reference.c
  src/scene/overlay.c
  src/sim/lattice.c
  src/sim/pattern.c
  src/sim/switching.c
  src/sim/forces.c
  src/sim/stepper.c
  src/sim/observables.c
  src/sim/hessian.c
  src/sim/sim.c
  src/sim/checkpoint.c
  src/sim/stability.c
  src/io/csv.c
  src/io/table.c
  src/io/ckpt.c
  src/io/extxyz.c
  src/io/png.c
  src/io/movie.c
  src/io/h5md.c
  src/render/glctx.c
  src/render/glctx_egl.c
  src/render/gl.c
  src/render/render.c
  src/render/colormap.c
  src/render/text.c
  src/render/raster.c
  src/render/lod.c
  src/compare/compare.c
  src/compare/golden.c
  ${CMAKE_CURRENT_BINARY_DIR}/anet_shaders.c
  src/run/run.c
  src/run/outputs.c
  src/run/trajectory.c
  src/run/rerender.c
  src/run/images.c
  src/study/run.c
  src/study/charts.c
  src/study/accuracy.c
  src/study/steady.c
  src/study/limits.c
  src/study/sweep.c
  src/study/figure.c
  src/study/figures.c
  ${CMAKE_CURRENT_BINARY_DIR}/anet_scenes.c
)
target_include_directories(anet_core PUBLIC src)
if(MPI_C_FOUND)
  target_compile_definitions(anet_core PRIVATE ANET_HAVE_MPI=1)
  target_link_libraries(anet_core PUBLIC MPI::MPI_C)
  message(STATUS "anet: MPI found: anet sweep runs across ranks under mpirun")
else()
  message(STATUS "anet: no MPI (libopenmpi-dev): anet sweep runs on this machine only")
endif()
target_compile_definitions(anet_core PUBLIC _POSIX_C_SOURCE=200809L
  ANET_VERSION="${PROJECT_VERSION}")
target_link_libraries(anet_core PUBLIC GSL::gsl PkgConfig::LIBCONFIG PNG::PNG ZLIB::ZLIB m)
target_link_libraries(anet_core PRIVATE PkgConfig::EGL PkgConfig::LIBAV Freetype::Freetype
                                        Threads::Threads hdf5::hdf5)
if(ANET_HAVE_OSMESA)
  target_sources(anet_core PRIVATE src/render/glctx_osmesa.c)
  target_link_libraries(anet_core PRIVATE PkgConfig::OSMESA)
  set_property(SOURCE src/render/glctx.c APPEND PROPERTY COMPILE_DEFINITIONS ANET_HAVE_OSMESA=1)
else()
  set_property(SOURCE src/render/glctx.c APPEND PROPERTY COMPILE_DEFINITIONS
               "ANET_OSMESA_ABSENT=\"${ANET_OSMESA_ABSENT}\"")
endif()

add_executable(anet
  src/cli/main.c
  src/cli/cmd_run.c
  src/cli/cmd_info.c
  src/cli/cmd_bench.c
  src/cli/bench_render.c
  src/cli/cmd_compare.c
  src/cli/cmd_accuracy.c
  src/cli/cmd_limits.c
  src/cli/cmd_sweep.c
  src/cli/cmd_render.c
  src/cli/cmd_figure.c
  src/cli/common.c
  src/cli/progress.c
)
target_link_libraries(anet PRIVATE anet_core)

# The x264 preset and crf study (scripts/movie_presets.sh, docs/movies.md
# "Presets and crf"): the movie encoder's calls wrapped by the linker, so
# the tool keeps the frames a run hands to it (tools/movie_presets.c).
add_executable(movie_presets tools/movie_presets.c)
target_link_libraries(movie_presets PRIVATE anet_core)
target_link_options(movie_presets PRIVATE "LINKER:--wrap=anet_movie_open,--wrap=anet_movie_frame")

# libFuzzer targets (tests/fuzz/, tests/fuzz.sh): a build of their own with
# clang, the library instrumented for coverage and ASan/UBSan.
option(ANET_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(ANET_FUZZ)
  # The force kernel's 24 AVX-512 row variants take clang 280 s to compile
  # with ASan and UBSan (branch-probability passes over the checked vector
  # code): here it is compiled with coverage only. No fuzz input reaches its
  # indexing (the checkpoint target's sheet is fixed), and the sanitizers
  # test builds it with both sanitizers and runs every kernel test on it.
  set_source_files_properties(src/sim/forces.c PROPERTIES
    COMPILE_OPTIONS "-fno-sanitize=address,undefined")
  foreach(t fuzz_scene fuzz_png fuzz_ckpt)
    add_executable(${t} tests/fuzz/${t}.c)
    target_link_libraries(${t} PRIVATE anet_core)
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
