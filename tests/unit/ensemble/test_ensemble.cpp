// Ensembles end to end on a tiny scene: outputs, refusal to overwrite, the preparation cache
// (reused bit for bit, keyed so a changed parameter never reuses a stale state), --init.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "intrudermd/ensemble/ensemble.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/json_file.hpp"
#include "support.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/protocol/seed_checkpointing.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/io/state_file.hpp"
#include "intrudermd/io/scene.hpp"
#include <cmath>
#include <numbers>

using namespace imd;
namespace fs = std::filesystem;

namespace {

fs::path scratch() { return test::scratch_dir("ens"); }

Scene tiny() {
  Scene s = parse_scene(R"(
[box]
lengths = [12.0, 8.0, 8.0]
[grains]
phi = 0.2
[intruder]
k = 3.0
[drive]
force = 20.0
n_kick = 50
[preparation]
duration = 0.5
[run]
duration = 0.5
steady_start = 0.25
[output]
series_interval = 0.05
[seeds]
count = 2
)",
                        "tiny");
  return s;
}

using test::slurp;

EnsembleOptions options(const fs::path& out, const fs::path& cache) {
  EnsembleOptions o;
  o.out = out.string();
  o.cache = cache.string();
  o.threads = 1;
  o.jobs = 2;
  o.quiet = true;
  return o;
}

}  // namespace

