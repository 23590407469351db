#include "intrudermd/io/scene.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>
#include <variant>

#include <toml++/toml.h>

#include "intrudermd/base/errors.hpp"

namespace imd {

namespace {

// One key of the scene: where it lives, its type (by member pointer), its range and its meaning.
struct Key {
  const char* section;
  const char* name;
  std::variant<double Scene::*, std::int64_t Scene::*, std::array<double, 3> Scene::*> member;
  double lo, hi;  // allowed closed range (for vectors: of each component)
  const char* doc;
};

const std::vector<Key>& keys() {
  static const std::vector<Key> table = {
      {"box", "lengths", &Scene::box, 1.0, 1e4, "box edges Lx, Ly, Lz (units of R1); force along +x"},
      {"grains", "phi", &Scene::phi, 0.0, 0.55, "core volume fraction, intruder included (0: use count)"},
      {"grains", "count", &Scene::count, 0, 1e8, "grain count N (0: from phi); give phi or count, not both"},
      {"grains", "core", &Scene::core, 1e-3, 1e3, "hard-core diameter R1"},
      {"grains", "shell", &Scene::shell, 1e-3, 1e3, "shell diameter R2 (> R1)"},
      {"grains", "v0", &Scene::v0, 1e-6, 1e6, "potential amplitude V0"},
      {"grains", "mass", &Scene::mass, 1e-6, 1e6, "grain mass m (inertia m R1^2/10)"},
      {"intruder", "k", &Scene::k, 0.0, 50.0, "intruder diameter in units of R1 (0: no intruder; else >= 1)"},
      {"drive", "force", &Scene::force, -1e6, 1e6, "constant force F on the intruder along +x"},
      {"drive", "mu", &Scene::mu, 0.0, 1.0, "friction coefficient (0: frictionless, no rotation)"},
      {"drive", "xi", &Scene::xi, 0.0, 100.0, "noise strength, Gamma = 12 xi^2 (0: no noise)"},
      {"drive", "n_kick", &Scene::n_kick, 1, 1e9, "steps between noise kicks"},
      {"integration", "dt", &Scene::dt, 1e-7, 0.01, "time step"},
      {"integration", "skin", &Scene::skin, 0.01, 5.0, "Verlet skin"},
      {"integration", "prune_skin", &Scene::prune_skin, 0.0, 5.0,
       "inner skin of the pruned pair list the force loop walks, re-picked from the Verlet list whenever "
       "grains may have moved half of it (0: the Verlet list itself); below integration.skin; changes the "
       "cost, not the trajectory"},
      {"integration", "sort_every", &Scene::sort_every, 0, 1e6,
       "re-sort storage by cell every this many list builds (0: never)"},
      {"integration", "guard", &Scene::guard, 0, 2,
       "collision guard: 0 none (core crossing only), 1 stop when a contact is too fast for dt, 2 sub-step "
       "such contacts"},
      {"integration", "books", &Scene::books, 0, 1,
       "energy books: 1 kept every step of the run (friction's exact work, the guard's ledger) and "
       "checked; 0 off, no residual and no check: a step skips the per-particle frictional forces and the "
       "ledger's pass, the same trajectory for less work (the preparation never keeps them)"},
      {"integration", "books_tolerance", &Scene::books_tolerance, 0.0, 1.0,
       "energy books: stop when abs(E - (E0 + W_F + Q - D)) > c (dt/0.0005)^2 S + the guard's share, S = "
       "abs(E0) + abs(W_F) + Q + D (docs/design/books.md; 0: no check)"},
      {"preparation", "duration", &Scene::prep_duration, 0.0, 1e6,
       "elastic relaxation time before t = 0 (paper: 50)"},
      {"preparation", "initial_speed", &Scene::initial_speed, 0.0, 100.0,
       "equal initial grain speed (T = m v^2/3)"},
      {"preparation", "placement_distance", &Scene::placement_distance, 1.0, 2.0,
       "closest start distance in units of the pair's core (lowered automatically where phi cannot reach "
       "it)"},
      {"run", "duration", &Scene::duration, 0.0, 1e7, "run length after t = 0"},
      {"run", "steady_start", &Scene::steady_start, 0.0, 1e7, "start of the steady-state averaging window"},
      {"output", "series_interval", &Scene::series_interval, 1e-6, 1e6,
       "time between rows of the time series"},
      {"output", "snapshot_interval", &Scene::snapshot_interval, 0.0, 1e7,
       "time between extended-XYZ snapshots (0: final state only)"},
      {"output", "field_radius", &Scene::field_radius, 0.0, 1e3,
       "radius of the velocity field written around the intruder"},
      {"seeds", "count", &Scene::seeds, 1, 100000, "independent runs in the ensemble"},
      {"seeds", "base", &Scene::base_seed, 0, 4294967295.0,
       "base seed; run i uses a seed derived from (base, i)"},
      {"structure", "msd_interval", &Scene::msd_interval, 0.0, 1e7,
       "time between linear samples of the grains' mean-square displacement, alpha2 and F_s(2 pi / R1) "
       "in their centre-of-mass frame, seed_NNN_msd.csv (0: off); a whole number of time steps"},
      {"structure", "msd_per_decade", &Scene::msd_per_decade, 0, 1000,
       "log-spaced MSD samples per decade of time from one time step up to structure.msd_interval (0: "
       "the linear samples only)"},
      {"structure", "crystal_interval", &Scene::crystal_interval, 0.0, 1e7,
       "time between rows of the bond order (Steinhardt Q6, ten Wolde solid fraction; bonds below 1.3 "
       "R1), seed_NNN_crystal.csv, from t = 0 (0: off); a whole number of time steps"},
      {"cloud", "interval", &Scene::cloud_interval, 0.0, 1e7,
       "time between samples of the co-moving fields around the intruder over the steady window, a whole "
       "number of time steps (0: not sampled, no cost; docs/design/cloud.md)"},
      {"cloud", "behind", &Scene::cloud_behind, 0.0, 5e3,
       "the fields' axial range behind the intruder (at most half the box length)"},
      {"cloud", "ahead", &Scene::cloud_ahead, 0.0, 5e3,
       "the fields' axial range ahead of the intruder (at most half the box length)"},
      {"cloud", "radius", &Scene::cloud_radius, 0.01, 5e3,
       "the fields' radial range about the force axis (at most half the smaller transverse edge)"},
      {"cloud", "dx", &Scene::cloud_dx, 0.01, 1e3,
       "axial bin width (the range holds the nearest whole number)"},
      {"cloud", "dr", &Scene::cloud_dr, 0.01, 1e3, "radial bin width (likewise)"},
      {"cloud", "width", &Scene::cloud_width, 0.0, 100.0,
       "width w of the Gaussian kernel the fields are also coarse-grained with (0: bins only)"},
  };
  return table;
}

// Shortest text that reads back as the same double, always with a decimal point (TOML float).
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string t(buf, r.ptr);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

std::string where(const Scene& s, const Key& k) { return s.source + ": " + k.section + "." + k.name; }

std::string range_text(const Key& k) {
  std::ostringstream o;
  o << "[" << k.lo << ", " << k.hi << "]";
  return o.str();
}

void check_range(const Scene& s, const Key& k, double v) {
  if (!(v >= k.lo && v <= k.hi)) {
    std::ostringstream o;
    o << where(s, k) << " = " << v << " is out of range; allowed " << range_text(k);
    throw InputError(o.str());
  }
}

double as_real(const Scene& s, const Key& k, const toml::node& n) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto v = n.value_exact<std::int64_t>()) return static_cast<double>(*v);
  throw InputError(where(s, k) + " must be a number");
}

