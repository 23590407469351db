// The layer above one seed: a sweep's task numbering, single tasks (run, interrupted, resumed), the
// merge from per-seed result files against the in-process ensemble, and the Slurm scripts.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/ensemble/slurm.hpp"
#include "intrudermd/io/state_file.hpp"
#include "intrudermd/ensemble/sweep.hpp"
#include "intrudermd/ensemble/task_lock.hpp"
#include "support.hpp"

using namespace imd;
namespace fs = std::filesystem;

namespace {

using test::slurp;

// Two forces x (2 or 3 seeds): small enough for seconds, long enough for several series rows.
fs::path write_files(const fs::path& d, const std::string& vary) {
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "tiny.toml") << test::tiny_scene_toml(0.4, 0.1, "[drive]\nn_kick = 50\n");
  std::ofstream(d / "sweep.toml") << "name = \"tiny\"\nscene = \"tiny.toml\"\n[vary]\n" << vary;
  return d / "sweep.toml";
}

SweepOptions options(const fs::path& out) {
  SweepOptions o;
  o.out = out.string();
  o.ensemble.cache = "";  // every seed prepares its own state: no dependence on the run order
  o.ensemble.threads = 1;
  o.ensemble.jobs = 1;
  o.ensemble.quiet = true;
  return o;
}

// seeds.csv without its wall_s column (the only field that depends on how the seeds were run).
std::string without_wall(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  int wall = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (wall < 0)
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == "wall_s") wall = static_cast<int>(i);
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (static_cast<int>(i) != wall) out += cells[i] + ",";
    out += "\n";
  }
  EXPECT_GE(wall, 0) << "seeds.csv has no wall_s column";
  return out;
}

}  // namespace

TEST(SweepTasks, NumberedPointMajorWithEachPointsSeedCount) {
  const fs::path d = test::scratch_dir("tasks") / "numbering";
  const Sweep sw =
      load_sweep(write_files(d, "\"drive.force\" = [5.0, 50.0]\n\"seeds.count\" = [2, 3]\n").string());
  ASSERT_EQ(sw.points.size(), 4u);  // (5, 2), (5, 3), (50, 2), (50, 3)
  const std::vector<SweepTask> t = sweep_tasks(sw);
  ASSERT_EQ(t.size(), 2u + 3u + 2u + 3u);
  const std::size_t point[] = {0, 0, 1, 1, 1, 2, 2, 3, 3, 3};
  const std::size_t seed[] = {0, 1, 0, 1, 2, 0, 1, 0, 1, 2};
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].index, i);
    EXPECT_EQ(t[i].point, point[i]) << "task " << i;
    EXPECT_EQ(t[i].seed, seed[i]) << "task " << i;
  }
  // Out of range: the error names the task count.
  try {
    run_sweep_task(sw, options(d / "out"), 10);
    FAIL() << "task 10 of 10 ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has 10 tasks (0 to 9)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "out" / "drive.force=50.0_seeds.count=3"));
}

TEST(SweepTasks, FingerprintFollowsTheResolvedScenes) {
  const fs::path d = test::scratch_dir("tasks") / "fingerprint";
  const std::string a =
      sweep_fingerprint(load_sweep(write_files(d, "\"drive.force\" = [5.0, 50.0]\n").string()));
  EXPECT_EQ(a.size(), 16u);
  EXPECT_EQ(a, sweep_fingerprint(load_sweep(write_files(d, "\"drive.force\" = [5.0, 50.0]\n").string())));
  EXPECT_NE(a, sweep_fingerprint(load_sweep(write_files(d, "\"drive.force\" = [5.0, 60.0]\n").string())));
  EXPECT_NE(a, sweep_fingerprint(load_sweep(write_files(d, "\"drive.force\" = [50.0, 5.0]\n").string())));
}

TEST(SweepTasks, ArrayRangesAndTimeLimits) {
  EXPECT_EQ(array_ranges({}), "");
  EXPECT_EQ(array_ranges({4}), "4");
  EXPECT_EQ(array_ranges({0, 1, 2, 5, 7, 8, 10}), "0-2,5,7-8,10");
  for (const char* ok : {"30", "30:00", "12:00:00", "2-00", "2-12:30", "1-00:00:00"})
    EXPECT_NO_THROW(check_slurm_time("--time", ok)) << ok;
  for (const char* bad : {"", "2h", "1:2:3:4", "-1", "12:00:00x", "1-"})
    EXPECT_THROW(check_slurm_time("--time", bad), InputError) << bad;
}

