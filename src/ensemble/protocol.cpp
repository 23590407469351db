#include "intrudermd/protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "intrudermd/errors.hpp"
#include "intrudermd/observables.hpp"
#include "intrudermd/preparation.hpp"
#include "intrudermd/rng.hpp"
#include "intrudermd/simulation.hpp"
#include "intrudermd/state_file.hpp"
#include "intrudermd/structure.hpp"

namespace imd {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// Largest distance between the empirical CDF of all velocity components and N(0, T).
double ks_distance(const System& sys, double T) {
  const Grains& g = sys.grains;
  const Vec3 c = grain_com_velocity(sys);
  std::vector<double> u;
  u.reserve(3 * g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    u.push_back(g.vx[i] - c[0]);
    u.push_back(g.vy[i] - c[1]);
    u.push_back(g.vz[i] - c[2]);
  }
  std::sort(u.begin(), u.end());
  const double s = std::sqrt(T / g.mass);
  double d = 0.0;
  const double n = static_cast<double>(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double F = 0.5 * std::erfc(-u[k] / (s * std::numbers::sqrt2));
    d = std::max({d, std::abs(F - k / n), std::abs(F - (k + 1) / n)});
  }
  return d;
}

double grain_msd(const System& sys, const Grains& start) {
  const Grains& g = sys.grains;
  const auto& L = sys.box.L;
  // Storage order changes with sorting: match by id.
  std::vector<std::uint32_t> at(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) at[start.id[i]] = static_cast<std::uint32_t>(i);
  double s = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::size_t j = at[g.id[i]];
    const double dx = g.x[i] + g.ix[i] * L[0] - start.x[j] - start.ix[j] * L[0];
    const double dy = g.y[i] + g.iy[i] * L[1] - start.y[j] - start.iy[j] * L[1];
    const double dz = g.z[i] + g.iz[i] * L[2] - start.z[j] - start.iz[j] * L[2];
    s += dx * dx + dy * dy + dz * dz;
  }
  return s / std::max<std::size_t>(1, g.size());
}

StepParams step_params(const Scene& s, std::uint32_t seed, int threads, bool production) {
  StepParams p;
  p.dt = s.dt;
  p.skin = s.skin;
  p.sort_every = static_cast<int>(s.sort_every);
  p.guard = static_cast<Guard>(s.guard);
  p.n_kick = static_cast<int>(s.n_kick);
  p.xi = production ? s.xi : 0.0;
  p.seed = seed;
  p.threads = threads;
  return p;
}

void fill_report(PreparationReport& r, const System& sys) {
  const BondOrder b = bond_order(sys, 1.3 * sys.grain_law.core);
  r.q6 = b.q6;
  r.solid_fraction = b.solid_fraction;
  r.temperature = grain_temperature(sys).translational;
  r.a2 = sonine_a2(sys);
  r.ks = ks_distance(sys, r.temperature);
  r.phi = sys.core_volume_fraction();
}

}  // namespace

std::uint32_t derive_seed(std::uint64_t base, std::size_t index) {
  return philox_words(static_cast<std::uint32_t>(base), static_cast<std::uint32_t>(base >> 32),
                      RngPurpose::Seed, index, 0)[0];
}

std::string preparation_key(const Scene& s, std::uint32_t seed, int threads) {
  std::ostringstream o;
  o.precision(17);
  o << "v1 box=" << s.box[0] << "," << s.box[1] << "," << s.box[2] << " N=" << s.grain_count()
    << " core=" << s.core << " shell=" << s.shell << " v0=" << s.v0 << " mass=" << s.mass
    << " k=" << s.k << " dt=" << s.dt << " skin=" << s.skin << " sort=" << s.sort_every
    << " prep=" << s.prep_duration << " speed=" << s.initial_speed
    << " place=" << s.placement_distance << " seed=" << seed << " threads=" << threads;
  return o.str();
}