void assign(Scene& s, const Key& k, const toml::node& n) {
  std::visit(
      [&](auto member) {
        using T = std::remove_cvref_t<decltype(s.*member)>;
        if constexpr (std::is_same_v<T, double>) {
          const double v = as_real(s, k, n);
          check_range(s, k, v);
          s.*member = v;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          auto v = n.value_exact<std::int64_t>();
          // A switch (range [0, 1]) also takes true / false.
          if (const auto b = n.value_exact<bool>(); b && k.lo == 0.0 && k.hi == 1.0) v = *b ? 1 : 0;
          if (!v) throw InputError(where(s, k) + " must be an integer; allowed " + range_text(k));
          check_range(s, k, static_cast<double>(*v));
          s.*member = *v;
        } else {
          const toml::array* a = n.as_array();
          if (!a || a->size() != 3)
            throw InputError(where(s, k) + " must be an array of 3 numbers, each in " + range_text(k));
          for (std::size_t c = 0; c < 3; ++c) {
            const double v = as_real(s, k, *a->get(c));
            check_range(s, k, v);
            (s.*member)[c] = v;
          }
        }
      },
      k.member);
}

const Key* find_key(const std::string& section, const std::string& name) {
  for (const Key& k : keys())
    if (section == k.section && name == k.name) return &k;
  return nullptr;
}

