file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
if(BENCH_SOURCES)
  add_executable(intrudermd_bench ${BENCH_SOURCES})
  target_link_libraries(intrudermd_bench PRIVATE intrudermd_libs intrudermd_support intrudermd_options benchmark::benchmark)
  target_compile_definitions(intrudermd_bench PRIVATE INTRUDERMD_CXX_FLAGS="${INTRUDERMD_OPTFLAGS} ${INTRUDERMD_ARCHFLAGS}")
endif()

# Probes (bench/probes/): small programs that isolate one effect, run by `make probe-layouts`.
# The streaming-pass layouts on plain arrays (OpenMP only, nothing of the engine).
add_executable(probe_l2_halves probes/l2_halves.cpp)
target_link_libraries(probe_l2_halves PRIVATE OpenMP::OpenMP_CXX intrudermd_options CLI11::CLI11)
# The same layouts with the engine's drift and kicks.
add_executable(probe_layouts_engine probes/layouts_engine.cpp)
target_link_libraries(probe_layouts_engine PRIVATE intrudermd_libs intrudermd_options CLI11::CLI11)
# The parallel regions and barriers of a step, counted (not timed).
add_executable(probe_omp_sync_count probes/omp_sync_count.cpp)
target_link_libraries(probe_omp_sync_count PRIVATE intrudermd_libs intrudermd_options benchmark::benchmark CLI11::CLI11 ${CMAKE_DL_LIBS})
# The same regions timed thread by thread (fork, work, barrier waits, join); -rdynamic so that
# dladdr names the function that opens each region.
add_executable(probe_omp_region_times probes/omp_region_times.cpp)
target_link_libraries(probe_omp_region_times PRIVATE intrudermd_libs intrudermd_options benchmark::benchmark CLI11::CLI11 ${CMAKE_DL_LIBS})
set_target_properties(probe_omp_region_times PROPERTIES ENABLE_EXPORTS ON)
