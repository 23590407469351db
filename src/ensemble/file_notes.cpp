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

Json run_file_notes(const Scene& s, const std::vector<SeedResult>& results) {
  Json series_seeds = Json::object(), fields = Json::object();
  for (const SeedResult& r : results) {
    series_seeds[std::filesystem::path(seed_path("", r.index, ".csv")).filename().string()] = r.seed;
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
  return notes;
}

}  // namespace imd
