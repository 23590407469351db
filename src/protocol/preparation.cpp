#include "intrudermd/protocol/preparation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <sstream>

#include "intrudermd/neighbour/cell_grid.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/base/rng.hpp"

namespace imd {

namespace {

Vec3 random_unit(std::uint32_t seed, std::uint32_t id, RngPurpose purpose, std::uint64_t counter) {
  const auto u = uniform4(seed, id, purpose, counter, 0);
  const double cz = 2.0 * u[0] - 1.0;
  const double phi = 2.0 * std::numbers::pi * u[1];
  const double s = std::sqrt(std::max(0.0, 1.0 - cz * cz));
  return {s * std::cos(phi), s * std::sin(phi), cz};
}

// Puts the grains (and the steps that go with them) in cell order, so that neighbours sit close
// in memory, and bins them again.
void resort(Grains& g, CellGrid& cells, std::initializer_list<Array*> steps) {
  const std::size_t n = g.size();
  g.permute(cells.order);
  std::vector<std::uint32_t> order(cells.order.begin(), cells.order.end());
  for (Array* a : steps) {
    Array t(n);
    for (std::size_t k = 0; k < n; ++k) t[k] = (*a)[order[k]];
    a->swap(t);
  }
  cells.bin(g);
}

// Moves every grain by its step and wraps it back into the box.
void move_by(Grains& g, const Box& box, const Array& sx, const Array& sy, const Array& sz) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.x[i] += sx[i];
    g.y[i] += sy[i];
    g.z[i] += sz[i];
    box.wrap(g.x[i], 0);
    box.wrap(g.y[i], 1);
    box.wrap(g.z[i], 2);
  }
}

// Overlap removal at distance factor * core: every pair closer than that is pushed apart by a
// fraction of its overlap (Jacobi sweeps of a capped steepest descent on a harmonic repulsion).
// The intruder stays put. Returns whether every overlap fell below a tenth of the margin.
// Measured on phi = 0.465 (N = 76126, 2 threads): 30 s without momentum, 5 s at 0.8, 9 s at 0.95.
constexpr double kMomentum = 0.8;
bool relax_overlaps(System& sys, double factor, int max_sweeps, double& worst,
                    const std::function<bool()>& stop) {
  Grains& g = sys.grains;
  const Box& box = sys.box;
  const Intruder& in = sys.intruder;
  const std::size_t n = g.size();
  const double d = factor * sys.grain_law.core;
  const double dI = factor * sys.intruder_law.core;
  const double done = 0.1 * (d - sys.grain_law.core);  // stop once every overlap is below this
  CellGrid cells;
  cells.resize(box, d);
  Array sx(n, 0.0), sy(n, 0.0), sz(n, 0.0);
  const double beta = kMomentum;
  worst = 0.0;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    if (stop && stop()) throw Interrupted("stopped during the random placement of the grains");
    cells.bin(g);
    if (sweep % 50 == 0) resort(g, cells, {&sx, &sy, &sz});
    worst = 0.0;
#pragma omp parallel for reduction(max : worst) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double mx = 0, my = 0, mz = 0;
      const std::uint32_t c = cells.cell_of[i];
      for (std::uint32_t s = cells.stencil_start[c]; s < cells.stencil_start[c + 1]; ++s) {
        const std::uint32_t cc = cells.stencil[s];
        for (std::uint32_t k = cells.start[cc]; k < cells.start[cc + 1]; ++k) {
          const std::uint32_t j = cells.order[k];
          if (j == i) continue;
          const double dx = box.min_image(g.x[i] - g.x[j], 0);
          const double dy = box.min_image(g.y[i] - g.y[j], 1);
          const double dz = box.min_image(g.z[i] - g.z[j], 2);
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (r2 >= d * d) continue;
          const double r = std::sqrt(r2);
          worst = std::max(worst, d - r);
          if (r < 1e-9) {  // coincident: separate along an arbitrary but deterministic axis
            mx += (i < j ? 0.2 : -0.2) * d;
            continue;
          }
          const double push = 0.3 * (d - r) / r;
          mx += push * dx;
          my += push * dy;
          mz += push * dz;
        }
      }
      if (in.present) {
        const double dx = box.min_image(g.x[i] - in.x[0], 0);
        const double dy = box.min_image(g.y[i] - in.x[1], 1);
        const double dz = box.min_image(g.z[i] - in.x[2], 2);
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 < dI * dI) {
          const double r = std::max(std::sqrt(r2), 1e-9);
          worst = std::max(worst, dI - r);
          const double push = 1.05 * (dI - r) / r;
          mx += push * dx;
          my += push * dy;
          mz += push * dz;
        }
      }
      const double m = std::sqrt(mx * mx + my * my + mz * mz);
      const double cap = 0.25 * d;
      const double scale = m > cap ? cap / m : 1.0;
      // Heavy-ball momentum: the previous step carries on, which beats plain descent near jamming.
      sx[i] = mx * scale + beta * sx[i];
      sy[i] = my * scale + beta * sy[i];
      sz[i] = mz * scale + beta * sz[i];
    }
    if (worst < done) return true;
    move_by(g, box, sx, sy, sz);
  }
  return worst < done;
}

}  // namespace

