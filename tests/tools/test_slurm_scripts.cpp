// rsc-bench --slurm's batch scripts without a cluster (issue 23): hostile
// values in every field that reaches a script (the program path, scene
// folders, --out, --plan-arg, --partition, --sbatch-arg) are written and
// submitted with stub sbatch/squeue/scancel programs first on PATH, then each
// written script runs under bash with a stub rsc-bench: every stub must get
// the hostile strings as single literal arguments, and nothing else may run
// (no file "pwned-*" appears). What no quoting carries (a newline or another
// control character, a backslash on an #SBATCH line) is refused, naming the
// option. Label unit: no Slurm needed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "rsc/bench/bench.h"
#include "rsc/bench/bench_slurm.h"
#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using bench::SlurmSweep;
using Call = std::vector<std::string>;  // program name, then its arguments

// Shell syntax that runs a command, splits a word or expands something when
// pasted unquoted: each "touch" would leave a file pwned-TAG* in the folder
// the scripts run in.
std::string hostile(const std::string& tag) {
  return "x $(touch pwned-" + tag + ") `touch pwned-" + tag + "b`; touch pwned-" + tag +
         "c & 'q' \"d\" # $HOME " + "* ? [a] ~ {b,c} < > | %j %a";
}

void writeExecutable(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  fs::permissions(file, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
}

// A program that appends its name, its argument count and its arguments
// (NUL-terminated) to $RSC_STUB_LOG; `then` runs after (bash).
std::string stub(const std::string& name, const std::string& then = "") {
  return "#!/bin/bash\n{ printf '%s\\0' " + name +
         " \"$#\"; printf '%s\\0' \"$@\"; } >> \"$RSC_STUB_LOG\"\n" + then;
}

// The calls the stubs recorded, in order.
std::vector<Call> calls(const fs::path& log) {
  const std::string bytes = test::readFile(log);
  std::vector<std::string> fields;
  for (size_t a = 0, b; a < bytes.size(); a = b + 1) {
    b = bytes.find('\0', a);
    if (b == std::string::npos) break;
    fields.push_back(bytes.substr(a, b - a));
  }
  std::vector<Call> out;
  for (size_t i = 0; i + 1 < fields.size();) {
    Call c{fields[i]};
    const int n = std::stoi(fields[i + 1]);
    for (int k = 0; k < n && i + 2 + k < fields.size(); ++k) c.push_back(fields[i + 2 + k]);
    out.push_back(c);
    i += 2 + n;
  }
  return out;
}

// The arguments sbatch reads from a script's #SBATCH lines, tokenized as
// sbatch does (src/sbatch/opt.c, _get_argument): whitespace separates, ' and
// " quote, a backslash escapes the next character, an unquoted # ends the
// line; the directives end at the first line that is not a comment.
std::vector<std::string> sbatchDirectives(const std::string& script) {
  std::vector<std::string> args;
  std::istringstream lines(script);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("#SBATCH", 0) != 0) {
      const size_t first = line.find_first_not_of(" \t");
      if (first != std::string::npos && line[first] != '#') break;
      continue;
    }
    size_t p = 7;
    for (;;) {
      while (p < line.size() && std::isspace(static_cast<unsigned char>(line[p]))) ++p;
      if (p >= line.size()) break;
      std::string arg;
      bool quoted = false, escape = false, comment = false;
      char q = 0;
      for (; p < line.size() && (quoted || !std::isspace(static_cast<unsigned char>(line[p])));
           ++p) {
        const char c = line[p];
        if (escape) {
          escape = false;
        } else if (c == '\\') {
          escape = true;
          continue;
        } else if (quoted) {
          if (c == q) {
            quoted = false;
            continue;
          }
        } else if (c == '"' || c == '\'') {
          quoted = true;
          q = c;
          continue;
        } else if (c == '#') {
          comment = true;
          break;
        }
        arg += c;
      }
      EXPECT_FALSE(quoted) << "unmatched quote in " << line;
      if (!arg.empty()) args.push_back(arg);
      if (comment) break;
    }
  }
  return args;
}

// Files named pwned* anywhere under `dir`: commands that ran from a script.
std::vector<std::string> pwned(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().rfind("pwned", 0) == 0) found.push_back(e.path().string());
  return found;
}

