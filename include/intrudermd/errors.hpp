#pragma once
#include <stdexcept>
#include <string>

namespace imd {

// A run that went numerically wrong: the message names the step, the particles and the numbers.
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bad input: the message names the file, the key and the allowed range.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace imd