double place_random(System& sys, std::size_t n, std::uint32_t seed, double min_distance,
                    const std::function<bool()>& stop) {
  Grains& g = sys.grains;
  const Box& box = sys.box;
  g.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto u = uniform4(seed, g.id[i], RngPurpose::Placement, 0, 0);
    g.x[i] = std::min(u[0] * box.L[0], std::nextafter(box.L[0], 0.0));
    g.y[i] = std::min(u[1] * box.L[1], std::nextafter(box.L[1], 0.0));
    g.z[i] = std::min(u[2] * box.L[2], std::nextafter(box.L[2], 0.0));
  }
  Intruder& in = sys.intruder;
  if (in.present) {
    in.id = static_cast<std::uint32_t>(n);
    const auto u = uniform4(seed, in.id, RngPurpose::Placement, 0, 0);
    for (int a = 0; a < 3; ++a) in.x[a] = std::min(u[a] * box.L[a], std::nextafter(box.L[a], 0.0));
    in.v = in.w = in.f = in.t = Vec3{};
    in.image = {0, 0, 0};
  }

  // The closest distance the relaxation can reach falls as phi nears random close packing of
  // that diameter: try the asked distance, then step down towards the core.
  // Start no higher than an effective fraction phi f^3 = 0.58, where the relaxation still
  // converges in a few hundred sweeps (it slows sharply towards random close packing, 0.64).
  double worst = 0.0;
  const double phi = sys.core_volume_fraction();
  double factor = std::min(min_distance, std::cbrt(0.58 / phi));
  factor = std::max(factor, 1.005);
  for (;;) {
    if (relax_overlaps(sys, factor, 4000, worst, stop)) break;
    const double next = 1.0 + 0.7 * (factor - 1.0);
    if (next < 1.005) {
      std::ostringstream msg;
      msg << "random placement of " << n << " grains (phi = " << sys.core_volume_fraction()
          << ") did not converge down to distance " << factor << " core: worst overlap " << worst
          << "; lower phi";
      throw InputError(msg.str());
    }
    factor = next;
  }
  const double gap = min_core_gap(sys);
  if (!(gap > 0.0))
    throw InputError("random placement left a core overlap (gap " + std::to_string(gap) + ")");
  return factor;
}

void assign_equal_speeds(System& sys, double speed, std::uint32_t seed) {
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  // Pair up grains in id order: the pair gets +u and -u. Storage order is irrelevant.
  std::vector<std::uint32_t> by_id(n);
  for (std::size_t i = 0; i < n; ++i) by_id[g.id[i]] = static_cast<std::uint32_t>(i);
  auto set = [&](std::uint32_t i, const Vec3& v) {
    g.vx[i] = v[0];
    g.vy[i] = v[1];
    g.vz[i] = v[2];
  };
  const std::size_t paired = n % 2 == 0 ? n : (n >= 3 ? n - 3 : 0);
  for (std::size_t k = 0; k < paired; k += 2) {
    const Vec3 u = random_unit(seed, static_cast<std::uint32_t>(k), RngPurpose::InitialVelocity, 0);
    set(by_id[k], {speed * u[0], speed * u[1], speed * u[2]});
    set(by_id[k + 1], {-speed * u[0], -speed * u[1], -speed * u[2]});
  }
  if (paired < n) {
    if (n - paired != 3) throw InputError("equal-speed start needs at least 2 grains");
    // Three velocities at 120 degrees in a random plane.
    const Vec3 a = random_unit(seed, static_cast<std::uint32_t>(paired), RngPurpose::InitialVelocity, 0);
    Vec3 b = random_unit(seed, static_cast<std::uint32_t>(paired + 1), RngPurpose::InitialVelocity, 0);
    const double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    for (int c = 0; c < 3; ++c) b[c] -= ab * a[c];
    const double nb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (int c = 0; c < 3; ++c) b[c] /= nb;
    for (int m = 0; m < 3; ++m) {
      const double th = 2.0 * std::numbers::pi * m / 3.0;
      const Vec3 v{speed * (std::cos(th) * a[0] + std::sin(th) * b[0]),
                   speed * (std::cos(th) * a[1] + std::sin(th) * b[1]),
                   speed * (std::cos(th) * a[2] + std::sin(th) * b[2])};
      set(by_id[paired + m], v);
    }
  }
  for (Array* w : {&g.wx, &g.wy, &g.wz}) std::fill(w->begin(), w->end(), 0.0);
  if (sys.intruder.present) sys.intruder.v = sys.intruder.w = Vec3{};
}

void assign_maxwell_spins(System& sys, double temperature, std::uint32_t seed) {
  auto gaussians = [&](std::uint32_t id) {
    const auto u = uniform4(seed, id, RngPurpose::AngularVelocity, 0, 0);
    const double r1 = std::sqrt(-2.0 * std::log(u[0])), r2 = std::sqrt(-2.0 * std::log(u[2]));
    const double t1 = 2.0 * std::numbers::pi * u[1], t2 = 2.0 * std::numbers::pi * u[3];
    return Vec3{r1 * std::cos(t1), r1 * std::sin(t1), r2 * std::cos(t2)};
  };
  Grains& g = sys.grains;
  const double s = std::sqrt(temperature / g.inertia);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Vec3 z = gaussians(g.id[i]);
    g.wx[i] = s * z[0];
    g.wy[i] = s * z[1];
    g.wz[i] = s * z[2];
  }
  Intruder& in = sys.intruder;
  if (in.present) {
    const Vec3 z = gaussians(in.id);
    const double si = std::sqrt(temperature / in.inertia);
    for (int c = 0; c < 3; ++c) in.w[c] = si * z[c];
  }
}

}  // namespace imd