TEST(Ensemble, WritesEveryOutputWithHeaders) {
  const fs::path d = scratch() / "outputs";
  fs::remove_all(d);
  const EnsembleSummary r = run_ensemble(tiny(), options(d, ""), "test");
  EXPECT_EQ(r.seeds, 2u);
  for (const char* f : {"scene.toml", "run.json", "summary.json", "ensemble.csv", "seeds.csv", "seed_000.csv",
                        "seed_001.csv", "seed_000_final.xyz", "seed_000_field.csv"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_FALSE(fs::exists(d / "RUNNING"));
  // Every CSV starts with its header line (what else a column needs is in run.json).
  auto first_line = [](const fs::path& p) {
    std::ifstream in(p);
    std::string l;
    std::getline(in, l);
    return l;
  };
  EXPECT_EQ(first_line(d / "ensemble.csv"), "t,V_mean,V_se,d_rms,d_rms_se,T_mean,T_se,seeds");
  EXPECT_EQ(first_line(d / "seed_000.csv"), "t,V_x,V_y,V_z,dy,dz,T_trans,T_rot,E_total,E_residual");
  EXPECT_EQ(first_line(d / "seed_000_field.csv"), "id,rx,ry,rz,vx,vy,vz,aligned");
  EXPECT_EQ(first_line(d / "seeds.csv").rfind("index,seed,V_s,T_s,a2,", 0), 0u)
      << first_line(d / "seeds.csv");
  const Json run = read_json_file((d / "run.json").string());
  EXPECT_EQ(run["units"]["time"], "sqrt(m R1^2 / u)");
  for (const char* f : {"seed_NNN.csv", "ensemble.csv", "seeds.csv", "seed_NNN_field.csv"})
    EXPECT_TRUE(run["files"].contains(f)) << f;
  EXPECT_EQ(run["files"]["seeds.csv"]["steady_window"], Json({tiny().steady_start, tiny().duration}));
  EXPECT_EQ(run["files"]["seed_NNN.csv"]["seeds"]["seed_001.csv"], derive_seed(1, 1));
  const Json summary = read_json_file((d / "summary.json").string());
  EXPECT_TRUE(summary["V_s"].is_number()) << summary;
  EXPECT_EQ(summary["phi_note"], "phi as given");
  // The box, so that the analysis keeps runs in different boxes apart without the scene: the
  // scene's doubles exactly.
  EXPECT_EQ(summary["box"], Json({tiny().box[0], tiny().box[1], tiny().box[2]})) << summary;
  // 0.5 / 0.05 rows plus the t = 0 row, per seed
  std::ifstream in(d / "seed_001.csv");
  int lines = 0;
  for (std::string l; std::getline(in, l);) lines += !l.empty() && l[0] != '#' && l[0] != 't';
  EXPECT_EQ(lines, 11);
  // The resolved scene reads back.
  EXPECT_NO_THROW(load_scene((d / "scene.toml").string()));
}

// run.json and summary.json are JSON whatever a scene name or a command line holds (quotes,
// backslashes, control characters, bytes that are not UTF-8), and their numbers read back as the
// doubles computed.
TEST(Ensemble, JsonOutputsAreValidForAnyNameAndCommandLine) {
  const fs::path d = scratch() / "json_names";
  fs::remove_all(d);
  Scene s = tiny();
  s.name = std::string("q\"b\\s\x01\x1f\t\n\x7f") + "\xc3\xa9";  // ends in a valid UTF-8 e-acute
  const std::string command = std::string("intrudermd run --set name=\"x\x02\" \\ \x1b[1m") + "\xff\xfe";
  const EnsembleSummary r = run_ensemble(s, options(d, ""), command);
  for (const char* f : {"run.json", "summary.json"}) {
    SCOPED_TRACE(f);
    const std::string text = slurp(d / f);
    for (unsigned char c : text) EXPECT_TRUE(c >= 0x20 || c == '\n') << "raw control character " << int(c);
    EXPECT_NO_THROW(parse_json(text, f));
  }
  const Json summary = read_json_file((d / "summary.json").string());
  EXPECT_EQ(summary["scene"], s.name);  // every valid byte kept
  EXPECT_EQ(summary["V_s"].get<double>(), r.vs);
  EXPECT_EQ(summary["T_s"].get<double>(), r.T_s);
  EXPECT_EQ(summary["V_s_se"].get<double>(), r.vs_se);
  const Json run = read_json_file((d / "run.json").string());
  // The bytes that are not UTF-8 become U+FFFD, the rest is the command line as given.
  EXPECT_EQ(run["command"], command.substr(0, command.size() - 2) + "\xef\xbf\xbd\xef\xbf\xbd");
  EXPECT_EQ(run["seeds"], 2);
}

// One seed: its standard error is unknown, not zero: null in summary.json, empty in
// ensemble.csv, "n/a" on the terminal.
TEST(Ensemble, OneSeedHasNoStandardError) {
  const fs::path d = scratch() / "one_seed";
  fs::remove_all(d);
  Scene s = tiny();
  s.seeds = 1;
  const EnsembleSummary r = run_ensemble(s, options(d, ""), "test");
  EXPECT_TRUE(std::isnan(r.vs_se));
  EXPECT_TRUE(std::isnan(r.T_s_se));
  const Json summary = read_json_file((d / "summary.json").string());
  EXPECT_TRUE(summary["V_s_se"].is_null()) << summary;
  EXPECT_TRUE(summary["T_s_se"].is_null()) << summary;
  EXPECT_EQ(summary["V_s"].get<double>(), r.vs);
  std::ifstream in(d / "ensemble.csv");
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    // t,V_mean,(V_se),d_rms,(d_rms_se),T_mean,(T_se),1
    std::vector<std::string> f(1);
    for (char c : line) {
      if (c == ',')
        f.emplace_back();
      else
        f.back().push_back(c);
    }
    ASSERT_EQ(f.size(), 8u) << line;
    EXPECT_EQ(f[2] + f[4] + f[6], "") << line;
    EXPECT_EQ(f[7], "1");
  }
  EXPECT_EQ(rows, 11);
  const std::string said = result_line(r);
  EXPECT_NE(said.find("V_s = "), std::string::npos) << said;
  EXPECT_NE(said.find(" +- n/a (one seed: no standard error), T_s = "), std::string::npos) << said;
  EXPECT_EQ(said.find("nan"), std::string::npos) << said;
  // Two seeds: numbers.
  EnsembleSummary two = r;
  two.seeds = 2, two.vs_se = 0.25, two.T_s_se = 0.125;
  EXPECT_NE(result_line(two).find("+- 0.25 (standard error over 2 seeds), T_s = "), std::string::npos)
      << result_line(two);
}

TEST(Ensemble, RefusesAnExistingDirectoryUnlessForced) {
  const fs::path d = scratch() / "exists";
  fs::create_directories(d);
  std::ofstream(d / "keep.txt") << "precious";
  EXPECT_THROW(run_ensemble(tiny(), options(d, ""), "test"), InputError);
  EXPECT_TRUE(fs::exists(d / "keep.txt"));
  // --force replaces only a run directory intrudermd made: this one is the user's.
  EnsembleOptions o = options(d, "");
  o.force = true;
  EXPECT_THROW(run_ensemble(tiny(), o, "test"), InputError);
  EXPECT_EQ(slurp(d / "keep.txt"), "precious");
  const fs::path run = scratch() / "replaced";
  fs::remove_all(run);
  run_ensemble(tiny(), options(run, ""), "test");
  std::ofstream(run / "seed_009.csv") << "stale";
  EnsembleOptions again = options(run, "");
  again.force = true;
  EXPECT_NO_THROW(run_ensemble(tiny(), again, "test"));
  EXPECT_FALSE(fs::exists(run / "seed_009.csv"));
  EXPECT_TRUE(fs::exists(run / "summary.json"));
}

TEST(Ensemble, PreparedStatesAreReusedBitForBitAndKeyedByParameters) {
  const fs::path cache = scratch() / "cache";
  fs::remove_all(cache);
  const fs::path a = scratch() / "first", b = scratch() / "second";
  fs::remove_all(a);
  fs::remove_all(b);
  run_ensemble(tiny(), options(a, cache), "test");
  std::size_t files = 0;
  for (auto& e : fs::directory_iterator(cache)) files += e.path().extension() == ".xyz";
  EXPECT_EQ(files, 2u);  // one per seed
  // Another force: the same t = 0 state, read from the cache, and the same trajectories as a
  // fresh preparation would give.
  Scene other = tiny();
  other.force = 20.0;  // same force: outputs must be identical to the first run
  run_ensemble(other, options(b, cache), "test");
  EXPECT_EQ(slurp(a / "seed_000.csv"), slurp(b / "seed_000.csv"));
  EXPECT_NE(slurp(b / "seeds.csv").find(",1,"), std::string::npos);  // prep_cached column
  // Everything of the t = 0 state's report (columns up to prep_solid) is the same whether the
  // state was computed or read back: the cache stores its numbers with 17 digits.
  auto report_columns = [](const fs::path& p) {
    std::ifstream in(p);
    std::string all, line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::size_t cut = 0;
      for (int c = 0; c < 12 && cut != std::string::npos; ++c) cut = line.find(',', cut + 1);
      all += line.substr(0, cut) + "\n";
    }
    return all;
  };
  EXPECT_EQ(report_columns(a / "seeds.csv"), report_columns(b / "seeds.csv"));
  PreparationReport computed, cached;
  const fs::path c2 = scratch() / "cache2";
  fs::remove_all(c2);
  prepare(tiny(), 7, 1, c2.string(), computed);
  prepare(tiny(), 7, 1, c2.string(), cached);
  ASSERT_TRUE(cached.from_cache);
  EXPECT_EQ(computed.msd, cached.msd);  // bit for bit
  EXPECT_EQ(computed.temperature, cached.temperature);
  // A changed preparation parameter gets its own key and file.
  Scene t = tiny();
  const std::uint32_t seed = derive_seed(1, 0);
  EXPECT_EQ(preparation_key(t, seed, 1), preparation_key(other, seed, 1));
  t.initial_speed = 1.5;
  EXPECT_NE(preparation_key(t, seed, 1), preparation_key(other, seed, 1));
  Scene f = tiny();
  f.force = 99.0;
  f.mu = 0.3;
  EXPECT_EQ(preparation_key(f, seed, 1), preparation_key(other, seed, 1));  // F, mu: not prep
  EXPECT_NE(preparation_key(other, seed, 1), preparation_key(other, seed, 2));
}

