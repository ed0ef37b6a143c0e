// rsc-bench --slurm: the batch scripts of a sweep and their submission with
// sbatch (tools/bench/include/rsc/bench/bench_slurm.h).
#include "rsc/bench/bench_slurm.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "rsc/bench/bench.h"
#include "rsc/common/file_io.h"

namespace rsc::bench {
namespace {

namespace fs = std::filesystem;

// `s` as one word for bash, and for sbatch, which reads #SBATCH lines with
// the same quotes: as it is when it has only safe characters, else in single
// quotes with each ' as '\''. The one quoting of every value in a script.
std::string quote(const std::string& s) {
  if (!s.empty() &&
      s.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./:=,@%+") ==
          std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string joinQuoted(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += (s.empty() ? "" : " ") + quote(a);
  return s;
}

// `value` as shown in a message: control characters as \n, \t or \xHH.
std::string shown(const std::string& value) {
  std::string out;
  for (unsigned char c : value) {
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c == '\r')
      out += "\\r";
    else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else
      out += static_cast<char>(c);
  }
  return out;
}

// Refuses what no quoting carries into a batch script: a control character
// (a newline would end the line: bash and sbatch would read the rest as a
// line of its own). On an #SBATCH line also a backslash, which sbatch takes
// as an escape even inside quotes (bash's single quotes keep it).
void checkScriptValue(const std::string& option, const std::string& value, bool sbatch_line) {
  for (unsigned char c : value)
    if (c < 0x20 || c == 0x7f)
      throw BenchInputError(
          option + " '" + shown(value) +
          "': a control character (newline, tab, ...) cannot go into a batch script");
  if (sbatch_line && value.find('\\') != std::string::npos)
    throw BenchInputError(
        option + " '" + value +
        "': a backslash cannot go into an #SBATCH line (sbatch reads it as an escape)");
}

// A path for sbatch --output: '%' doubled, since sbatch expands %j, %a, ...
std::string outputPattern(const fs::path& p) {
  std::string out;
  for (char c : p.string()) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out;
}

// "#SBATCH" lines every job of the sweep shares, after its own. `log` is a
// sbatch --output pattern (outputPattern, then %a and the like).
std::string header(const SlurmSweep& sw, const std::string& name, const std::string& log, int cpus,
                   const std::string& extra = {}) {
  const SlurmOptions& o = sw.options;
  std::ostringstream h;
  h << "#!/bin/bash\n"
    << "# Written by rsc-bench --slurm; submitted with sbatch.\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH " << quote("--output=" + log) << "\n"
    << "#SBATCH --time=" << o.time << "\n"
    << "#SBATCH --cpus-per-task=" << cpus << "\n"
    << "#SBATCH --ntasks=1\n";
  if (!o.partition.empty()) h << "#SBATCH " << quote("--partition=" + o.partition) << "\n";
  for (const auto& a : o.sbatch_args) h << "#SBATCH " << quote(a) << "\n";
  h << extra;
  return h.str();
}

// Which option an argument of SlurmSweep::args came from, for messages.
std::string optionOf(const std::vector<std::string>& args, size_t i) {
  const std::string& a = args[i];
  if (a.rfind("--", 0) == 0) return a.substr(0, a.find('='));
  if (i > 0 && args[i - 1].rfind("--", 0) == 0 && args[i - 1].find('=') == std::string::npos)
    return args[i - 1];
  return "SCENE_DIR";
}

struct Captured {
  int status = -1;
  std::string output;
};

// Runs a command (stdout and stderr together) and returns what it printed.
Captured capture(const std::vector<std::string>& argv) {
  Captured c;
  FILE* p = ::popen((joinQuoted(argv) + " 2>&1").c_str(), "r");
  if (!p) return c;
  char buf[4096];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) c.output.append(buf, n);
  const int st = ::pclose(p);
  c.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return c;
}

bool onPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':'))
    if (!d.empty() && ::access((fs::path(d) / exe).c_str(), X_OK) == 0) return true;
  return false;
}

