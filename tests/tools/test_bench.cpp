// rsc-bench and rsc-make-clutter as separate processes (issue 6): a small run
// on the shipped planar cubicle in both modes, the structure of its JSON and
// Markdown, that every reported solved plan was validated (and replays), seeds
// 1..N, exit codes for bad arguments, and generated clutter scenes that load
// with the counts asked for.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench_compare.h"
#include "rsc/bench/bench.h"
#include "rsc/model/scene.h"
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
const std::string kClutter = test::program("rsc-make-clutter");
const std::string kValidate = test::program("rsc-validate");

// Every line of each Markdown table has as many cells as its header.
void expectWellFormedTables(const std::string& md) {
  std::istringstream in(md);
  std::string line;
  int header_cells = -1, line_no = 0;
  auto cells = [](const std::string& l) {
    return static_cast<int>(std::count(l.begin(), l.end(), '|'));
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] != '|') {
      header_cells = -1;
      continue;
    }
    if (header_cells < 0)
      header_cells = cells(line);
    else
      EXPECT_EQ(cells(line), header_cells) << "Markdown line " << line_no << ": " << line;
  }
}

class Bench : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(test::tempDir("bench"));
    // Both modes, 3 trials on 2 processes; the caches, plans and logs go to
    // the output folder, never into the scene.
    const RunResult r =
        run(kBench + " " + shellQuote(test::scenesDir() / "planar_cubicle") +
                " --trials 3 --jobs 2 --mode fast,paper --time-limit 20 --out " +
                shellQuote(*root_ / "out") + " --json " + shellQuote(*root_ / "bench.json") +
                " --markdown " + shellQuote(*root_ / "bench.md"),
            *root_);
    code_ = r.code;
    output_ = new std::string(r.output);
  }
  static void TearDownTestSuite() {
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (suite && suite->Passed()) fs::remove_all(*root_);
    delete root_;
    delete output_;
  }
  static json results() { return json::parse(readFile(*root_ / "bench.json")); }

  static fs::path* root_;
  static int code_;
  static std::string* output_;
};
fs::path* Bench::root_ = nullptr;
int Bench::code_ = -1;
std::string* Bench::output_ = nullptr;

TEST(BenchSummary, PlannerThatProvesItImpossibleNeverSolvesRatherThanRunningOutOfTime) {
  using namespace rsc::bench;
  std::vector<TrialRecord> records;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    TrialRecord fast;
    fast.scene = "swap";
    fast.mode = "fast";
    fast.seed = seed;
    fast.status = TrialStatus::Solved;
    fast.stats.t_total = 0.1 * static_cast<double>(seed);
    records.push_back(fast);
    TrialRecord proved = fast;
    proved.mode = "planner:rsc";
    proved.status = TrialStatus::NoPlan;
    proved.message = "rsc-plan: swap: no plan: monotone planning ... (cycle 'a' -> 'b' -> 'a')";
    records.push_back(proved);
    TrialRecord slow = proved;
    slow.mode = "paper";
    slow.message = "rsc-plan: swap: no plan: time limit 30 s reached after 9 sampling round(s)";
    records.push_back(slow);
  }
  const CellSummary base = summarize("swap", "fast", records);
  const CellSummary never = summarize("swap", "planner:rsc", records);
  const CellSummary limit = summarize("swap", "paper", records);
  EXPECT_DOUBLE_EQ(*base.median_all, 0.25);
  EXPECT_EQ(never.gave_up, 4);
  EXPECT_TRUE(never.never());
  EXPECT_FALSE(ratioOfMedians(never, base, 30.0).value.has_value());
  EXPECT_EQ(limit.gave_up, 0);
  EXPECT_FALSE(limit.never());
  const Ratio r = ratioOfMedians(limit, base, 30.0);
  ASSERT_TRUE(r.value.has_value());
  EXPECT_TRUE(r.lower_bound);
  EXPECT_DOUBLE_EQ(*r.value, 120.0);
  EXPECT_EQ(modeByName("planner:rsc").plan_args, (std::vector<std::string>{"--planner", "rsc"}));
  EXPECT_THROW(modeByName("planner:"), std::invalid_argument);
  EXPECT_THROW(modeByName("planner:a b"), std::invalid_argument);
  EXPECT_EQ(modeByName("planner:rsc-buffers").plan_args,
            (std::vector<std::string>{"--planner", "rsc-buffers"}));
  try {
    modeByName("planner:bogus");
    ADD_FAILURE() << "planner:bogus was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "unknown planner 'bogus'")) << e.what();
    EXPECT_TRUE(contains(e.what(), "known: rsc, rsc-buffers")) << e.what();
  }
}

