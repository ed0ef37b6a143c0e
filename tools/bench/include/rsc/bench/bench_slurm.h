#pragma once
// rsc-bench --slurm: a sweep as Slurm jobs. Slurm's own job arrays do the
// scheduling; rsc-bench only writes and submits three batch scripts:
//   prepare  builds the scene snapshot and the caches once (--prepare-only);
//   trials   a job array of N tasks, task I running shard I/N (--prepared
//            --shard I/N --jobs $SLURM_CPUS_PER_TASK), after prepare succeeds;
//   merge    rsc-bench --merge --expect-shards N of the shard results, after
//            the whole array has ended (afterany), naming the trials of any
//            task that left no result.
#include <filesystem>
#include <string>
#include <vector>

namespace rsc::bench {

struct SlurmOptions {
  int tasks = 4;                         // array tasks (shards)
  int cpus_per_task = 1;                 // --cpus-per-task; each task runs that many trials at once
  std::string partition;                 // empty: the cluster's default partition
  std::string time = "01:00:00";         // --time of each job
  std::vector<std::string> sbatch_args;  // further sbatch options (--account=..., --qos=...)
  bool dry_run = false;  // print the scripts and the sbatch commands, submit nothing
  bool hold = false;     // submit the array held (scontrol release JOBID starts it)
  bool wait = false;     // wait for the merge job and exit with its exit code
};

struct SlurmSweep {
  std::filesystem::path
      bench_exe;                  // this rsc-bench, by absolute path (nodes share the file system)
  std::filesystem::path out_dir;  // absolute; shared by every node
  // The arguments prepare and every task share: scene folders, --mode,
  // --trials, --time-limit, --out, --bin-dir, ... (absolute paths).
  std::vector<std::string> args;
  int trials_total = 0;  // for the summary line
  SlurmOptions options;
};

struct SlurmScripts {
  std::filesystem::path prepare, trials, merge;  // OUT/slurm/*.sbatch
  std::string prepare_text, trials_text, merge_text;
};

// The three batch scripts (pure: no file is written).
SlurmScripts slurmScripts(const SlurmSweep& sweep);

// Writes the scripts under OUT/slurm and submits them with sbatch (or, with
// dry_run, prints them and the sbatch commands). Prints the job ids, the
// queue (squeue) and where the outputs land. Returns the exit code for
// rsc-bench: 0 submitted (or, with wait, the merge's exit code), 2 when
// sbatch is missing or refuses a script. Throws BenchInputError for bad
// options.
int submitSlurm(const SlurmSweep& sweep);

}  // namespace rsc::bench
