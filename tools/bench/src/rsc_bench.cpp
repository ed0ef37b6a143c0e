// rsc-bench SCENE_DIR...: seeded trials of rsc-plan as independent processes,
// every solved plan checked by rsc-validate, summarised as the paper's Tables
// I and II beside our figures (JSON, Markdown, and an SVG plot for generated
// clutter scenes). `--merge` summarises the JSON of earlier runs instead.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "rsc/bench/bench.h"
#include "rsc/bench/bench_slurm.h"
#include "rsc/bench/motion_bench.h"
#include "rsc/common/cli_checks.h"
#include "rsc/common/error.h"
#include "rsc/common/file_io.h"

namespace fs = std::filesystem;

namespace {

// rsc-bench --slurm: the arguments every job shares, with absolute paths
// (the jobs run elsewhere), then the scripts and their submission.
int submitSweep(const rsc::bench::BenchConfig& cfg, const rsc::bench::SlurmOptions& slurm,
                const std::string& bin_dir) {
  auto exact = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  rsc::bench::SlurmSweep sw;
  std::error_code ec;
  sw.bench_exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw rsc::bench::BenchInputError("cannot find this rsc-bench's own path: " + ec.message());
  sw.out_dir = fs::absolute(cfg.out_dir).lexically_normal();
  for (const auto& s : cfg.scenes) {
    if (!fs::is_directory(s))
      throw rsc::bench::BenchInputError(s.string() + ": no such scene folder");
    sw.args.push_back(fs::absolute(s).lexically_normal().string());
  }
  std::string modes;
  for (const auto& m : cfg.modes) modes += (modes.empty() ? "" : ",") + m.name;
  sw.args.insert(sw.args.end(),
                 {"--mode", modes, "--trials", std::to_string(cfg.trials), "--time-limit",
                  exact(cfg.time_limit), "--out", sw.out_dir.string()});
  if (cfg.trial_timeout > 0)
    sw.args.insert(sw.args.end(), {"--trial-timeout", exact(cfg.trial_timeout)});
  for (const auto& a : cfg.extra_plan_args) sw.args.push_back("--plan-arg=" + a);
  if (!cfg.snapshot) sw.args.push_back("--no-snapshot");
  if (!bin_dir.empty())
    sw.args.insert(sw.args.end(), {"--bin-dir", fs::absolute(bin_dir).string()});
  sw.trials_total = static_cast<int>(cfg.scenes.size() * cfg.modes.size()) * cfg.trials;
  sw.options = slurm;
  return rsc::bench::submitSlurm(sw);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs N seeded trials (seeds 1..N) of rsc-plan per scene and mode, each an independent\n"
      "process, spread over J processes; replays every solved plan with rsc-validate; writes\n"
      "the paper's Tables I and II beside ours (Markdown), every trial and summary (JSON) and,\n"
      "for scenes from rsc-make-clutter, a plot of t_total against m and k (SVG).\n"
      "Modes: fast (defaults), paper (paper-faithful: rejection-sampled placements, discrete\n"
      "swept volumes, no approach prefilter, FCL only, no shortcutting, no free paths first),\n"
      "ablate:FLAG (fast with one improvement off), ablations (all of those), all (fast, paper,\n"
      "ablations), planner:NAME (fast with rsc-plan --planner NAME: rsc, rsc-buffers).\n"
      "Exit codes: 0 done, 2 bad input or usage, 1 internal error, a trial that crashed or a\n"
      "solved plan that rsc-validate rejected (the outputs are written all the same)."};
  std::vector<std::string> inputs, mode_names, ablate, plan_args;
  rsc::bench::BenchConfig cfg;
  std::string out_dir = "rsc-bench-out", bin_dir, json_path, md_path, plot_path;
  bool merge = false;
  cfg.jobs = std::max(1u, std::thread::hardware_concurrency());
  app.add_option("SCENE_DIR", inputs,
                 "scene directories (with --merge: rsc-bench JSON files; none with --motion)");
  app.add_option("--trials", cfg.trials, "trials per scene and mode (seeds 1..N)")
      ->capture_default_str()
      ->check(rsc::cli::integer(1));
  app.add_option("-j,--jobs", cfg.jobs, "processes at a time (default: the number of cores)")
      ->capture_default_str()
      ->check(rsc::cli::integer(1));
  app.add_option(
         "--mode", mode_names,
         "fast, paper, ablations, all, ablate:FLAG or planner:NAME; repeat or separate by commas "
         "(default: fast,paper)")
      ->delimiter(',');
  app.add_option(
         "--ablate", ablate,
         "switch one improvement off in an extra mode: rejection-sampler, discrete-swept-volume, "
         "no-approach-prefilter, fcl-only, no-simplify, no-free-paths-first, no-blocking-graph "
         "(repeatable)")
      ->delimiter(',');
  app.add_option("--time-limit", cfg.time_limit, "rsc-plan --time-limit per trial (s)")
      ->capture_default_str()
      ->check(rsc::cli::positive("s"));
  app.add_option("--trial-timeout", cfg.trial_timeout,
                 "kill a trial's process after this many seconds (default 2 x time limit + 30)")
      ->check(rsc::cli::positive("s"));
  app.add_option("--out", out_dir, "folder for caches, plans and logs")->capture_default_str();
  app.add_option(
      "--bin-dir", bin_dir,
      "where rsc-plan, rsc-preprocess and rsc-validate are (a build tree or an install folder; "
      "default: beside rsc-bench)");
  app.add_option("--json", json_path, "JSON output (default: OUT/bench.json)");
  app.add_option("--markdown", md_path, "Markdown output (default: OUT/bench.md)");
  app.add_option("--plot", plot_path,
                 "SVG scaling plot, for rsc-make-clutter scenes (default: OUT/scaling.svg)");
  app.add_option("--plan-arg", plan_args, "extra argument for every rsc-plan run (repeatable)")
      ->allow_extra_args(false);
  app.add_flag("!--no-snapshot", cfg.snapshot,
               "run from the scene folders themselves instead of a copy of their input files");
  app.add_flag("--merge", merge,
               "summarise the JSON outputs of earlier runs instead of running trials");
  std::string shard;
  int expect_shards = 0;
  rsc::bench::SlurmOptions slurm;
  bool use_slurm = false;
  CLI::Option* shard_option = app.add_option(
      "--shard", shard,
      "run only the I-th of N equal slices of the trials (seed-major order), e.g. 2/8; "
      "--merge of all N results gives the unsharded run");
  app.add_flag(
      "--prepare-only", cfg.prepare_only,
      "snapshot the scenes and build the caches in --out, run no trial (for --prepared shards)");
  app.add_flag("--prepared", cfg.prepared,
               "use the snapshot and caches --prepare-only made in --out instead of building them");
  app.add_option(
         "--expect-shards", expect_shards,
         "with --merge: N shards were run; trials of an absent shard are named as missing (exit 1)")
      ->check(rsc::cli::integer(1));
  auto* slurm_group =
      app.add_option_group("Slurm", "run the sweep as Slurm jobs (a job array of shards)");
  slurm_group->add_flag(
      "--slurm", use_slurm,
      "write and submit (sbatch) a prepare job, a job array of --slurm-tasks shards and a "
      "merge job; outputs land in --out");
  slurm_group->add_option("--slurm-tasks", slurm.tasks, "array tasks (shards)")
      ->capture_default_str()
      ->check(rsc::cli::integer(1));
  slurm_group
      ->add_option("--cpus-per-task", slurm.cpus_per_task,
                   "CPUs per task; each task runs that many trials at once (--jobs from "
                   "SLURM_CPUS_PER_TASK)")
      ->capture_default_str()
      ->check(rsc::cli::integer(1));
  slurm_group->add_option("--partition", slurm.partition,
                          "Slurm partition (default: the cluster's default)");
  slurm_group->add_option("--slurm-time", slurm.time, "time limit of each job (Slurm format)")
      ->capture_default_str();
  slurm_group->add_option(
      "--sbatch-arg", slurm.sbatch_args,
      "further sbatch option for every job, e.g. --sbatch-arg=--account=lab (repeatable)");
  slurm_group->add_flag("--dry-run", slurm.dry_run,
                        "print the batch scripts and sbatch commands, submit nothing");
  slurm_group->add_flag("--hold", slurm.hold, "submit the array held (scontrol release starts it)");
  slurm_group->add_flag("--wait", slurm.wait,
                        "wait for the merge job, print the jobs' final state, exit with its code");
  app.add_flag("-q,--quiet", cfg.quiet, "no progress on stderr");
  std::string motion_dir;
  rsc::bench::MotionBenchConfig motion;
  motion.robot_urdf = RSC_PANDA_URDF;
  auto* mg = app.add_option_group(
      "Motion benchmark",
      "--motion DIR: the MotionBenchMaker Panda problems (as VAMP ships them) through "
      "rsc's RRT-Connect and plain OMPL RRT-Connect + FCL, in one process");
  mg->add_option(
      "--motion", motion_dir,
      "folder of <scenario>_panda/ problem folders, or one holding problems/ or problems.tar.bz2");
  mg->add_option("--scenarios", motion.scenarios, "only these scenarios (comma-separated)")
      ->delimiter(',');
  mg->add_option("--problems", motion.problems, "the first N problems of each scenario (0: all)")
      ->check(CLI::NonNegativeNumber);
  mg->add_option("--robot", motion.robot_urdf, "the Panda URDF")->capture_default_str();
  mg->add_option("--seed", motion.seed, "seed of both planners")->capture_default_str();
  mg->add_option(
        "--problem-time-limit", motion.time_limit,
        "OMPL: CPU seconds per problem (rsc: --rrt-iterations, wall-clock safety net 10x this)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  mg->add_option("--padding", motion.padding, "padding of rsc's world (m)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  mg->add_option("--check-step", motion.check_step, "rsc's displacement between checks (m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  mg->add_option("--rrt-iterations", motion.rrt_iterations, "rsc's RRT iterations per problem")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  mg->add_option("--ompl-resolution", motion.ompl_resolution,
                 "OMPL's validity checking resolution (fraction of the extent; default: rsc's "
                 "check step's worst case)")
      ->check(CLI::PositiveNumber);
  mg->add_option("--validate-step", motion.validate_step,
                 "replay resolution (m of any robot point's motion)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  mg->add_option("--check-samples", motion.check_samples,
                 "random states per problem for the isolated check cost")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  mg->add_flag("!--no-simplify", motion.simplify, "no shortcutting (either planner)");
  if (const auto code = rsc::cli::parse(app, argc, argv)) return *code;

  std::string command = "rsc-bench";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];

  return rsc::cli::run("rsc-bench", [&]() -> int {
    try {
      if (!motion_dir.empty()) {
        if (!inputs.empty() || merge || use_slurm)
          throw rsc::bench::BenchInputError("--motion takes no SCENE_DIR, --merge or --slurm");
        const fs::path out = out_dir;
        const fs::path json = json_path.empty() ? out / "motion.json" : fs::path(json_path);
        const fs::path md = md_path.empty() ? out / "motion.md" : fs::path(md_path);
        for (const fs::path& p : {json, md})
          if (const std::string problem = rsc::outputFileProblem(p); !problem.empty())
            throw rsc::bench::BenchInputError(p.string() + " " + problem);
        motion.problems_dir = motion_dir;
        motion.quiet = cfg.quiet;
        rsc::bench::MotionBenchResults r = rsc::bench::runMotionBench(motion);
        r.command = command;
        // All or nothing, as for a sweep's summary.
        rsc::OutputFiles outputs;
        for (const fs::path& p : {json, md})
          if (p.has_parent_path()) outputs.createDirectories(p.parent_path());
        outputs.write(json, rsc::bench::motionToJson(r));
        outputs.write(md, rsc::bench::motionToMarkdown(r));
        outputs.commit();
        std::fprintf(stderr, "rsc-bench: wrote %s and %s (%.1f s)\n", json.c_str(), md.c_str(),
                     r.wall_seconds);
        return rsc::kExitOk;
      }
      if (inputs.empty())
        throw rsc::bench::BenchInputError("SCENE_DIR is required (or --motion DIR)");
      // Given at all, even empty (--shard ''), it must be I/N.
      const bool sharded = shard_option->count() > 0;
      if (sharded) std::tie(cfg.shard_index, cfg.shard_count) = rsc::bench::parseShard(shard);
      if (use_slurm && (merge || sharded || cfg.prepared || cfg.prepare_only))
        throw rsc::bench::BenchInputError(
            "--slurm makes its own shards: no --merge, --shard, --prepared or --prepare-only");
      if (!use_slurm && (slurm.dry_run || slurm.hold || slurm.wait))
        throw rsc::bench::BenchInputError("--dry-run, --hold and --wait go with --slurm");
      if (expect_shards > 0 && !merge)
        throw rsc::bench::BenchInputError("--expect-shards goes with --merge");
      if (cfg.prepared && cfg.prepare_only)
        throw rsc::bench::BenchInputError("--prepared or --prepare-only, not both");
      // Every destination is checked before anything runs or is written.
      const fs::path out = out_dir;
      const fs::path json = json_path.empty() ? out / "bench.json" : fs::path(json_path);
      const fs::path md = md_path.empty() ? out / "bench.md" : fs::path(md_path);
      const fs::path plot = plot_path.empty() ? out / "scaling.svg" : fs::path(plot_path);
      if (!use_slurm && !cfg.prepare_only) {
        const std::pair<const char*, fs::path> destinations[] = {
            {json_path.empty() ? "--out" : "--json", json},
            {md_path.empty() ? "--out" : "--markdown", md},
            {plot_path.empty() ? "--out" : "--plot", plot}};
        for (const auto& [option, path] : destinations)
          if (const std::string problem = rsc::outputFileProblem(path); !problem.empty())
            throw rsc::bench::BenchInputError(std::string(option) + ": " + path.string() + " " +
                                              problem);
      }
      rsc::bench::BenchResults results;
      if (merge) {
        std::vector<rsc::bench::BenchResults> runs;
        // Regular files only: a FIFO is refused by name, never opened to block.
        for (const auto& f : inputs)
          runs.push_back(rsc::bench::fromJson(rsc::readInputFile(f, "rsc-bench result"), f));
        results = rsc::bench::merge(runs, expect_shards);
      } else {
        if (mode_names.empty() && ablate.empty()) mode_names = {"fast", "paper"};
        for (const auto& a : ablate) {
          std::string flag = a;
          if (flag.rfind("--", 0) == 0) flag = flag.substr(2);
          mode_names.push_back("ablate:" + flag);
        }
        try {
          cfg.modes = rsc::bench::expandModes(mode_names);
        } catch (const std::invalid_argument& e) {
          std::fprintf(stderr, "rsc-bench: --mode/--ablate: %s\n", e.what());
          return rsc::kExitBadInput;
        }
        for (const auto& s : inputs) cfg.scenes.emplace_back(s);
        cfg.out_dir = out_dir;
        cfg.extra_plan_args = plan_args;
        cfg.plan_exe = rsc::bench::findBinary("rsc-plan", bin_dir);
        cfg.preprocess_exe = rsc::bench::findBinary("rsc-preprocess", bin_dir);
        cfg.validate_exe = rsc::bench::findBinary("rsc-validate", bin_dir);
        const std::vector<std::pair<std::string, fs::path>> binaries = {
            {"rsc-plan", cfg.plan_exe},
            {"rsc-preprocess", cfg.preprocess_exe},
            {"rsc-validate", cfg.validate_exe}};
        for (const auto& [name, path] : binaries) {
          if (path.empty()) {
            std::fprintf(stderr, "rsc-bench: cannot find %s %s (pass --bin-dir)\n", name.c_str(),
                         bin_dir.empty() ? "beside rsc-bench or in the build tree"
                                         : ("in " + bin_dir).c_str());
            return rsc::kExitBadInput;
          }
        }
        if (use_slurm) return submitSweep(cfg, slurm, bin_dir);
        results = rsc::bench::runBench(cfg);
        results.command = command;
        if (cfg.prepare_only) return rsc::kExitOk;
      }

      // All or nothing: a failure leaves no summary file and every earlier one as it was.
      rsc::OutputFiles outputs;
      const std::string svg = rsc::bench::scalingSvg(results);
      for (const fs::path& p : {json, md})
        if (p.has_parent_path()) outputs.createDirectories(p.parent_path());
      if (!svg.empty() && plot.has_parent_path()) outputs.createDirectories(plot.parent_path());
      std::string plot_link;
      if (!svg.empty()) {
        outputs.write(plot, svg);
        std::error_code ec;
        const fs::path rel = fs::relative(fs::absolute(plot), fs::absolute(md).parent_path(), ec);
        plot_link = ec || rel.empty() ? plot.string() : rel.string();
      } else if (!plot_path.empty() && cfg.shard_count == 1) {
        std::fprintf(
            stderr,
            "rsc-bench: --plot: no scene from rsc-make-clutter in this run, no plot written\n");
      }
      outputs.write(json, rsc::bench::toJson(results));
      outputs.write(md, rsc::bench::toMarkdown(results, plot_link));
      outputs.commit();
      std::fprintf(stderr, "rsc-bench: wrote %s and %s%s%s (%.1f s)\n", json.c_str(), md.c_str(),
                   svg.empty() ? "" : " and ", svg.empty() ? "" : plot.c_str(),
                   results.wall_seconds);

      int invalid = 0, errors = 0;
      for (const auto& t : results.records) {
        if (t.status == rsc::bench::TrialStatus::Solved && !t.validated) ++invalid;
        if (t.status == rsc::bench::TrialStatus::Error) ++errors;
      }
      if (!results.missing.empty()) {
        std::string names;
        for (size_t i = 0; i < results.missing.size() && i < 20; ++i)
          names += (i ? ", " : "") + rsc::bench::trialName(results.missing[i]);
        if (results.missing.size() > 20) names += ", ... (" + md.string() + " lists all)";
        std::fprintf(stderr, "rsc-bench: %zu trial(s) missing, their shard left no result: %s\n",
                     results.missing.size(), names.c_str());
      }
      if (invalid || errors) {
        std::fprintf(stderr,
                     "rsc-bench: %d solved plan(s) rejected by rsc-validate, %d trial(s) ended in "
                     "an error\n",
                     invalid, errors);
        return rsc::kExitInternal;
      }
      if (!results.missing.empty()) return rsc::kExitInternal;
      return rsc::kExitOk;
    } catch (const rsc::bench::BenchInputError& e) {
      std::fprintf(stderr, "rsc-bench: %s\n", e.what());
      return rsc::kExitBadInput;
    }
  });
}