// Tasks run one by one in a scrambled order, one of them stopped as by SIGTERM and resumed, then
// merged: the ensemble outputs equal those of the in-process ensemble of the same points.
TEST(SweepTasks, MergeOfTasksEqualsTheInProcessEnsemble) {
  const fs::path d = test::scratch_dir("tasks") / "merge";
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0, 50.0]\n").string());
  const SweepOptions o = options(d / "tasks");
  ASSERT_EQ(sweep_tasks(sw).size(), 4u);
  // Nothing to merge yet: no point is complete, merge says so and writes no summary.
  EXPECT_EQ(merge_sweep(sw, o, "test"), 0u);
  for (std::size_t i : {3u, 0u}) EXPECT_EQ(run_sweep_task(sw, o, i), 0);
  EXPECT_EQ(merge_sweep(sw, o, "test"), 0u);  // each point has one of its two seeds
  EXPECT_FALSE(fs::exists(d / "tasks" / sw.points[0].label / "summary.json"));

  // Task 2 is asked to stop before it starts: it reports 75 at once and stays pending (nothing
  // ran, so there is nothing to checkpoint).
  request_stop(SIGTERM);
  const int rc = run_sweep_task(sw, o, 2);
  request_stop(0);
  EXPECT_EQ(rc, kExitInterrupted);
  EXPECT_EQ(task_state(sw, o, sweep_tasks(sw)[2]), TaskState::Pending);
  EXPECT_FALSE(fs::exists(d / "tasks" / sw.points[1].label / "seed_000.csv"));
  EXPECT_EQ(run_sweep_task(sw, o, 2), 0);
  EXPECT_EQ(task_state(sw, o, sweep_tasks(sw)[2]), TaskState::Done);
  EXPECT_EQ(run_sweep_task(sw, o, 1), 0);
  EXPECT_EQ(run_sweep_task(sw, o, 1), 0);  // done: returns at once
  EXPECT_EQ(merge_sweep(sw, o, "test"), 2u);
  EXPECT_TRUE(fs::exists(d / "tasks" / "analysis.md"));
  EXPECT_NE(slurp(d / "tasks" / "sweep.csv").find("drive.force=50.0,50.0,1"), std::string::npos);

  for (const SweepPoint& p : sw.points) {
    const fs::path a = d / "ensemble" / p.label, b = d / "tasks" / p.label;
    EnsembleOptions e = o.ensemble;
    e.out = a.string();
    run_ensemble(point_scene(sw, p), e, "test");
    for (const char* f : {"ensemble.csv", "summary.json", "scene.toml", "seed_000.csv", "seed_001.csv",
                          "seed_000_final.xyz", "seed_001_final.xyz"}) {
      const std::string x = slurp(a / f);
      EXPECT_FALSE(x.empty()) << a / f;
      EXPECT_EQ(x, slurp(b / f)) << p.label << "/" << f;
    }
    EXPECT_EQ(without_wall(slurp(a / "seeds.csv")), without_wall(slurp(b / "seeds.csv"))) << p.label;
  }
  // Merging again changes nothing but run.json.
  const std::string before = slurp(d / "tasks" / sw.points[1].label / "ensemble.csv");
  EXPECT_EQ(merge_sweep(sw, o, "test"), 2u);
  EXPECT_EQ(slurp(d / "tasks" / sw.points[1].label / "ensemble.csv"), before);
}

TEST(SweepTasks, LocalRunnerStopsOnASignalAndResumes) {
  const fs::path d = test::scratch_dir("tasks") / "local";
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0]\n").string());
  SweepOptions o = options(d / "out");
  o.ensemble.jobs = 2;
  request_stop(SIGINT);
  EXPECT_EQ(run_sweep(sw, o, "test"), -1);
  request_stop(0);
  EXPECT_FALSE(fs::exists(d / "out" / sw.points[0].label / "summary.json"));
  EXPECT_EQ(run_sweep(sw, o, "test"), 1);  // the one point
  EXPECT_TRUE(fs::exists(d / "out" / sw.points[0].label / "summary.json"));
  EXPECT_EQ(run_sweep(sw, o, "test"), 0);
}