class SlurmScripts : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::tempDir("slurm_scripts");
    cwd_ = root_ / "cwd";
    stubs_ = root_ / "stubs";
    log_ = root_ / "calls";
    fs::create_directories(cwd_);
    // sbatch prints the next job id (101, 102, ...), as --parsable does.
    writeExecutable(stubs_ / "sbatch",
                    stub("sbatch",
                         "n=$(cat \"$RSC_STUB_LOG.n\" 2>/dev/null || echo 100); n=$((n + 1))\n"
                         "echo \"$n\" > \"$RSC_STUB_LOG.n\"; echo \"$n\"\n"));
    for (const char* p : {"squeue", "scancel", "sacct", "scontrol"})
      writeExecutable(stubs_ / p, stub(p));
    const char* path = std::getenv("PATH");
    old_path_ = path ? path : "";
    setenv("PATH", (stubs_.string() + ":" + old_path_).c_str(), 1);
    setenv("RSC_STUB_LOG", log_.c_str(), 1);
    old_cwd_ = fs::current_path();
    fs::current_path(cwd_);  // popen's commands run here too

    sw_.bench_exe = root_ / ("bin " + hostile("prog") + " \\") / "rsc-bench";
    writeExecutable(sw_.bench_exe, stub("rsc-bench"));
    sw_.out_dir = root_ / ("out " + hostile("out"));
    const fs::path scene = root_ / ("scene " + hostile("scene") + " \\n");
    fs::create_directories(scene);
    sw_.args = {scene.string(),
                "--mode",
                "fast",
                "--trials",
                "3",
                "--out",
                sw_.out_dir.string(),
                "--plan-arg=--seed=" + hostile("plan") + " \\"};
    sw_.trials_total = 3;
    sw_.options.tasks = 2;
    sw_.options.cpus_per_task = 3;
    sw_.options.partition = "part " + hostile("part");
    sw_.options.time = "00:10:00";
    sw_.options.sbatch_args = {"--comment=" + hostile("sbatch")};
  }
  void TearDown() override {
    fs::current_path(old_cwd_);
    setenv("PATH", old_path_.c_str(), 1);
    unsetenv("RSC_STUB_LOG");
    if (!HasFailure()) fs::remove_all(root_);
  }
  // Runs `script` with bash as array task 2 with 3 CPUs; returns its exit
  // code, its output in *output.
  int runScript(const fs::path& script, std::string* output) {
    fs::remove(log_);
    const fs::path out = root_ / "script.out";
    const std::string cmd = "cd " + test::shellQuote(cwd_) +
                            " && SLURM_ARRAY_TASK_ID=2 SLURM_CPUS_PER_TASK=3 bash " +
                            test::shellQuote(script) + " > " + test::shellQuote(out) + " 2>&1";
    const int status = std::system(cmd.c_str());
    *output = test::readFile(out);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  Call bench(std::vector<std::string> tail) const {
    Call c{"rsc-bench"};
    c.insert(c.end(), sw_.args.begin(), sw_.args.end());
    c.insert(c.end(), tail.begin(), tail.end());
    return c;
  }

  fs::path root_, cwd_, stubs_, log_, old_cwd_;
  std::string old_path_;
  SlurmSweep sw_;
};

TEST_F(SlurmScripts, HostileValuesReachTheCommandsAsSingleArgumentsAndNothingElseRuns) {
  ASSERT_EQ(bench::submitSlurm(sw_), 0);
  const fs::path dir = sw_.out_dir / "slurm";
  const fs::path prepare = dir / "prepare.sbatch", trials = dir / "trials.sbatch",
                 merge = dir / "merge.sbatch";
  // The submission: sbatch and squeue each got the script paths as one argument.
  const std::vector<Call> submitted = calls(log_);
  const std::vector<Call> expected_submission = {
      {"sbatch", "--parsable", prepare.string()},
      {"sbatch", "--parsable", "--kill-on-invalid-dep=yes", "--dependency=afterok:101",
       trials.string()},
      {"sbatch", "--parsable", "--dependency=afterany:102", merge.string()},
      {"squeue", "-j", "101,102,103"}};
  EXPECT_EQ(submitted, expected_submission);

  // What sbatch reads from the #SBATCH lines: the values as given, '%' of
  // the log path doubled (sbatch would expand %j and %a).
  std::string log_dir;
  for (char c : (dir / "logs").string())
    log_dir += c == '%' ? std::string("%%") : std::string(1, c);
  const std::vector<std::string> directives = sbatchDirectives(test::readFile(prepare));
  const std::vector<std::string> expected_directives = {"--job-name=rsc-prepare",
                                                        "--output=" + log_dir + "/prepare.log",
                                                        "--time=00:10:00",
                                                        "--cpus-per-task=3",
                                                        "--ntasks=1",
                                                        "--partition=" + sw_.options.partition,
                                                        sw_.options.sbatch_args[0]};
  EXPECT_EQ(directives, expected_directives);
  const std::vector<std::string> trial_directives = sbatchDirectives(test::readFile(trials));
  EXPECT_NE(std::find(trial_directives.begin(), trial_directives.end(),
                      "--output=" + log_dir + "/trials-%a.log"),
            trial_directives.end());
  EXPECT_NE(std::find(trial_directives.begin(), trial_directives.end(), "--array=1-2"),
            trial_directives.end());

  // Each script under bash: only the stub rsc-bench runs, with the arguments intended.
  std::string output;
  EXPECT_EQ(runScript(prepare, &output), 0) << output;
  EXPECT_EQ(calls(log_), std::vector<Call>{bench({"--prepare-only", "--jobs", "3"})}) << output;

  EXPECT_EQ(runScript(trials, &output), 0) << output;
  const fs::path shards = sw_.out_dir / "shards";
  EXPECT_EQ(calls(log_), std::vector<Call>{bench({"--prepared", "--shard", "2/2", "--jobs", "3",
                                                  "--json", (shards / "shard-2.json").string(),
                                                  "--markdown", (shards / "shard-2.md").string(),
                                                  "--plot", (shards / "shard-2.svg").string()})})
      << output;

  // The merge with no shard result: it says where the logs are, runs nothing, fails.
  EXPECT_EQ(runScript(merge, &output), 1) << output;
  EXPECT_TRUE(contains(output, "see " + (dir / "logs").string() + "/")) << output;
  EXPECT_TRUE(calls(log_).empty());
  EXPECT_EQ(test::readFile(dir / "merge.exit"), "1\n");
  // With both: one rsc-bench --merge of them.
  for (const char* f : {"shard-1.json", "shard-2.json"}) std::ofstream(shards / f) << "{}";
  EXPECT_EQ(runScript(merge, &output), 0) << output;
  const std::vector<Call> merged = {
      {"rsc-bench", "--merge", "--expect-shards", "2", (shards / "shard-1.json").string(),
       (shards / "shard-2.json").string(), "--out", sw_.out_dir.string()}};
  EXPECT_EQ(calls(log_), merged) << output;
  EXPECT_EQ(test::readFile(dir / "merge.exit"), "0\n");

  EXPECT_EQ(pwned(root_), std::vector<std::string>{});
}