TEST_F(Bench, JsonHasEveryTrialAndEverySolvedPlanWasValidated) {
  ASSERT_EQ(code_, 0) << *output_;
  const json j = results();
  EXPECT_EQ(j["format"], "rsc-bench/1");
  EXPECT_EQ(j["trials"], 3);
  EXPECT_EQ(j["jobs"], 2);
  ASSERT_EQ(j["modes"].size(), 2u);
  EXPECT_EQ(j["modes"][0]["name"], "fast");
  EXPECT_EQ(j["modes"][1]["name"], "paper");
  EXPECT_TRUE(j["modes"][0]["plan_args"].empty());
  EXPECT_EQ(j["modes"][1]["preprocess_args"], json({"--rejection-sampler"}));
  EXPECT_EQ(j["modes"][1]["plan_args"],
            json({"--discrete-swept-volume", "--no-approach-prefilter", "--fcl-only",
                  "--no-simplify", "--no-free-paths-first", "--no-blocking-graph"}));
  EXPECT_GE(j["machine"]["cores"].get<int>(), 1);
  EXPECT_GT(j["wall_seconds"].get<double>(), 0.0);

  ASSERT_EQ(j["scenes"].size(), 1u);
  const json& s = j["scenes"][0];
  EXPECT_EQ(s["name"], "planar_cubicle");
  EXPECT_EQ(s["movables"], 6);
  EXPECT_EQ(s["paper"]["figure"], "Fig. 7");
  EXPECT_DOUBLE_EQ(s["paper"]["t_total"].get<double>(), 7.15);
  EXPECT_TRUE(s["preprocess_seconds"].contains("exact"));
  EXPECT_TRUE(s["preprocess_seconds"].contains("rejection"));
  for (const std::string mode : {"fast", "paper"}) {
    SCOPED_TRACE(mode);
    const json& c = s["modes"][mode];
    EXPECT_EQ(c["trials"], 3);
    EXPECT_EQ(c["seeds"], json({1, 2, 3}));
    const int solved = c["solved"];
    EXPECT_EQ(solved + c["no_plan"].get<int>() + c["timeouts"].get<int>() + c["errors"].get<int>(),
              3);
    EXPECT_EQ(c["errors"], 0);
    EXPECT_DOUBLE_EQ(c["success_rate"].get<double>(), solved / 3.0);
    // Every solved plan was replayed and accepted.
    EXPECT_EQ(c["validated"], solved);
    if (solved > 0) {
      EXPECT_DOUBLE_EQ(c["valid_rate"].get<double>(), 1.0);
      const json& t = c["t_total"];
      EXPECT_EQ(t["n"], solved);
      EXPECT_LE(t["min"].get<double>(), t["median"].get<double>());
      EXPECT_LE(t["median"].get<double>(), t["p95"].get<double>());
      EXPECT_LE(t["p95"].get<double>(), t["max"].get<double>());
      EXPECT_LE(t["min"].get<double>(), t["mean"].get<double>());
      EXPECT_LE(t["mean"].get<double>(), t["max"].get<double>());
      // The goal object and at least one blocker move in the cubicle.
      EXPECT_GE(c["objects_moved_mean"].get<double>(), 2.0);
      for (const std::string comp : {"t_rrt", "t_sv", "t_place", "t_M", "t_N", "t_grasp"}) {
        EXPECT_GE(c["components_mean"][comp].get<double>(), 0.0) << comp;
        EXPECT_LE(c["components_mean"][comp].get<double>(), t["mean"].get<double>() * 1.0001)
            << comp;
        const double p = c["proportions"][comp];
        EXPECT_GE(p, 0.0) << comp;
        EXPECT_LE(p, 1.0001) << comp;
      }
    } else {
      EXPECT_TRUE(c["valid_rate"].is_null());
    }
  }
  EXPECT_TRUE(s["modes"]["paper"].contains("ratio_vs_fast"));
  EXPECT_FALSE(s["modes"]["fast"].contains("ratio_vs_fast"));

  // One record per scene, mode and seed; the stats are those of the plan file,
  // and the plan file replays.
  ASSERT_EQ(j["trials_detail"].size(), 6u);
  std::map<std::string, std::set<int>> seeds;
  bool replayed = false;
  for (const json& t : j["trials_detail"]) {
    seeds[t["mode"]].insert(t["seed"].get<int>());
    if (t["status"] != "solved") {
      EXPECT_FALSE(t["validated"].get<bool>());
      continue;
    }
    EXPECT_TRUE(t["validated"].get<bool>()) << t.dump();
    EXPECT_EQ(t["validate_exit"], 0);
    char stem[32];
    std::snprintf(stem, sizeof stem, "seed-%04d.plan.json", t["seed"].get<int>());
    const fs::path plan = *root_ / "out" / "planar_cubicle" / t["mode"].get<std::string>() / stem;
    ASSERT_TRUE(fs::exists(plan)) << plan;
    const json pj = json::parse(readFile(plan));
    EXPECT_EQ(pj["stats"]["seed"], t["seed"]);
    EXPECT_DOUBLE_EQ(pj["stats"]["t_total"].get<double>(), t["t_total"].get<double>());
    EXPECT_EQ(pj["objects_moved"].size(), t["objects_moved"].get<size_t>());
    if (!replayed) {
      const RunResult v =
          run(kValidate + " -q " + shellQuote(test::scenesDir() / "planar_cubicle") + " " +
                  shellQuote(plan),
              *root_);
      EXPECT_EQ(v.code, 0) << v.output;
      replayed = true;
    }
  }
  EXPECT_EQ(seeds["fast"], (std::set<int>{1, 2, 3}));
  EXPECT_EQ(seeds["paper"], (std::set<int>{1, 2, 3}));
  EXPECT_TRUE(j["table2"].contains("fast"));
  EXPECT_DOUBLE_EQ(j["paper_table2"]["t_rrt"].get<double>(), 0.467);
  // One cache per preprocessing configuration, in the output folder.
  EXPECT_TRUE(fs::exists(*root_ / "out" / "planar_cubicle" / "cache-exact.rsccache"));
  EXPECT_TRUE(fs::exists(*root_ / "out" / "planar_cubicle" / "cache-rejection.rsccache"));
}

