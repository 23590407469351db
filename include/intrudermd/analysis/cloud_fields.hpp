#pragma once
// The cloud around the intruder (docs/design/cloud.md): co-moving, axisymmetric fields on a grid
// of axial distance x (minimum image, relative to the intruder, + along the force) and radial
// distance r from the force axis through the intruder. Each sample adds every grain (and every
// touching pair, along its branch vector) to the cells with a weight, either the plain bin count
// (1 in the cell that holds it) or the share of a 3D Gaussian of width w centred on it that falls
// in the cell; the weights of one grain sum to 1 over a grid that covers it, so the fields
// integrate back to the totals. The sums over samples are kept; the fields are formed from them.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "intrudermd/base/byte_io.hpp"
#include "intrudermd/base/system.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"

namespace imd {

enum class CloudMethod : int { Bins = 0, Gaussian = 1 };
inline constexpr int kCloudMethods = 2;
const char* cloud_method_name(CloudMethod m);

struct CloudGrid {
  double behind = 10.0, ahead = 10.0;  // x in [-behind, ahead]
  double radius = 5.0;                 // r in [0, radius]
  double dx = 0.5, dr = 0.5;           // nominal bin widths (the range holds a whole number of bins)
  double width = 0.0;                  // Gaussian's w (0: bins only)
  int nx = 0, nr = 0;

  // The grid over the ranges with bins as close to dx, dr as a whole number allows.
  static CloudGrid make(double behind, double ahead, double radius, double dx, double dr, double width);
  double bin_x() const { return (ahead + behind) / nx; }
  double bin_r() const { return radius / nr; }
  double x_centre(int i) const { return -behind + (i + 0.5) * bin_x(); }
  double r_centre(int j) const { return (j + 0.5) * bin_r(); }
  double cell_volume(int j) const;  // pi (r1^2 - r0^2) bin_x
  std::size_t cells() const { return static_cast<std::size_t>(nx) * nr; }
  std::size_t cell(int i, int j) const { return static_cast<std::size_t>(i) * nr + j; }
  int methods() const { return width > 0.0 ? 2 : 1; }
};

// The Gaussian's reach: weights beyond kCloudReach w of a point are not added; the 3D Gaussian's
// mass outside a slab |x| < 5w is 5.7e-7, the bound on what a grain loses to the cut.
inline constexpr double kCloudReach = 5.0;

// The share of a 1D Gaussian (mean c, width w) in [a, b).
double gaussian_share(double a, double b, double c, double w);
// The share of a 2D isotropic Gaussian (width w) centred at distance rho from the axis that falls
// in the annulus r0 <= r < r1 (a radial integral of (r/w^2) exp(-(r^2 + rho^2)/2w^2) I0(r rho/w^2),
// by Gauss-Legendre on pieces of at most w/2).
double gaussian_annulus_share(double r0, double r1, double rho, double w);
// The 3D Gaussian of width w at distance d, normalised over all space.
double gaussian_kernel(double d, double w);

// A touching pair at a sample: f_ij, the force on i from j (contact law with friction), the
// branch vector r_ij = r_i - r_j (minimum image) and the position of j (the segment runs from
// r_j to r_j + r_ij).
struct CloudContact {
  Vec3 from, branch, force;
};

// The touching pairs of the state now (grain-grain from the half list, intruder-grain from its
// list), their forces recomputed with the engine's contact law; `touching[i]` is 1 for every
// grain (storage order) with at least one contact.
std::vector<CloudContact> touching_pairs(const System& sys, const NeighbourList& nl,
                                         std::vector<std::uint8_t>& touching);

// The sums over samples, per method and cell. A cell's quantities (weights W, grain mass m, the
// grain's velocity v relative to the grains' centre of mass in the local cylindrical basis
// e_x, e_r, e_theta of its position; for a contact, W over the points of its segment):
enum CloudSum : int {
  kWeight,    // sum W
  kTouching,  // sum W [grain has a contact]
  kPx,        // sum W m v_x
  kPr,        // sum W m v_r
  kPt,        // sum W m v_theta
  kKxx,       // sum W m v_x v_x
  kKrr,       // sum W m v_r v_r
  kKtt,       // sum W m v_theta v_theta
  kKxr,       // sum W m v_x v_r
  kCxx,       // sum W f_x r_x
  kCrr,       // sum W f_r r_r
  kCtt,       // sum W f_theta r_theta
  kCxr,       // sum W (f_x r_r + f_r r_x) / 2
  kCloudSums
};

struct CloudSums {
  CloudGrid grid;
  std::int64_t samples = 0;
  std::vector<double> sum;  // [method][quantity][cell]

  explicit CloudSums(const CloudGrid& g = {});
  double& at(CloudMethod m, int q, std::size_t cell) {
    return sum[(static_cast<std::size_t>(m) * kCloudSums + q) * grid.cells() + cell];
  }
  double at(CloudMethod m, int q, std::size_t cell) const {
    return sum[(static_cast<std::size_t>(m) * kCloudSums + q) * grid.cells() + cell];
  }
  void save(ByteWriter& w) const;
  void load(ByteReader& in);  // the grid must be the one it was saved with
};

// Segment points a contact's f_ij r_ij is spread over (equal shares at s = (k + 1/2)/n).
inline constexpr int kCloudSegmentPoints = 8;

// Adds one sample of the state: the grains (velocities relative to `com_velocity`) and the
// contacts, in the intruder's frame.
void add_cloud_sample(const System& sys, const std::vector<CloudContact>& contacts,
                      const std::vector<std::uint8_t>& touching, const Vec3& com_velocity, CloudSums& sums);

// The fields of one cell from the sums (NaN where the cell saw no grain, for the means).
struct CloudCell {
  double x, r, volume;
  double samples, grains;  // samples; mean weighted grain count of the cell per sample
  double n, phi;           // number density, packing fraction (cores of diameter `core`)
  double mass_density;     // m n
  double px;               // axial momentum density sum W m v_x / (samples V)
  double ux, ur;           // mean velocity: momentum / mass
  double T;                // granular temperature about the local mean: m <|v - u|^2> / 3
  double touching;         // fraction of grains in contact
  double kin[4], con[4];   // stress xx, rr, theta-theta, xr: kinetic (about u) and contact parts
};
inline constexpr const char* kCloudStressNames[4] = {"xx", "rr", "tt", "xr"};

CloudCell cloud_cell(const CloudSums& s, CloudMethod m, int i, int j, double grain_mass, double core);

}  // namespace imd
