#pragma once
// Fake run directories for the figure tests: every file `intrudermd figures` reads (scene.toml,
// summary.json, run.json, ensemble.csv and, on request, a field file and a final state), with
// the numbers the test chooses.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/io/state_file.hpp"
#include "support.hpp"

namespace imd::test {

namespace fs = std::filesystem;

// A fake run directory with every file the figures read.
struct Fake {
  double phi, k, F, xi, Vs, Ts;
  analysis::Box box = analysis::kNoBox;  // the default scene's box unless given
};

inline void write_fake(const fs::path& d, const Fake& f, std::mt19937_64& rng, bool with_states) {
  fs::create_directories(d);
  Scene s = default_scene();
  s.k = f.k, s.force = f.F, s.xi = f.xi, s.phi = 0.3;
  if (std::isfinite(f.box[0])) s.box = f.box;
  std::ofstream(d / "scene.toml") << to_toml(s);
  char b[1024];
  std::snprintf(b, sizeof b,
                "{\n  \"scene\": \"fake\",\n  \"intruder_k\": %g,\n  \"phi\": %.6f,\n  \"force\": %.9g,\n  "
                "\"seeds\": 8,\n"
                "  \"steady_window\": [50, 100],\n  \"V_s\": %.9g,\n  \"V_s_se\": %.6g,\n  \"T_s\": %.9g,\n  "
                "\"T_s_se\": %.6g,\n"
                "  \"a2\": 0.01\n}\n",
                f.k, f.phi, f.F, f.Vs, 0.01 * std::fabs(f.Vs), f.Ts, 0.01 * f.Ts);
  std::ofstream(d / "summary.json") << b;
  std::ofstream(d / "run.json") << "{}\n";  // a complete result has its run.json
  std::ofstream e(d / "ensemble.csv");
  e << "# fake\nt,V_mean,V_se,d_rms,d_rms_se,T_mean,T_se,seeds\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.5 * i;
    e << t << ',' << f.Vs * (1 - std::exp(-t / 3)) << ',' << 0.02 * f.Vs << ',' << 0.3 * std::sqrt(t)
      << ",0.01,1,0.01,8\n";
  }
  if (!with_states) return;
  std::ofstream fld(d / "seed_000_field.csv");
  fld << "# fake field\nid,rx,ry,rz,vx,vy,vz,aligned\n";
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 50; ++i) {
    const double vx = u(rng), vy = u(rng), vz = u(rng);
    const double ang = std::acos(vx / std::sqrt(vx * vx + vy * vy + vz * vz));
    fld << i << ',' << u(rng) << ',' << u(rng) << ',' << u(rng) << ',' << vx << ',' << vy << ',' << vz << ','
        << (ang < 0.2 * M_PI) << '\n';
  }
  System sys = test::random_fluid(0.2, {10.0, 9.0, 8.0}, 0.1, 3, 0.0, 1.0);
  write_state((d / "seed_000_final.xyz").string(), sys, {{"Time", "100"}});
}

}  // namespace imd::test
