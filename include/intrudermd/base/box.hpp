#pragma once
// Orthorhombic periodic box with the origin at a corner; positions live in [0, L), except the
// grains' between neighbour-list builds, which may stand up to half the skin outside
// (NeighbourList).
#include <array>
#include <cmath>

namespace imd {

struct Box {
  std::array<double, 3> L{1.0, 1.0, 1.0};

  double volume() const { return L[0] * L[1] * L[2]; }

  // Minimum image of a separation component; exact for |d| < 1.5 L, which holds for any two
  // positions within half a box length of [0, L).
  double min_image(double d, int a) const {
    const double h = 0.5 * L[a];
    if (d > h) return d - L[a];
    if (d < -h) return d + L[a];
    return d;
  }

  // Half lengths precomputed for the hot loops (min_image above recomputes them every call).
  struct Image {
    double L[3], h[3];
    double operator()(double d, int a) const {
      if (d > h[a]) return d - L[a];
      if (d < -h[a]) return d + L[a];
      return d;
    }
  };
  Image image() const { return {{L[0], L[1], L[2]}, {0.5 * L[0], 0.5 * L[1], 0.5 * L[2]}}; }

  // Wraps x into [0, L) and returns the number of box lengths crossed (for unwrapping).
  int wrap(double& x, int a) const {
    int n = 0;
    if (x >= L[a] || x < 0.0) {
      n = static_cast<int>(std::floor(x / L[a]));
      x -= n * L[a];
    }
    if (x >= L[a]) x = 0.0;  // -tiny wrapped to L by round-off
    return n;
  }
};

}  // namespace imd
