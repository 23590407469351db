cmake_minimum_required(VERSION 3.20)
project(IntruderMD VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(INTRUDERMD_OPTFLAGS "-O3" CACHE STRING "optimisation flags for Release builds")
set(INTRUDERMD_ARCHFLAGS "-march=native" CACHE STRING "target architecture flags")
set(INTRUDERMD_SANITIZE "" CACHE STRING "comma-separated sanitizers (address,undefined / thread)")
option(INTRUDERMD_TIMERS "compile the phase timers in" ON)

find_package(OpenMP REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(GSL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

add_compile_options(-Wall -Wextra)
set(CMAKE_CXX_FLAGS_RELEASE "${INTRUDERMD_OPTFLAGS} -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "${INTRUDERMD_OPTFLAGS} -g -DNDEBUG")
add_compile_options(${INTRUDERMD_ARCHFLAGS})
# Nothing here reads errno after a math call; with errno set, g++ keeps a scalar call to sqrt for
# the error case inside every loop that takes a square root, and that alone keeps the contact
# law's loop from vectorising (docs/design/smaller-choices.md).
add_compile_options(-fno-math-errno)
if(INTRUDERMD_SANITIZE)
  add_compile_options(-fsanitize=${INTRUDERMD_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${INTRUDERMD_SANITIZE})
endif()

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

file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(REMOVE_ITEM CORE_SOURCES ${CMAKE_SOURCE_DIR}/src/main.cpp)
add_library(intrudermd_core STATIC ${CORE_SOURCES} ${GIT_VERSION_CPP})
add_dependencies(intrudermd_core git_version)
# The kicks and the force loops round each product before its addition, whatever else uses it.
# Contraction into FMAs is decided after vectorisation, separately for a loop's vector body and
# its remainder, and from each product's other uses: with it, a pair's force would depend on its
# place in a block (so on the thread count even for the full list), and the step with the energy
# books would differ from the one without, or a joined pair of kicks from two separate ones.
# Measured: the step costs the same either way (docs/design/fp-contract.md). The engine's loop
# (simulation.cpp) too: it books the kicks' work as D -= h/2 P, which clang contracts into one
# FMA on the joined path but not on the separate one (whose h/2 P comes rounded from kicks.cpp),
# so D would differ by an ulp between them.
set_source_files_properties(src/integrate/kicks.cpp src/forces/forces.cpp src/forces/intruder_pairs.cpp
                            src/core/simulation.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(intrudermd_core PUBLIC include ${RANDOM123_INCLUDE_DIR}
                           PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(intrudermd_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen GSL::gsl
                      tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_link_libraries(intrudermd_core PRIVATE CLI11::CLI11)
# The installed data (scenes, sweeps): sweeps look for their scene there when it is not beside them.
include(GNUInstallDirs)
set(INTRUDERMD_DATA_DIR ${CMAKE_INSTALL_FULL_DATADIR}/intrudermd)
set_property(SOURCE src/ensemble/sweep.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             INTRUDERMD_DATA_DIR="${INTRUDERMD_DATA_DIR}")
set_property(SOURCE src/io/command_line.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             INTRUDERMD_VERSION="${PROJECT_VERSION}")
target_compile_definitions(intrudermd_core PUBLIC
  INTRUDERMD_CXX_FLAGS="${INTRUDERMD_OPTFLAGS} ${INTRUDERMD_ARCHFLAGS}"
  $<$<BOOL:${INTRUDERMD_TIMERS}>:INTRUDERMD_TIMERS=1>)

add_executable(intrudermd src/main.cpp)
target_link_libraries(intrudermd PRIVATE intrudermd_core)

enable_testing()
add_subdirectory(tests/support)
add_subdirectory(tests)
add_subdirectory(bench)
