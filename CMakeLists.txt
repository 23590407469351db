cmake_minimum_required(VERSION 3.20)
project(IntruderMD VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# compile_commands.json for clang-tidy (tools/check_tidy.sh).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The per-machine settings (Makefile.inc hands them over; docs/cluster.md shows them on a cluster).
set(INTRUDERMD_OPTFLAGS "-O3" CACHE STRING "optimisation flags for Release and RelWithDebInfo builds")
set(INTRUDERMD_ARCHFLAGS "-march=native" CACHE STRING "target architecture flags")
set(INTRUDERMD_SANITIZE "" CACHE STRING "comma-separated sanitizers (address,undefined / thread)")
option(INTRUDERMD_TIMERS "compile the phase timers in" ON)
option(INTRUDERMD_BUILD_TESTS "build the tests (needs GoogleTest)" ON)
option(INTRUDERMD_BUILD_BENCHMARKS "build the benchmarks (needs Google Benchmark)" ON)
option(INTRUDERMD_WERROR "treat compiler warnings as errors (make test turns it on)" OFF)

# The libraries. Every one that is missing is named at once, with the Debian package that has it
# and the way to point CMake at an install of one's own (docs/cluster.md: building without root).
set(intrudermd_missing "")
macro(intrudermd_find package debian hint)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    string(APPEND intrudermd_missing "\n  ${package} (Debian ${debian}): ${hint}")
  endif()
endmacro()
set(intrudermd_config_hint "load its module, or add its prefix to CMAKE_PREFIX_PATH")
intrudermd_find(OpenMP "g++ or libomp-dev" "a compiler with OpenMP (g++, or clang++ with libomp)")
intrudermd_find(GSL libgsl-dev "load its module, or pass -DGSL_ROOT_DIR=<prefix>")
intrudermd_find(Eigen3 libeigen3-dev "${intrudermd_config_hint}" 3.3 NO_MODULE)
intrudermd_find(tomlplusplus libtomlplusplus-dev "${intrudermd_config_hint}")
intrudermd_find(nlohmann_json nlohmann-json3-dev "${intrudermd_config_hint}" 3)
intrudermd_find(CLI11 libcli11-dev "${intrudermd_config_hint}")
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h DOC "directory holding the Random123 headers")
if(NOT RANDOM123_INCLUDE_DIR)
  string(APPEND intrudermd_missing "\n  Random123 headers, Random123/philox.h (Debian librandom123-dev): "
                                   "pass -DRANDOM123_INCLUDE_DIR=<directory holding Random123/>")
endif()
if(INTRUDERMD_BUILD_TESTS)
  intrudermd_find(GTest libgtest-dev "${intrudermd_config_hint}, or -DINTRUDERMD_BUILD_TESTS=OFF")
endif()
if(INTRUDERMD_BUILD_BENCHMARKS)
  intrudermd_find(benchmark libbenchmark-dev "${intrudermd_config_hint}, or -DINTRUDERMD_BUILD_BENCHMARKS=OFF")
endif()
if(intrudermd_missing)
  message(FATAL_ERROR "IntruderMD: these libraries were not found:${intrudermd_missing}\n"
                      "On Debian: tools/install_deps.sh (as root). Elsewhere: docs/cluster.md.")
endif()

# The compile settings of every target (libraries, program, tests, benchmarks), which each links
# privately. CMAKE_CXX_FLAGS_<CONFIG> stay the user's; the machine's flags come after them on the
# command line, so they win.
separate_arguments(intrudermd_optflags UNIX_COMMAND "${INTRUDERMD_OPTFLAGS}")
separate_arguments(intrudermd_archflags UNIX_COMMAND "${INTRUDERMD_ARCHFLAGS}")
add_library(intrudermd_options INTERFACE)
target_compile_options(intrudermd_options INTERFACE
  -Wall -Wextra $<$<BOOL:${INTRUDERMD_WERROR}>:-Werror>
  $<$<CONFIG:Release,RelWithDebInfo>:${intrudermd_optflags}> ${intrudermd_archflags}
  # Nothing here reads errno after a math call; with errno set, g++ keeps a scalar call to sqrt
  # for the error case inside every loop that takes a square root, and that alone keeps the
  # contact law's loop from vectorising (docs/design/smaller-choices.md).
  -fno-math-errno)
