// Saving and restoring a Simulation bit for bit. The force sums run in list and storage order,
// so a restart that rebuilt the list at another moment would differ by round-off, which the
// dynamics amplifies to O(1) within thousands of steps: the list is saved as it was built.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "intrudermd/engine/simulation.hpp"

namespace imd {

void save(ByteWriter& out, const Grains& g) {
  for (const Array* a :
       {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx, &g.fy, &g.fz, &g.tx, &g.ty, &g.tz})
    out.put(*a);
  out.put(g.ix), out.put(g.iy), out.put(g.iz), out.put(g.id);
  out.put(g.mass), out.put(g.inertia);
}

void load(ByteReader& in, Grains& g) {
  for (Array* a :
       {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx, &g.fy, &g.fz, &g.tx, &g.ty, &g.tz})
    in.get(*a);
  in.get(g.ix), in.get(g.iy), in.get(g.iz), in.get(g.id);
  in.get(g.mass), in.get(g.inertia);
  const std::size_t n = g.x.size();
  for (std::size_t m : {g.y.size(), g.tz.size(), g.ix.size(), g.iz.size(), g.id.size()})
    if (m != n) in.fail("grain arrays of different lengths");
}

namespace {

// The parameters that change the trajectory must be those the state ran with.
void check_params(const ByteReader& in, const StepParams& saved, const StepParams& p, int threads) {
  std::ostringstream why;
  why.precision(17);
  auto differ = [&](const char* name, auto a, auto b) {
    if (a != b)
      why << (why.tellp() > 0 ? ", " : "") << name << " " << a << " (checkpoint) vs " << b << " (now)";
  };
  differ("dt", saved.dt, p.dt);
  differ("guard", static_cast<int>(saved.guard), static_cast<int>(p.guard));
  differ("gap_fraction", saved.gap_fraction, p.gap_fraction);
  differ("omega_dt", saved.omega_dt, p.omega_dt);
  differ("entry_fraction", saved.entry_fraction, p.entry_fraction);
  differ("max_substeps", saved.max_substeps, p.max_substeps);
  differ("n_kick", saved.n_kick, p.n_kick);
  differ("xi", saved.xi, p.xi);
  differ("skin", saved.skin, p.skin);
  differ("sort_every", saved.sort_every, p.sort_every);
  differ("seed", saved.seed, p.seed);
  differ("books", saved.books, p.books);
  differ("threads", saved.threads, threads);
  if (why.tellp() > 0)
    in.fail("it was made with other step parameters: " + why.str() +
            "; a bit-identical continuation needs the same ones (the same scene and --threads)");
}

}  // namespace

void NeighbourList::save(ByteWriter& out) const {
  out.put(skin), out.put(sort_every);
  out.put(offset), out.put(cross_offset), out.put(list), out.put(intruder);
  out.put(import_threads), out.put(import_offset), out.put(import_owner), out.put(import_list);
  out.put(x0), out.put(y0), out.put(z0), out.put(intruder_x0);
  out.put(builds), out.put(dangerous), out.put(sorts), out.put(checked_max2_);
}

void NeighbourList::load(ByteReader& in) {
  in.get(skin), in.get(sort_every);
  in.get(offset), in.get(cross_offset), in.get(list), in.get(intruder);
  in.get(import_threads), in.get(import_offset), in.get(import_owner), in.get(import_list);
  const bool imports_ok =
      import_threads >= 0 && import_owner.size() == import_list.size() &&
      (import_threads == 0 ? import_offset.empty()
                           : import_offset.size() == static_cast<std::size_t>(import_threads) + 1 &&
                                 import_offset.back() == import_owner.size());
  if (!imports_ok) in.fail("the neighbour list's thread imports do not match their offsets");
  if (offset.empty() || offset.front() != 0 || cross_offset.size() != offset.size() ||
      cross_offset.front() != offset.back() || cross_offset.back() != list.size() ||
      !std::is_sorted(offset.begin(), offset.end()) ||
      !std::is_sorted(cross_offset.begin(), cross_offset.end()))
    in.fail("the neighbour list's row offsets do not match its length");
  owner.resize(list.size());
  fill_owner({0, offset.size() - 1});
  in.get(x0), in.get(y0), in.get(z0), in.get(intruder_x0);
  in.get(builds), in.get(dangerous), in.get(sorts), in.get(checked_max2_);
}

void Simulation::save(ByteWriter& out) const {
  StepParams p = p_;
  p.threads = threads_;
  out.put(p);
  out.put(sys_.box), out.put(sys_.intruder), out.put(sys_.grain_law), out.put(sys_.intruder_law);
  out.put(sys_.external_force);
  imd::save(out, sys_.grains);
  nl_.save(out);
  // The frictional forces of the last evaluation: the next half kick books their work.
  out.put(buf_.ffx), out.put(buf_.ffy), out.put(buf_.ffz), out.put(buf_.intruder_ff);
  out.put(tally_), out.put(books_), out.put(timers_), out.put(guard_stats_);
  out.put(vmax2_), out.put(step_), out.put(time_origin_);
}

Simulation Simulation::restore(ByteReader& in, const StepParams& p) {
  Simulation sim;
  const auto saved = in.get<StepParams>();
  const int threads = p.threads > 0 ? p.threads : omp_get_max_threads();
  check_params(in, saved, p, threads);
  sim.p_ = p;
  sim.threads_ = threads;
  in.get(sim.sys_.box), in.get(sim.sys_.intruder), in.get(sim.sys_.grain_law), in.get(sim.sys_.intruder_law);
  in.get(sim.sys_.external_force);
  imd::load(in, sim.sys_.grains);
  sim.nl_.load(in);
  sim.buf_.resize(threads, sim.sys_.grains.size());
  in.get(sim.buf_.ffx), in.get(sim.buf_.ffy), in.get(sim.buf_.ffz), in.get(sim.buf_.intruder_ff);
  in.get(sim.tally_), in.get(sim.books_), in.get(sim.timers_), in.get(sim.guard_stats_);
  in.get(sim.vmax2_), in.get(sim.step_), in.get(sim.time_origin_);
  if (sim.nl_.offset.size() != sim.sys_.grains.size() + 1 || sim.nl_.x0.size() != sim.sys_.grains.size())
    in.fail("neighbour list does not match the grains");
  sim.features_ = features_of(sim.sys_, sim.p_);
  sim.pruned_.skin = p.prune_skin;  // pruned at the first step: any valid pruning gives the same bits
  return sim;
}

}  // namespace imd
