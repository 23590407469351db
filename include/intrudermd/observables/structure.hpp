#pragma once
// Structure of the grains: is a state amorphous or crystalline? Steinhardt bond-orientational
// order with l = 6 over neighbours within rc (cell search, so usable on the paper's N).
#include <cstddef>

#include "intrudermd/base/system.hpp"

namespace imd {

struct BondOrder {
  double q6 = 0.0;              // global Q6: 0.5745 fcc, 0.511 bcc, ~1/sqrt(bonds) for a liquid
  double solid_fraction = 0.0;  // ten Wolde criterion: >= 7 bonds with normalised q6.q6* > 0.7
  double neighbours = 0.0;      // mean neighbour count within rc
  std::size_t bonds = 0;
};

BondOrder bond_order(const System& sys, double rc);

}  // namespace imd
