include(GoogleTest)

# Unit tests: one executable per file, each test discovered by ctest. The files in HEAVY run the
# paper's full-size scenes or long elastic phases: too slow under sanitizers (label heavy, still
# part of `make test`).
set(HEAVY test_paper_scenes test_protocol)
# Tests whose reference arithmetic must round as the engine's does: compiled without FMA
# contraction (docs/design/fp-contract.md).
set(EXACT_FP test_guard_ledger)
# tests/unit/<layer>/ holds the tests of that layer (docs/design/layers.md).
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS unit/*/*.cpp)
foreach(src ${UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  set(labels unit)
  if(name IN_LIST HEAVY)
    set(labels heavy)
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE intrudermd_libs intrudermd_support intrudermd_options GSL::gsl nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE INTRUDERMD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(name IN_LIST EXACT_FP)
    target_link_libraries(${name} PRIVATE intrudermd_exact_fp)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${labels})
endforeach()

# Validations: long statistical checks, `make validate` (ctest -L validation).
file(GLOB VALIDATION_TESTS CONFIGURE_DEPENDS validation/*.cpp)
foreach(src ${VALIDATION_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE intrudermd_libs intrudermd_options GSL::gsl nlohmann_json::nlohmann_json GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS validation)
endforeach()

# The command line: bad input gets a one-line error naming file and key, and a non-zero exit.
add_test(NAME cli_errors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_errors.sh $<TARGET_FILE:intrudermd>)
set_tests_properties(cli_errors PROPERTIES LABELS unit)

# Real signals: SIGTERM exits 75 with checkpoints, kill -9 loses at most the work since the last
# one, and resumed outputs equal an uninterrupted run's.
add_test(NAME cli_restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_restart.sh $<TARGET_FILE:intrudermd>)
set_tests_properties(cli_restart PROPERTIES LABELS cli)

# The command line as a table of invocations, exit codes and outputs (--help, --version, both
# spellings of every option, ranges, sweep --set/--seeds, scene lookup).
add_test(NAME cli_table COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_cli.sh $<TARGET_FILE:intrudermd>)
set_tests_properties(cli_table PROPERTIES LABELS unit)

# The state files and trajectories read by ASE and MDAnalysis through Debian's own interpreter
# (a python3 earlier on PATH may lack them), the columns checked against OVITO's documented
# names. Exit 77 (a reader missing) is a skip, except under CI=true, where the script fails.
find_program(INTRUDERMD_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT INTRUDERMD_DEBIAN_PYTHON)
  set(INTRUDERMD_DEBIAN_PYTHON python3)
endif()
add_test(NAME tools_extxyz COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_extxyz.py
         $<TARGET_FILE:intrudermd> ${CMAKE_SOURCE_DIR})
set_tests_properties(tools_extxyz PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# The LAMMPS comparison's converter (bench/lammps/xyz2data.py) on a state the program writes, read
# back by ASE's LAMMPS-data reader and, where Debian's lmp is installed, by LAMMPS itself; skip
# and CI=true as above.
add_test(NAME tools_lammps_data COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_lammps_data.py
         $<TARGET_FILE:intrudermd> ${CMAKE_SOURCE_DIR})
set_tests_properties(tools_lammps_data PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# Every CSV file of a run, a one-seed run and a sweep with its analysis opened by plain
# pandas.read_csv, every JSON file by a strict parser (no NaN, no key twice); skip and CI=true as above.
add_test(NAME tools_formats COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_formats.py
         $<TARGET_FILE:intrudermd>)
set_tests_properties(tools_formats PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# The thread-scaling table of `make bench` (tools/thread_scaling.py) from a benchmark JSON of known
# values: medians, speed-ups, efficiencies, the cases it skips.
add_test(NAME tools_thread_scaling COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_thread_scaling.py
         ${CMAKE_SOURCE_DIR})
set_tests_properties(tools_thread_scaling PROPERTIES LABELS unit)

# The per-phase model of a threaded step (tools/region_model.py) on region times of known values,
# and the probe that times the regions (bench/probes/omp_region_times.cpp) on a small system,
# where the benchmarks are built.
add_test(NAME tools_region_model COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_region_model.py
         ${CMAKE_SOURCE_DIR} $<$<BOOL:${INTRUDERMD_BUILD_BENCHMARKS}>:${CMAKE_BINARY_DIR}/bench/probe_omp_region_times>)
set_tests_properties(tools_region_model PROPERTIES LABELS unit)
# bench/probe_regions.sh end to end, a few steps at the paper's three N (heavy: their preparation).
if(INTRUDERMD_BUILD_BENCHMARKS)
  add_test(NAME tools_probe_regions COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_probe_regions.py
           ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(tools_probe_regions PROPERTIES LABELS heavy)
endif()
# bench/ensemble_splits.sh end to end on the phi 0.10 scene, 2 seeds of 0.01 (heavy: its preparation).
add_test(NAME tools_ensemble_splits COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_ensemble_splits.py
         ${CMAKE_SOURCE_DIR} $<TARGET_FILE:intrudermd>)
set_tests_properties(tools_ensemble_splits PROPERTIES LABELS heavy)

# The accuracy study's tools (tools/accuracy/) on a tiny plan: the error stage's tables and one
# paired difference against a hand computation, the skip of a finished case, the table step, and
# the cost stage's refusal of a busy machine; skip and CI=true as above.
add_test(NAME tools_accuracy COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_accuracy_tools.py
         $<TARGET_FILE:intrudermd> ${CMAKE_SOURCE_DIR})
set_tests_properties(tools_accuracy PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# Fault injection: --force on what is not a run of ours, bad inputs under --force, names that would
# leave runs/, a full disk and too few inodes (a tmpfs, as root), damaged cache entries; every
# failing call held to one rule (tests/cli/lib_faults.sh).
add_test(NAME cli_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_faults.sh $<TARGET_FILE:intrudermd>)
set_tests_properties(cli_faults PROPERTIES LABELS cli)

# Exit codes: one row per class of outcome (errors.hpp), each a real process.
add_test(NAME cli_exit_codes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_exit_codes.sh $<TARGET_FILE:intrudermd>)
set_tests_properties(cli_exit_codes PROPERTIES LABELS cli)

# SIGTERM between short seeds, in a short phase, between sweep tasks and after the last seed;
# resumed = uninterrupted.
add_test(NAME cli_signals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_signals.sh $<TARGET_FILE:intrudermd>)
set_tests_properties(cli_signals PROPERTIES LABELS cli)

# Sweep tasks and run directories: two processes on one task or one run, failed and corrupted
# tasks, Slurm injection.
add_test(NAME cli_tasks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_tasks.sh $<TARGET_FILE:intrudermd>)
set_tests_properties(cli_tasks PROPERTIES LABELS cli)

# SIGTERM in the placement, the elastic phase and the run of a 131k-grain scene (100 steps take
# seconds): answered in well under that, resumed = uninterrupted byte for byte.
add_test(NAME cli_stop_latency COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_stop_latency.sh $<TARGET_FILE:intrudermd>)
set_tests_properties(cli_stop_latency PROPERTIES LABELS cli)

# The install: cmake --install of this build into a fresh prefix, then the installed program from
# an unrelated directory (--version, a tiny run, a shortened installed sweep, the scene lookup).
add_test(NAME cli_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_install.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR})
set_tests_properties(cli_install PROPERTIES LABELS cli)

# The layer rule (docs/design/layers.md): every #include of src/ and include/ reaches only its own
# layer and the layers below it.
add_test(NAME layers COMMAND ${INTRUDERMD_DEBIAN_PYTHON} ${CMAKE_SOURCE_DIR}/tools/check_layers.py ${CMAKE_SOURCE_DIR})
set_tests_properties(layers PROPERTIES LABELS unit)

# The code's form: every C++ file as .clang-format writes it, and clang-tidy's bugprone-*,
# performance-* and function-size checks (.clang-tidy) without a finding over src/. A missing
# tool is a skip, except under CI=true.
add_test(NAME format COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_format.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(format PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
add_test(NAME tidy COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_tidy.sh ${CMAKE_BINARY_DIR})
set_tests_properties(tidy PROPERTIES LABELS lint SKIP_RETURN_CODE 77 TIMEOUT 1500)