TEST(Ensemble, InitFromAStateFile) {
  const fs::path a = scratch() / "init_src", b = scratch() / "init_run";
  fs::remove_all(a);
  fs::remove_all(b);
  run_ensemble(tiny(), options(a, ""), "test");
  EnsembleOptions o = options(b, "");
  o.init = (a / "seed_000_final.xyz").string();
  Scene s = tiny();
  s.seeds = 1;
  EXPECT_NO_THROW(run_ensemble(s, o, "test"));
  EXPECT_TRUE(fs::exists(b / "seed_000.csv"));
  EnsembleOptions bad = options(scratch() / "init_bad", "");
  bad.init = (a / "nope.xyz").string();
  EXPECT_THROW(run_ensemble(s, bad, "test"), InputError);
}

TEST(Ensemble, SeedsAreDistinctAndDeterministic) {
  EXPECT_EQ(derive_seed(1, 0), derive_seed(1, 0));
  EXPECT_NE(derive_seed(1, 0), derive_seed(1, 1));
  EXPECT_NE(derive_seed(1, 0), derive_seed(2, 0));
}

TEST(Ensemble, ParallelismDefaults) {
  constexpr BarrierWait spin = BarrierWait::Spin;
  int t = 0, j = 0;
  EXPECT_EQ(choose_parallelism(2000, 25, 2, 1e8, 0.0, spin, false, t, j), "seeds side by side");
  EXPECT_EQ(j, 2);
  EXPECT_EQ(t, 1);
  t = j = 0;
  choose_parallelism(56000, 25, 2, 1e8, 0.0, spin, false, t, j);
  EXPECT_EQ(j, 2);  // paper-size seeds too: jobs beat threads at every N measured
  EXPECT_EQ(t, 1);
  t = j = 0;
  choose_parallelism(56000, 25, 8, 1e9, 3.5e9, spin, false, t, j);
  EXPECT_EQ(j, 3);  // as many as fit in memory
  EXPECT_EQ(t, 1);  // and the thread count as without the limit: it is part of the result
  t = j = 0;
  choose_parallelism(56000, 25, 2, 1e9, 0.5e9, spin, false, t, j);
  EXPECT_EQ(j, 1);  // one that does not fit is left to check_resources
  EXPECT_EQ(t, 1);
  t = 4, j = 4;
  EXPECT_EQ(choose_parallelism(2000, 8, 8, 1e8, 0.0, spin, false, t, j), "");  // as asked: nothing chosen
  EXPECT_EQ(j, 4);
  EXPECT_EQ(t, 4);
  // One of the two given: the other from the cores, and the run's first line says how.
  t = 0, j = 4;
  EXPECT_EQ(choose_parallelism(2000, 2, 8, 1e8, 0.0, spin, false, t, j), "threads from --jobs 4 on 8 cores");
  EXPECT_EQ(j, 2);  // never more jobs than seeds
  EXPECT_EQ(t, 2);
  t = 2, j = 0;
  EXPECT_EQ(choose_parallelism(2000, 25, 8, 1e8, 0.0, spin, false, t, j),
            "seeds at a time from --threads 2 on 8 cores");
  EXPECT_EQ(j, 4);
  EXPECT_EQ(t, 2);
}

