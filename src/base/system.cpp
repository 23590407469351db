#include "intrudermd/base/system.hpp"

#include <numbers>

namespace imd {

double System::core_volume_fraction() const {
  const double c = grain_law.core;
  double v = grains.size() * std::numbers::pi / 6.0 * c * c * c;
  if (intruder.present) {
    const double d = intruder.diameter;
    v += std::numbers::pi / 6.0 * d * d * d;
  }
  return v / box.volume();
}

}  // namespace imd