// Slurm's own sbatch, where it is installed, reads the #SBATCH lines the same
// way: run with a configuration whose controller port answers nothing and
// --test-only (never submits), its verbose log lists the arguments it found
// before it tries to connect.
TEST_F(SlurmScripts, TheInstalledSbatchReadsTheDirectivesAsWritten) {
  fs::path sbatch;
  std::istringstream dirs(old_path_);
  for (std::string d; std::getline(dirs, d, ':') && sbatch.empty();)
    if (!d.empty() && ::access((fs::path(d) / "sbatch").c_str(), X_OK) == 0)
      sbatch = fs::path(d) / "sbatch";
  if (sbatch.empty())
    GTEST_SKIP() << "no sbatch on PATH (Debian: slurm-client); the tokenizer test above still ran";
  const fs::path conf = root_ / "slurm.conf", script = root_ / "prepare.sbatch",
                 out = root_ / "sbatch.out";
  std::ofstream(conf) << "ClusterName=rsctest\nSlurmctldHost=localhost\nSlurmctldPort=9\n"
                         "NodeName=localhost CPUs=1 State=UNKNOWN\nPartitionName=batch "
                         "Nodes=localhost Default=YES\n";
  const std::string text = bench::slurmScripts(sw_).prepare_text;
  std::ofstream(script) << text;
  const std::string cmd = "cd " + test::shellQuote(cwd_) +
                          " && SLURM_CONF=" + test::shellQuote(conf) + " timeout 5 " +
                          test::shellQuote(sbatch) + " -vvvv --test-only " +
                          test::shellQuote(script) + " > " + test::shellQuote(out) + " 2>&1";
  (void)std::system(cmd.c_str());
  std::vector<std::string> found;
  std::istringstream lines(test::readFile(out));
  const std::string tag = "Found in script, argument \"";
  for (std::string line; std::getline(lines, line);) {
    const size_t a = line.find(tag), b = line.rfind('"');
    if (a != std::string::npos && b > a + tag.size())
      found.push_back(line.substr(a + tag.size(), b - a - tag.size()));
  }
  if (found.empty())
    GTEST_SKIP() << "this sbatch does not log the arguments it finds:\n" << test::readFile(out);
  EXPECT_EQ(found, sbatchDirectives(text));
  EXPECT_EQ(found.at(5), "--partition=" + sw_.options.partition);
  EXPECT_EQ(pwned(root_), std::vector<std::string>{});
}

TEST_F(SlurmScripts, DryRunWritesNothingAndRunsNothing) {
  sw_.options.dry_run = true;
  testing::internal::CaptureStdout();
  const int code = bench::submitSlurm(sw_);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 0);
  EXPECT_FALSE(fs::exists(sw_.out_dir));
  EXPECT_TRUE(calls(log_).empty());
  // The printed scripts are the ones a submission writes.
  const bench::SlurmScripts s = bench::slurmScripts(sw_);
  EXPECT_TRUE(contains(printed, s.prepare_text));
  EXPECT_TRUE(contains(printed, s.merge_text));
  EXPECT_EQ(pwned(root_), std::vector<std::string>{});
}