// sbatch --parsable prints "JOBID" or "JOBID;CLUSTER" on its last line.
std::string jobIdOf(const std::string& output) {
  static const std::regex id(R"((^|\n)([0-9]+)(;[^\n]*)?\n?$)");
  std::smatch m;
  return std::regex_search(output, m, id) ? m[2].str() : std::string();
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// The final state of the jobs: sacct where accounting is on, else scontrol
// (which keeps finished jobs for MinJobAge seconds).
std::string finalStates(const std::vector<std::string>& ids) {
  std::string list;
  for (const auto& i : ids) list += (list.empty() ? "" : ",") + i;
  const Captured acct =
      capture({"sacct", "-n", "-X", "-j", list, "-o", "JobID%16,JobName%14,State%12,ExitCode"});
  if (acct.status == 0 && !trimmed(acct.output).empty()) return acct.output;
  std::string out;
  static const std::regex field(
      R"((?:^|\s)(JobId|ArrayJobId|ArrayTaskId|JobName|JobState|ExitCode)=(\S+))");
  for (const auto& i : ids) {
    const Captured sc = capture({"scontrol", "-o", "show", "job", i});
    std::istringstream lines(sc.output);
    std::string line;
    while (std::getline(lines, line)) {
      std::map<std::string, std::string> f;
      for (std::sregex_iterator it(line.begin(), line.end(), field), end; it != end; ++it)
        f[(*it)[1]] = (*it)[2];
      if (!f.count("JobId")) continue;
      const std::string job =
          f.count("ArrayTaskId") ? f["ArrayJobId"] + "_" + f["ArrayTaskId"] : f["JobId"];
      out +=
          "  " + job + " " + f["JobName"] + " " + f["JobState"] + " exit " + f["ExitCode"] + "\n";
    }
  }
  return out;
}

}  // namespace

SlurmScripts slurmScripts(const SlurmSweep& sw) {
  const SlurmOptions& o = sw.options;
  if (o.tasks < 1) throw BenchInputError("--slurm-tasks must be at least 1");
  if (o.cpus_per_task < 1) throw BenchInputError("--cpus-per-task must be at least 1");
  // Slurm's time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S, or unlimited.
  static const std::regex slurm_time(
      R"(([0-9]+-)?[0-9]+(:[0-9]+){0,2}|UNLIMITED|unlimited|INFINITE|infinite)");
  if (!std::regex_match(o.time, slurm_time))
    throw BenchInputError("--slurm-time '" + shown(o.time) +
                          "': expected a Slurm time such as 01:00:00, 90 or 2-00:00:00");
  checkScriptValue("--partition", o.partition, true);
  for (const auto& a : o.sbatch_args) {
    checkScriptValue("--sbatch-arg", a, true);
    if (a.rfind("--", 0) != 0)
      throw BenchInputError("--sbatch-arg '" + a +
                            "': expected one sbatch option such as --account=NAME");
  }
  checkScriptValue("rsc-bench's own path", sw.bench_exe.string(), false);
  checkScriptValue("--out", sw.out_dir.string(), true);  // in every #SBATCH --output
  for (size_t i = 0; i < sw.args.size(); ++i)
    checkScriptValue(optionOf(sw.args, i), sw.args[i], false);
  const fs::path dir = sw.out_dir / "slurm", logs = dir / "logs", shards = sw.out_dir / "shards";
  const std::string log_pattern = outputPattern(logs);
  const std::string bench = quote(sw.bench_exe.string()), common = joinQuoted(sw.args);
  const std::string n = std::to_string(o.tasks);
  SlurmScripts s;
  s.prepare = dir / "prepare.sbatch";
  s.trials = dir / "trials.sbatch";
  s.merge = dir / "merge.sbatch";

  s.prepare_text = header(sw, "rsc-prepare", log_pattern + "/prepare.log", o.cpus_per_task) +
                   "# The scene snapshot and every cache, built once before the array.\n"
                   "set -euo pipefail\n"
                   "exec " +
                   bench + " " + common + " --prepare-only --jobs \"${SLURM_CPUS_PER_TASK:-1}\"\n";

  s.trials_text = header(sw, "rsc-trials", log_pattern + "/trials-%a.log", o.cpus_per_task,
                         "#SBATCH --array=1-" + n + "\n") +
                  "# Task I runs shard I/" + n +
                  " of the trials from the prepared caches.\n"
                  "set -euo pipefail\n"
                  "i=${SLURM_ARRAY_TASK_ID:?this script runs as a task of a Slurm job array}\n"
                  "exec " +
                  bench + " " + common + " --prepared --shard \"$i/" + n +
                  "\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" \\\n"
                  "  --json " +
                  quote(shards.string()) + "/shard-$i.json --markdown " + quote(shards.string()) +
                  "/shard-$i.md --plot " + quote(shards.string()) + "/shard-$i.svg\n";

  const std::string status_file = quote((dir / "merge.exit").string());
  s.merge_text = header(sw, "rsc-merge", log_pattern + "/merge.log", 1) +
                 "# After the whole array (any outcome): one summary; trials of a task that\n"
                 "# left no result are named as missing and the job fails.\n"
                 "set -u\n"
                 "shopt -s nullglob\n"
                 "shards=(" +
                 quote(shards.string()) +
                 "/shard-*.json)\n"
                 "if [ ${#shards[@]} -eq 0 ]; then\n"
                 "  echo 'rsc-bench merge: no array task left a result; see '" +
                 quote(logs.string() + "/") +
                 " >&2\n"
                 "  status=1\n"
                 "else\n"
                 "  " +
                 bench + " --merge --expect-shards " + n + " \"${shards[@]}\" --out " +
                 quote(sw.out_dir.string()) +
                 "\n"
                 "  status=$?\n"
                 "fi\n"
                 "echo \"$status\" > " +
                 status_file + ".tmp && mv " + status_file + ".tmp " + status_file +
                 "\n"
                 "exit \"$status\"\n";
  return s;
}