// One seed on 2 cores, at the grain counts of bench/results/wait_policy.txt: two threads where
// they were measured faster than one, one thread where they were slower.
TEST(Ensemble, ASingleSeedGetsTheThreadsItsGrainsKeepBusy) {
  const auto threads_for = [](std::size_t grains, int cores, BarrierWait wait) {
    int t = 0, j = 0;
    choose_parallelism(grains, 1, cores, 1e8, 0.0, wait, false, t, j);
    EXPECT_EQ(j, 1);
    return t;
  };
  EXPECT_EQ(threads_for(1262, 2, BarrierWait::Spin), 1);    // 0.85x
  EXPECT_EQ(threads_for(3793, 2, BarrierWait::Spin), 2);    // 1.18x
  EXPECT_EQ(threads_for(12005, 2, BarrierWait::Spin), 2);   // 1.47x
  EXPECT_EQ(threads_for(12005, 2, BarrierWait::Sleep), 1);  // 0.49x
  EXPECT_EQ(threads_for(36069, 2, BarrierWait::Sleep), 1);  // 0.97x
  EXPECT_EQ(threads_for(55922, 2, BarrierWait::Sleep), 2);  // 1.92x
  // More cores: no more threads than the grains keep busy.
  EXPECT_EQ(threads_for(12005, 16, BarrierWait::Spin), 9);
  EXPECT_EQ(threads_for(55922, 16, BarrierWait::Sleep), 2);
  // An elastic step has less work a particle to share (the step benchmark: 0.82x at 12007, 1.18x
  // at 36070, spinning).
  int t = 0, j = 0;
  choose_parallelism(12007, 1, 2, 1e8, 0.0, BarrierWait::Spin, true, t, j);
  EXPECT_EQ(t, 1);
  t = j = 0;
  choose_parallelism(36070, 1, 2, 1e8, 0.0, BarrierWait::Spin, true, t, j);
  EXPECT_EQ(t, 2);
  t = j = 0;
  const std::string why = choose_parallelism(12005, 1, 2, 1e8, 0.0, BarrierWait::Sleep, false, t, j);
  EXPECT_NE(why.find("a thread per 23000 particles"), std::string::npos) << why;
  EXPECT_NE(why.find("OMP_WAIT_POLICY=passive"), std::string::npos) << why;
}

