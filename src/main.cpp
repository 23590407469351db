// intrudermd: the command-line front end. Thin by design: all work lives in the library.
#include <cstdio>
#include <exception>
#include <string>

#include "intrudermd/app.hpp"
#include "intrudermd/checkpoint.hpp"

int main(int argc, char** argv) {
  try {
    return imd::app_main(argc, argv);
  } catch (const imd::Interrupted& e) {
    std::fprintf(stderr, "intrudermd: interrupted: %s\n", e.what());
    return imd::kExitInterrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "intrudermd: error: %s\n", e.what());
    return 2;
  }
}
