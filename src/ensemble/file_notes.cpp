#include "intrudermd/ensemble/file_notes.hpp"

#include <filesystem>

#include "intrudermd/ensemble/structure_ensemble.hpp"

namespace imd {

Json run_units() {
  return {{"length", "R1, the grain radius"},
          {"mass", "m, the grain mass"},
          {"energy", "u = V0/10 (= kB T)"},
          {"time", "sqrt(m R1^2 / u)"}};
}

namespace {

// What the cloud's tables hold (docs/design/cloud.md).
Json cloud_notes(const Scene& s) {
  return {
      {"rows", "one per method and grid cell (x, r: the cell's centre)"},
      {"frame",
       "x: axial distance from the intruder along the force (minimum image, + ahead); r: distance from the "
       "force axis through the intruder; velocities relative to the grains' centre of mass, components "
       "along e_x and e_r"},
      {"window", {s.steady_start, s.duration}},
      {"interval", s.cloud_interval},
      {"grid",
       {{"x", {-s.cloud_behind, s.cloud_ahead}},
        {"r", {0.0, s.cloud_radius}},
        {"dx", s.cloud_dx},
        {"dr", s.cloud_dr}}},
      {"method",
       {{"bins", "each grain (each point of a contact's segment) counted in the cell that holds it"},
        {"gaussian",
         "each grain spread over the cells with the shares of a 3D Gaussian of width w centred on it"},
        {"w", s.cloud_width}}},
      {"samples", "samples of the state averaged (every interval from the window's start)"},
      {"grains", "mean (weighted) count of grains in the cell per sample"},
      {"n, phi", "number density and core packing fraction"},
      {"u_x, u_r", "mean grain velocity (momentum over mass)"},
      {"T", "granular temperature m <|v - u|^2> / 3 about the cell's mean velocity"},
      {"contact_fraction", "fraction of the cell's grains touching a grain or the intruder"},
      {"s_ab_kin, s_ab_con",
       "stress components xx, rr, tt (theta-theta), xr, positive in compression: kinetic sum m (v - u)_a "
       "(v - u)_b and contact sum f_ij,a r_ij,b spread along each touching pair's branch vector, per unit "
       "volume"}};
}

}  // namespace

Json run_file_notes(const Scene& s, const std::vector<SeedResult>& results) {
  Json series_seeds = Json::object(), fields = Json::object(), clouds = Json::object();
  for (const SeedResult& r : results) {
    series_seeds[std::filesystem::path(seed_path("", r.index, ".csv")).filename().string()] = r.seed;
    if (r.cloud.written)
      clouds[std::filesystem::path(seed_path("", r.index, "_cloud.csv")).filename().string()] = {
          {"seed", r.seed}, {"samples", r.cloud.samples}};
    if (!r.field.written) continue;
    const Vec3& c = r.field.lab_com_velocity;
    fields[std::filesystem::path(seed_path("", r.index, "_field.csv")).filename().string()] = {
        {"seed", r.seed}, {"t", r.field.t}, {"lab_com_velocity", {c[0], c[1], c[2]}}};
  }
  Json notes = {
      {"seed_NNN.csv",
       {{"rows", "one per output.series_interval from t = 0, written as the run goes"},
        {"frame",
         "V_x, V_y, V_z, dy, dz: the intruder's velocity and transverse displacement (unwrapped, since t = "
         "0) "
         "relative to the grains' centre of mass"},
        {"seeds", series_seeds}}},
      {"ensemble.csv",
       {{"rows", "one per series time that every seed has"},
        {"statistics", "mean and standard error over the seeds (empty where one seed leaves it unknown)"},
        {"frame", "V in the grains' centre-of-mass frame"},
        {"d_rms", "<dy^2 + dz^2>^(1/2) over seeds (unwrapped, since t = 0); its error from the delta method"},
        {"seeds", results.size()}}},
      {"seeds.csv",
       {{"rows", "one per seed"},
        {"steady_window", {s.steady_start, s.duration}},
        {"V_s, T_s, a2", "time averages over the steady window"},
        {"prep_*", "the t = 0 state, at the end of the preparation"}}}};
  if (!fields.empty())
    notes["seed_NNN_field.csv"] = {
        {"rows", "the grains within radius of the intruder at the end of the run"},
        {"radius", s.field_radius},
        {"frame",
         "rx, ry, rz: minimum-image position relative to the intruder; vx, vy, vz: velocity in the grains' "
         "centre-of-mass frame (lab velocity minus lab_com_velocity)"},
        {"aligned", "1 where the velocity is within 0.2 pi of +x"},
        {"files", fields}};
  add_structure_file_notes(notes, s, results);
  if (!clouds.empty()) {
    const Json cloud = cloud_notes(s);
    notes["seed_NNN_cloud.csv"] = cloud;
    notes["seed_NNN_cloud.csv"]["files"] = clouds;
    notes["ensemble_cloud.csv"] = cloud;
    notes["ensemble_cloud.csv"]["statistics"] =
        "each field's mean over the seeds that know it (seeds: those whose cell saw a grain) and its "
        "standard "
        "error over them (empty for one seed)";
    notes["ensemble_cloud.csv"]["seeds"] = clouds.size();
  }
  return notes;
}

}  // namespace imd