TEST_F(Bench, MarkdownMirrorsTablesOneAndTwoWithThePapersFigures) {
  ASSERT_EQ(code_, 0) << *output_;
  const std::string md = readFile(*root_ / "bench.md");
  EXPECT_TRUE(contains(md, "## Table I")) << md;
  EXPECT_TRUE(contains(md, "## Table II")) << md;
  EXPECT_TRUE(contains(md, "### planar_cubicle (paper Fig. 7)")) << md;
  EXPECT_TRUE(contains(md, "| | paper (2007) | fast | paper | paper / fast |")) << md;
  // The paper's Fig. 7 row of Table I and its Table II, beside ours.
  for (const char* v :
       {"| m̄ | 4.6 |", "| t_total | 7.15 |", "| t_rrt | 2.63 |", "| t_grasp | 0.71 |",
        "| RRT | 46.7% |", "| SV | 22.9% |", "| Grasp | 12.5% |", "| Total | 100% |"})
    EXPECT_TRUE(contains(md, v)) << v << "\n" << md;
  EXPECT_TRUE(contains(md, "| planar_cubicle | fast | 3 |")) << md;
  EXPECT_TRUE(contains(md, "| planar_cubicle | paper | 3 |")) << md;
  const json j = results();
  const int invalid = j["scenes"][0]["modes"]["fast"]["solved"].get<int>() -
                      j["scenes"][0]["modes"]["fast"]["validated"].get<int>();
  if (invalid == 0) {
    EXPECT_TRUE(contains(md, "Every solved plan passed rsc-validate.")) << md;
  }
  expectWellFormedTables(md);
}

TEST_F(Bench, MergeOfOneRunGivesTheSameSummary) {
  ASSERT_EQ(code_, 0) << *output_;
  const RunResult r =
      run(kBench + " --merge " + shellQuote(*root_ / "bench.json") + " -q --out " +
              shellQuote(*root_ / "merged") + " --json " + shellQuote(*root_ / "merged.json"),
          *root_);
  ASSERT_EQ(r.code, 0) << r.output;
  const json a = results(), b = json::parse(readFile(*root_ / "merged.json"));
  EXPECT_EQ(a["scenes"][0]["modes"], b["scenes"][0]["modes"]);
  EXPECT_EQ(a["trials_detail"], b["trials_detail"]);
  EXPECT_TRUE(fs::exists(*root_ / "merged" / "bench.md"));
}

