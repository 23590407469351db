# Machine settings for IntruderMD: edit these per machine, as with any HPC code.
# The top-level Makefile reads this file and hands the values to CMake.

# Compiler (C++20 with OpenMP).
CXX        = g++
# Optimisation flags for the Release build.
OPTFLAGS   = -O3
# Target architecture. 'native' tunes for the build machine; a cluster whose nodes differ from the
# login node wants an explicit target such as -march=x86-64-v3.
ARCHFLAGS  = -march=native
# Build type: Release (default), Debug, RelWithDebInfo.
BUILD_TYPE = Release
# Default OpenMP thread count for `make run` and `make bench` (0 = all cores).
THREADS    = 0
# Parallel compile jobs.
JOBS       = 2
# Build the tests (GoogleTest) and the benchmarks (Google Benchmark): ON or OFF. `make test` and
# `make bench` turn theirs on; a cluster without these libraries sets OFF (docs/cluster.md).
BUILD_TESTS      = ON
BUILD_BENCHMARKS = ON