std::string known_keys(const std::string& section) {
  std::string out;
  for (const Key& k : keys())
    if (section.empty() || section == k.section)
      out += (out.empty() ? "" : ", ") + std::string(k.section) + "." + k.name;
  return out;
}

void read_table(Scene& s, const toml::table& root) {
  for (const auto& [sec, node] : root) {
    const std::string section(sec.str());
    if (section == "name") {
      auto v = node.value_exact<std::string>();
      if (!v) throw InputError(s.source + ": name must be a string");
      s.name = *v;
      continue;
    }
    const toml::table* t = node.as_table();
    if (!t)
      throw InputError(s.source + ": unknown top-level key '" + section +
                       "'; sections are box, grains, intruder, drive, integration, preparation, run, output, "
                       "seeds, structure (and name)");
    bool any = false;
    for (const Key& k : keys()) any = any || section == k.section;
    if (!any)
      throw InputError(
          s.source + ": unknown section [" + section +
          "]; sections are box, grains, intruder, drive, integration, preparation, run, output, seeds, "
          "structure, cloud");
    for (const auto& [name, value] : *t) {
      const Key* k = find_key(section, std::string(name.str()));
      if (!k)
        throw InputError(s.source + ": unknown key " + section + "." + std::string(name.str()) +
                         "; known in [" + section + "]: " + known_keys(section));
      assign(s, *k, value);
    }
  }
}

// The [cloud] keys across each other and the box, when the fields are sampled.
void validate_cloud(const Scene& s) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw InputError(s.source + ": " + key + " " + why);
  };
  const double steps = s.cloud_interval / s.dt;
  if (steps < 0.5 || std::abs(steps - std::round(steps)) > 1e-6 * steps)
    fail("cloud.interval",
         "must be 0 (off) or a whole number of time steps (integration.dt = " + shortest(s.dt) + ")");
  if (s.k <= 0.0) fail("cloud.interval", "needs an intruder (intruder.k >= 1): the fields are in its frame");
  const double half_x = 0.5 * s.box[0], half_t = 0.5 * std::min(s.box[1], s.box[2]);
  if (s.cloud_behind > half_x)
    fail("cloud.behind",
         "= " + shortest(s.cloud_behind) + " must be in [0, " + shortest(half_x) + "] (half box.lengths x)");
  if (s.cloud_ahead > half_x)
    fail("cloud.ahead",
         "= " + shortest(s.cloud_ahead) + " must be in [0, " + shortest(half_x) + "] (half box.lengths x)");
  if (!(s.cloud_behind + s.cloud_ahead > 0.0)) fail("cloud.ahead", "plus cloud.behind must be above 0");
  if (s.cloud_radius > half_t)
    fail("cloud.radius", "= " + shortest(s.cloud_radius) + " must be in [0.01, " + shortest(half_t) +
                             "] (half the smaller transverse edge)");
  if (s.cloud_dx > s.cloud_behind + s.cloud_ahead)
    fail("cloud.dx",
         "must be at most cloud.behind + cloud.ahead (" + shortest(s.cloud_behind + s.cloud_ahead) + ")");
  if (s.cloud_dr > s.cloud_radius)
    fail("cloud.dr", "must be at most cloud.radius (" + shortest(s.cloud_radius) + ")");
  const double cells =
      std::round((s.cloud_behind + s.cloud_ahead) / s.cloud_dx) * std::round(s.cloud_radius / s.cloud_dr);
  if (cells > 1e6)
    fail("cloud.dx", "and cloud.dr give " + shortest(cells) + " cells, above the limit of 1e6");
}

}  // namespace