TEST_F(Bench, BadArgumentsExitWithTwo) {
  const std::string scene = shellQuote(test::scenesDir() / "planar_cubicle");
  const std::string out = " --out " + shellQuote(*root_ / "bad");
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"", "SCENE_DIR"},
      {scene + " --trials 0" + out, "--trials"},
      {scene + " --jobs x" + out, "--jobs"},
      {scene + " --mode bogus" + out, "bogus"},
      {scene + " --ablate no-such-flag" + out, "no-such-flag"},
      {shellQuote(*root_ / "no_such_scene") + out, "no_such_scene"},
      {scene + " --bin-dir " + shellQuote(*root_ / "no_bin") + out, "rsc-plan"},
      {"--merge " + shellQuote(*root_ / "no_such.json") + out, "no_such.json"},
      // rsc-bench --motion (issue 26): the folder and the scenarios named.
      {"--motion " + shellQuote(*root_ / "no_such_problems") + out, "no_such_problems"},
      {"--motion " + shellQuote(fs::path(RSC_TEST_DATA_DIR) / "motion_bench") +
           " --scenarios kitchen" + out,
       "kitchen"},
      {"--motion " + shellQuote(fs::path(RSC_TEST_DATA_DIR) / "motion_bench") + " " + scene + out,
       "SCENE_DIR"},
  };
  for (const Case& c : cases) {
    const RunResult r = run(kBench + " " + c.args, *root_);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, c.says)) << c.args << "\n" << r.output;
  }
  const RunResult help = run(kBench + " --help", *root_);
  EXPECT_EQ(help.code, 0);
  EXPECT_TRUE(contains(help.output, "Exit codes")) << help.output;
}

// Issue 23: a merge that cannot write one of its outputs leaves none of them
// (the destinations are checked before anything is written) and every
// earlier output as it was.
TEST_F(Bench, AFailingMergeLeavesNothingBehind) {
  ASSERT_EQ(code_, 0) << *output_;
  const std::string input = " --merge " + shellQuote(*root_ / "bench.json") + " -q";
  const fs::path dir = *root_ / "a_folder";
  fs::create_directories(dir);
  RunResult r =
      run(kBench + input + " --out " + shellQuote(*root_ / "m") + " --markdown " + shellQuote(dir),
          *root_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--markdown: " + dir.string() + " is a directory")) << r.output;
  EXPECT_FALSE(fs::exists(*root_ / "m")) << "m/bench.json or m/ left behind";
  r = run(kBench + input + " --out " + shellQuote(*root_ / "m") + " --json " +
              shellQuote(dir / "x" / "y.json") + " --plot " + shellQuote(dir),
          *root_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--plot: ")) << r.output;
  EXPECT_FALSE(fs::exists(*root_ / "m"));
  EXPECT_FALSE(fs::exists(dir / "x"));
  // Earlier summaries stay as they were.
  r = run(kBench + input + " --out " + shellQuote(*root_ / "kept"), *root_);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ofstream(*root_ / "kept" / "bench.json", std::ios::app) << "\n";
  const std::string earlier = readFile(*root_ / "kept" / "bench.json");
  r = run(
      kBench + input + " --out " + shellQuote(*root_ / "kept") + " --markdown " + shellQuote(dir),
      *root_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(readFile(*root_ / "kept" / "bench.json"), earlier);
  for (const auto& e : fs::directory_iterator(*root_ / "kept"))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// --merge of what is not an rsc-bench result: a FIFO is refused by name
// without blocking; JSON of another shape names the file and what was
// expected, not nlohmann's exception.
TEST_F(Bench, MergeRefusesWhatIsNotAResultByName) {
  const fs::path fifo = *root_ / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  RunResult r = run("timeout 60 " + kBench + " --merge " + shellQuote(fifo) + " --out " +
                        shellQuote(*root_ / "f"),
                    *root_);
  EXPECT_EQ(r.code, 2) << "124: blocked on the FIFO\n" << r.output;
  EXPECT_TRUE(contains(r.output, "fifo.json: rsc-bench result is a FIFO, not a regular file"))
      << r.output;
  const std::pair<std::string, std::string> cases[] = {
      {"[]",
       "array.json: expected a JSON object (an rsc-bench result, format rsc-bench/1), got an "
       "array"},
      {"3",
       "array.json: expected a JSON object (an rsc-bench result, format rsc-bench/1), got a "
       "number"},
      {"{\"format\": \"rsc-bench/1\", \"trials\": \"x\"}",
       "array.json: not a valid rsc-bench result (format rsc-bench/1): type must be number, but is "
       "string"},
      {"{\"format\": 1}", "array.json: not a valid rsc-bench result (format rsc-bench/1): "},
  };
  for (const auto& [text, says] : cases) {
    std::ofstream(*root_ / "array.json") << text;
    r = run(kBench + " --merge " + shellQuote(*root_ / "array.json") + " --out " +
                shellQuote(*root_ / "f"),
            *root_);
    EXPECT_EQ(r.code, 2) << text << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, says)) << text << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "json.exception")) << text << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(*root_ / "f"));
}

