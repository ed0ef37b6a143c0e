// rsc-bench --slurm on a real one-node Slurm cluster (issue 17). These tests
// run through tools/scripts/slurm-local.sh, which starts munged, slurmctld and slurmd
// and sets RSC_SLURM_TEST=1 and SLURM_CONF (the README's test command does
// that); on their own they skip, except under CI, where a missing cluster is
// a failure.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>

#include "bench_compare.h"
#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::readFile;
using test::run;
using test::RunResult;
using test::shellQuote;

const std::string kBench = test::program("rsc-bench");

class Slurm : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* flag = std::getenv("RSC_SLURM_TEST");
    if (flag && std::string(flag) == "1") {
      root_ = test::tempDir("slurm");
      return;
    }
    if (std::getenv("CI"))
      FAIL() << "no Slurm cluster: under CI the Slurm tests must run through "
                "tools/scripts/slurm-local.sh run -- ...";
    GTEST_SKIP() << "needs a Slurm cluster: run `tools/scripts/slurm-local.sh run -- ctest "
                    "--test-dir build -L slurm`";
  }
  void TearDown() override {
    if (!root_.empty() && !HasFailure()) fs::remove_all(root_);
  }
  std::string scene(const char* name) const { return shellQuote(test::scenesDir() / name); }
  // Job ids rsc-bench --slurm wrote to OUT/slurm/jobs.txt ("prepare N" ...).
  static std::map<std::string, std::string> jobs(const fs::path& out) {
    std::map<std::string, std::string> ids;
    std::ifstream in(out / "slurm" / "jobs.txt");
    std::string what, id;
    while (in >> what >> id) ids[what] = id;
    return ids;
  }
  // Waits until `job` has left the queue.
  bool waitGone(const std::string& job, int seconds) {
    for (int i = 0; i < seconds * 2; ++i) {
      const RunResult q = run("squeue -h -j " + job + " -o %i", root_);
      if (q.code != 0 || q.output.find_first_not_of(" \n") == std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    return false;
  }
  fs::path root_;
};

// planar_cubicle and tools, 20 seeds each, as a 4-task job array, merged:
// the same trial records as the same sweep run locally.
TEST_F(Slurm, ArraySweepEqualsTheSameSweepRunLocally) {
  const std::string sweep = kBench + " " + scene("planar_cubicle") + " " + scene("tools") +
                            " --mode fast --trials 20 --time-limit 20";
  const RunResult local = run(sweep + " --jobs 2 -q --out " + shellQuote(root_ / "local"), root_);
  ASSERT_EQ(local.code, 0) << local.output;
  const RunResult slurm =
      run(sweep + " --slurm --slurm-tasks 4 --cpus-per-task 1 --slurm-time 00:30:00 --wait --out " +
              shellQuote(root_ / "slurm"),
          root_);
  ASSERT_EQ(slurm.code, 0) << slurm.output;
  for (const char* part : {"submitted 40 trial(s) in 4 array task(s)",
                           "squeue:", "Outputs:", "final state:", "rsc-merge COMPLETED exit 0:0"})
    EXPECT_TRUE(contains(slurm.output, part)) << part << "\n" << slurm.output;
  for (int i = 1; i <= 4; ++i) {
    const fs::path shard = root_ / "slurm" / "shards" / ("shard-" + std::to_string(i) + ".json");
    ASSERT_TRUE(fs::exists(shard)) << shard;
    EXPECT_EQ(json::parse(readFile(shard))["trials_detail"].size(), 10u) << shard;
    EXPECT_TRUE(contains(
        readFile(root_ / "slurm" / "slurm" / "logs" / ("trials-" + std::to_string(i) + ".log")),
        "using the scenes and caches prepared in"))
        << "task " << i << " built caches of its own";
  }
  const json a = json::parse(readFile(root_ / "local" / "bench.json"));
  const json b = json::parse(readFile(root_ / "slurm" / "bench.json"));
  ASSERT_EQ(b["trials_detail"].size(), 40u);
  EXPECT_EQ(test::withoutTimings(b["trials_detail"]), test::withoutTimings(a["trials_detail"]));
  EXPECT_EQ(test::withoutTimings(b), test::withoutTimings(a));
  EXPECT_TRUE(fs::exists(root_ / "slurm" / "bench.md"));
}

// One array task cancelled before it runs: the merge still runs (afterany),
// names that task's trials as missing and fails.
TEST_F(Slurm, CancelledArrayTaskIsNamedMissingAndTheMergeFails) {
  const fs::path out = root_ / "cancel";
  const RunResult submit =
      run(kBench + " " + scene("planar_cubicle") +
              " --mode fast --trials 8 --time-limit 20 --slurm --slurm-tasks 4 --hold --out " +
              shellQuote(out),
          root_);
  ASSERT_EQ(submit.code, 0) << submit.output;
  EXPECT_TRUE(contains(submit.output, "(held: scontrol release")) << submit.output;
  const auto ids = jobs(out);
  ASSERT_TRUE(ids.count("trials") && ids.count("merge")) << readFile(out / "slurm" / "jobs.txt");
  RunResult r = run("scancel " + ids.at("trials") + "_2", root_);
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("scontrol release " + ids.at("trials"), root_);
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(waitGone(ids.at("merge"), 300)) << "the merge job did not end within 300 s";

  EXPECT_EQ(readFile(out / "slurm" / "merge.exit"), "1\n");
  const RunResult state = run("scontrol -o show job " + ids.at("merge"), root_);
  EXPECT_TRUE(contains(state.output, "JobState=FAILED")) << state.output;
  const std::string log = readFile(out / "slurm" / "logs" / "merge.log");
  EXPECT_TRUE(contains(log, "2 trial(s) missing")) << log;
  EXPECT_TRUE(contains(log, "planar_cubicle/fast/seed 3, planar_cubicle/fast/seed 4")) << log;
  const json j = json::parse(readFile(out / "bench.json"));
  ASSERT_EQ(j["missing_trials"].size(), 2u);
  EXPECT_EQ(j["trials_detail"].size(), 6u);
  EXPECT_FALSE(fs::exists(out / "shards" / "shard-2.json"));
}

}  // namespace
}  // namespace rsc