// A resume that chooses its threads takes those of its checkpoints: the choice depends on the
// cores and the wait policy, which may differ when it resumes, and a checkpoint of another thread
// count is refused.
TEST(Ensemble, AResumeChoosesTheThreadsItsCheckpointsWereWrittenWith) {
  const fs::path d = scratch() / "resume_threads";
  fs::remove_all(d);
  const Scene s = tiny();
  EnsembleOptions first = options(d, "");
  first.threads = 2;
  first.jobs = 1;
  first.oversubscribe = true;
  run_ensemble(s, first, "test");
  // Seed 1 as if stopped mid-run on its 2 threads.
  fs::remove(d / "seed_001.result");
  SeedOutput o = test::resumable_seed_output(d);
  o.threads = 2;
  o.stop_after_run_steps = 300;
  EXPECT_THROW(run_seed(s, 1, o), Interrupted);
  EXPECT_EQ(checkpoint_threads((d / "seed_001.ckpt").string()), 2);
  EXPECT_EQ(checkpoint_threads((d / "seed_000.ckpt").string()), 0);  // none: seed 0 finished
  {
    std::ofstream bad(d / "junk.ckpt");
    bad << "not a checkpoint";
  }
  EXPECT_EQ(checkpoint_threads((d / "junk.ckpt").string()), 0);
  // Where threads sleep at barriers the tiny scene alone would get one thread.
  const char* was = std::getenv("OMP_WAIT_POLICY");
  const std::string keep = was ? was : "";
  setenv("OMP_WAIT_POLICY", "passive", 1);
  EnsembleOptions again = options(d, "");
  again.threads = 0;
  again.jobs = 0;
  again.resume = true;
  again.oversubscribe = true;
  EXPECT_NO_THROW(run_ensemble(s, again, "test"));
  if (was)
    setenv("OMP_WAIT_POLICY", keep.c_str(), 1);
  else
    unsetenv("OMP_WAIT_POLICY");
  const Json run = read_json_file((d / "run.json").string());
  EXPECT_EQ(run.at("threads_per_seed").get<int>(), 2);
}

// As libgomp reads its environment: GOMP_SPINCOUNT, where it parses, before OMP_WAIT_POLICY.
TEST(Ensemble, BarrierWaitFollowsLibgompsReadingOfTheEnvironment) {
  EXPECT_EQ(barrier_wait(nullptr, nullptr), BarrierWait::Spin);
  EXPECT_EQ(barrier_wait("passive", nullptr), BarrierWait::Sleep);
  EXPECT_EQ(barrier_wait(" PASSIVE ", nullptr), BarrierWait::Sleep);
  EXPECT_EQ(barrier_wait("active", nullptr), BarrierWait::Spin);
  EXPECT_EQ(barrier_wait("passive", "1000"), BarrierWait::Spin);
  EXPECT_EQ(barrier_wait("passive", "10k"), BarrierWait::Spin);
  EXPECT_EQ(barrier_wait(nullptr, "infinite"), BarrierWait::Spin);
  EXPECT_EQ(barrier_wait(nullptr, "0"), BarrierWait::Sleep);
  EXPECT_EQ(barrier_wait("active", "0"), BarrierWait::Sleep);
  EXPECT_EQ(barrier_wait("passive", "lots"), BarrierWait::Sleep);  // unreadable: the policy decides
}

