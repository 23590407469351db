# Code the tests and the benchmarks share and the engine does not carry: the full-list reference
# force loop (full_list.hpp). It walks the engine's own pair loop (src/forces/pair_loop.hpp), so it
# is compiled as the engine's kernels are, without FMA contraction. The headers beside it
# (periodic_scenes.hpp, pair_reference.hpp) are the unit tests' own, header-only.
add_library(intrudermd_support STATIC full_list.cpp)
target_include_directories(intrudermd_support PUBLIC ${CMAKE_SOURCE_DIR}/tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(intrudermd_support PUBLIC intrudermd_libs PRIVATE intrudermd_options)
target_compile_options(intrudermd_support PRIVATE -ffp-contract=off)