// --- shards (issue 17) ---------------------------------------------------------

class BenchShards : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { root_ = new fs::path(test::tempDir("bench_shards")); }
  static void TearDownTestSuite() {
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (suite && suite->Passed()) fs::remove_all(*root_);
    delete root_;
  }
  // planar_cubicle, fast mode, 5 seeds: the sweep every test here shards.
  static std::string sweep(const std::string& out) {
    return kBench + " " + shellQuote(test::scenesDir() / "planar_cubicle") +
           " --mode fast --trials 5 --time-limit 20 -q --out " + shellQuote(*root_ / out);
  }
  static json load(const std::string& out) {
    return json::parse(readFile(*root_ / out / "bench.json"));
  }
  static fs::path* root_;
};
fs::path* BenchShards::root_ = nullptr;

TEST_F(BenchShards, MergeOfAllShardsIsTheUnshardedRun) {
  RunResult r = run(sweep("full") + " --jobs 2", *root_);
  ASSERT_EQ(r.code, 0) << r.output;
  // Caches built once, then three shards from them (as the array tasks do).
  r = run(sweep("sharded") + " --prepare-only", *root_);
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(*root_ / "sharded" / "prepared.json"));
  EXPECT_FALSE(fs::exists(*root_ / "sharded" / "bench.json")) << "--prepare-only runs no trial";
  std::string shards;
  const size_t expected_sizes[] = {1, 2, 2};  // 5 trials in 3 contiguous slices
  for (int i = 1; i <= 3; ++i) {
    const fs::path json_out = *root_ / ("shard-" + std::to_string(i) + ".json");
    r = run(sweep("sharded") + " --prepared --shard " + std::to_string(i) + "/3 --json " +
                shellQuote(json_out),
            *root_);
    ASSERT_EQ(r.code, 0) << r.output;
    const json shard = json::parse(readFile(json_out));
    EXPECT_EQ(shard["shard"]["index"], i);
    EXPECT_EQ(shard["shard"]["count"], 3);
    EXPECT_EQ(shard["trials_detail"].size(), expected_sizes[i - 1]);
    shards += " " + shellQuote(json_out);
  }
  // Given in another order: the merge puts the trials back in the sweep's order.
  r = run(kBench + " --merge" + shards.substr(shards.find(' ', 1)) +
              shards.substr(0, shards.find(' ', 1)) + " --expect-shards 3 -q --out " +
              shellQuote(*root_ / "merged"),
          *root_);
  ASSERT_EQ(r.code, 0) << r.output;
  const json full = load("full"), merged = load("merged");
  EXPECT_FALSE(merged.contains("shard"));
  EXPECT_FALSE(merged.contains("missing_trials"));
  EXPECT_EQ(test::withoutTimings(merged["trials_detail"]),
            test::withoutTimings(full["trials_detail"]));
  EXPECT_EQ(test::withoutTimings(merged), test::withoutTimings(full));
  for (const auto& t : merged["trials_detail"]) EXPECT_TRUE(t["validated"].get<bool>()) << t;
}

TEST_F(BenchShards, MergeNamesTheTrialsOfAnAbsentShardAndFails) {
  for (int i : {1, 3}) {
    const RunResult r =
        run(sweep("part" + std::to_string(i)) + " --shard " + std::to_string(i) + "/3", *root_);
    ASSERT_EQ(r.code, 0) << r.output;
  }
  const std::string parts = " " + shellQuote(*root_ / "part1" / "bench.json") + " " +
                            shellQuote(*root_ / "part3" / "bench.json");
  RunResult r =
      run(kBench + " --merge" + parts + " -q --out " + shellQuote(*root_ / "incomplete"), *root_);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "2 trial(s) missing")) << r.output;
  EXPECT_TRUE(contains(r.output, "planar_cubicle/fast/seed 2")) << r.output;
  EXPECT_TRUE(contains(r.output, "planar_cubicle/fast/seed 3")) << r.output;
  const json j = load("incomplete");
  ASSERT_EQ(j["missing_trials"].size(), 2u);
  EXPECT_EQ(j["missing_trials"][0]["seed"], 2);
  EXPECT_TRUE(contains(readFile(*root_ / "incomplete" / "bench.md"), "## Missing trials"));
  // Four shards were submitted: the fourth one's trials are missing as well.
  r = run(
      kBench + " --merge" + parts + " --expect-shards 4 -q --out " + shellQuote(*root_ / "four"),
      *root_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "not one of 4 shards")) << r.output;
  r = run(kBench + " --merge " + shellQuote(*root_ / "part1" / "bench.json") + " " +
              shellQuote(*root_ / "part1" / "bench.json") + " -q --out " +
              shellQuote(*root_ / "twice"),
          *root_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "given twice")) << r.output;
}

