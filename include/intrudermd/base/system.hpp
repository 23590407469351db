#pragma once
// The physical system: box, grains, the optional intruder and the two contact laws.
#include "intrudermd/base/box.hpp"
#include "intrudermd/base/contact_law.hpp"
#include "intrudermd/base/particles.hpp"

namespace imd {

struct System {
  Box box;
  Grains grains;
  Intruder intruder;
  ContactLaw grain_law;         // grain-grain
  ContactLaw intruder_law;      // intruder-grain (grain_law scaled by the intruder size)
  double external_force = 0.0;  // on the intruder, along +x

  std::size_t grain_count() const { return grains.size(); }
  // Volume fraction of hard cores, intruder included (docs/model.md's definition).
  double core_volume_fraction() const;
};

}  // namespace imd
