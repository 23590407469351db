#pragma once
// The program's error classes and the exit code of each. A script that runs intrudermd tells the
// classes apart by the code alone; the one-line message on stderr says what and where.
#include <exception>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>

namespace imd {

// Exit codes, one per class of outcome (documented in every --help and in docs/).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;    // an unexpected failure: a bug, please report it
inline constexpr int kExitInput = 2;       // bad input: command line, scene, sweep, state file, limits
inline constexpr int kExitIncomplete = 3;  // sweep --merge: some points are not done yet
inline constexpr int kExitSimulation = 4;  // a run went numerically wrong (diagnosis in the message)
inline constexpr int kExitIo = 5;          // a file could not be read, written, renamed or removed
inline constexpr int kExitInterrupted =
    75;  // stopped on request with checkpoints written: resume (EX_TEMPFAIL)

// A run that went numerically wrong: the message names the step, the particles and the numbers.
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bad input: the message names the file, the key and the allowed range.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A failed open, write, flush, close, rename or removal: the message names the path and the reason.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A run stopped on request (SIGTERM, SIGINT or a test's stop step) after writing its checkpoint.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Rethrows `e` with `context` ("sweep fig3, point drive.force=10, seed 2 (task 7): ") before its
// message and `after` behind it, keeping its class (and so its exit code): a runner that catches a seed's failure
// reports where it happened without turning an I/O error into a simulation error.
[[noreturn]] inline void rethrow_with_context(const std::exception_ptr& e, const std::string& context,
                                              const std::string& after = "") {
  try {
    std::rethrow_exception(e);
  } catch (const Interrupted& x) {
    throw Interrupted(context + x.what() + after);
  } catch (const InputError& x) {
    throw InputError(context + x.what() + after);
  } catch (const SimulationError& x) {
    throw SimulationError(context + x.what() + after);
  } catch (const IoError& x) {
    throw IoError(context + x.what() + after);
  } catch (const std::filesystem::filesystem_error& x) {
    throw IoError(context + x.what() + after);
  } catch (const std::bad_alloc&) { throw; } catch (const std::exception& x) {
    throw std::runtime_error(context + x.what() + after);
  }
}

// A checkpoint that cannot be used: wrong magic, version, kind, length or checksum.
struct CheckpointError : IoError {
  using IoError::IoError;
};

}  // namespace imd