int submitSlurm(const SlurmSweep& sw) {
  const SlurmOptions& o = sw.options;
  const SlurmScripts s = slurmScripts(sw);
  const fs::path dir = sw.out_dir / "slurm";
  const std::vector<std::string> prepare_cmd = {"sbatch", "--parsable", s.prepare.string()};
  std::vector<std::string> trials_cmd = {"sbatch", "--parsable", "--kill-on-invalid-dep=yes"};
  if (o.hold) trials_cmd.push_back("--hold");
  const std::string per_task = std::to_string((sw.trials_total + o.tasks - 1) / o.tasks);
  if (o.dry_run) {
    for (const auto& [path, text] :
         {std::pair{s.prepare, s.prepare_text}, std::pair{s.trials, s.trials_text},
          std::pair{s.merge, s.merge_text}})
      std::printf("==> %s <==\n%s\n", path.c_str(), text.c_str());
    std::printf(
        "Submission (dry run: nothing submitted; %d trial(s) in %d array task(s), up to %s each):\n"
        "  PREPARE=$(%s)\n"
        "  TRIALS=$(%s --dependency=afterok:$PREPARE %s)\n"
        "  sbatch --parsable --dependency=afterany:$TRIALS %s\n",
        sw.trials_total, o.tasks, per_task.c_str(), joinQuoted(prepare_cmd).c_str(),
        joinQuoted(trials_cmd).c_str(), quote(s.trials.string()).c_str(),
        quote(s.merge.string()).c_str());
    return 0;
  }
  if (!onPath("sbatch")) {
    std::fprintf(
        stderr,
        "rsc-bench --slurm: sbatch is not on PATH: install Slurm's client (Debian: slurm-client) "
        "or run on "
        "a cluster's login node (a one-node test cluster: tools/scripts/slurm-local.sh start)\n");
    return 2;
  }

  // A new sweep in this folder: nothing of an earlier one may be merged.
  std::error_code ec;
  fs::remove_all(sw.out_dir / "shards", ec);
  for (const char* f : {"bench.json", "bench.md", "scaling.svg", "prepared.json"})
    fs::remove(sw.out_dir / f, ec);
  fs::remove(dir / "merge.exit", ec);
  fs::create_directories(dir / "logs");
  fs::create_directories(sw.out_dir / "shards");
  writeFileAtomically(s.prepare, s.prepare_text);
  writeFileAtomically(s.trials, s.trials_text);
  writeFileAtomically(s.merge, s.merge_text);

  std::vector<std::string> ids;
  auto submit = [&](std::vector<std::string> cmd, const std::string& what) {
    const Captured c = capture(cmd);
    const std::string id = c.status == 0 ? jobIdOf(c.output) : std::string();
    if (id.empty()) {
      std::fprintf(stderr, "rsc-bench --slurm: %s refused the %s job (exit %d): %s\n",
                   joinQuoted(cmd).c_str(), what.c_str(), c.status, trimmed(c.output).c_str());
      if (!ids.empty()) {  // no half-submitted sweep
        std::vector<std::string> cancel = {"scancel"};
        cancel.insert(cancel.end(), ids.begin(), ids.end());
        capture(cancel);
      }
      return false;
    }
    ids.push_back(id);
    return true;
  };
  if (!submit(prepare_cmd, "prepare")) return 2;
  trials_cmd.push_back("--dependency=afterok:" + ids[0]);
  trials_cmd.push_back(s.trials.string());
  if (!submit(trials_cmd, "trials")) return 2;
  if (!submit({"sbatch", "--parsable", "--dependency=afterany:" + ids[1], s.merge.string()},
              "merge"))
    return 2;

  const std::string list = ids[0] + "," + ids[1] + "," + ids[2];
  const std::string held = o.hold ? " (held: scontrol release " + ids[1] + ")" : "";
  std::printf(
      "rsc-bench: submitted %d trial(s) in %d array task(s) (up to %s each)\n"
      "  prepare  job %s   snapshot and caches, once\n"
      "  trials   job %s_[1-%d]   after %s succeeds%s\n"
      "  merge    job %s   after the array ends\n",
      sw.trials_total, o.tasks, per_task.c_str(), ids[0].c_str(), ids[1].c_str(), o.tasks,
      ids[0].c_str(), held.c_str(), ids[2].c_str());
  std::printf("squeue:\n%s", capture({"squeue", "-j", list}).output.c_str());
  std::printf(
      "Watch with: squeue -j %s; sacct -j %s (where accounting is on)\n"
      "Outputs: %s/bench.json, bench.md (merge); per task %s/shards/shard-I.json; logs %s/logs/\n",
      list.c_str(), list.c_str(), sw.out_dir.c_str(), sw.out_dir.c_str(), dir.c_str());
  std::fflush(stdout);
  writeFileAtomically(dir / "jobs.txt",
                      "prepare " + ids[0] + "\ntrials " + ids[1] + "\nmerge " + ids[2] + "\n");
  if (!o.wait) return 0;

  std::string last;
  for (;;) {
    const Captured q = capture({"squeue", "-h", "-j", list, "-o", "%i %j %T %r"});
    if (q.status != 0 || trimmed(q.output).empty()) break;
    if (q.output != last) std::printf("%s", q.output.c_str());
    std::fflush(stdout);
    last = q.output;
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  std::printf("final state:\n%s", finalStates(ids).c_str());
  std::ifstream status(dir / "merge.exit");
  int code = -1;
  if (!(status >> code)) {
    std::fprintf(stderr,
                 "rsc-bench --slurm: the merge job left no exit status; see %s/logs/merge.log\n",
                 dir.c_str());
    return 1;
  }
  std::printf("merge exit %d; summary in %s/bench.md\n", code, sw.out_dir.c_str());
  return code;
}

}  // namespace rsc::bench
