// Run directories and checked writes: what --force may replace, the names that may become
// runs/<name>, the swap of a staged run, temporaries of dead processes, and writes that fail.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/output_file.hpp"
#include "intrudermd/io/run_directory.hpp"
#include "support.hpp"

using namespace imd;
namespace fs = std::filesystem;

namespace {

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("imd_rundir_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string refusal(const std::string& out, const std::vector<std::string>& kept = {}) {
  try {
    check_replaceable(out, kept);
  } catch (const InputError& e) { return e.what(); }
  return "";
}

}  // namespace

TEST(RunDirectory, ForceNeverReplacesTheRootHomeOrTheWorkingDirectory) {
  EXPECT_NE(refusal("/").find("it is the root directory"), std::string::npos) << refusal("/");
  EXPECT_NE(refusal(".").find("it is the working directory"), std::string::npos);
  EXPECT_NE(refusal("..").find("it holds the working directory"), std::string::npos);
  const fs::path home = scratch() / "home";
  fs::create_directories(home);
  std::ofstream(home / kRunMarker) << "x";
  const std::string saved = std::getenv("HOME") ? std::getenv("HOME") : "";
  ::setenv("HOME", home.c_str(), 1);
  EXPECT_NE(refusal(home.string()).find("it is $HOME"), std::string::npos) << refusal(home.string());
  ::setenv("HOME", saved.c_str(), 1);
}

TEST(RunDirectory, ForceReplacesOnlyRunsOfOursHoldingNoInput) {
  const fs::path d = scratch() / "user";
  fs::create_directories(d);
  EXPECT_NE(refusal(d.string()).find("intrudermd did not create it"), std::string::npos);
  std::ofstream(d / "scene.toml") << "x";
  EXPECT_NE(refusal(d.string()).find("intrudermd did not create it"), std::string::npos);  // no run.json
  std::ofstream(d / "run.json") << "{}";
  EXPECT_EQ(refusal(d.string()), "");  // an older run
  EXPECT_NE(refusal(d.string(), {(d / "scene.toml").string()}).find("it holds"), std::string::npos);
  EXPECT_NE(refusal(d.string(), {(d / "cache" / "not_yet").string()}).find("it holds"), std::string::npos);
  EXPECT_EQ(refusal(d.string(), {(scratch() / "elsewhere.toml").string()}), "");
  const fs::path f = scratch() / "file";
  std::ofstream(f) << "x";
  EXPECT_NE(refusal(f.string()).find("it is a file"), std::string::npos);
  fs::remove(scratch() / "link");
  fs::create_directory_symlink(d, scratch() / "link");
  EXPECT_NE(refusal((scratch() / "link").string()).find("symbolic link"), std::string::npos);
}

TEST(RunDirectory, NamesStayInsideRuns) {
  EXPECT_NO_THROW(check_run_name("paper_phi030_k3", "s.toml: name"));
  EXPECT_NO_THROW(check_run_name("drive.force=10.0", "s.toml: name"));
  for (const char* bad : {"", "../x", "a/b", "..", ".", "x..y", "a\"b", "a\nb"})
    EXPECT_THROW(check_run_name(bad, "s.toml: name"), InputError) << bad;
  EXPECT_EQ(default_run_directory("fig3", "s: name"), "runs/fig3");
}

TEST(RunDirectory, AStagedRunReplacesTheOldOneWhole) {
  const fs::path out = scratch() / "run", staged = staging_directory(out.string());
  fs::remove_all(out);
  fs::create_directories(out);
  std::ofstream(out / "old.csv") << "old";
  fs::create_directories(staged);
  std::ofstream(fs::path(staged) / "new.csv") << "new";
  replace_directory(out.string(), staged);
  EXPECT_TRUE(fs::exists(out / "new.csv"));
  EXPECT_FALSE(fs::exists(out / "old.csv"));
  EXPECT_FALSE(fs::exists(staged));
  for (const auto& e : fs::directory_iterator(scratch()))
    EXPECT_EQ(e.path().filename().string().find("run.old"), std::string::npos) << e.path();
}

TEST(OutputFile, WritesWholeOrNotAtAllAndSaysWhy) {
  const fs::path d = scratch() / "atomic";
  fs::remove_all(d);
  fs::create_directories(d);
  write_file_atomically((d / "a.json").string(), "{}\n");
  EXPECT_EQ(test::slurp(d / "a.json"), "{}\n");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left
  try {
    write_file_atomically((d / "missing" / "b.json").string(), "{}");
    ADD_FAILURE() << "wrote into a directory that does not exist";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing/b.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}

TEST(OutputFile, AStreamOnAFullDiskFailsAtTheWrite) {
  // /dev/full: every write fails with ENOSPC, as on a disk that has filled up.
  OutputStream s("/dev/full", false);
  try {
    s.print("t,V_x\n");
    s.flush();
    ADD_FAILURE() << "a write to /dev/full succeeded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: writing failed: No space left on device"),
              std::string::npos)
        << e.what();
  }
}

TEST(OutputFile, TemporariesOfDeadProcessesGoOthersStay) {
  const fs::path d = scratch() / "stale";
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string mine = private_temporary((d / "x.csv").string());
  const std::string stem = mine.substr(0, mine.rfind(".tmp.") + 5);  // <path>.tmp.
  std::string host = mine.substr(stem.size());
  host = host.substr(0, host.find('.' + std::to_string(::getpid()) + '.'));
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string stale = stem + host + "." + std::to_string(dead) + ".1";
  const std::string alive = stem + host + "." + std::to_string(getppid()) + ".1";
  for (const auto& f : {stale, alive, (d / "notes.tmp").string(), mine}) std::ofstream(f) << "x";
  EXPECT_EQ(remove_stale_temporaries(d.string()), 1u);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(alive));
  EXPECT_TRUE(fs::exists(d / "notes.tmp"));
  EXPECT_TRUE(fs::exists(mine));  // this process's own
}