System prepare(const Scene& s, std::uint32_t seed, int threads, const std::string& cache_dir,
               PreparationReport& report, const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  report.key = preparation_key(s, seed, threads);
  System sys = make_system(s);
  sys.grain_law.mu = sys.intruder_law.mu = 0.0;  // the elastic phase
  sys.external_force = 0.0;
  std::string cached;
  if (!cache_dir.empty()) {
    char name[64];
    std::snprintf(name, sizeof name, "prep-%016llx.xyz",
                  static_cast<unsigned long long>(fnv1a(report.key)));
    cached = (std::filesystem::path(cache_dir) / name).string();
    if (std::filesystem::exists(cached)) {
      const StateInfo info = read_state(cached, sys);
      const auto it = info.find("prep_key");
      if (it != info.end() && it->second == report.key) {
        report.from_cache = true;
        report.msd = std::stod(info.at("msd"));
        report.fluid = info.at("fluid") == "T";
        fill_report(report, sys);
        report.wall = seconds_since(t0);
        return sys;
      }
      // Same hash, other parameters: recompute and overwrite.
    }
  }
  place_random(sys, s.grain_count(), seed, s.placement_distance);
  assign_equal_speeds(sys, s.initial_speed, seed);
  const Grains start = sys.grains;
  Simulation sim(std::move(sys), step_params(s, seed, threads, false));
  sim.set_time_origin(-s.prep_duration);
  const std::int64_t steps = std::llround(s.prep_duration / s.dt);
  const std::int64_t chunk = std::max<std::int64_t>(1, std::llround(1.0 / s.dt));
  for (std::int64_t done = 0; done < steps; done += chunk) {
    sim.advance(std::min(chunk, steps - done));
    if (progress) progress(sim.time());
  }
  System out = sim.system();
  report.msd = grain_msd(out, start);
  report.fluid = report.msd > s.core * s.core;
  fill_report(report, out);
  if (!cached.empty()) {
    std::filesystem::create_directories(cache_dir);
    write_state(cached, out,
                {{"prep_key", report.key}, {"Time", "0"}, {"msd", std::to_string(report.msd)},
                 {"fluid", report.fluid ? "T" : "F"}});
  }
  report.wall = seconds_since(t0);
  return out;
}