TEST_F(BenchShards, BadShardArgumentsExitWithTwo) {
  const std::pair<std::string, std::string> cases[] = {
      {" --shard 0/3", "--shard '0/3'"},
      {" --shard 4/3", "--shard '4/3'"},
      {" --shard 2", "--shard '2'"},
      {" --shard a/b", "--shard 'a/b'"},
      {" --prepared", "prepared.json: no prepared sweep here"},
      {" --prepared --prepare-only", "not both"},
      {" --slurm --shard 1/2", "--slurm makes its own shards"},
      {" --dry-run", "go with --slurm"},
      // Issue 23: an empty shard, an unknown planner, checked before any trial.
      {" --shard ''", "--shard '': expected I/N"},
      {" --mode planner:bogus",
       "unknown planner 'bogus' in mode 'planner:bogus' (known: rsc, rsc-buffers)"},
  };
  for (const auto& [args, says] : cases) {
    const RunResult r = run(sweep("bad") + args, *root_);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, says)) << args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(*root_ / "bad" / "bench.json")) << "no trial ran";
  // Range messages name the option and the rule (not CLI11's "Value 0 not
  // in range 0.000000 to" and the 309 digits of the largest double).
  const std::string scene = shellQuote(test::scenesDir() / "planar_cubicle");
  const std::pair<std::string, std::string> ranges[] = {
      {scene + " --time-limit 0", "--time-limit: 0 is not allowed: must be > 0"},
      {scene + " --time-limit nan", "--time-limit: nan is not a finite number"},
      {scene + " --trials 0", "--trials: 0 is not allowed: must be at least 1"},
      {scene + " --jobs 0", "--jobs: 0 is not allowed: must be at least 1"},
      {scene + " --trial-timeout 0", "--trial-timeout: 0 is not allowed: must be > 0"},
      {"--merge x.json --expect-shards 0", "--expect-shards: 0 is not allowed: must be at least 1"},
      {scene + " --slurm --slurm-tasks 0", "--slurm-tasks: 0 is not allowed: must be at least 1"},
      {scene + " --slurm --cpus-per-task 0",
       "--cpus-per-task: 0 is not allowed: must be at least 1"},
  };
  for (const auto& [args, says] : ranges) {
    const RunResult r = run(kBench + " " + args, *root_);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, says)) << args << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "1797693134862315")) << args << "\n" << r.output;
  }
}

TEST_F(BenchShards, SlurmDryRunPrintsTheScriptsAndSubmitsNothing) {
  const RunResult r =
      run(sweep("dry") +
              " --slurm --dry-run --slurm-tasks 4 --cpus-per-task 2 --partition short "
              "--slurm-time 00:20:00 --sbatch-arg=--account=lab",
          *root_);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* part :
       {"prepare.sbatch <==", "trials.sbatch <==", "merge.sbatch <==", "#SBATCH --array=1-4",
        "#SBATCH --partition=short", "#SBATCH --cpus-per-task=2", "#SBATCH --time=00:20:00",
        "#SBATCH --account=lab", "--prepare-only", "--prepared --shard \"$i/4\"",
        "--jobs \"${SLURM_CPUS_PER_TASK:-1}\"", "--merge --expect-shards 4",
        "--dependency=afterok:$PREPARE", "--dependency=afterany:$TRIALS",
        "5 trial(s) in 4 array task(s)"})
    EXPECT_TRUE(contains(r.output, part)) << part << "\n" << r.output;
  EXPECT_FALSE(fs::exists(*root_ / "dry")) << "a dry run writes nothing";
}

TEST_F(BenchShards, SlurmWithoutSbatchSaysWhatIsMissing) {
  const RunResult r = run("env PATH=/nonexistent " + sweep("nosbatch") + " --slurm", *root_);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "sbatch is not on PATH")) << r.output;
}

struct Counts {
  int goal = 0, direct = 0, indirect = 0, clutter = 0;
};
Counts countRoles(const Scene& s) {
  Counts c;
  for (const auto& o : s.movables) {
    if (o.name == "goal_box")
      ++c.goal;
    else if (o.name.rfind("direct_", 0) == 0)
      ++c.direct;
    else if (o.name.rfind("indirect_", 0) == 0)
      ++c.indirect;
    else if (o.name.rfind("clutter_", 0) == 0)
      ++c.clutter;
  }
  return c;
}