TEST(SweepTasks, SlurmScriptsRunEveryTaskRequeueOnExit75AndMergeAfterOk) {
  const fs::path d = test::scratch_dir("tasks") / "slurm";
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0, 50.0]\n").string());
  SweepOptions o = options(d / "out dir");  // a space: the scripts must quote paths
  o.ensemble.cache = (d / "cache").string();
  SlurmOptions so;
  so.binary = "/opt/imd/bin/intrudermd";
  so.workdir = d.string();
  so.partition = "long";
  so.time = "2-00:00:00";
  so.cpus = 4;
  so.max_running = 50;
  so.checkpoint_wall = 900;
  const SlurmScripts s = slurm_scripts(sw, o, so);
  auto has = [](const std::string& text, const std::string& what) {
    EXPECT_NE(text.find(what), std::string::npos) << "missing: " << what << "\n" << text;
  };
  has(s.array, "#SBATCH --array=0-3%50\n");
  has(s.array, "#SBATCH --cpus-per-task=4\n");
  has(s.array, "#SBATCH --time=2-00:00:00\n");
  has(s.array, "#SBATCH --partition=long\n");
  has(s.array, "#SBATCH --requeue\n");
  has(s.array, "#SBATCH --signal=TERM@120\n");
  has(s.array, "#SBATCH --open-mode=append\n");
  has(s.array, "export OMP_NUM_THREADS=4\n");
  has(s.array, "srun --ntasks=1 --cpus-per-task=4 '/opt/imd/bin/intrudermd' sweep '" +
                   (d / "sweep.toml").string() + "' --out '" + (d / "out dir").string() + "' --fingerprint " +
                   sweep_fingerprint(sw) + " --cache '" + (d / "cache").string() +
                   "' --checkpoint-wall 900 --threads 4 --progress-every 60 --task \"$SLURM_ARRAY_TASK_ID\"");
  has(s.array, "trap '");
  has(s.array, "if [ \"$rc\" -eq 75 ]; then");
  has(s.array, "scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"");
  has(s.merge, "--threads 4 --merge\n");
  has(s.merge, "#SBATCH --partition=long\n");
  has(s.submit, " --pending)\n");
  has(s.submit, "squeue -h --me -n 'imd-tiny,imd-tiny-merge'");
  has(s.submit, "--array=\"$pending%50\"");
  has(s.submit, "--dependency=afterok:$array --kill-on-invalid-dep=yes");
  // Bash accepts all three, and the files written are the strings returned.
  const std::string dir = write_slurm_scripts(sw, o, so);
  for (const char* f : {"array.sbatch", "merge.sbatch", "submit.sh"}) {
    const std::string cmd = "bash -n '" + (fs::path(dir) / f).string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  EXPECT_EQ(slurp(fs::path(dir) / "array.sbatch"), s.array);
  EXPECT_TRUE(fs::is_directory(fs::path(dir) / "logs"));
  so.time = "48h";
  EXPECT_THROW(slurm_scripts(sw, o, so), InputError);
}

// Tasks of one seed at different forces (a job array runs them at once) write the same prepared
// state into the shared cache: concurrent writers of one state file must not collide.
TEST(SweepTasks, ConcurrentWritersOfOneStateFileDoNotCollide) {
  const fs::path d = test::scratch_dir("tasks") / "race";
  fs::remove_all(d);
  fs::create_directories(d);
  const System sys = test::random_fluid(0.2, {8.0, 8.0, 8.0}, 0.0, 7);
  const std::string path = (d / "prep.xyz").string();
  std::atomic<int> errors{0};
  auto writer = [&]() {
    for (int i = 0; i < 200; ++i) {
      try {
        write_state(path, sys, {{"Time", "0"}});
      } catch (const std::exception&) { ++errors; }
    }
  };
  std::thread a(writer), b(writer);
  a.join();
  b.join();
  EXPECT_EQ(errors.load(), 0);
  System back = sys;
  ASSERT_NO_THROW(read_state(path, back, sys.grains.size()));
  EXPECT_EQ(back.grains.x, sys.grains.x);
  std::size_t left = 0;
  for (auto& e : fs::directory_iterator(d)) left += e.path().filename() != "prep.xyz";
  EXPECT_EQ(left, 0u) << "temporary files left behind";
}

// A sweep file edited after some seeds ran (same labels, other values) must not mix the old seeds
// with the new scene: tasks and the merge refuse, naming the point's scene file.
TEST(SweepTasks, RefusesSeedsOfAnotherScene) {
  const fs::path d = test::scratch_dir("tasks") / "edited";
  const fs::path file = write_files(d, "\"drive.force\" = [5.0]\n");
  const SweepOptions o = options(d / "out");
  const Sweep before = load_sweep(file.string());
  EXPECT_EQ(run_sweep_task(before, o, 0), 0);
  EXPECT_EQ(run_sweep_task(before, o, 1), 0);
  std::ofstream(file) << "name = \"tiny\"\nscene = \"tiny.toml\"\n[set]\n\"drive.xi\" = "
                         "2.0\n[vary]\n\"drive.force\" = [5.0]\n";
  const Sweep after = load_sweep(file.string());
  ASSERT_EQ(after.points[0].label, before.points[0].label);
  for (std::size_t task : {0u, 1u}) {
    try {
      run_sweep_task(after, o, task);
      FAIL() << "task " << task << " ran against seeds of another scene";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("scene.toml: this point was run with another scene"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(merge_sweep(after, o, "test"), InputError);
  EXPECT_EQ(merge_sweep(before, o, "test"), 1u);
}

// Two equal values in a [vary] list would be two points in one directory, counted twice by the
// fits: refused, naming the file, the key and the value, however the value is spelled.
TEST(SweepTasks, RefusesDuplicateValuesInAVaryList) {
  const fs::path d = test::scratch_dir("tasks") / "duplicates";
  for (const char* list : {"[5.0, 50.0, 5.0]", "[10, 10.0]", "[1e1, 10.0]"}) {
    const fs::path file = write_files(d, std::string("\"drive.force\" = ") + list + "\n");
    try {
      load_sweep(file.string());
      FAIL() << list << " was accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(file.string() + ": vary.drive.force: the value "), std::string::npos) << m;
      EXPECT_NE(m.find("is listed twice"), std::string::npos) << m;
    }
  }
  EXPECT_NO_THROW(
      load_sweep(write_files(d, "\"drive.force\" = [5.0, 50.0]\n\"seeds.count\" = [2, 3]\n").string()));
}

// A seed that fails leaves seed_NNN.failed with the reason; the error names the sweep, point,
// seed and task and keeps its class (an I/O failure stays an IoError, exit code 5); the task is
// listed as failed and pending; a rerun that succeeds removes the marker.
TEST(SweepTasks, FailedTaskLeavesAMarkerKeepsItsClassAndIsRerun) {
  const fs::path d = test::scratch_dir("tasks") / "failed";
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0]\n").string());
  const SweepOptions o = options(d / "out");
  const fs::path blocker = d / "out" / "drive.force=5.0" / "seed_001.csv";
  fs::create_directories(blocker);  // the seed's series cannot be written
  const SweepTask t = sweep_tasks(sw)[1];
  try {
    run_sweep_task(sw, o, 1);
    FAIL() << "the task ran with its series file a directory";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("sweep tiny, point drive.force=5.0, seed 1 (task 1): ", 0), 0u)
        << e.what();
  }
  const fs::path marker = d / "out" / "drive.force=5.0" / "seed_001.failed";
  ASSERT_TRUE(fs::exists(marker));
  EXPECT_NE(slurp(marker).find("seed 1 (task 1): "), std::string::npos) << slurp(marker);
  EXPECT_EQ(task_state(sw, o, t), TaskState::Failed);
  EXPECT_STREQ(task_state_name(TaskState::Failed), "failed");
  // The local runner rethrows the same class.
  EXPECT_THROW(run_sweep(sw, o, "test"), IoError);
  fs::remove(blocker);
  EXPECT_EQ(run_sweep_task(sw, o, 1), 0);
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_EQ(task_state(sw, o, t), TaskState::Done);
}

// A result file torn or edited is never counted: not done for --list-tasks and --pending, not
// merged; the task's rerun moves it aside (kept, as .corrupt) and writes a good one.
TEST(SweepTasks, CorruptedOrTruncatedResultIsNeverCountedAsDone) {
  const fs::path d = test::scratch_dir("tasks") / "corrupt";
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0]\n").string());
  const SweepOptions o = options(d / "out");
  for (std::size_t i : {0u, 1u}) ASSERT_EQ(run_sweep_task(sw, o, i), 0);
  const fs::path dir = d / "out" / "drive.force=5.0";
  const fs::path result = dir / "seed_001.result";
  const std::string good = slurp(result);
  for (int fault = 0; fault < 2; ++fault) {
    std::string bad = good;
    if (fault == 0)
      bad[bad.size() / 2] ^= 0x01;  // one bit of one number
    else
      bad.resize(bad.size() - 9);  // cut short
    std::ofstream(result, std::ios::binary | std::ios::trunc) << bad;
    fs::remove(dir / "summary.json");
    EXPECT_EQ(task_state(sw, o, sweep_tasks(sw)[1]), TaskState::Corrupt) << "fault " << fault;
    EXPECT_EQ(merge_sweep(sw, o, "test"), 0u) << "fault " << fault;
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
  }
  EXPECT_EQ(run_sweep_task(sw, o, 1), 0);
  EXPECT_TRUE(fs::exists(dir / "seed_001.result.corrupt"));
  EXPECT_EQ(task_state(sw, o, sweep_tasks(sw)[1]), TaskState::Done);
  EXPECT_EQ(slurp(result).size(), good.size());
  EXPECT_EQ(merge_sweep(sw, o, "test"), 1u);
}

// While another process holds a task, a second one is refused at once, naming the lock and the
// holder, and writes nothing into the task's files.
TEST(SweepTasks, SecondRunOfATaskIsRefusedWhileTheFirstHoldsIt) {
  const fs::path d = test::scratch_dir("tasks") / "locked";
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0]\n").string());
  const SweepOptions o = options(d / "out");
  const fs::path dir = d / "out" / "drive.force=5.0";
  fs::create_directories(dir);
  {
    const TaskLock held((dir / "seed_000.lock").string());
    try {
      run_sweep_task(sw, o, 0);
      FAIL() << "the task ran while locked";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("seed_000.lock: this task is being run by pid "),
                std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "seed_000.csv"));
    EXPECT_FALSE(fs::exists(dir / "seed_000.failed"));
    EXPECT_EQ(run_sweep_task(sw, o, 1), 0);  // the other seed is not locked
  }
  EXPECT_EQ(run_sweep_task(sw, o, 0), 0);
  EXPECT_EQ(task_state(sw, o, sweep_tasks(sw)[0]), TaskState::Done);
}

