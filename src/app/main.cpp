// intrudermd: the command-line front end. Thin by design: all work lives in the library; this file
// only turns each class of failure into its exit code (errors.hpp).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>

#include "intrudermd/app/app.hpp"
#include "intrudermd/base/errors.hpp"

int main(int argc, char** argv) {
  try {
    return imd::app_main(argc, argv);
  } catch (const imd::Interrupted& e) {
    std::fprintf(stderr, "intrudermd: interrupted: %s\n", e.what());
    return imd::kExitInterrupted;
  } catch (const imd::InputError& e) {
    std::fprintf(stderr, "intrudermd: error: %s\n", e.what());
    return imd::kExitInput;
  } catch (const imd::SimulationError& e) {
    std::fprintf(stderr, "intrudermd: simulation failed: %s\n", e.what());
    return imd::kExitSimulation;
  } catch (const imd::IoError& e) {
    std::fprintf(stderr, "intrudermd: I/O error: %s\n", e.what());
    return imd::kExitIo;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "intrudermd: I/O error: %s\n", e.what());
    return imd::kExitIo;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "intrudermd: internal error: out of memory (the memory estimate did not foresee this)\n");
    return imd::kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "intrudermd: internal error: %s\n", e.what());
    return imd::kExitInternal;
  }
}
