#pragma once
// Small builders shared by the tests.
#include <cmath>
#include <numbers>

#include "intrudermd/preparation.hpp"
#include "intrudermd/system.hpp"

namespace imd::test {

// An empty system in a periodic box with the paper's contact law; k > 0 adds an intruder.
inline System make_system(Vec3 L, double mu, double k = 0.0) {
  System s;
  s.box.L = L;
  s.grain_law = ContactLaw{1.0, 1.1, 10.0, mu};
  if (k > 0.0) {
    s.intruder = Intruder::make(k, 1.0, 0);
    s.intruder_law = s.grain_law.scaled(k);
  }
  return s;
}

// Grain count for a core volume fraction phi (intruder included) in box L.
inline std::size_t grains_for(double phi, const Vec3& L, double k = 0.0) {
  const double v = L[0] * L[1] * L[2];
  const double vi = k > 0.0 ? std::numbers::pi / 6.0 * k * k * k : 0.0;
  return static_cast<std::size_t>(std::lround((phi * v - vi) / (std::numbers::pi / 6.0)));
}

// A random, overlap-free fluid at phi with equal speeds (and optional intruder of size k).
inline System random_fluid(double phi, Vec3 L, double mu, std::uint32_t seed, double k = 0.0,
                           double speed = 1.0) {
  System s = make_system(L, mu, k);
  place_random(s, grains_for(phi, L, k), seed);
  assign_equal_speeds(s, speed, seed);
  return s;
}

}  // namespace imd::test