if(INTRUDERMD_SANITIZE)
  target_compile_options(intrudermd_options INTERFACE -fsanitize=${INTRUDERMD_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(intrudermd_options INTERFACE -fsanitize=${INTRUDERMD_SANITIZE})
endif()

# No contraction of a * b + c into one FMA wherever a trajectory's arithmetic is computed (the
# engine, and the layers that build a system and switch its drive on: io, run). Contraction is
# decided after vectorisation, separately for a loop's vector body and its remainder, and from
# each product's other uses: with it, a pair's force would depend on its place in a block (so on
# the thread count even for the full list), the step with the energy books would differ from the
# one without, and a joined pair of kicks from two separate ones. The step costs the same either
# way (docs/design/fp-contract.md).
add_library(intrudermd_exact_fp INTERFACE)
target_compile_options(intrudermd_exact_fp INTERFACE -ffp-contract=off)
# Two files keep the compiler's contraction until the next planned change of the reference bits
# (docs/design/bit_identity.md): the reference trajectories were computed with their products
# fused where the compiler chose, so switching it off there moves them by round-off (the drift:
# the 2-thread runs; the preparation: the prepared state at any thread count).
set(INTRUDERMD_CONTRACTED_SOURCES src/integrate/integrator.cpp src/protocol/preparation.cpp)

# Version stamp for the run records, refreshed at every build (cmake/write_git_version.cmake).
set(GIT_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/git_version.cpp)
add_custom_target(git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${GIT_VERSION_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_git_version.cmake
  BYPRODUCTS ${GIT_VERSION_CPP}
  COMMENT "git version stamp")

# The default scene is embedded in the program, from the same file users read.
set(DEFAULT_SCENE ${CMAKE_SOURCE_DIR}/data/scenes/default.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEFAULT_SCENE})
file(READ ${DEFAULT_SCENE} DEFAULT_SCENE_TEXT)
configure_file(src/io/default_scene.inc.in ${CMAKE_BINARY_DIR}/generated/default_scene.inc @ONLY)

# Where `cmake --install build --prefix P` puts the program (P/bin), its scenes and sweeps
# (P/share/intrudermd) and its documentation (P/share/doc/intrudermd: README.md, docs/).
include(GNUInstallDirs)
set(INTRUDERMD_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/intrudermd)
set(INTRUDERMD_INSTALL_DOCDIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/intrudermd)
file(RELATIVE_PATH INTRUDERMD_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/intrudermd)

# The layers, bottom up (docs/design/layers.md), as static libraries over the folders of src/:
# the one place to edit when folders move. Each links only the layers below it and what it calls.
function(intrudermd_layer name)
  cmake_parse_arguments(LAYER "" "" "DIRS;SOURCES;EXCLUDE" ${ARGN})
  set(sources)
  foreach(dir IN LISTS LAYER_DIRS)
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${dir}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  foreach(file IN LISTS LAYER_SOURCES)
    list(APPEND sources ${CMAKE_SOURCE_DIR}/src/${file})
  endforeach()
  foreach(file IN LISTS LAYER_EXCLUDE)
    list(REMOVE_ITEM sources ${CMAKE_SOURCE_DIR}/src/${file})
  endforeach()
  add_library(${name} STATIC ${sources})
  target_link_libraries(${name} PRIVATE intrudermd_options)
endfunction()

intrudermd_layer(intrudermd_engine   DIRS base neighbour forces integrate noise observables engine)
intrudermd_layer(intrudermd_io       DIRS io)
intrudermd_layer(intrudermd_analysis DIRS analysis)
intrudermd_layer(intrudermd_run      DIRS protocol ensemble)
intrudermd_layer(intrudermd_app      DIRS app EXCLUDE app/main.cpp)
set_source_files_properties(${INTRUDERMD_CONTRACTED_SOURCES} PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)

# engine (base, neighbour, forces, integrate, noise, observables, engine): the time loop and all
# it calls, with OpenMP and nothing else.
target_include_directories(intrudermd_engine PUBLIC include ${RANDOM123_INCLUDE_DIR})
target_link_libraries(intrudermd_engine PUBLIC OpenMP::OpenMP_CXX PRIVATE intrudermd_exact_fp)
target_compile_definitions(intrudermd_engine PUBLIC $<$<BOOL:${INTRUDERMD_TIMERS}>:INTRUDERMD_TIMERS=1>)

# io: scenes, state files, trajectories, checkpoints, the run directory, the checked writers.
target_sources(intrudermd_io PRIVATE ${GIT_VERSION_CPP})
add_dependencies(intrudermd_io git_version)
target_include_directories(intrudermd_io PRIVATE ${CMAKE_BINARY_DIR}/generated)
# json_file.hpp hands nlohmann::json values to the layers above, so they see it too.
target_link_libraries(intrudermd_io PUBLIC intrudermd_engine nlohmann_json::nlohmann_json
                      PRIVATE intrudermd_exact_fp tomlplusplus::tomlplusplus)

# analysis: fits, statistics and figures over finished runs.
target_link_libraries(intrudermd_analysis PUBLIC intrudermd_io
                      PRIVATE GSL::gsl Eigen3::Eigen)

# run (protocol, ensemble): preparation, the per-seed run, ensembles, sweeps, Slurm.
target_link_libraries(intrudermd_run PUBLIC intrudermd_io
                      PRIVATE intrudermd_analysis intrudermd_exact_fp OpenMP::OpenMP_CXX
                              tomlplusplus::tomlplusplus)
# Sweeps look for their scene in the installed data when it is not beside them: the path from the
# installed program's directory to it, so that an install moved whole still finds it.
target_compile_definitions(intrudermd_run PRIVATE INTRUDERMD_DATA_FROM_BIN="${INTRUDERMD_DATA_FROM_BIN}")

# Compiler and flags, for the run records (run.json) and --version.
foreach(layer intrudermd_run intrudermd_app)
  target_compile_definitions(${layer} PRIVATE INTRUDERMD_CXX_FLAGS="${INTRUDERMD_OPTFLAGS} ${INTRUDERMD_ARCHFLAGS}")
endforeach()

# The program: the command line over the layers, behind a thin main.
target_link_libraries(intrudermd_app PUBLIC intrudermd_run intrudermd_analysis intrudermd_io
                      PRIVATE CLI11::CLI11)
target_compile_definitions(intrudermd_app PRIVATE INTRUDERMD_VERSION="${PROJECT_VERSION}")
add_executable(intrudermd src/app/main.cpp)
target_link_libraries(intrudermd PRIVATE intrudermd_app intrudermd_options)

# Every layer, for the tests and the benchmarks.
add_library(intrudermd_libs INTERFACE)
target_link_libraries(intrudermd_libs INTERFACE intrudermd_app)

install(TARGETS intrudermd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY data/scenes data/sweeps DESTINATION ${INTRUDERMD_INSTALL_DATADIR})
install(FILES README.md DESTINATION ${INTRUDERMD_INSTALL_DOCDIR})
install(DIRECTORY docs DESTINATION ${INTRUDERMD_INSTALL_DOCDIR})

# The code the tests and the benchmarks share (the full-list reference path).
if(INTRUDERMD_BUILD_TESTS OR INTRUDERMD_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
if(INTRUDERMD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(INTRUDERMD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
