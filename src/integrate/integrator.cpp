#include "intrudermd/integrator.hpp"

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace imd {

namespace {

// Intruder drift; returns its x-displacement.
double drift_intruder(System& sys, double dt) {
  Intruder& in = sys.intruder;
  if (!in.present) return 0.0;
  const double dx = dt * in.v[0];
  for (int c = 0; c < 3; ++c) {
    in.x[c] += dt * in.v[c];
    in.image[c] += sys.box.wrap(in.x[c], c);
  }
  return dx;
}

// Box::wrap without branches (the same result bit for bit, for finite x): x wrapped into [0, L),
// the box lengths crossed added to the image count.
inline double wrap_into(double x, double L, std::int32_t& image) {
  const double n = (x >= L || x < 0.0) ? std::floor(x / L) : 0.0;
  x -= n * L;
  image += static_cast<std::int32_t>(n);
  return x >= L ? 0.0 : x;  // -tiny wrapped to L by round-off
}

}  // namespace

double drift(System& sys, double dt, int threads) {
  Grains& g = sys.grains;
  const Box& box = sys.box;
  const std::size_t n = g.size();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    g.x[i] += dt * g.vx[i];
    g.y[i] += dt * g.vy[i];
    g.z[i] += dt * g.vz[i];
    g.ix[i] += box.wrap(g.x[i], 0);
    g.iy[i] += box.wrap(g.y[i], 1);
    g.iz[i] += box.wrap(g.z[i], 2);
  }
  return drift_intruder(sys, dt);
}

double drift(System& sys, double dt, int threads, const NeighbourList& nl,
             NeighbourList::Displacement& moved) {
  Grains& g = sys.grains;
  const Box& box = sys.box;
  const Box::Image image = box.image();
  const std::size_t n = g.size();
  if (nl.x0.size() != n) {  // no build yet for these grains: ask for one
    moved = {std::numeric_limits<double>::infinity(), NeighbourList::Displacement::none};
    return drift(sys, dt, threads);
  }
  const double* __restrict x0 = nl.x0.data();
  const double* __restrict y0 = nl.y0.data();
  const double* __restrict z0 = nl.z0.data();
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  double* __restrict z = g.z.data();
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double* __restrict vz = g.vz.data();
  std::int32_t* __restrict ix = g.ix.data();
  std::int32_t* __restrict iy = g.iy.data();
  std::int32_t* __restrict iz = g.iz.data();
  const double Lx = box.L[0], Ly = box.L[1], Lz = box.L[2];
  double m2 = 0.0;
  std::size_t first_bad = NeighbourList::Displacement::none;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : m2) \
    reduction(min : first_bad)
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = wrap_into(x[i] + dt * vx[i], Lx, ix[i]);
    const double yi = wrap_into(y[i] + dt * vy[i], Ly, iy[i]);
    const double zi = wrap_into(z[i] + dt * vz[i], Lz, iz[i]);
    x[i] = xi;
    y[i] = yi;
    z[i] = zi;
    const double dx = image(xi - x0[i], 0);
    const double dy = image(yi - y0[i], 1);
    const double dz = image(zi - z0[i], 2);
    const double d2 = dx * dx + dy * dy + dz * dz;
    const std::size_t bad = d2 < 1e300 ? NeighbourList::Displacement::none : i;  // NaN or inf
    first_bad = bad < first_bad ? bad : first_bad;
    m2 = d2 > m2 ? d2 : m2;
  }
  moved.max2 = m2;
  moved.first_bad = first_bad;
  return drift_intruder(sys, dt);
}

}  // namespace imd
