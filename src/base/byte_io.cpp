#include "intrudermd/base/byte_io.hpp"

namespace imd {

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void ByteReader::fail(const std::string& why) const {
  throw CheckpointError(source_ + ": unusable checkpoint (" + why + ")");
}

}  // namespace imd