std::size_t Scene::grain_count() const {
  if (count > 0) return static_cast<std::size_t>(count);
  const double vol = box[0] * box[1] * box[2];
  const double vi = k > 0.0 ? std::numbers::pi / 6.0 * k * k * k * core * core * core : 0.0;
  const double vg = std::numbers::pi / 6.0 * core * core * core;
  const double n = (phi * vol - vi) / vg;
  return n > 0.0 ? static_cast<std::size_t>(std::lround(n)) : 0;
}

double Scene::actual_phi() const {
  const double vol = box[0] * box[1] * box[2];
  const double vi = k > 0.0 ? std::numbers::pi / 6.0 * k * k * k * core * core * core : 0.0;
  const double vg = std::numbers::pi / 6.0 * core * core * core;
  return (grain_count() * vg + vi) / vol;
}

Scene parse_scene(const std::string& text, const std::string& source) {
  Scene s;
  s.source = source;
  try {
    const toml::table root = toml::parse(std::string_view(text), std::string_view(source));
    read_table(s, root);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": malformed TOML: " << e.description();
    throw InputError(o.str());
  }
  validate(s);
  return s;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  Scene s = parse_scene(ss.str(), path);
  if (s.name == "default") {
    const auto slash = path.find_last_of('/');
    std::string stem = path.substr(slash == std::string::npos ? 0 : slash + 1);
    if (const auto dot = stem.rfind('.'); dot != std::string::npos) stem.resize(dot);
    s.name = stem;
  }
  return s;
}

void apply_override(Scene& s, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw InputError("--set " + assignment + ": expected section.key=value (keys: " + known_keys("") + ")");
  const std::string section = assignment.substr(0, dot);
  const std::string name = assignment.substr(dot + 1, eq - dot - 1);
  const std::string value = assignment.substr(eq + 1);
  const Key* k = find_key(section, name);
  if (!k)
    throw InputError("--set " + assignment + ": unknown key " + section + "." + name +
                     "; known: " + known_keys(""));
  const std::string text = "v = " + value;
  toml::table t;
  try {
    t = toml::parse(std::string_view(text), std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    throw InputError("--set " + assignment + ": malformed value (" + std::string(e.description()) + ")");
  }
  const std::string saved = s.source;
  s.source = "--set";
  assign(s, *k, *t.get("v"));
  s.source = saved;
}

void validate(const Scene& s) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw InputError(s.source + ": " + key + " " + why);
  };
  if (s.phi > 0.0 && s.count > 0) {
    // Both given: they must agree to the grain.
    Scene byphi = s;
    byphi.count = 0;
    if (byphi.grain_count() != static_cast<std::size_t>(s.count))
      fail("grains.phi/grains.count", "are inconsistent: phi = " + std::to_string(s.phi) +
                                          " gives N = " + std::to_string(byphi.grain_count()) +
                                          ", count = " + std::to_string(s.count) + "; give only one");
  }
  if (s.phi <= 0.0 && s.count <= 0) fail("grains.phi", "or grains.count must be given (phi in (0, 0.55])");
  if (!(s.shell > s.core)) fail("grains.shell", "must exceed grains.core (R2 > R1)");
  if (!(s.shell < 2.0 * s.core)) fail("grains.shell", "must be below 2 grains.core (R2 - R1 < R1)");
  if (s.k != 0.0 && s.k < 1.0) fail("intruder.k", "must be 0 (no intruder) or in [1, 50]");
  const double range = std::max(s.shell, s.k > 0.0 ? 0.5 * (1.0 + s.k) * s.shell : 0.0);
  for (int a = 0; a < 3; ++a)
    if (s.box[a] < 2.0 * (range + s.skin)) {
      std::ostringstream o;
      o << "edge " << s.box[a] << " is smaller than twice the largest interaction range plus skin ("
        << 2.0 * (range + s.skin) << ")";
      fail("box.lengths", o.str());
    }
  if (s.prune_skin >= s.skin && s.prune_skin > 0.0)
    fail("integration.prune_skin", "must be 0 (off) or below integration.skin (" + shortest(s.skin) + ")");
  if (s.grain_count() > 100000000)
    fail("grains.phi",
         "= " + shortest(s.phi) + " gives N = " + std::to_string(s.grain_count()) +
             " grains in this box with grains.core = " + shortest(s.core) +
             ", above the limit of 1e8 grains (grains.count's range); use a smaller box or a larger core");
  if (s.grain_count() < 2) fail("grains.phi", "gives fewer than 2 grains");
  if (s.actual_phi() > 0.55)
    fail("grains.count", "gives phi = " + std::to_string(s.actual_phi()) +
                             " above 0.55, beyond what the placement can reach");
  if (s.steady_start > s.duration) fail("run.steady_start", "must lie within [0, run.duration]");
  const double steps_per_row = s.series_interval / s.dt;
  if (std::abs(steps_per_row - std::round(steps_per_row)) > 1e-6 * steps_per_row)
    fail("output.series_interval", "must be a whole number of time steps (integration.dt)");
  const double steps_per_frame = s.snapshot_interval / s.dt;
  if (s.snapshot_interval > 0.0 &&
      (steps_per_frame < 0.5 ||
       std::abs(steps_per_frame - std::round(steps_per_frame)) > 1e-6 * steps_per_frame))
    fail("output.snapshot_interval",
         "must be 0 (no trajectory) or a whole number of time steps (integration.dt = " + shortest(s.dt) +
             "); frames are written at exactly its multiples");
  for (const auto& [key, interval] : {std::pair{"structure.msd_interval", s.msd_interval},
                                      std::pair{"structure.crystal_interval", s.crystal_interval}}) {
    const double steps = interval / s.dt;
    if (interval > 0.0 && (steps < 0.5 || std::abs(steps - std::round(steps)) > 1e-6 * steps))
      fail(key, "= " + shortest(interval) +
                    " must be 0 (off) or a whole number of time steps (integration.dt = " + shortest(s.dt) +
                    ")");
  }
  if (s.cloud_interval > 0.0) validate_cloud(s);
}