// Every value that reaches a script is checked: a newline or a shell character in an option
// cannot add a command or end the #SBATCH block.
TEST(SweepTasks, SlurmValuesCannotInjectCommands) {
  const fs::path d = test::scratch_dir("tasks") / "inject";
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0]\n").string());
  const SweepOptions o = options(d / "out");
  SlurmOptions base;
  base.binary = "/opt/imd/bin/intrudermd";
  base.workdir = d.string();
  auto refused = [&](SlurmOptions so, const std::string& what) {
    try {
      slurm_scripts(sw, o, so);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  SlurmOptions so = base;
  so.partition = "long\ntouch /tmp/pwned";
  refused(so, "--partition");
  so = base, so.partition = "long;reboot";
  refused(so, "--partition");
  so = base, so.account = "proj$(id)";
  refused(so, "--account");
  so = base, so.time = "1:00:00\n#SBATCH --mem=1T";
  refused(so, "--time");
  so = base, so.binary = "/opt/imd\n/rm";
  refused(so, "--binary");
  so = base, so.workdir = (d / "a\"b").string();
  refused(so, "the working directory");
  SweepOptions pct = o;
  pct.out = (d / "out%j").string();
  try {
    slurm_scripts(sw, pct, base);
    ADD_FAILURE() << "accepted a % in --out";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos) << e.what();
  }
  // Accepted values with shell characters are inert: quoted where a shell reads them.
  so = base, so.binary = "/opt/i md/$(touch pwned)/intrudermd", so.account = "proj-1", so.partition = "a,b";
  const SlurmScripts s = slurm_scripts(sw, o, so);
  EXPECT_NE(s.array.find("'/opt/i md/$(touch pwned)/intrudermd' sweep"), std::string::npos) << s.array;
  EXPECT_NE(s.array.find("#SBATCH --account=proj-1\n"), std::string::npos);
  EXPECT_NE(s.merge.find("#SBATCH --account=proj-1\n"), std::string::npos);
  // The extra sbatch arguments of submit.sh reach the merge job too.
  EXPECT_NE(s.submit.find("merge=$(sbatch --parsable $dependency \"$@\" \"$here/merge.sbatch\")"),
            std::string::npos)
      << s.submit;
}

// The sweep's name becomes a directory and a job name: only plain characters.
TEST(SweepTasks, RefusesSweepNamesThatAreNotPlain) {
  const fs::path d = test::scratch_dir("tasks") / "names";
  for (const char* name : {"", "../up", "a b", "x\\ny", "$(id)", ".hidden"}) {
    const fs::path file = write_files(d, "\"drive.force\" = [5.0]\n");
    std::ofstream(file) << "name = \"" << name
                        << "\"\nscene = \"tiny.toml\"\n[vary]\n\"drive.force\" = [5.0]\n";
    EXPECT_THROW(load_sweep(file.string()), InputError) << name;
  }
}
