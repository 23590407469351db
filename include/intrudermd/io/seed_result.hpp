#pragma once
// What one seed of a scene yields: the report on its t = 0 state, its time series and its
// steady-state averages and costs (run_seed returns it; seed_NNN.result stores it bit-exact for a
// later merge; the ensemble and the sweep read it).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "intrudermd/engine/books_check.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/base/timers.hpp"

namespace imd {

struct PreparationReport {
  bool from_cache = false;
  std::string key;           // the parameters the cached state is keyed by
  double temperature = 0.0;  // translational grain temperature at t = 0
  double a2 = 0.0;           // Sonine coefficient at t = 0
  double ks = 0.0;           // Kolmogorov-Smirnov distance of velocity components from N(0, T)
  double msd = 0.0;          // grains' mean-square displacement over the elastic phase
  bool fluid = true;         // msd above one core diameter squared
  double q6 = 0.0;           // global bond order (neighbours within 1.3 R1): amorphous ~0.02, fcc 0.57
  double solid_fraction = 0.0;
  double phi = 0.0;
  double wall = 0.0;
};

// One row of a seed's time series.
struct SeriesRow {
  double t;
  double vx, vy, vz;      // intruder velocity in the grains' centre-of-mass frame
  double dy, dz;          // unwrapped transverse displacement of the intruder since t = 0
  double T_trans, T_rot;  // grain temperatures (COM frame)
  double energy;          // total energy
  double residual;        // energy books: E - (E0 + W_F + Q_noise - D)
};

// What run.json says of a seed's field file (seed_NNN_field.csv): when it was taken and the lab
// velocity of the grains' centre of mass that was subtracted from its velocities.
struct FieldRecord {
  bool written = false;
  double t = 0.0, radius = 0.0;
  Vec3 lab_com_velocity{};
};

// The cloud around the intruder (seed_NNN_cloud.csv): the sums over the steady window's samples,
// [method][quantity][cell] on the grid the scene's [cloud] keys give (CloudSums, cloud_fields.hpp).
struct CloudRecord {
  bool written = false;
  std::int64_t samples = 0;
  std::vector<double> sum;
};

struct SeedResult {
  std::size_t index = 0;
  std::uint32_t seed = 0;
  PreparationReport prep;
  std::vector<SeriesRow> rows;
  double vs = 0.0;    // time average of V_x over the steady window
  double T_s = 0.0;   // time average of the grain temperature over the steady window
  double a2 = 0.0;    // Sonine a2 averaged over the steady window's rows
  double wall = 0.0;  // seconds for this seed (production only)
  double particle_steps = 0.0;
  std::int64_t builds = 0, dangerous = 0;
  GuardStats guard;
  BooksRecord books;   // the energy books' worst and final residual
  PhaseTimers timers;  // wall seconds per phase of the production steps
  FieldRecord field;   // the field file's time and frame (not written: none, or a result of an older version)
  CloudRecord cloud;   // the cloud's sums (not written: cloud.interval = 0)
};

}  // namespace imd