SeedResult run_seed(const Scene& s, std::size_t index, const SeedOutput& out) {
  SeedResult r;
  r.index = index;
  r.seed = derive_seed(static_cast<std::uint64_t>(s.base_seed), index);
  System sys;
  if (out.init.empty()) {
    sys = prepare(s, r.seed, out.threads, out.cache, r.prep, out.progress);
  } else {
    sys = make_system(s);
    read_state(out.init, sys);
    fill_report(r.prep, sys);
  }
  // t = 0: Maxwellian spins at the current translational temperature, then friction, noise and
  // force on (MODEL.md, step 4).
  sys.grain_law.mu = s.mu;
  sys.intruder_law.mu = sys.intruder.present ? s.mu : 0.0;
  sys.external_force = sys.intruder.present ? s.force : 0.0;
  if (out.init.empty()) assign_maxwell_spins(sys, r.prep.temperature, r.seed);
  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim(std::move(sys), step_params(s, r.seed, out.threads, true));
  const System& st = sim.system();
  // Transverse displacement in the grains' centre-of-mass frame: the kicks make the grains' total
  // momentum random-walk, and the whole packing (intruder with it) drifts sideways; measured in
  // the lab frame that drift grows as t^(3/2) and swamps the intruder's own diffusion.
  const Vec3 com0 = grain_com_position(st);
  const Vec3 start = st.intruder.present ? st.intruder.unwrapped(st.box.L) : Vec3{};

  char name[64];
  std::snprintf(name, sizeof name, "seed_%03zu", index);
  const std::string stem = (std::filesystem::path(out.dir) / name).string();
  std::FILE* csv = std::fopen((stem + ".csv").c_str(), "w");
  if (!csv) throw InputError(stem + ".csv: cannot write");
  std::fprintf(csv,
               "# seed %u of scene %s; V, dy, dz: intruder velocity and displacement relative to the grains' centre of mass; "
               "units: length R1, mass m, energy u = V0/10 (= kB T), time sqrt(m R1^2/u)\n"
               "t,V_x,V_y,V_z,dy,dz,T_trans,T_rot,E_total,E_residual\n",
               r.seed, s.name.c_str());

  const std::int64_t per_row = std::llround(s.series_interval / s.dt);
  const std::int64_t total = std::llround(s.duration / s.dt);
  const std::int64_t per_snap =
      s.snapshot_interval > 0.0 ? std::max<std::int64_t>(1, std::llround(s.snapshot_interval / s.dt)) : 0;
  double vs_sum = 0.0, T_sum = 0.0, a2_sum = 0.0;
  long n_steady = 0;
  auto record = [&]() {
    const System& y = sim.system();
    SeriesRow row{};
    row.t = sim.time();
    if (y.intruder.present) {
      const Vec3 v = intruder_relative_velocity(y);
      const Vec3 p = y.intruder.unwrapped(y.box.L);
      row.vx = v[0], row.vy = v[1], row.vz = v[2];
      const Vec3 com = grain_com_position(y);
      row.dy = (p[1] - start[1]) - (com[1] - com0[1]);
      row.dz = (p[2] - start[2]) - (com[2] - com0[2]);
    }
    const GrainTemperature T = grain_temperature(y);
    row.T_trans = T.translational, row.T_rot = T.rotational;
    row.energy = sim.total_energy();
    row.residual = sim.books().residual(row.energy);
    if (!std::isfinite(row.energy))
      throw SimulationError("seed " + std::to_string(index) + ": total energy is not finite at t = " + std::to_string(row.t));
    const BooksCheck books = check_books(sim, row.energy, s.books_tolerance);
    r.books.add(books);
    std::fprintf(csv, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.12g,%.6g\n", row.t, row.vx, row.vy,
                 row.vz, row.dy, row.dz, row.T_trans, row.T_rot, row.energy, row.residual);
    std::fflush(csv);
    enforce_books(sim, books, "seed " + std::to_string(index));
    if (row.t >= s.steady_start - 1e-9) {
      vs_sum += row.vx;
      T_sum += row.T_trans;
      a2_sum += sonine_a2(y);
      ++n_steady;
    }
    r.rows.push_back(row);
  };
  try {
    record();
    for (std::int64_t done = 0; done < total;) {
      const std::int64_t chunk = std::min(per_row, total - done);
      sim.advance(chunk);
      done += chunk;
      record();
      if (per_snap > 0 && done % per_snap == 0) {
        char snap[96];
        std::snprintf(snap, sizeof snap, "%s_t%010.3f.xyz", stem.c_str(), sim.time());
        write_state(snap, sim.system(), {{"Time", std::to_string(sim.time())}, {"seed", std::to_string(r.seed)}});
      }
      if (out.progress) out.progress(sim.time());
    }
  } catch (...) {
    std::fclose(csv);
    // Keep what the failing run reached, for diagnosis.
    write_state(stem + "_failed.xyz", sim.system(), {{"Time", std::to_string(sim.time())}});
    throw;
  }
  std::fclose(csv);
  r.wall = seconds_since(t0);
  r.particle_steps = static_cast<double>(total) * (st.grains.size() + (st.intruder.present ? 1 : 0));
  r.guard = sim.guard_stats();
  r.timers = sim.timers();
  r.builds = sim.neighbours().builds;
  r.dangerous = sim.neighbours().dangerous;
  r.vs = n_steady ? vs_sum / n_steady : 0.0;
  r.T_s = n_steady ? T_sum / n_steady : 0.0;
  r.a2 = n_steady ? a2_sum / n_steady : 0.0;

  write_state(stem + "_final.xyz", sim.system(), {{"Time", std::to_string(sim.time())}, {"seed", std::to_string(r.seed)}});
  // The velocity field around the intruder (the paper's Fig. 1), lab frame.
  if (st.intruder.present && s.field_radius > 0.0) {
    std::FILE* f = std::fopen((stem + "_field.csv").c_str(), "w");
    if (f) {
      std::fprintf(f, "# grains within %.3g of the intruder at t = %.3f, lab frame; aligned: angle with +x < 0.2 pi\n"
                      "id,rx,ry,rz,vx,vy,vz,aligned\n", s.field_radius, sim.time());
      const Grains& g = st.grains;
      for (std::size_t i = 0; i < g.size(); ++i) {
        const double rx = st.box.min_image(g.x[i] - st.intruder.x[0], 0);
        const double ry = st.box.min_image(g.y[i] - st.intruder.x[1], 1);
        const double rz = st.box.min_image(g.z[i] - st.intruder.x[2], 2);
        if (rx * rx + ry * ry + rz * rz > s.field_radius * s.field_radius) continue;
        const double v = std::sqrt(g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
        const bool aligned = v > 0.0 && g.vx[i] / v > std::cos(0.2 * std::numbers::pi);
        std::fprintf(f, "%u,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", g.id[i], rx, ry, rz, g.vx[i], g.vy[i],
                     g.vz[i], aligned ? 1 : 0);
      }
      std::fclose(f);
    }
  }
  return r;
}

}  // namespace imd