TEST_F(SlurmScripts, WhatNoQuotingCarriesIsRefusedNamingTheOption) {
  struct Case {
    std::string option;
    std::function<void(SlurmSweep&)> set;
    std::string says;
  };
  const std::string nl = "a\ntouch pwned-nl";
  const std::string in = root_.string() + "/";
  const std::vector<Case> cases = {
      {"--partition", [&](SlurmSweep& s) { s.options.partition = nl; }, "control character"},
      {"--partition", [](SlurmSweep& s) { s.options.partition = "a\\b"; }, "backslash"},
      {"--slurm-time", [&](SlurmSweep& s) { s.options.time = "01:00:00\ntouch pwned-t"; },
       "expected a Slurm time"},
      {"--slurm-time", [](SlurmSweep& s) { s.options.time = "1 hour"; }, "expected a Slurm time"},
      {"--sbatch-arg", [&](SlurmSweep& s) { s.options.sbatch_args = {"--comment=" + nl}; },
       "control character"},
      {"--sbatch-arg", [](SlurmSweep& s) { s.options.sbatch_args = {"--comment=a\\b"}; },
       "backslash"},
      {"--sbatch-arg", [](SlurmSweep& s) { s.options.sbatch_args = {"touch pwned"}; },
       "one sbatch option"},
      {"--out", [&](SlurmSweep& s) { s.out_dir = in + nl; }, "control character"},
      {"--out", [&](SlurmSweep& s) { s.out_dir = in + "a\tb"; }, "control character"},
      {"--out", [&](SlurmSweep& s) { s.out_dir = in + "a\\b"; }, "backslash"},
      {"rsc-bench's own path", [&](SlurmSweep& s) { s.bench_exe = in + nl; }, "control character"},
      {"SCENE_DIR", [&](SlurmSweep& s) { s.args[0] = in + nl; }, "control character"},
      {"--plan-arg", [](SlurmSweep& s) { s.args.back() = "--plan-arg=a\rb"; }, "control character"},
      {"--mode", [](SlurmSweep& s) { s.args[2] = "fast\x7f"; }, "control character"},
  };
  for (const Case& c : cases) {
    SlurmSweep sw = sw_;
    c.set(sw);
    EXPECT_THROW_MSG(bench::slurmScripts(sw), bench::BenchInputError, c.option + " '");
    EXPECT_THROW_MSG(bench::slurmScripts(sw), bench::BenchInputError, c.says);
    EXPECT_THROW_MSG(bench::submitSlurm(sw), bench::BenchInputError, c.option);
    EXPECT_FALSE(fs::exists(sw.out_dir / "slurm")) << c.option << ": nothing is written";
  }
  EXPECT_TRUE(calls(log_).empty()) << "nothing was submitted";
  EXPECT_EQ(pwned(root_), std::vector<std::string>{});
}

// The command line: exit 2 and the option named, no script printed.
TEST(SlurmScriptsCli, ANewlineInAnOptionIsExitTwo) {
  const fs::path root = test::tempDir("slurm_scripts_cli");
  const std::string bench = test::program("rsc-bench");
  const std::string scene = test::shellQuote(test::scenesDir() / "planar_cubicle");
  const std::pair<std::string, std::string> cases[] = {
      {" --partition 'a\ntouch pwned'", "--partition"},
      {" --sbatch-arg='--comment=a\ntouch pwned'", "--sbatch-arg"},
      {" --slurm-time '1:00\ntouch pwned'", "--slurm-time"},
      {" --plan-arg='--seed\ntouch pwned'", "--plan-arg"},
  };
  for (const auto& [args, says] : cases) {
    const test::RunResult r =
        test::run("cd " + test::shellQuote(root) + " && " + bench + " " + scene +
                      " --mode fast --trials 2 --slurm --dry-run --out " +
                      test::shellQuote(root / "out") + args,
                  root);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "rsc-bench: " + says + " '")) << args << "\n" << r.output;
    EXPECT_FALSE(contains(r.output, "#SBATCH")) << r.output;
  }
  const test::RunResult r =
      test::run("cd " + test::shellQuote(root) + " && " + bench + " " + scene +
                    " --mode fast --slurm --dry-run --out " + test::shellQuote(root / "a\nb"),
                root);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "rsc-bench: --out '")) << r.output;
  EXPECT_EQ(pwned(root), std::vector<std::string>{});
  fs::remove_all(root);
}

}  // namespace
}  // namespace rsc