std::string to_toml(const Scene& s) {
  std::ostringstream o;
  o << "# Resolved scene: every key, defaults filled in.\n";
  o << "name = \"" << s.name << "\"\n";
  std::string section;
  for (const Key& k : keys()) {
    if (section != k.section) {
      section = k.section;
      o << "\n[" << section << "]\n";
    }
    o << k.name << " = ";
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(s.*member)>;
          if constexpr (std::is_same_v<T, std::array<double, 3>>)
            o << "[" << shortest((s.*member)[0]) << ", " << shortest((s.*member)[1]) << ", "
              << shortest((s.*member)[2]) << "]";
          else if constexpr (std::is_same_v<T, double>)
            o << shortest(s.*member);
          else
            o << s.*member;
        },
        k.member);
    o << "  # " << k.doc << "\n";
  }
  return o.str();
}

std::string key_table_markdown() {
  const Scene d;
  std::ostringstream o;
  o << "| key | default | range | meaning |\n|---|---|---|---|\n";
  for (const Key& k : keys()) {
    o << "| `" << k.section << "." << k.name << "` | ";
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(d.*member)>;
          if constexpr (std::is_same_v<T, std::array<double, 3>>)
            o << "[" << (d.*member)[0] << ", " << (d.*member)[1] << ", " << (d.*member)[2] << "]";
          else
            o << d.*member;
        },
        k.member);
    o << " | " << range_text(k) << " | " << k.doc << " |\n";
  }
  return o.str();
}

System make_system(const Scene& s) {
  System sys;
  sys.box.L = s.box;
  sys.grain_law = ContactLaw{s.core, s.shell, s.v0, s.mu};
  sys.grains.mass = s.mass;
  sys.grains.inertia = s.mass * s.core * s.core / 10.0;
  if (s.k > 0.0) {
    sys.intruder = Intruder::make(s.k * s.core, s.mass, static_cast<std::uint32_t>(s.grain_count()));
    sys.intruder.mass = s.mass * s.k * s.k * s.k;
    sys.intruder.inertia = sys.intruder.mass * (s.k * s.core) * (s.k * s.core) / 10.0;
    sys.intruder_law = sys.grain_law.scaled(s.k);
  }
  sys.external_force = s.force;
  return sys;
}

}  // namespace imd

namespace imd {
Scene default_scene() {
  static const char* text =
#include "default_scene.inc"
      ;
  Scene s = parse_scene(text, "data/scenes/default.toml (built in)");
  s.name = "default";
  return s;
}
}  // namespace imd