// Fig. 1's field: velocities in the grains' COM frame (the lab frame drifts with F t), so the
// file's velocities are the final state's minus the grains' mean velocity, grain by grain.
TEST(Ensemble, FieldAroundTheIntruderIsInTheGrainsComFrame) {
  const fs::path d = scratch() / "field";
  fs::remove_all(d);
  Scene s = tiny();
  s.force = 400.0;  // enough momentum fed in that the lab frame's drift is plain
  run_ensemble(s, options(d, ""), "test");
  System sys = make_system(s);
  read_state((d / "seed_000_final.xyz").string(), sys, s.grain_count());
  const Vec3 c = grain_com_velocity(sys);
  ASSERT_GT(std::abs(c[0]), 0.1) << "the test needs a drifting lab frame";
  std::vector<std::size_t> at(sys.grains.size());
  for (std::size_t i = 0; i < sys.grains.size(); ++i) at[sys.grains.id[i]] = i;
  // run.json names the frame and the lab COM velocity subtracted: the final state's, bit for bit
  // (the same sum over the same grains), at the final time.
  const Json run = read_json_file((d / "run.json").string());
  const Json& field = run["files"]["seed_NNN_field.csv"];
  EXPECT_EQ(field["radius"].get<double>(), s.field_radius);
  EXPECT_NE(field["frame"].get<std::string>().find("centre-of-mass frame"), std::string::npos) << field;
  const Json& f0 = field["files"]["seed_000_field.csv"];
  EXPECT_EQ(f0["t"].get<double>(), s.duration);
  EXPECT_EQ(f0["seed"], derive_seed(static_cast<std::uint64_t>(s.base_seed), 0));
  EXPECT_EQ(f0["lab_com_velocity"], Json({c[0], c[1], c[2]})) << f0;
  ASSERT_EQ(field["files"].size(), 2u);  // both seeds
  std::ifstream in(d / "seed_000_field.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "id,rx,ry,rz,vx,vy,vz,aligned");  // the header first
  int rows = 0;
  while (std::getline(in, line)) {
    unsigned id;
    double rx, ry, rz, vx, vy, vz;
    int aligned;
    ASSERT_EQ(std::sscanf(line.c_str(), "%u,%lf,%lf,%lf,%lf,%lf,%lf,%d", &id, &rx, &ry, &rz, &vx, &vy, &vz,
                          &aligned),
              8);
    const std::size_t i = at[id];
    EXPECT_NEAR(vx, sys.grains.vx[i] - c[0], 1e-5 * (1 + std::abs(vx)));
    EXPECT_NEAR(vy, sys.grains.vy[i] - c[1], 1e-5 * (1 + std::abs(vy)));
    EXPECT_NEAR(vz, sys.grains.vz[i] - c[2], 1e-5 * (1 + std::abs(vz)));
    const double speed = std::sqrt(vx * vx + vy * vy + vz * vz);
    EXPECT_EQ(aligned, vx / speed > std::cos(0.2 * std::numbers::pi) ? 1 : 0);
    ++rows;
  }
  EXPECT_GT(rows, 10);
}

// integration.books = 0: the same results (the trajectories are the same bits), no residual in
// the series (nan), null residuals and "energy_books": false in the JSON files, empty books
// columns in seeds.csv.
TEST(Ensemble, BooksOffGivesTheSameResultsWithoutResiduals) {
  const fs::path on = scratch() / "books_on", off = scratch() / "books_off";
  fs::remove_all(on);
  fs::remove_all(off);
  Scene unbooked = tiny();
  unbooked.books = 0;
  const EnsembleSummary a = run_ensemble(tiny(), options(on, ""), "test");
  const EnsembleSummary b = run_ensemble(unbooked, options(off, ""), "test");
  EXPECT_EQ(a.vs, b.vs);
  EXPECT_EQ(a.T_s, b.T_s);
  for (const char* file : {"summary.json", "run.json"}) {
    SCOPED_TRACE(file);
    const std::string s_on = slurp(on / file), s_off = slurp(off / file);
    EXPECT_NE(s_on.find("\"energy_books\": true"), std::string::npos);
    EXPECT_NE(s_off.find("\"energy_books\": false"), std::string::npos);
    EXPECT_NE(s_off.find("\"energy_residual_max\": null"), std::string::npos);
    EXPECT_EQ(s_on.find("\"energy_residual_max\": null"), std::string::npos);  // booked: numbers
  }
  // Every series column but the residual is the same text.
  std::ifstream fa(on / "seed_000.csv"), fb(off / "seed_000.csv");
  int rows = 0;
  for (std::string la, lb; std::getline(fa, la) && std::getline(fb, lb);) {
    if (la.empty() || la[0] == '#' || la[0] == 't') continue;
    ++rows;
    EXPECT_EQ(la.substr(0, la.rfind(',')), lb.substr(0, lb.rfind(',')));
    EXPECT_EQ(lb.substr(lb.rfind(',') + 1), "nan");
    EXPECT_NE(la.substr(la.rfind(',') + 1), "nan");
  }
  EXPECT_EQ(rows, 11);
  const std::string seeds = slurp(off / "seeds.csv");
  EXPECT_NE(seeds.find(",,,\n"), std::string::npos) << seeds;
}
