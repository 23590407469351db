#pragma once
// Every random number in IntruderMD is a pure function of (seed, particle id, purpose, counter,
// draw) through Philox4x32-10: no stream state, so results never depend on the thread count or
// on the order particles sit in memory. Key = {seed, particle id}; counter = {draw, purpose,
// counter low word, counter high word}. Every purpose is listed here, so no two uses collide.
#include <array>
#include <cstdint>

#include <Random123/philox.h>
#include <Random123/uniform.hpp>

namespace imd {

enum class RngPurpose : std::uint32_t {
  Placement = 1,        // random initial positions
  InitialVelocity = 2,  // equal-speed directions at t = -50
  AngularVelocity = 3,  // Maxwellian angular velocities at t = 0
  Kick = 4,             // the heating kicks, counter = kick index
  Seed = 5,             // deriving per-seed keys of an ensemble from the base seed
};

inline std::array<std::uint32_t, 4> philox_words(std::uint32_t seed, std::uint32_t id, RngPurpose purpose,
                                                 std::uint64_t counter, std::uint32_t draw) {
  using G = r123::Philox4x32;
  const G::key_type key = {{seed, id}};
  const G::ctr_type ctr = {{draw, static_cast<std::uint32_t>(purpose), static_cast<std::uint32_t>(counter),
                            static_cast<std::uint32_t>(counter >> 32)}};
  const G::ctr_type r = G()(ctr, key);
  return {r[0], r[1], r[2], r[3]};
}

// Four uniforms symmetric about zero, in (-1/2, 1/2].
inline std::array<double, 4> uniform_symmetric4(std::uint32_t seed, std::uint32_t id, RngPurpose purpose,
                                                std::uint64_t counter, std::uint32_t draw) {
  const auto w = philox_words(seed, id, purpose, counter, draw);
  return {r123::u01<double>(w[0]) - 0.5, r123::u01<double>(w[1]) - 0.5, r123::u01<double>(w[2]) - 0.5,
          r123::u01<double>(w[3]) - 0.5};
}

// Four uniforms in (0, 1].
inline std::array<double, 4> uniform4(std::uint32_t seed, std::uint32_t id, RngPurpose purpose,
                                      std::uint64_t counter, std::uint32_t draw) {
  const auto w = philox_words(seed, id, purpose, counter, draw);
  return {r123::u01<double>(w[0]), r123::u01<double>(w[1]), r123::u01<double>(w[2]), r123::u01<double>(w[3])};
}

}  // namespace imd
