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

// The sweeps both figure tests draw from. Pulled: k = 5 at phi 0.1 ... 0.4 over nine forces from
// 0.01 to 1e4 on the crossover law with V_cross = 2 and the mobility C^-1 (phi_J - phi)^gamma
// (C = 2, gamma = 1.75, phi_J = 0.48), one run directory p<n> each; `with_states(phi, i)` asks for
// a run's field file and final state, `extra(dir, phi, i)` adds files of the test's own. Heated: four
// unforced runs at xi 0.25 ... 2 with T_s = 0.7 xi^(4/3), with final states.
// GCC 12 reports a bogus overlap (-Wrestrict) in std::string's insert when a literal is prepended to
// a temporary string, as in the directory names here: GCC bug 105329.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
template <class WithStates, class Extra>
void write_pulled_runs(const fs::path& root, std::mt19937_64& rng, WithStates&& with_states, Extra&& extra) {
  const double Vc = 2.0, C = 2.0, gamma = 1.75, phiJ = 0.48;
  int n = 0;
  for (double phi : {0.1, 0.2, 0.3, 0.4}) {
    const double mu = std::pow(phiJ - phi, gamma) / C;
    for (int i = 0; i < 9; ++i) {
      const double F = 0.01 * std::pow(1e6, i / 8.0);
      const fs::path d = root / ("p" + std::to_string(n++));
      write_fake(d, {phi, 5.0, F, 1.0, analysis::crossover_model(F, Vc / mu, Vc, 1.0, 0.5, 2.0), 1.0}, rng,
                 with_states(phi, i));
      extra(d, phi, i);
    }
  }
}

inline void write_heated_runs(const fs::path& root, std::mt19937_64& rng) {
  for (double xi : {0.25, 0.5, 1.0, 2.0})
    write_fake(root / ("x" + std::to_string(xi)), {0.3, 0.0, 0.0, xi, 0.0, 0.7 * std::pow(xi, 4.0 / 3.0)},
               rng, true);
}

// Grain runs without an intruder, with the structure tables the structure recorder's ensemble
// writes (the header of src/ensemble/structure_ensemble.cpp): a fluid (phi 0.40: MSD t^2 then t,
// F_s to zero) and a caged one (0.465: a plateau, a growing solid-like fraction). The fluid's
// first MSD row has an error larger than itself, so its band's lower end is not positive.
inline void write_structure_runs(const fs::path& root, std::mt19937_64& rng) {
  for (const double phi : {0.40, 0.465}) {
    const fs::path d = root / ("phi" + std::to_string(phi));
    write_fake(d, {phi, 0.0, 0.0, 1.0, 0.0, 1.0, {30.0, 15.0, 15.0}}, rng, false);
    const bool caged = phi > 0.45;
    std::ofstream m(d / "msd_ensemble.csv");
    m.precision(17);
    m << "t,msd,msd_se,msd_x,msd_x_se,alpha2,alpha2_se,F_s,F_s_se,seeds\n";
    for (int i = 0; i <= 40; ++i) {
      const double t = 1e-3 * std::pow(10.0, i / 8.0);
      const double msd = caged ? 0.05 * t * t / (t * t + 0.01) + 1e-3 * t : t * t / (1.0 + t);
      const double se = i == 0 && !caged ? 2.0 * msd : 0.02 * msd;
      const double a2 = caged ? 0.6 * t / (t + 10.0) : -0.01 + 0.1 * t / (1.0 + t * t);
      const double Fs = std::exp(-msd);
      m << t << ',' << msd << ',' << se << ',' << msd / 3 << ',' << se / 3 << ',' << a2 << ",0.02," << Fs
        << ",0.01,4\n";
    }
    std::ofstream c(d / "crystal_ensemble.csv");
    c << "t,q6,q6_se,solid_fraction,solid_fraction_se,neighbours,neighbours_se,seeds\n";
    for (int i = 0; i <= 20; ++i) {
      const double t = 10.0 * i;
      c << t << ",0.02,0.001," << (caged ? 0.08 + 0.001 * t : 0.0002) << ",0.005,8.3,0.01,4\n";
    }
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace imd::test