TEST(MakeClutter, ScenesLoadWithTheCountsAskedForAndAreSeeded) {
  const fs::path root = test::tempDir("make_clutter");
  RunResult r =
      run(kClutter + " " + shellQuote(root / "a") + " --m 4,12,32 --k 1,4,8 --seed 5", root);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "skipped m = 4, k = 4")) << r.output;
  EXPECT_FALSE(fs::exists(root / "a" / "clutter_m04_k8"));
  struct Expect {
    int m, k, direct, indirect;
  };
  for (const Expect e :
       {Expect{4, 1, 1, 0}, Expect{12, 4, 2, 2}, Expect{12, 8, 4, 4}, Expect{32, 8, 4, 4}}) {
    char name[32];
    std::snprintf(name, sizeof name, "clutter_m%02d_k%d", e.m, e.k);
    SCOPED_TRACE(name);
    const Scene s = loadScene(root / "a" / name);
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(static_cast<int>(s.movables.size()), e.m);
    const Counts c = countRoles(s);
    EXPECT_EQ(c.goal, 1);
    EXPECT_EQ(c.direct, e.direct);
    EXPECT_EQ(c.indirect, e.indirect);
    EXPECT_EQ(c.clutter, e.m - 1 - e.k);
    EXPECT_EQ(s.goals.front().object, "goal_box");
    EXPECT_EQ(s.robot.start.size(), 3);
    // No two boxes overlap (centres at least a box diagonal apart), and clutter
    // stays out of the working area.
    for (size_t i = 0; i < s.movables.size(); ++i) {
      const Eigen::Vector3d p = s.movables[i].X_WO.translation();
      EXPECT_NEAR(p.z(), 0.051, 1e-9);
      if (s.movables[i].name.rfind("clutter_", 0) == 0) {
        EXPECT_TRUE(p.x() <= -0.5 || std::hypot(p.x(), p.y()) >= 1.3)
            << s.movables[i].name << " at " << p.transpose();
      }
      for (size_t j = i + 1; j < s.movables.size(); ++j) {
        // Two 10 cm boxes are apart when their centres are a diagonal apart,
        // or, both unrotated, 10 cm apart along x or y.
        const Eigen::Vector3d d = p - s.movables[j].X_WO.translation();
        const bool unrotated = s.movables[i].X_WO.linear().isIdentity(1e-9) &&
                               s.movables[j].X_WO.linear().isIdentity(1e-9);
        EXPECT_TRUE(d.norm() >= 0.1 * std::sqrt(2.0) ||
                    (unrotated && std::max(std::abs(d.x()), std::abs(d.y())) >= 0.1 + 1e-3))
            << s.movables[i].name << " / " << s.movables[j].name << ": " << d.transpose();
      }
    }
  }
  // The same seed gives the same scene; another seed moves the clutter.
  r = run(kClutter + " " + shellQuote(root / "b") + " --m 32 --k 8 --seed 5 -q", root);
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(kClutter + " " + shellQuote(root / "c") + " --m 32 --k 8 --seed 6 -q", root);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string a = readFile(root / "a" / "clutter_m32_k8" / "scene.yaml");
  EXPECT_EQ(a, readFile(root / "b" / "clutter_m32_k8" / "scene.yaml"));
  EXPECT_NE(a, readFile(root / "c" / "clutter_m32_k8" / "scene.yaml"));
  // Nothing to write, or a bad value: exit 2.
  EXPECT_EQ(run(kClutter + " " + shellQuote(root / "d") + " --m 4 --k 8", root).code, 2);
  EXPECT_EQ(run(kClutter + " " + shellQuote(root / "d") + " --k 11", root).code, 2);
  EXPECT_EQ(run(kClutter, root).code, 2);
  if (!HasFailure()) fs::remove_all(root);
}

