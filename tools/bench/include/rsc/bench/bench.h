#pragma once
// rsc-bench: seeded trials of rsc-plan (each an independent process, as on a
// cluster), every solved plan replayed by rsc-validate, summarised as the
// paper's Tables I and II (Stilman et al., ICRA 2007, Sec. VIII) beside our
// figures, with fast vs paper-faithful mode and one-at-a-time ablations as
// ratios of medians measured in the same run.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rsc/plan/plan.h"

namespace rsc::bench {

// One planner configuration: what rsc-preprocess and rsc-plan are given.
struct Mode {
  std::string name;  // "fast", "paper", "ablate:fcl-only", ...
  std::string description;
  std::vector<std::string> preprocess_args;  // e.g. {"--rejection-sampler"}
  std::vector<std::string> plan_args;        // e.g. {"--fcl-only"}
};

// Our improvements over the paper, each named by the flag that switches it off:
// rejection-sampler (rsc-preprocess), discrete-swept-volume,
// no-approach-prefilter, fcl-only, no-simplify (rsc-plan).
const std::vector<std::string>& ablationFlags();
// "fast", "paper", "ablate:FLAG" or "planner:NAME" (rsc-plan --planner NAME). Throws
// std::invalid_argument for an unknown name.
Mode modeByName(const std::string& name);
// Expands a --mode list: "fast", "paper", "ablations" (every ablate:FLAG),
// "all" (fast, paper, ablations); duplicates removed, order kept. When an
// ablation is present, "fast" is added first (ratios are taken against it).
std::vector<Mode> expandModes(const std::vector<std::string>& names);

// Parameters of a generated clutter scene (rsc-make-clutter writes them under
// the scene's `x-clutter` key).
struct ClutterInfo {
  int m = 0;  // movable objects, goal and blockers included
  int k = 0;  // blocking objects (direct + indirect)
  int direct = 0;
  int indirect = 0;
  std::uint64_t seed = 0;
};

struct SceneInfo {
  std::string name;           // scene.yaml `name`
  std::filesystem::path dir;  // as given on the command line
  int movables = 0;
  int statics = 0;
  int joints = 0;
  std::optional<ClutterInfo> clutter;
  // The scene's `x-min-moves` (rsc-make-clutter --crowd): the fewest objects
  // any plan moves, the goal object included, as the construction knows it.
  std::optional<int> min_moves;
  std::map<std::string, double> preprocess_seconds;  // per cache ("exact", "rejection"): wall time
  // FNV-1a (64 bit, hex) over the bytes of every input file (Scene::inputFiles)
  // when the run started, and how many files that is.
  std::string inputs_hash;
  int input_files = 0;
  // What the trials read: a copy of the input files under the output folder
  // (so that edits to the scene during a run cannot mix two versions), or the
  // scene folder itself when the copy is disabled or does not load.
  std::filesystem::path run_dir;
  bool snapshot = false;
};

enum class TrialStatus {
  Solved,   // rsc-plan exit 0 and a readable plan
  NoPlan,   // exit 3: no plan within the limits
  Timeout,  // killed after the per-trial timeout
  Error,    // exit 1 or 2, a signal, or an unreadable plan
};
std::string toString(TrialStatus s);
TrialStatus trialStatusFromString(const std::string& s);

struct TrialRecord {
  std::string scene;  // SceneInfo::name
  std::string mode;   // Mode::name
  std::uint64_t seed = 0;
  TrialStatus status = TrialStatus::Error;
  int plan_exit = -1;      // exit code of rsc-plan, -1 for a signal/timeout
  bool validated = false;  // rsc-validate exit 0 (solved trials only)
  int validate_exit = -1;  // -1 when not run
  double wall_plan = 0;    // seconds, rsc-plan process (load + search + write)
  double wall_validate = 0;
  std::string message;  // last stderr line of a failure or an invalid plan
  // From the plan (solved trials only): its Manipulate steps and its stats.
  int objects_moved = 0;
  PlanStats stats;
};

// The components of the paper's Table I, in its column order.
const std::vector<std::string>& componentNames();  // t_rrt t_sv t_place t_M t_N t_grasp
double component(const TrialRecord& r, const std::string& name);

struct Distribution {
  int n = 0;
  double mean = 0, median = 0, p95 = 0, min = 0, max = 0;
};
// Quantiles by linear interpolation between order statistics (R's type 7).
Distribution distribution(std::vector<double> values);
double quantile(std::vector<double> sorted_values, double q);

// Summary of one (scene, mode) cell. Times are over solved trials, as the
// paper reports them; proportions (Table II) are means over solved trials of
// t_x / t_total.
struct CellSummary {
  std::string scene, mode;
  int trials = 0, solved = 0, validated = 0, no_plan = 0, timeouts = 0, errors = 0;
  // Of the no_plan trials, those that stopped before their time limit (the
  // planner proved the problem impossible for it, or could not progress).
  int gave_up = 0;
  double success_rate = 0;
  std::optional<double> valid_rate;  // validated / solved; none when nothing solved
  std::optional<double> objects_moved_mean;
  Distribution t_total, wall_plan;
  std::map<std::string, double> component_mean;   // over solved trials
  std::map<std::string, double> proportion_mean;  // t_x / t_total, mean over solved trials
  std::map<std::string, double> counter_mean;     // rounds, nodes, rrt_calls, ...
  // Median over every trial with an unsolved trial counted as +infinity: the
  // honest median time to a plan. None when half or more did not solve.
  std::optional<double> median_all;
  std::vector<std::uint64_t> seeds;
  // Half or more did not solve, and every unsolved trial gave up before the
  // limit: its median time is not "beyond the limit" but "never".
  bool never() const { return !median_all && trials > 0 && gave_up == trials - solved; }
};
CellSummary summarize(const std::string& scene, const std::string& mode,
                      const std::vector<TrialRecord>& records);

// median_all(mode) / median_all(fast) for one scene (none when the mode
// never solves: CellSummary::never). `lower_bound` when the
// mode's median is censored (half or more unsolved): then the ratio is at
// least time_limit / median_all(fast).
struct Ratio {
  std::optional<double> value;
  bool lower_bound = false;
};
Ratio ratioOfMedians(const CellSummary& mode, const CellSummary& base, double time_limit);

struct MachineInfo {
  int cores = 0;
  std::string cpu;
  double load_start = 0, load_end = 0, load_mean = 0;  // 1-min load averages sampled during the run
};

struct BenchConfig {
  std::vector<std::filesystem::path> scenes;
  std::vector<Mode> modes;
  int trials = 10;
  int jobs = 1;
  double time_limit = 30;         // rsc-plan --time-limit
  double trial_timeout = 0;       // kill after this many seconds; 0: 2 * time_limit + 30
  std::filesystem::path out_dir;  // caches, plans, logs
  std::filesystem::path plan_exe, preprocess_exe, validate_exe;
  std::vector<std::string> extra_plan_args;
  bool snapshot = true;  // run from a copy of each scene's input files
  bool quiet = false;
  // Run only shard `shard_index` (1-based) of `shard_count` equal, contiguous
  // slices of the trials in their canonical order (trialOrder).
  int shard_index = 1, shard_count = 1;
  // Cluster sweeps: `prepare_only` loads and snapshots the scenes, builds the
  // caches and writes preparedFile(out_dir), running no trial; `prepared`
  // reads that file instead (several shards at once never rebuild a cache).
  bool prepare_only = false;
  bool prepared = false;
};

// One trial's identity; trialOrder lists a run's trials in the order they are
// queued and stored: seed-major, then scene, then mode, as given.
struct TrialKey {
  std::string scene, mode;
  std::uint64_t seed = 0;
  bool operator==(const TrialKey& o) const {
    return seed == o.seed && scene == o.scene && mode == o.mode;
  }
};
std::vector<TrialKey> trialOrder(const std::vector<std::string>& scenes,
                                 const std::vector<std::string>& modes, int trials);
// [begin, end) of shard `index` (1-based) of `count` equal contiguous slices
// of `total` trials; slice sizes differ by at most one.
std::pair<std::size_t, std::size_t> shardRange(std::size_t total, int index, int count);
// Parses "I/N" (1 <= I <= N). Throws BenchInputError naming the text.
std::pair<int, int> parseShard(const std::string& text);
// "scene/mode/seed N", as the merge names a missing trial.
std::string trialName(const TrialKey& k);
// Where prepare_only writes the scenes and caches it made ready.
std::filesystem::path preparedFile(const std::filesystem::path& out_dir);

struct BenchResults {
  std::string command;  // how the run was invoked
  std::string started;  // UTC, ISO 8601
  double wall_seconds = 0;
  int trials = 0, jobs = 0;
  double time_limit = 0;
  MachineInfo machine;
  std::vector<SceneInfo> scenes;
  std::vector<Mode> modes;
  std::vector<TrialRecord> records;
  // A shard's own result says which slice it is (count 1: not a shard).
  int shard_index = 1, shard_count = 1;
  // After merging shards: the trials of shards whose result is absent.
  std::vector<TrialKey> missing;
};

// Thrown for a problem the user can fix (bad scene, failing rsc-preprocess):
// the app exits 2 with its message.
struct BenchInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Loads the scenes, builds the caches (one per scene per preprocess
// configuration) and runs scenes x modes x seeds 1..trials over `jobs`
// processes. Progress goes to stderr unless quiet.
BenchResults runBench(const BenchConfig& config);

// Sibling binary `name` (rsc-plan, rsc-preprocess, rsc-validate): in bin_dir
// (or its planner/, preprocess/, tools/ subfolders) when given, else beside
// this executable or in the build tree's layout. Empty when not found.
std::filesystem::path findBinary(const std::string& name, const std::filesystem::path& bin_dir);

// The outputs. JSON keeps every trial so that results of several runs (one
// per cluster job) can be merged and summarised again.
std::string toJson(const BenchResults& results);
BenchResults fromJson(const std::string& text,
                      const std::string& source);  // throws BenchInputError
// Concatenates runs (scenes by name, records, wall time summed); the config of
// the first run is kept and differing trial counts are allowed.
// When the runs are shards of one sweep (shard_count > 1, all alike), the
// result is that of the unsharded run: records in trialOrder, no shard
// fields, and every trial of an absent shard listed in `missing`;
// `expect_shards` (0: the count the shards state) is the number of shards
// submitted. Throws BenchInputError for shards of different sweeps or a
// shard given twice.
BenchResults merge(const std::vector<BenchResults>& runs, int expect_shards = 0);
// `plot_file`: the scaling plot to link from the scaling section (may be empty).
std::string toMarkdown(const BenchResults& results, const std::string& plot_file = {});
// t_total median against m, one line per k, log-log; empty when no scene has
// clutter parameters.
std::string scalingSvg(const BenchResults& results);

// Facts about this host for a run record: the CPU model (/proc/cpuinfo),
// the 1-minute load average, the time now as ISO 8601 UTC.
std::string cpuModel();
double loadAverage();
std::string utcNow();

}  // namespace rsc::bench
