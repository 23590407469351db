#include "intrudermd/io/seed_outputs.hpp"

#include <cmath>
#include <exception>
#include <numbers>

#include "intrudermd/io/output_file.hpp"
#include "intrudermd/io/state_file.hpp"

namespace imd {

SeedTrajectory SeedTrajectory::create(const std::string& path, std::int64_t every, std::uint32_t seed) {
  SeedTrajectory t;
  t.every_ = every;
  t.seed_ = seed;
  if (every > 0) t.file_.emplace(Trajectory::create(path));
  return t;
}

SeedTrajectory SeedTrajectory::resume(const std::string& path, std::int64_t every, std::uint32_t seed,
                                      std::int64_t step, std::string& note) {
  SeedTrajectory t;
  t.every_ = every;
  t.seed_ = seed;
  // The frames of steps 0, every, 2 every, ... up to `step`.
  if (every > 0)
    t.file_.emplace(Trajectory::resume(path, step, static_cast<std::size_t>(step / every) + 1, note));
  return t;
}

std::int64_t SeedTrajectory::steps_to_frame(std::int64_t step, std::int64_t otherwise) const {
  return every_ > 0 ? every_ - step % every_ : otherwise;
}

void SeedTrajectory::record(const System& sys, double t, std::int64_t step) {
  if (file_ && step % every_ == 0) file_->write(sys, t, step, {{"seed", std::to_string(seed_)}});
}

void SeedTrajectory::close() {
  if (file_) file_->close();
}

void write_final_state(const std::string& path, const System& sys, double t, std::uint32_t seed) {
  write_state(path, sys, {{"Time", exact_number(t)}, {"seed", std::to_string(seed)}});
}

void write_failed_state(const std::string& path, const System& sys, double t) noexcept {
  try {
    write_state(path, sys, {{"Time", exact_number(t)}});
  } catch (const std::exception&) {}
}

void write_field_file(const std::string& path, const System& sys, double radius, const Vec3& com_velocity) {
  const Vec3& c = com_velocity;
  // The header is the first line; the time, the radius and the lab COM velocity subtracted go to
  // run.json through the seed's result.
  std::string text = "id,rx,ry,rz,vx,vy,vz,aligned\n";
  const Grains& g = sys.grains;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double rx = sys.box.min_image(g.x[i] - sys.intruder.x[0], 0);
    const double ry = sys.box.min_image(g.y[i] - sys.intruder.x[1], 1);
    const double rz = sys.box.min_image(g.z[i] - sys.intruder.x[2], 2);
    if (rx * rx + ry * ry + rz * rz > radius * radius) continue;
    const double ux = g.vx[i] - c[0], uy = g.vy[i] - c[1], uz = g.vz[i] - c[2];
    const double v = std::sqrt(ux * ux + uy * uy + uz * uz);
    const bool aligned = v > 0.0 && ux / v > std::cos(0.2 * std::numbers::pi);
    text += format_text("%u,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", g.id[i], rx, ry, rz, ux, uy, uz,
                        aligned ? 1 : 0);
  }
  write_file_atomically(path, text);
}

void save_report(ByteWriter& w, const PreparationReport& r) {
  w.put(r.from_cache), w.put(r.key), w.put(r.temperature), w.put(r.a2), w.put(r.ks), w.put(r.msd);
  w.put(r.fluid), w.put(r.q6), w.put(r.solid_fraction), w.put(r.phi), w.put(r.wall);
}

void load_report(ByteReader& in, PreparationReport& r) {
  in.get(r.from_cache), in.get(r.key), in.get(r.temperature), in.get(r.a2), in.get(r.ks), in.get(r.msd);
  in.get(r.fluid), in.get(r.q6), in.get(r.solid_fraction), in.get(r.phi), in.get(r.wall);
}

void write_seed_result(const std::string& path, const SeedResult& r) {
  ByteWriter w;
  w.put<std::uint64_t>(r.index), w.put(r.seed);
  save_report(w, r.prep);
  w.put(r.rows);
  w.put(r.vs), w.put(r.T_s), w.put(r.a2), w.put(r.wall), w.put(r.particle_steps);
  w.put(r.builds), w.put(r.dangerous), w.put(r.guard), w.put(r.timers), w.put(r.books);
  w.put(r.field.written), w.put(r.field.t), w.put(r.field.radius), w.put(r.field.lab_com_velocity);
  if (r.cloud.written) w.put(r.cloud.samples), w.put(r.cloud.sum);
  write_file_atomically(path, checkpoint_header("seed-result", w.bytes()) + w.bytes());
}

SeedResult read_seed_result(const std::string& path) {
  ByteReader in = read_checkpoint(path, "seed-result");
  SeedResult r;
  r.index = in.get<std::uint64_t>();
  in.get(r.seed);
  load_report(in, r.prep);
  in.get(r.rows);
  in.get(r.vs), in.get(r.T_s), in.get(r.a2), in.get(r.wall), in.get(r.particle_steps);
  in.get(r.builds), in.get(r.dangerous), in.get(r.guard), in.get(r.timers), in.get(r.books);
  // A result of an earlier version ends here (its field files carry their time in a first line).
  if (!in.done())
    in.get(r.field.written), in.get(r.field.t), in.get(r.field.radius), in.get(r.field.lab_com_velocity);
  // The cloud's sums follow when the scene sampled them.
  if (!in.done()) {
    r.cloud.written = true;
    in.get(r.cloud.samples), in.get(r.cloud.sum);
  }
  if (!in.done()) in.fail("trailing bytes");
  return r;
}

}  // namespace imd