// Every object that has to move can be taken by the three-link arm: for one
// of its grasps the wrist (joint 3, link3 = 0.3 m behind the tool along the
// approach axis) is within the 0.9 m links 1-2 reach, at the grasp and at the
// pre-grasp (approach_length back). k >= 6 at m = 16 had indirect_1_1 at
// (0.66, -0.20) with a -y grasp only, whose pre-grasp wanted the wrist 0.906 m out.
TEST(MakeClutter, EveryObjectToMoveHasAGraspWithinTheArmsReach) {
  const fs::path root = test::tempDir("make_clutter_reach");
  RunResult r =
      run(kClutter + " " + shellQuote(root) + " --m 16 --k 1,2,3,4,5,6,7,8,9,10 -q", root);
  ASSERT_EQ(r.code, 0) << r.output;
  constexpr double kLink3 = 0.3, kReach12 = 0.5 + 0.4;
  for (int k = 1; k <= 10; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "clutter_m16_k%d", k);
    SCOPED_TRACE(name);
    const Scene s = loadScene(root / name);
    const Eigen::Vector3d axis = s.robot.approach_axis.normalized();
    for (const auto& mo : s.movables) {
      if (mo.name.rfind("clutter_", 0) == 0) continue;
      double best = std::numeric_limits<double>::infinity();
      for (const Pose& X_OG : mo.grasps) {
        const Pose X_WG = mo.X_WO * X_OG;
        const Eigen::Vector3d a_W = X_WG.linear() * axis;
        double worst = 0.0;
        for (double back : {0.0, s.robot.approach_length}) {
          const Eigen::Vector3d wrist = X_WG.translation() - (back + kLink3) * a_W;
          worst = std::max(worst, std::hypot(wrist.x(), wrist.y()));
        }
        best = std::min(best, worst);
      }
      EXPECT_LE(best, kReach12) << mo.name << ": every grasp's (pre-)grasp wants the wrist " << best
                                << " m from the base";
    }
  }
  if (!HasFailure()) fs::remove_all(root);
}

TEST(MakeClutter, BenchOnGeneratedScenesWritesTheScalingPlot) {
  const fs::path root = test::tempDir("bench_scaling");
  RunResult r = run(kClutter + " " + shellQuote(root / "scenes") + " --m 3,6 --k 1 -q", root);
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(kBench + " " + shellQuote(root / "scenes" / "clutter_m03_k1") + " " +
              shellQuote(root / "scenes" / "clutter_m06_k1") +
              " --trials 2 --jobs 2 --mode fast --time-limit 20 -q --out " +
              shellQuote(root / "out") + " --plot " + shellQuote(root / "scaling.svg") +
              " --markdown " + shellQuote(root / "scaling.md"),
          root);
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(readFile(root / "out" / "bench.json"));
  ASSERT_EQ(j["scenes"].size(), 2u);
  EXPECT_EQ(j["scenes"][0]["clutter"]["m"], 3);
  EXPECT_EQ(j["scenes"][1]["clutter"]["m"], 6);
  EXPECT_EQ(j["scenes"][1]["clutter"]["k"], 1);
  const std::string svg = readFile(root / "scaling.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u) << svg.substr(0, 200);
  EXPECT_TRUE(contains(svg, "</svg>"));
  EXPECT_TRUE(contains(svg, "k = 1"));
  const std::string md = readFile(root / "scaling.md");
  EXPECT_TRUE(contains(md, "## Scaling with clutter")) << md;
  EXPECT_TRUE(contains(md, "![t_total against m](scaling.svg)")) << md;
  expectWellFormedTables(md);
  if (!HasFailure()) fs::remove_all(root);
}

// rsc-make-clutter --crowd as a program: bad arguments exit 2 and write
// nothing; rsc-bench reports the scene's x-min-moves beside m-bar.
TEST(MakeClutter, CrowdSceneCarriesItsMinimumIntoTheBenchReport) {
  const fs::path root = test::tempDir("bench_crowd");
  for (const char* bad : {" --crowd --k 0", " --crowd --k 36", " --crowd --m 4", " --k 11"}) {
    const RunResult r = run(kClutter + " " + shellQuote(root / "bad") + bad, root);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(root / "bad" / "crowd_k00")) << bad;
  }
  RunResult r =
      run(kClutter + " " + shellQuote(root / "scenes") + " --crowd --k 4 --seed 2 -q", root);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string yaml = readFile(root / "scenes" / "crowd_k04" / "scene.yaml");
  const auto at = yaml.find("\nx-min-moves: ");
  ASSERT_NE(at, std::string::npos) << yaml.substr(0, 2000);
  const int min_moves = std::stoi(yaml.substr(at + 14));
  EXPECT_GE(min_moves, 2);
  r = run(kBench + " " + shellQuote(root / "scenes" / "crowd_k04") +
              " --trials 1 --jobs 1 --mode fast --time-limit 20 -q --plan-arg=--padding "
              "--plan-arg=0.002 --out " +
              shellQuote(root / "out"),
          root);
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(readFile(root / "out" / "bench.json"));
  ASSERT_EQ(j["scenes"].size(), 1u);
  EXPECT_EQ(j["scenes"][0]["min_moves"], min_moves);
  const std::string md = readFile(root / "out" / "bench.md");
  EXPECT_TRUE(contains(md, "(min " + std::to_string(min_moves) + ")")) << md;
  expectWellFormedTables(md);
  if (!HasFailure()) fs::remove_all(root);
}

}  // namespace
}  // namespace rsc
