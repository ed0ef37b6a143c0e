// rsc-bench's library: modes, the process pool that runs trials as separate
// rsc-plan / rsc-validate processes, statistics, and the JSON, Markdown and
// SVG outputs (tools/bench/include/rsc/bench/bench.h).
#include "rsc/bench/bench.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/model/scene.h"
#include "rsc/plan/plan.h"
#include "rsc/plan/planner.h"
#include "rsc/planner/options.h"
#include "rsc/planner/planner_registry.h"

extern char** environ;

namespace rsc::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::ordered_json;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// Seconds with about three significant digits, never in exponent notation.
std::string seconds(double v) {
  if (!std::isfinite(v)) return "–";
  const double a = std::fabs(v);
  if (a == 0) return "0";
  if (a >= 100) return format("%.0f", v);
  if (a >= 10) return format("%.1f", v);
  if (a >= 1) return format("%.2f", v);
  if (a >= 0.01) return format("%.3f", v);
  if (a >= 0.0001) return format("%.4f", v);
  return "<0.0001";
}

std::string percent(double v) { return std::isfinite(v) ? format("%.1f%%", 100.0 * v) : "–"; }

std::string lastLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  if (last.size() > 400) last = last.substr(0, 400) + "...";
  return last;
}

std::string safeName(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '-';
  }
  return out;
}

// The paper's Table I (Sec. VIII) by the shipped scene that reproduces each figure.
struct PaperRow {
  const char* figure;
  double m_bar, t_total, t_rrt, t_sv, t_place, t_M, t_N, t_grasp;
};
const std::map<std::string, PaperRow>& paperTable1() {
  static const std::map<std::string, PaperRow> rows = {
      {"tools", {"Fig. 1", 3.0, 13.12, 6.55, 1.12, 1.75, 7.52, 1.06, 1.15}},
      {"workshop", {"Fig. 6", 3.8, 13.26, 4.56, 3.16, 0.55, 5.92, 1.30, 1.69}},
      {"planar_cubicle", {"Fig. 7", 4.6, 7.15, 2.63, 1.68, 0.97, 1.10, 2.38, 0.71}},
  };
  return rows;
}
// The times of Table I in a row (the paper's, or a trial's PlanStats), by name;
// NaN for another name.
template <class Row>
double tableOneTime(const Row& r, const std::string& key) {
  if (key == "t_total") return r.t_total;
  if (key == "t_rrt") return r.t_rrt;
  if (key == "t_sv") return r.t_sv;
  if (key == "t_place") return r.t_place;
  if (key == "t_M") return r.t_M;
  if (key == "t_N") return r.t_N;
  if (key == "t_grasp") return r.t_grasp;
  return NAN;
}
double paperValue(const PaperRow& r, const std::string& key) {
  return key == "m_bar" ? r.m_bar : tableOneTime(r, key);
}
// The paper's Table II: average proportion of t_total over all experiments.
const std::map<std::string, double>& paperTable2() {
  static const std::map<std::string, double> p = {{"t_rrt", 0.467},   {"t_sv", 0.229},
                                                  {"t_place", 0.118}, {"t_M", 0.449},
                                                  {"t_N", 0.206},     {"t_grasp", 0.125}};
  return p;
}
const char* table2Label(const std::string& c) {
  if (c == "t_rrt") return "RRT";
  if (c == "t_sv") return "SV";
  if (c == "t_place") return "Place";
  if (c == "t_M") return "M";
  if (c == "t_N") return "N";
  return "Grasp";
}

// --- process pool ------------------------------------------------------------

volatile sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }

struct ProcOutcome {
  int exit_code = -1;  // -1: killed by a signal, timed out or never started
  int signal = 0;
  bool timed_out = false;
  std::string spawn_error;
  double wall = 0;
};

struct Job {
  std::vector<std::string> argv;
  fs::path log;  // stdout and stderr
  double timeout = 0;
  // Called when the process has ended; may return the next process of the
  // same task (validation after planning), which starts right away.
  std::function<std::optional<Job>(const ProcOutcome&)> then;
};

pid_t spawn(const Job& job, std::string& error) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Its own process group, so that a timeout ends the trial and anything it started.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    error = "cannot run " + job.argv[0] + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

struct Running {
  Job job;
  Clock::time_point start;
  bool timed_out = false;
};

// Runs the queue with at most `jobs` processes at a time. `tick` is called
// about once a second (load sampling).
void runPool(std::deque<Job> queue, int jobs, const std::function<void()>& tick) {
  std::map<pid_t, Running> running;
  auto last_tick = Clock::now();
  auto finish = [&](Job job, const ProcOutcome& outcome) {
    if (!job.then) return;
    if (std::optional<Job> next = job.then(outcome)) queue.push_front(std::move(*next));
  };
  while (!queue.empty() || !running.empty()) {
    if (g_interrupted) {
      for (auto& [pid, r] : running) kill(-pid, SIGKILL);
      for (auto& [pid, r] : running) waitpid(pid, nullptr, 0);
      throw std::runtime_error("interrupted; trials in progress were stopped");
    }
    while (static_cast<int>(running.size()) < jobs && !queue.empty()) {
      Job job = std::move(queue.front());
      queue.pop_front();
      ProcOutcome failed;
      const pid_t pid = spawn(job, failed.spawn_error);
      if (pid < 0) {
        finish(std::move(job), failed);
        continue;
      }
      running.emplace(pid, Running{std::move(job), Clock::now(), false});
    }
    int status = 0;
    const pid_t pid = running.empty() ? 0 : waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      auto it = running.find(pid);
      if (it == running.end()) continue;
      ProcOutcome out;
      out.wall = secondsSince(it->second.start);
      out.timed_out = it->second.timed_out;
      if (WIFEXITED(status) && !out.timed_out) out.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) out.signal = WTERMSIG(status);
      Job job = std::move(it->second.job);
      running.erase(it);
      finish(std::move(job), out);
      continue;
    }
    for (auto& [p, r] : running) {
      if (!r.timed_out && r.job.timeout > 0 && secondsSince(r.start) > r.job.timeout) {
        kill(-p, SIGKILL);
        r.timed_out = true;
      }
    }
    if (secondsSince(last_tick) >= 1.0) {
      last_tick = Clock::now();
      if (tick) tick();
    }
    const timespec ts{0, 2'000'000};
    nanosleep(&ts, nullptr);
  }
}

std::string joinArgs(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += (s.empty() ? "" : " ") + a;
  return s;
}

// Which cache a mode needs: its preprocess arguments, named for the files.
std::string cacheKey(const Mode& m) {
  if (m.preprocess_args.empty()) return "exact";
  if (m.preprocess_args == std::vector<std::string>{"--rejection-sampler"}) return "rejection";
  std::string k;
  for (const auto& a : m.preprocess_args) k += safeName(a);
  return k;
}

std::uint64_t fnv1a(std::uint64_t h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Copies every input file of `scene` to root + its absolute path, so that the
// relative paths between them still resolve, plus any package.xml above them
// (package:// URIs). Returns the scene folder inside the copy.
fs::path snapshotScene(const Scene& scene, const std::vector<fs::path>& files,
                       const fs::path& root) {
  std::set<fs::path> copy(files.begin(), files.end());
  for (const auto& f : files) {
    fs::path d = f.parent_path();
    for (int up = 0; up < 8 && !d.empty() && d != d.root_path(); ++up, d = d.parent_path())
      if (fs::is_regular_file(d / "package.xml")) copy.insert(d / "package.xml");
  }
  for (const auto& f : copy) {
    const fs::path to = root / f.relative_path();
    fs::create_directories(to.parent_path());
    fs::copy_file(f, to, fs::copy_options::overwrite_existing);
  }
  return root / fs::weakly_canonical(scene.dir).relative_path();
}

SceneInfo loadSceneInfo(const fs::path& dir, const fs::path& snapshot_root,
                        const std::function<void(const std::string&)>& warn) {
  SceneInfo info;
  info.dir = dir;
  info.run_dir = fs::absolute(dir);
  try {
    const Scene scene = loadScene(dir);
    const std::vector<fs::path> files = scene.inputFiles();
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const auto& f : files) h = fnv1a(fnv1a(h, f.filename().string()), readBytes(f));
    char hex[20];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    info.inputs_hash = hex;
    info.input_files = static_cast<int>(files.size());
    if (!snapshot_root.empty()) {
      try {
        const fs::path copy = snapshotScene(scene, files, snapshot_root);
        const Scene check = loadScene(copy);
        if (check.name != scene.name)
          throw std::runtime_error("the copy loads as '" + check.name + "'");
        info.run_dir = copy;
        info.snapshot = true;
      } catch (const std::exception& e) {
        warn(scene.name + ": running from " + dir.string() +
             " itself, its copy did not work: " + e.what());
      }
    }
    info.name = scene.name;
    info.movables = static_cast<int>(scene.movables.size());
    info.statics = static_cast<int>(scene.statics.size());
    info.joints = static_cast<int>(scene.robot.start.size());
    const YAML::Node root = YAML::LoadFile(scene.file.string());
    if (const YAML::Node c = root["x-clutter"]) {
      ClutterInfo ci;
      ci.m = c["m"].as<int>();
      ci.k = c["k"].as<int>();
      ci.direct = c["direct"] ? c["direct"].as<int>() : 0;
      ci.indirect = c["indirect"] ? c["indirect"].as<int>() : 0;
      ci.seed = c["seed"] ? c["seed"].as<std::uint64_t>() : 0;
      info.clutter = ci;
    }
    if (const YAML::Node n = root["x-min-moves"]) info.min_moves = n.as<int>();
  } catch (const InputError& e) {
    throw BenchInputError(e.what());
  } catch (const YAML::Exception& e) {
    throw BenchInputError(dir.string() + ": x-clutter or x-min-moves: " + e.what());
  }
  return info;
}

// A scene's entry in the results (and, with its run_dir, in the prepared file).
ordered_json sceneInfoJson(const SceneInfo& s, bool with_run_dir = false) {
  ordered_json js;
  js["name"] = s.name;
  js["dir"] = s.dir.string();
  if (with_run_dir) js["run_dir"] = s.run_dir.string();
  js["movables"] = s.movables;
  js["statics"] = s.statics;
  js["joints"] = s.joints;
  if (s.clutter)
    js["clutter"] = {{"m", s.clutter->m},
                     {"k", s.clutter->k},
                     {"direct", s.clutter->direct},
                     {"indirect", s.clutter->indirect},
                     {"seed", s.clutter->seed}};
  if (s.min_moves) js["min_moves"] = *s.min_moves;
  js["preprocess_seconds"] = s.preprocess_seconds;
  js["inputs_hash"] = s.inputs_hash;
  js["input_files"] = s.input_files;
  js["snapshot"] = s.snapshot;
  return js;
}

SceneInfo sceneInfoFromJson(const nlohmann::json& s) {
  SceneInfo info;
  info.name = s.at("name").get<std::string>();
  info.dir = s.value("dir", "");
  info.run_dir = s.value("run_dir", "");
  info.movables = s.value("movables", 0);
  if (s.contains("min_moves")) info.min_moves = s.at("min_moves").get<int>();
  info.statics = s.value("statics", 0);
  info.joints = s.value("joints", 0);
  if (s.contains("clutter")) {
    const auto& c = s["clutter"];
    info.clutter = ClutterInfo{c.at("m").get<int>(), c.at("k").get<int>(), c.value("direct", 0),
                               c.value("indirect", 0), c.value("seed", std::uint64_t{0})};
  }
  info.preprocess_seconds = s.value("preprocess_seconds", std::map<std::string, double>{});
  info.inputs_hash = s.value("inputs_hash", "");
  info.input_files = s.value("input_files", 0);
  info.snapshot = s.value("snapshot", false);
  return info;
}

const CellSummary* findCell(const std::vector<CellSummary>& cells, const std::string& scene,
                            const std::string& mode) {
  for (const auto& c : cells)
    if (c.scene == scene && c.mode == mode) return &c;
  return nullptr;
}

std::vector<CellSummary> summarizeAll(const BenchResults& r) {
  std::vector<CellSummary> cells;
  for (const auto& s : r.scenes)
    for (const auto& m : r.modes) cells.push_back(summarize(s.name, m.name, r.records));
  return cells;
}

// Table II over a whole run: mean over every solved trial of every scene.
std::map<std::string, double> pooledProportions(const BenchResults& r, const std::string& mode,
                                                int* n_out) {
  std::map<std::string, double> sum;
  int n = 0;
  for (const auto& t : r.records) {
    if (t.mode != mode || t.status != TrialStatus::Solved || !(t.stats.t_total > 0)) continue;
    ++n;
    for (const auto& c : componentNames()) sum[c] += component(t, c) / t.stats.t_total;
  }
  for (auto& [k, v] : sum) v /= n;
  if (n_out) *n_out = n;
  return n > 0 ? sum : std::map<std::string, double>{};
}

ordered_json optionalJson(const std::optional<double>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

ordered_json distributionJson(const Distribution& d) {
  if (d.n == 0) return ordered_json(nullptr);
  return {{"n", d.n},     {"mean", d.mean}, {"median", d.median},
          {"p95", d.p95}, {"min", d.min},   {"max", d.max}};
}

}  // namespace

// Facts about this host for a run record.
double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double l = 0;
  in >> l;
  return l;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string s = line.substr(colon + 1);
        s.erase(0, s.find_first_not_of(' '));
        return s;
      }
    }
  }
  return "unknown";
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// --- modes -------------------------------------------------------------------

namespace {

// rsc-plan's flag of a planning option, from the option table (options.h):
// "simplify" -> "--no-simplify".
std::string planFlag(const std::string& option) {
  for (const auto& spec : planOptionTable())
    if (spec.flag && option == spec.name) return spec.flag;
  throw std::logic_error("rsc-bench: the planning option table has no rsc-plan flag for '" +
                         option + "'");
}

// The paper-faithful variants of the planner (PlannerOptions, rsc.h), each
// switching one of our improvements off: the option (its table name) and
// what the mode does, in mode order.
struct PlanAblation {
  const char* option;
  const char* description;
};
const std::vector<PlanAblation>& planAblations() {
  static const std::vector<PlanAblation> a = {
      {"discrete_swept_volume",
       "C_V as link hulls at poses along each path (Sec. VII-A) instead of conservative sweep "
       "hulls"},
      {"approach_prefilter", "IK tried for every grasp, no Embree approach-corridor prefilter"},
      {"fcl_only",
       "every collision check through FCL BVHs (no convex MPR fast path, no reachability culling)"},
      {"simplify", "RRT paths not shortcut"},
      {"prefer_free_paths",
       "Manipulate and Navigate paths planned against O_FUT only, with no first try around every "
       "object"},
      {"blocking_graph",
       "one goal: the RSC rounds only, no order of removals planned on the geometric blocking "
       "graph first"},
  };
  return a;
}

// rsc-preprocess's ablation (not a planning option).
constexpr const char* kRejectionSampler = "rejection-sampler";

}  // namespace

const std::vector<std::string>& ablationFlags() {
  static const std::vector<std::string> flags = [] {
    std::vector<std::string> f = {kRejectionSampler};
    for (const PlanAblation& a : planAblations()) f.push_back(planFlag(a.option).substr(2));
    return f;
  }();
  return flags;
}

namespace {
std::string ablationDescription(const std::string& flag) {
  if (flag == kRejectionSampler)
    return "placements by bounding-box rejection sampling (Eq. 2-3) instead of the exact "
           "alias-table sampler";
  for (const PlanAblation& a : planAblations())
    if ("--" + flag == planFlag(a.option)) return a.description;
  throw std::logic_error("rsc-bench: no ablation '" + flag + "'");
}
}  // namespace

Mode modeByName(const std::string& name) {
  Mode m;
  m.name = name;
  if (name == "fast") {
    m.description = "rsc defaults: every improvement on";
    return m;
  }
  if (name == "paper") {
    m.description = "paper-faithful baseline: every improvement off";
    m.preprocess_args = {std::string("--") + kRejectionSampler};
    for (const PlanAblation& a : planAblations()) m.plan_args.push_back(planFlag(a.option));
    return m;
  }
  // Another planner (rsc-plan --planner NAME), checked before any trial runs.
  const std::string planner = "planner:";
  if (name.rfind(planner, 0) == 0) {
    const std::string which = name.substr(planner.size());
    const auto& known = plannerNames();
    if (std::find(known.begin(), known.end(), which) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("unknown planner '" + which + "' in mode '" + name +
                                  "' (known: " + list + ")");
    }
    m.description = "fast with rsc-plan --planner " + which;
    m.plan_args = {planFlag("planner"), which};
    return m;
  }
  const std::string prefix = "ablate:";
  if (name.rfind(prefix, 0) == 0) {
    const std::string flag = name.substr(prefix.size());
    const auto& flags = ablationFlags();
    if (std::find(flags.begin(), flags.end(), flag) == flags.end())
      throw std::invalid_argument("unknown ablation '" + flag + "' (one of: " + joinArgs(flags) +
                                  ")");
    m.description = "fast with one improvement off: " + ablationDescription(flag);
    if (flag == kRejectionSampler)
      m.preprocess_args = {"--" + flag};
    else
      m.plan_args = {"--" + flag};
    return m;
  }
  throw std::invalid_argument("unknown mode '" + name +
                              "' (fast, paper, ablations, all, ablate:FLAG or planner:NAME)");
}

std::vector<Mode> expandModes(const std::vector<std::string>& names) {
  std::vector<std::string> list;
  auto add = [&](const std::string& n) {
    if (std::find(list.begin(), list.end(), n) == list.end()) list.push_back(n);
  };
  for (const auto& n : names) {
    if (n == "ablations" || n == "all") {
      if (n == "all") {
        add("fast");
        add("paper");
      }
      for (const auto& f : ablationFlags()) add("ablate:" + f);
    } else {
      add(n);
    }
  }
  const bool any_ablation = std::any_of(
      list.begin(), list.end(), [](const std::string& n) { return n.rfind("ablate:", 0) == 0; });
  if ((any_ablation || std::find(list.begin(), list.end(), "paper") != list.end()) &&
      std::find(list.begin(), list.end(), "fast") == list.end())
    list.insert(list.begin(), "fast");
  std::vector<Mode> modes;
  for (const auto& n : list) modes.push_back(modeByName(n));
  return modes;
}

std::string toString(TrialStatus s) {
  switch (s) {
    case TrialStatus::Solved:
      return "solved";
    case TrialStatus::NoPlan:
      return "no_plan";
    case TrialStatus::Timeout:
      return "timeout";
    case TrialStatus::Error:
      return "error";
  }
  return "error";
}

TrialStatus trialStatusFromString(const std::string& s) {
  if (s == "solved") return TrialStatus::Solved;
  if (s == "no_plan") return TrialStatus::NoPlan;
  if (s == "timeout") return TrialStatus::Timeout;
  if (s == "error") return TrialStatus::Error;
  throw std::invalid_argument("unknown trial status '" + s + "'");
}

// --- statistics --------------------------------------------------------------

const std::vector<std::string>& componentNames() {
  static const std::vector<std::string> names = {"t_rrt", "t_sv", "t_place",
                                                 "t_M",   "t_N",  "t_grasp"};
  return names;
}

double component(const TrialRecord& r, const std::string& name) {
  const auto& names = componentNames();
  if (name != "t_total" && std::find(names.begin(), names.end(), name) == names.end())
    throw std::invalid_argument("unknown component '" + name + "'");
  return tableOneTime(r.stats, name);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  if (!std::isfinite(v[hi])) return h == static_cast<double>(lo) ? v[lo] : v[hi];
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Distribution distribution(std::vector<double> v) {
  Distribution d;
  d.n = static_cast<int>(v.size());
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  d.mean = sum / static_cast<double>(v.size());
  d.median = quantile(v, 0.5);
  d.p95 = quantile(v, 0.95);
  d.min = v.front();
  d.max = v.back();
  return d;
}

CellSummary summarize(const std::string& scene, const std::string& mode,
                      const std::vector<TrialRecord>& records) {
  CellSummary c;
  c.scene = scene;
  c.mode = mode;
  std::vector<double> totals, walls, all;
  double moved = 0;
  std::map<std::string, double> comp, prop, counters;
  int with_total = 0;
  for (const auto& r : records) {
    if (r.scene != scene || r.mode != mode) continue;
    ++c.trials;
    c.seeds.push_back(r.seed);
    switch (r.status) {
      case TrialStatus::Solved:
        ++c.solved;
        break;
      case TrialStatus::NoPlan:
        ++c.no_plan;
        // rsc-plan's last line names the limit it reached, if it did.
        if (r.message.find("time limit") == std::string::npos) ++c.gave_up;
        break;
      case TrialStatus::Timeout:
        ++c.timeouts;
        break;
      case TrialStatus::Error:
        ++c.errors;
        break;
    }
    if (r.status != TrialStatus::Solved) {
      all.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    if (r.validated) ++c.validated;
    const PlanStats& st = r.stats;
    totals.push_back(st.t_total);
    walls.push_back(r.wall_plan);
    all.push_back(st.t_total);
    moved += r.objects_moved;
    for (const auto& n : componentNames()) comp[n] += component(r, n);
    if (st.t_total > 0) {
      ++with_total;
      for (const auto& n : componentNames()) prop[n] += component(r, n) / st.t_total;
    }
    counters["rounds"] += st.rounds;
    counters["nodes"] += st.nodes;
    counters["rrt_calls"] += st.rrt_calls;
    counters["rrt_iterations"] += static_cast<double>(st.rrt_iterations);
    counters["collision_checks"] += static_cast<double>(st.collision_checks);
  }
  std::sort(c.seeds.begin(), c.seeds.end());
  c.success_rate = c.trials > 0 ? static_cast<double>(c.solved) / c.trials : 0.0;
  if (c.solved > 0) {
    c.valid_rate = static_cast<double>(c.validated) / c.solved;
    c.objects_moved_mean = moved / c.solved;
    for (auto& [k, v] : comp) c.component_mean[k] = v / c.solved;
    for (auto& [k, v] : counters) c.counter_mean[k] = v / c.solved;
  }
  if (with_total > 0)
    for (auto& [k, v] : prop) c.proportion_mean[k] = v / with_total;
  c.t_total = distribution(totals);
  c.wall_plan = distribution(walls);
  if (!all.empty()) {
    const double m = quantile(all, 0.5);
    if (std::isfinite(m)) c.median_all = m;
  }
  return c;
}

Ratio ratioOfMedians(const CellSummary& mode, const CellSummary& base, double time_limit) {
  Ratio r;
  if (!base.median_all || *base.median_all <= 0) return r;
  if (mode.median_all) {
    r.value = *mode.median_all / *base.median_all;
  } else if (mode.trials > 0 && !mode.never()) {
    // Half or more ran out of time: their times are at least the limit.
    r.value = time_limit / *base.median_all;
    r.lower_bound = true;
  }
  return r;
}

// --- shards --------------------------------------------------------------------

std::vector<TrialKey> trialOrder(const std::vector<std::string>& scenes,
                                 const std::vector<std::string>& modes, int trials) {
  std::vector<TrialKey> order;
  order.reserve(scenes.size() * modes.size() * static_cast<size_t>(std::max(trials, 0)));
  for (int seed = 1; seed <= trials; ++seed)
    for (const auto& s : scenes)
      for (const auto& m : modes) order.push_back({s, m, static_cast<std::uint64_t>(seed)});
  return order;
}

std::pair<size_t, size_t> shardRange(size_t total, int index, int count) {
  if (count < 1 || index < 1 || index > count)
    throw std::invalid_argument("shard index out of range");
  const auto n = static_cast<size_t>(count);
  return {total * static_cast<size_t>(index - 1) / n, total * static_cast<size_t>(index) / n};
}

std::pair<int, int> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 6 ||
        part.find_first_not_of("0123456789") != std::string::npos)
      throw BenchInputError("--shard '" + text + "': expected I/N with 1 <= I <= N, e.g. 2/8");
    return std::stoi(part);
  };
  if (slash == std::string::npos) number("");
  const int i = number(text.substr(0, slash)), n = number(text.substr(slash + 1));
  if (n < 1 || i < 1 || i > n)
    throw BenchInputError("--shard '" + text + "': expected I/N with 1 <= I <= N, e.g. 2/8");
  return {i, n};
}

std::string trialName(const TrialKey& k) {
  return k.scene + "/" + k.mode + "/seed " + std::to_string(k.seed);
}

fs::path preparedFile(const fs::path& out_dir) { return out_dir / "prepared.json"; }

// --- running -----------------------------------------------------------------

fs::path findBinary(const std::string& name, const fs::path& bin_dir) {
  std::vector<fs::path> dirs;
  if (!bin_dir.empty()) {
    dirs = {bin_dir, bin_dir / "planner", bin_dir / "preprocess", bin_dir / "tools"};
  } else {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      const fs::path dir = self.parent_path();
      dirs = {dir, dir.parent_path() / "planner", dir.parent_path() / "preprocess",
              dir.parent_path() / "tools"};
    }
  }
  for (const auto& d : dirs) {
    const fs::path p = d / name;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return fs::absolute(p);
  }
  return {};
}

namespace {

using Logger = std::function<void(const std::string&)>;
using CachePathFn = std::function<fs::path(const SceneInfo&, const std::string&)>;

// Offline stage: rsc-preprocess for every scene and preprocessing
// configuration (`keys`), `config.jobs` at a time; the wall times go into the
// scenes' preprocess_seconds.
void buildCaches(std::vector<SceneInfo>& scenes, const std::vector<std::string>& keys,
                 const std::map<std::string, std::vector<std::string>>& key_args,
                 const CachePathFn& cachePath, const BenchConfig& config,
                 const std::function<void()>& tick, const Logger& log) {
  std::deque<Job> pre;
  std::vector<std::string> pre_errors;
  for (auto& s : scenes) {
    for (const auto& key : keys) {
      const fs::path cache = cachePath(s, key);
      fs::create_directories(cache.parent_path());
      Job job;
      job.argv = {config.preprocess_exe.string(),
                  s.run_dir.string(),
                  "--out",
                  cache.string(),
                  "--force",
                  "-q"};
      for (const auto& a : key_args.at(key)) job.argv.push_back(a);
      job.log = cache.parent_path() / ("preprocess-" + key + ".log");
      SceneInfo* sp = &s;
      const fs::path logfile = job.log;
      job.then = [&, sp, key, logfile](const ProcOutcome& o) -> std::optional<Job> {
        if (o.exit_code == 0) {
          sp->preprocess_seconds[key] = o.wall;
          log(sp->name + ": cache '" + key + "' built in " + seconds(o.wall) + " s");
        } else {
          const std::string why = !o.spawn_error.empty() ? o.spawn_error
                                  : o.signal ? "killed by signal " + std::to_string(o.signal)
                                             : "exit " + std::to_string(o.exit_code);
          pre_errors.push_back(sp->name + ": rsc-preprocess (" + key + ") failed (" + why +
                               "): " + lastLine(logfile) + " [log: " + logfile.string() + "]");
        }
        return std::nullopt;
      };
      pre.push_back(std::move(job));
    }
  }
  log("preprocessing " + std::to_string(pre.size()) + " cache(s)");
  runPool(std::move(pre), config.jobs, tick);
  if (!pre_errors.empty()) {
    std::string msg;
    for (const auto& e : pre_errors) msg += (msg.empty() ? "" : "\n") + e;
    throw BenchInputError(msg);
  }
}

void writePrepared(const fs::path& out, const std::vector<SceneInfo>& scenes) {
  ordered_json j;
  j["format"] = "rsc-bench-prepared/1";
  j["scenes"] = ordered_json::array();
  for (const auto& s : scenes) j["scenes"].push_back(sceneInfoJson(s, /*with_run_dir=*/true));
  writeFileAtomically(preparedFile(out), j.dump(2) + "\n");
}

// The scenes prepare_only made ready in `out`, checked against the scene
// folders of this run (same folders, same order).
std::vector<SceneInfo> readPrepared(const fs::path& out, const std::vector<fs::path>& dirs) {
  const fs::path file = preparedFile(out);
  const std::string hint =
      "; run rsc-bench --prepare-only with the same scenes, modes and --out first";
  if (!fs::is_regular_file(file))
    throw BenchInputError(file.string() + ": no prepared sweep here" + hint);
  std::vector<SceneInfo> scenes;
  try {
    const nlohmann::json j = nlohmann::json::parse(readBytes(file));
    if (j.value("format", "") != "rsc-bench-prepared/1")
      throw BenchInputError(file.string() +
                            ": not an rsc-bench prepared sweep (format rsc-bench-prepared/1)");
    for (const auto& s : j.at("scenes")) scenes.push_back(sceneInfoFromJson(s));
  } catch (const nlohmann::json::exception& e) {
    throw BenchInputError(file.string() + ": " + e.what());
  }
  bool same = scenes.size() == dirs.size();
  for (size_t i = 0; same && i < dirs.size(); ++i) same = scenes[i].dir == dirs[i];
  if (!same) throw BenchInputError(file.string() + ": prepared for other scene folders" + hint);
  return scenes;
}

}  // namespace

BenchResults runBench(const BenchConfig& config) {
  const auto t0 = Clock::now();
  auto log = [&](const std::string& s) {
    if (!config.quiet) std::fprintf(stderr, "[%7.1f s] %s\n", secondsSince(t0), s.c_str());
  };
  if (config.trials < 1) throw BenchInputError("--trials must be at least 1");
  if (config.jobs < 1) throw BenchInputError("--jobs must be at least 1");
  if (config.modes.empty()) throw BenchInputError("no modes to run");
  if (config.scenes.empty()) throw BenchInputError("no scene directories given");
  for (const auto* exe : {&config.plan_exe, &config.preprocess_exe, &config.validate_exe})
    if (exe->empty() || ::access(exe->c_str(), X_OK) != 0)
      throw BenchInputError("cannot run '" + exe->string() + "' (pass --bin-dir)");

  BenchResults res;
  res.started = utcNow();
  res.trials = config.trials;
  res.jobs = config.jobs;
  res.time_limit = config.time_limit;
  res.modes = config.modes;
  res.machine.cores = static_cast<int>(std::thread::hardware_concurrency());
  res.machine.cpu = cpuModel();
  res.machine.load_start = loadAverage();
  double load_sum = 0;
  int load_n = 0;
  auto sampleLoad = [&] {
    load_sum += loadAverage();
    ++load_n;
  };

  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  struct RestoreSignals {
    struct sigaction a, b;
    ~RestoreSignals() {
      sigaction(SIGINT, &a, nullptr);
      sigaction(SIGTERM, &b, nullptr);
    }
  } restore{old_int, old_term};

  const fs::path out = fs::absolute(config.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
    throw BenchInputError(out.string() + ": cannot create the output folder: " + ec.message());
  if (config.shard_count < 1 || config.shard_index < 1 || config.shard_index > config.shard_count)
    throw BenchInputError("--shard: expected I/N with 1 <= I <= N");
  res.shard_index = config.shard_index;
  res.shard_count = config.shard_count;

  // Offline stage: one cache per scene per preprocessing configuration.
  std::vector<std::string> keys;
  std::map<std::string, std::vector<std::string>> key_args;
  for (const auto& m : config.modes) {
    const std::string k = cacheKey(m);
    if (!key_args.count(k)) keys.push_back(k);
    key_args[k] = m.preprocess_args;
  }
  auto cachePath = [&](const SceneInfo& s, const std::string& key) {
    return out / safeName(s.name) / ("cache-" + key + ".rsccache");
  };
  if (config.prepared) {
    res.scenes = readPrepared(out, config.scenes);
    for (const auto& s : res.scenes)
      for (const auto& key : keys)
        if (!fs::is_regular_file(cachePath(s, key)))
          throw BenchInputError(cachePath(s, key).string() +
                                ": no such cache; run rsc-bench --prepare-only with "
                                "the same scenes, modes and --out first");
    log("using the scenes and caches prepared in " + out.string());
  } else {
    std::set<std::string> names;
    for (size_t i = 0; i < config.scenes.size(); ++i) {
      const fs::path& dir = config.scenes[i];
      const fs::path snapshot_root =
          config.snapshot ? out / "snapshot" / std::to_string(i) : fs::path();
      if (!snapshot_root.empty()) fs::remove_all(snapshot_root, ec);
      SceneInfo info = loadSceneInfo(dir, snapshot_root, log);
      if (!names.insert(info.name).second)
        throw BenchInputError(dir.string() + ": a second scene named '" + info.name + "'");
      res.scenes.push_back(std::move(info));
    }
    buildCaches(res.scenes, keys, key_args, cachePath, config, sampleLoad, log);
  }
  if (config.prepare_only) {
    writePrepared(out, res.scenes);
    log("prepared " + std::to_string(res.scenes.size()) + " scene(s) in " +
        preparedFile(out).string());
    res.wall_seconds = secondsSince(t0);
    return res;
  }
  // Trials, interleaved (seed-major) so that changes in machine load fall on
  // every scene and mode alike.
  const double timeout =
      config.trial_timeout > 0 ? config.trial_timeout : 2 * config.time_limit + 30;
  std::vector<std::string> scene_names, mode_names;
  for (const auto& sc : res.scenes) scene_names.push_back(sc.name);
  for (const auto& m : config.modes) mode_names.push_back(m.name);
  const std::vector<TrialKey> order = trialOrder(scene_names, mode_names, config.trials);
  const auto [first, last] = shardRange(order.size(), config.shard_index, config.shard_count);
  const size_t total = last - first;
  res.records.resize(total);
  size_t done = 0, idx = 0;
  std::deque<Job> queue;
  std::map<std::string, const SceneInfo*> scene_by_name;
  std::map<std::string, const Mode*> mode_by_name;
  for (const auto& sc : res.scenes) scene_by_name[sc.name] = &sc;
  for (const auto& m : config.modes) mode_by_name[m.name] = &m;
  for (size_t k = first; k < last; ++k) {
    const SceneInfo& s = *scene_by_name.at(order[k].scene);
    const Mode& m = *mode_by_name.at(order[k].mode);
    const auto seed = order[k].seed;
    TrialRecord& rec = res.records[idx++];
    rec.scene = s.name;
    rec.mode = m.name;
    rec.seed = seed;
    const fs::path dir = out / safeName(s.name) / safeName(m.name);
    fs::create_directories(dir);
    char stem[32];
    std::snprintf(stem, sizeof stem, "seed-%04llu", static_cast<unsigned long long>(seed));
    const fs::path plan = dir / (std::string(stem) + ".plan.json");
    fs::remove(plan, ec);  // never read a plan from an earlier run
    const fs::path scene_dir = s.run_dir;
    Job job;
    job.argv = {config.plan_exe.string(),
                scene_dir.string(),
                "--cache",
                cachePath(s, cacheKey(m)).string(),
                planFlag("seed"),
                std::to_string(seed),
                planFlag("time_limit"),
                format("%.17g", config.time_limit),
                "-o",
                plan.string(),
                "-q"};
    for (const auto& a : m.plan_args) job.argv.push_back(a);
    for (const auto& a : config.extra_plan_args) job.argv.push_back(a);
    job.log = dir / (std::string(stem) + ".plan.log");
    job.timeout = timeout;
    const fs::path plan_log = job.log, validate_log = dir / (std::string(stem) + ".validate.log");
    auto report = [&, recp = &rec] {
      ++done;
      std::string what = toString(recp->status);
      if (recp->status == TrialStatus::Solved)
        what += " in " + seconds(recp->stats.t_total) + " s, " +
                (recp->validated ? "valid" : "INVALID");
      if (!recp->message.empty() && !(recp->status == TrialStatus::Solved && recp->validated))
        what += ": " + recp->message;
      log(std::to_string(done) + "/" + std::to_string(total) + " " + recp->scene + " " +
          recp->mode + " seed " + std::to_string(recp->seed) + ": " + what);
    };
    job.then = [&, recp = &rec, plan, plan_log, validate_log, scene_dir,
                report](const ProcOutcome& o) -> std::optional<Job> {
      recp->wall_plan = o.wall;
      recp->plan_exit = o.exit_code;
      if (o.timed_out) {
        recp->status = TrialStatus::Timeout;
        recp->message = "killed after " + seconds(timeout) + " s";
      } else if (o.exit_code == kExitOk) {
        try {
          const Plan p = readPlan(plan);
          const PlanStats& st = p.stats;
          recp->status = TrialStatus::Solved;
          recp->objects_moved = static_cast<int>(p.objects_moved.size());
          recp->stats = st;
        } catch (const std::exception& e) {
          recp->status = TrialStatus::Error;
          recp->message = std::string("unreadable plan: ") + e.what();
          report();
          return std::nullopt;
        }
        Job v;
        v.argv = {config.validate_exe.string(), scene_dir.string(), plan.string(), "-q"};
        v.log = validate_log;
        v.timeout = timeout;
        v.then = [recp, validate_log, report](const ProcOutcome& vo) -> std::optional<Job> {
          recp->wall_validate = vo.wall;
          recp->validate_exit = vo.exit_code;
          recp->validated = vo.exit_code == kExitOk;
          if (!recp->validated)
            recp->message = vo.timed_out              ? "rsc-validate timed out"
                            : !vo.spawn_error.empty() ? vo.spawn_error
                                                      : "rsc-validate: " + lastLine(validate_log);
          report();
          return std::nullopt;
        };
        return v;
      } else {
        recp->status = o.exit_code == kExitNoPlan ? TrialStatus::NoPlan : TrialStatus::Error;
        recp->message = !o.spawn_error.empty() ? o.spawn_error
                        : o.signal ? "rsc-plan killed by signal " + std::to_string(o.signal)
                                   : lastLine(plan_log);
      }
      report();
      return std::nullopt;
    };
    queue.push_back(std::move(job));
  }
  log("running " + std::to_string(total) + " trial(s) on " + std::to_string(config.jobs) +
      " process(es)");
  runPool(std::move(queue), config.jobs, sampleLoad);
  res.machine.load_end = loadAverage();
  res.machine.load_mean = load_n > 0 ? load_sum / load_n : res.machine.load_end;
  res.wall_seconds = secondsSince(t0);
  return res;
}

// --- JSON --------------------------------------------------------------------

std::string toJson(const BenchResults& r) {
  const std::vector<CellSummary> cells = summarizeAll(r);
  ordered_json j;
  j["format"] = "rsc-bench/1";
  j["command"] = r.command;
  j["started"] = r.started;
  j["wall_seconds"] = r.wall_seconds;
  j["trials"] = r.trials;
  j["jobs"] = r.jobs;
  j["time_limit"] = r.time_limit;
  if (r.shard_count > 1) j["shard"] = {{"index", r.shard_index}, {"count", r.shard_count}};
  if (!r.missing.empty()) {
    j["missing_trials"] = ordered_json::array();
    for (const auto& k : r.missing)
      j["missing_trials"].push_back({{"scene", k.scene}, {"mode", k.mode}, {"seed", k.seed}});
  }
  j["machine"] = {{"cores", r.machine.cores},
                  {"cpu", r.machine.cpu},
                  {"load_start", r.machine.load_start},
                  {"load_end", r.machine.load_end},
                  {"load_mean", r.machine.load_mean}};
  j["modes"] = ordered_json::array();
  for (const auto& m : r.modes)
    j["modes"].push_back({{"name", m.name},
                          {"description", m.description},
                          {"preprocess_args", m.preprocess_args},
                          {"plan_args", m.plan_args}});
  j["definitions"] = {
      {"times", "seconds; mean/median/p95 over solved trials (p95: linear interpolation)"},
      {"median_all",
       "median over all trials with an unsolved trial counted as +infinity (null: half or more "
       "unsolved)"},
      {"proportions", "Table II: mean over solved trials of t_x / t_total"},
      {"ratio",
       "median_all(mode) / median_all(fast) in the same run; lower_bound: the mode's median is "
       "censored at the time limit"},
      {"valid_rate", "solved plans accepted by rsc-validate / solved plans"}};
  j["scenes"] = ordered_json::array();
  for (const auto& s : r.scenes) {
    ordered_json js = sceneInfoJson(s);
    const auto pit = paperTable1().find(s.name);
    if (pit != paperTable1().end()) {
      const PaperRow& p = pit->second;
      js["paper"] = {{"figure", p.figure}, {"m_bar", p.m_bar}, {"t_total", p.t_total},
                     {"t_rrt", p.t_rrt},   {"t_sv", p.t_sv},   {"t_place", p.t_place},
                     {"t_M", p.t_M},       {"t_N", p.t_N},     {"t_grasp", p.t_grasp}};
    }
    js["modes"] = ordered_json::object();
    const CellSummary* base = findCell(cells, s.name, "fast");
    for (const auto& m : r.modes) {
      const CellSummary* c = findCell(cells, s.name, m.name);
      ordered_json jc;
      jc["trials"] = c->trials;
      jc["solved"] = c->solved;
      jc["validated"] = c->validated;
      jc["no_plan"] = c->no_plan;
      jc["timeouts"] = c->timeouts;
      jc["errors"] = c->errors;
      jc["success_rate"] = c->success_rate;
      jc["valid_rate"] = optionalJson(c->valid_rate);
      jc["objects_moved_mean"] = optionalJson(c->objects_moved_mean);
      jc["t_total"] = distributionJson(c->t_total);
      jc["median_all"] = optionalJson(c->median_all);
      jc["wall_plan"] = distributionJson(c->wall_plan);
      jc["components_mean"] = c->component_mean;
      jc["proportions"] = c->proportion_mean;
      jc["counters_mean"] = c->counter_mean;
      jc["seeds"] = c->seeds;
      if (base && m.name != "fast") {
        const Ratio q = ratioOfMedians(*c, *base, r.time_limit);
        jc["ratio_vs_fast"] = {{"value", optionalJson(q.value)}, {"lower_bound", q.lower_bound}};
      }
      js["modes"][m.name] = jc;
    }
    j["scenes"].push_back(js);
  }
  j["table2"] = ordered_json::object();
  for (const auto& m : r.modes) {
    int n = 0;
    const auto p = pooledProportions(r, m.name, &n);
    j["table2"][m.name] = {{"trials", n}, {"proportions", p}};
  }
  j["paper_table2"] = paperTable2();
  j["trials_detail"] = ordered_json::array();
  for (const auto& t : r.records) {
    ordered_json jt = {{"scene", t.scene},
                       {"mode", t.mode},
                       {"seed", t.seed},
                       {"status", toString(t.status)},
                       {"plan_exit", t.plan_exit},
                       {"validated", t.validated},
                       {"validate_exit", t.validate_exit},
                       {"wall_plan", t.wall_plan},
                       {"wall_validate", t.wall_validate}};
    if (!t.message.empty()) jt["message"] = t.message;
    if (t.status == TrialStatus::Solved) {
      jt["objects_moved"] = t.objects_moved;
      jt["t_total"] = t.stats.t_total;
      for (const auto& c : componentNames()) jt[c] = component(t, c);
      jt["rounds"] = t.stats.rounds;
      jt["nodes"] = t.stats.nodes;
      jt["rrt_calls"] = t.stats.rrt_calls;
      jt["rrt_iterations"] = t.stats.rrt_iterations;
      jt["collision_checks"] = t.stats.collision_checks;
    }
    j["trials_detail"].push_back(jt);
  }
  return j.dump(2) + "\n";
}

namespace {
// nlohmann's message without its "[json.exception.type_error.302] " prefix.
std::string jsonReason(const nlohmann::json::exception& e) {
  const std::string what = e.what();
  const size_t close = what.rfind("[json.exception.", 0) == 0 ? what.find("] ") : std::string::npos;
  return close == std::string::npos ? what : what.substr(close + 2);
}
}  // namespace

BenchResults fromJson(const std::string& text, const std::string& source) {
  BenchResults r;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object())
      throw BenchInputError(
          source + ": expected a JSON object (an rsc-bench result, format rsc-bench/1), got " +
          (j.is_array() ? "an array" : std::string("a ") + j.type_name()));
    if (j.value("format", "") != "rsc-bench/1")
      throw BenchInputError(source + ": not an rsc-bench result (format rsc-bench/1)");
    r.command = j.value("command", "");
    r.started = j.value("started", "");
    r.wall_seconds = j.value("wall_seconds", 0.0);
    r.trials = j.at("trials").get<int>();
    r.jobs = j.at("jobs").get<int>();
    r.time_limit = j.at("time_limit").get<double>();
    if (j.contains("shard")) {
      r.shard_index = j["shard"].at("index").get<int>();
      r.shard_count = j["shard"].at("count").get<int>();
      if (r.shard_count < 1 || r.shard_index < 1 || r.shard_index > r.shard_count)
        throw BenchInputError(source + ": shard " + std::to_string(r.shard_index) + "/" +
                              std::to_string(r.shard_count) + " is not a valid shard");
    }
    if (j.contains("missing_trials"))
      for (const auto& m : j["missing_trials"])
        r.missing.push_back({m.at("scene").get<std::string>(), m.at("mode").get<std::string>(),
                             m.at("seed").get<std::uint64_t>()});
    const auto& mj = j.at("machine");
    r.machine.cores = mj.value("cores", 0);
    r.machine.cpu = mj.value("cpu", "");
    r.machine.load_start = mj.value("load_start", 0.0);
    r.machine.load_end = mj.value("load_end", 0.0);
    r.machine.load_mean = mj.value("load_mean", 0.0);
    for (const auto& m : j.at("modes")) {
      Mode mode;
      mode.name = m.at("name").get<std::string>();
      mode.description = m.value("description", "");
      mode.preprocess_args = m.value("preprocess_args", std::vector<std::string>{});
      mode.plan_args = m.value("plan_args", std::vector<std::string>{});
      r.modes.push_back(mode);
    }
    for (const auto& s : j.at("scenes")) {
      r.scenes.push_back(sceneInfoFromJson(s));
    }
    for (const auto& t : j.at("trials_detail")) {
      TrialRecord rec;
      rec.scene = t.at("scene").get<std::string>();
      rec.mode = t.at("mode").get<std::string>();
      rec.seed = t.at("seed").get<std::uint64_t>();
      rec.status = trialStatusFromString(t.at("status").get<std::string>());
      rec.plan_exit = t.value("plan_exit", -1);
      rec.validated = t.value("validated", false);
      rec.validate_exit = t.value("validate_exit", -1);
      rec.wall_plan = t.value("wall_plan", 0.0);
      rec.wall_validate = t.value("wall_validate", 0.0);
      rec.message = t.value("message", "");
      if (rec.status == TrialStatus::Solved) {
        rec.objects_moved = t.at("objects_moved").get<int>();
        PlanStats& st = rec.stats;
        st.seed = rec.seed;
        st.t_total = t.at("t_total").get<double>();
        st.t_rrt = t.at("t_rrt").get<double>();
        st.t_sv = t.at("t_sv").get<double>();
        st.t_place = t.at("t_place").get<double>();
        st.t_M = t.at("t_M").get<double>();
        st.t_N = t.at("t_N").get<double>();
        st.t_grasp = t.at("t_grasp").get<double>();
        st.rounds = t.value("rounds", 0);
        st.nodes = t.value("nodes", 0);
        st.rrt_calls = t.value("rrt_calls", 0);
        st.rrt_iterations = t.value("rrt_iterations", 0LL);
        st.collision_checks = t.value("collision_checks", 0LL);
      }
      r.records.push_back(rec);
    }
  } catch (const nlohmann::json::exception& e) {
    throw BenchInputError(source +
                          ": not a valid rsc-bench result (format rsc-bench/1): " + jsonReason(e));
  } catch (const std::invalid_argument& e) {
    throw BenchInputError(source + ": " + e.what());
  }
  return r;
}

namespace {

// Names of a run's scenes and modes, in its order.
std::pair<std::vector<std::string>, std::vector<std::string>> sweepAxes(const BenchResults& r) {
  std::pair<std::vector<std::string>, std::vector<std::string>> axes;
  for (const auto& s : r.scenes) axes.first.push_back(s.name);
  for (const auto& m : r.modes) axes.second.push_back(m.name);
  return axes;
}

// Shards of one sweep back into the unsharded run: every shard of the same
// scenes, modes and trial count; records in trialOrder; the trials of absent
// shards listed as missing.
void mergeShards(BenchResults& r, const std::vector<BenchResults>& runs, int expect_shards) {
  const int count = expect_shards > 0 ? expect_shards : runs.front().shard_count;
  const auto axes = sweepAxes(runs.front());
  std::vector<bool> present(static_cast<size_t>(count) + 1, false);
  for (const auto& o : runs) {
    const std::string name =
        "shard " + std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
    if (o.shard_count != count)
      throw BenchInputError(name + " is not one of " + std::to_string(count) +
                            " shards of this sweep");
    if (sweepAxes(o) != axes || o.trials != runs.front().trials ||
        o.time_limit != runs.front().time_limit)
      throw BenchInputError(
          name + " belongs to another sweep (other scenes, modes, trials or time limit)");
    if (present[static_cast<size_t>(o.shard_index)])
      throw BenchInputError(name + " is given twice");
    present[static_cast<size_t>(o.shard_index)] = true;
  }
  const std::vector<TrialKey> order = trialOrder(axes.first, axes.second, r.trials);
  std::map<std::tuple<std::string, std::string, std::uint64_t>, size_t> position;
  for (size_t k = 0; k < order.size(); ++k)
    position[{order[k].scene, order[k].mode, order[k].seed}] = k;
  auto pos = [&](const TrialRecord& t) {
    const auto it = position.find({t.scene, t.mode, t.seed});
    if (it == position.end())
      throw BenchInputError("trial " + trialName({t.scene, t.mode, t.seed}) +
                            " is not part of the sweep");
    return it->second;
  };
  std::stable_sort(r.records.begin(), r.records.end(),
                   [&](const TrialRecord& a, const TrialRecord& b) { return pos(a) < pos(b); });
  for (size_t i = 1; i < r.records.size(); ++i)
    if (pos(r.records[i]) == pos(r.records[i - 1]))
      throw BenchInputError("trial " + trialName(order[pos(r.records[i])]) +
                            " appears in two shards");
  r.missing.clear();
  for (int i = 1; i <= count; ++i) {
    if (present[static_cast<size_t>(i)]) continue;
    const auto [first, last] = shardRange(order.size(), i, count);
    for (size_t k = first; k < last; ++k) r.missing.push_back(order[k]);
  }
  r.shard_index = r.shard_count = 1;
}

}  // namespace

BenchResults merge(const std::vector<BenchResults>& runs, int expect_shards) {
  if (runs.empty()) return {};
  BenchResults r = runs.front();
  for (size_t i = 1; i < runs.size(); ++i) {
    const BenchResults& o = runs[i];
    r.wall_seconds += o.wall_seconds;
    r.trials = std::max(r.trials, o.trials);
    r.time_limit = std::max(r.time_limit, o.time_limit);
    r.machine.load_end = o.machine.load_end;
    r.machine.load_mean = (r.machine.load_mean * static_cast<double>(i) + o.machine.load_mean) /
                          static_cast<double>(i + 1);
    for (const auto& m : o.modes)
      if (std::none_of(r.modes.begin(), r.modes.end(),
                       [&](const Mode& x) { return x.name == m.name; }))
        r.modes.push_back(m);
    for (const auto& s : o.scenes) {
      auto it = std::find_if(r.scenes.begin(), r.scenes.end(),
                             [&](const SceneInfo& x) { return x.name == s.name; });
      if (it == r.scenes.end())
        r.scenes.push_back(s);
      else
        for (const auto& [k, v] : s.preprocess_seconds) it->preprocess_seconds.emplace(k, v);
    }
    r.records.insert(r.records.end(), o.records.begin(), o.records.end());
    r.missing.insert(r.missing.end(), o.missing.begin(), o.missing.end());
    if (!o.command.empty()) r.command += "\n" + o.command;
  }
  const bool sharded =
      expect_shards > 0 || std::any_of(runs.begin(), runs.end(),
                                       [](const BenchResults& o) { return o.shard_count > 1; });
  if (sharded) mergeShards(r, runs, expect_shards);
  return r;
}

// --- Markdown ----------------------------------------------------------------

std::string toMarkdown(const BenchResults& r, const std::string& plot_file) {
  const std::vector<CellSummary> cells = summarizeAll(r);
  std::ostringstream md;
  auto has = [&](const std::string& mode) {
    return std::any_of(r.modes.begin(), r.modes.end(),
                       [&](const Mode& m) { return m.name == mode; });
  };
  md << "# rsc-bench results\n\n";
  md << "- Started " << r.started << ", " << seconds(r.wall_seconds)
     << " s wall for the whole run.\n";
  md << "- Machine: " << r.machine.cores << " cores (" << r.machine.cpu << "); 1-min load average "
     << format("%.2f", r.machine.load_start) << " at the start, "
     << format("%.2f", r.machine.load_mean) << " on average, " << format("%.2f", r.machine.load_end)
     << " at the end.\n";
  md << "- Up to " << r.trials << " trial(s) per scene and mode, seeds 1..N, " << r.jobs
     << " at a time, each an independent rsc-plan process (time limit " << seconds(r.time_limit)
     << " s); every solved plan replayed by rsc-validate.\n";
  {
    int clutter = 0;
    md << "- Scenes:";
    bool first = true;
    for (const auto& s : r.scenes) {
      if (s.clutter) {
        ++clutter;
        continue;
      }
      md << (first ? " " : ", ") << s.name << " (" << s.movables << " movable, " << s.joints
         << " joints, inputs " << (s.inputs_hash.empty() ? "?" : s.inputs_hash) << ")";
      first = false;
    }
    if (clutter) md << (first ? " " : ", ") << clutter << " generated clutter scene(s)";
    md << "; input hash: FNV-1a over every file the scene reads.\n";
  }
  if (!r.command.empty()) {
    md << "- Command:\n\n```\n" << r.command << "\n```\n";
  }
  md << "\nModes:\n\n";
  for (const auto& m : r.modes) {
    md << "- `" << m.name << "`: " << m.description;
    // One entry per flag; a value joins the flag before it (--planner rsc).
    std::vector<std::string> args;
    const auto add = [&](const char* program, const std::vector<std::string>& list) {
      for (const auto& a : list) {
        if (a.rfind("--", 0) != 0 && !args.empty())
          args.back() += " " + a;
        else
          args.push_back(std::string(program) + " " + a);
      }
    };
    add("rsc-preprocess", m.preprocess_args);
    add("rsc-plan", m.plan_args);
    if (!args.empty()) {
      md << " (";
      for (size_t i = 0; i < args.size(); ++i) md << (i ? ", " : "") << "`" << args[i] << "`";
      md << ")";
    }
    md << ".\n";
  }

  if (!r.missing.empty()) {
    md << "\n## Missing trials\n\n"
       << r.missing.size()
       << " trial(s) have no result: the shard that was to run them produced none.\n\n";
    const size_t shown = std::min<size_t>(r.missing.size(), 100);
    for (size_t i = 0; i < shown; ++i) md << "- " << trialName(r.missing[i]) << "\n";
    if (shown < r.missing.size())
      md << "- … and " << r.missing.size() - shown << " more (see the JSON)\n";
  }

  // Summary over every scene and mode.
  md << "\n## Summary\n\n";
  md << "Times in seconds over solved trials. *median (all)* counts an unsolved trial as "
        "infinitely slow "
        "(*never*: half or more unsolved, each stopping before the time limit, e.g. proved "
        "impossible for "
        "that planner); "
        "*ratio* is median (all) of the mode over that of `fast` in this run (>1: fast is "
        "faster).\n\n";
  md << "| scene | mode | trials | solved | valid | m̄ | mean t_total | median | p95 | median (all) "
        "| ratio vs fast |\n";
  md << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& s : r.scenes) {
    const CellSummary* base = findCell(cells, s.name, "fast");
    for (const auto& m : r.modes) {
      const CellSummary& c = *findCell(cells, s.name, m.name);
      std::string ratio = "–";
      if (base && m.name != "fast") {
        const Ratio q = ratioOfMedians(c, *base, r.time_limit);
        if (q.value) ratio = (q.lower_bound ? "≥ " : "") + format("%.2f×", *q.value);
      }
      md << "| " << s.name << " | " << m.name << " | " << c.trials << " | "
         << percent(c.success_rate) << " | " << (c.valid_rate ? percent(*c.valid_rate) : "–")
         << " | " << (c.objects_moved_mean ? format("%.2f", *c.objects_moved_mean) : "–")
         << (s.min_moves ? format(" (min %.0f)", *s.min_moves) : "") << " | "
         << (c.t_total.n ? seconds(c.t_total.mean) : "–") << " | "
         << (c.t_total.n ? seconds(c.t_total.median) : "–") << " | "
         << (c.t_total.n ? seconds(c.t_total.p95) : "–") << " | "
         << (c.median_all ? seconds(*c.median_all)
             : c.never()  ? "never"
                          : "> limit")
         << " | " << ratio << " |\n";
    }
  }
  int invalid = 0, errors = 0;
  for (const auto& t : r.records) {
    if (t.status == TrialStatus::Solved && !t.validated) ++invalid;
    if (t.status == TrialStatus::Error) ++errors;
  }
  md << "\n"
     << (invalid == 0
             ? "Every solved plan passed rsc-validate."
             : std::to_string(invalid) + " solved plan(s) FAILED rsc-validate (see the JSON).")
     << (errors ? " " + std::to_string(errors) + " trial(s) ended in an error (see the JSON)." : "")
     << "\n";

  // Throughput: what a node of this kind does per hour, and what a
  // 10,000-trial sweep would take on a cluster of such nodes.
  md << "\n## Throughput and cluster-size estimate\n\n"
     << "Process seconds per trial: mean wall time of a trial's rsc-plan and rsc-validate "
        "processes in this run ("
     << r.jobs << " at a time). A node of this kind (" << r.machine.cores
     << " cores) running one trial per core does 3600 × cores / (s per trial) trials an hour; a "
        "10,000-trial "
        "sweep in array tasks then takes about 10,000 / (N × that) hours on N nodes, plus the "
        "caches, built once.\n\n";
  md << "| scene | mode | s per trial | trials per node-hour | 10,000 trials on 1 node | on 10 "
        "nodes | on 100 nodes |\n";
  md << "|---|---|---:|---:|---:|---:|---:|\n";
  auto duration = [](double hours) {
    return hours >= 1        ? format("%.1f h", hours)
           : hours * 60 >= 1 ? format("%.1f min", hours * 60)
                             : format("%.0f s", hours * 3600);
  };
  for (const auto& s : r.scenes) {
    for (const auto& m : r.modes) {
      double sum = 0;
      int n = 0;
      for (const auto& t : r.records)
        if (t.scene == s.name && t.mode == m.name && t.status != TrialStatus::Error) {
          sum += t.wall_plan + t.wall_validate;
          ++n;
        }
      if (n == 0 || sum <= 0) continue;
      const double per_trial = sum / n,
                   per_hour = 3600.0 * std::max(r.machine.cores, 1) / per_trial;
      md << "| " << s.name << " | " << m.name << " | " << format("%.3f", per_trial) << " | "
         << format("%.0f", per_hour) << " | " << duration(1e4 / per_hour) << " | "
         << duration(1e4 / (10 * per_hour)) << " | " << duration(1e4 / (100 * per_hour)) << " |\n";
    }
  }

  // Table I per (non-generated) scene: the paper's column beside ours.
  const std::vector<std::string> rows = {"m_bar",   "t_total", "t_rrt", "t_sv",
                                         "t_place", "t_M",     "t_N",   "t_grasp"};
  auto rowLabel = [](const std::string& k) { return k == "m_bar" ? std::string("m̄") : k; };
  bool any_table1 = false;
  for (const auto& s : r.scenes) {
    if (s.clutter) continue;
    if (!any_table1) {
      md << "\n## Table I — run times of the algorithm components\n\n";
      md << "Means over solved trials, in seconds (m̄: objects moved, the goal object included). "
            "The paper's figures (Stilman et al. 2007, Table I; 100 experiments on 2007 hardware) "
            "are in the first column; *paper / fast* is the ratio of the two modes' means in this "
            "table.\n";
      any_table1 = true;
    }
    const auto pit = paperTable1().find(s.name);
    md << "\n### " << s.name;
    if (pit != paperTable1().end()) md << " (paper " << pit->second.figure << ")";
    md << "\n\n| | paper (2007)";
    for (const auto& m : r.modes) md << " | " << m.name;
    if (has("paper")) md << " | paper / fast";
    md << " |\n|---|---:";
    for (size_t i = 0; i < r.modes.size(); ++i) md << "|---:";
    if (has("paper")) md << "|---:";
    md << "|\n";
    for (const auto& key : rows) {
      md << "| " << rowLabel(key) << " | "
         << (pit != paperTable1().end()
                 ? (key == "m_bar" ? format("%.1f", paperValue(pit->second, key))
                                   : format("%.2f", paperValue(pit->second, key)))
                 : "–");
      auto value = [&](const CellSummary& c) -> double {
        if (c.solved == 0) return NAN;
        if (key == "m_bar") return *c.objects_moved_mean;
        if (key == "t_total") return c.t_total.mean;
        return c.component_mean.at(key);
      };
      for (const auto& m : r.modes) {
        const double v = value(*findCell(cells, s.name, m.name));
        md << " | " << (key == "m_bar" ? (std::isfinite(v) ? format("%.2f", v) : "–") : seconds(v));
      }
      if (has("paper")) {
        const double a = value(*findCell(cells, s.name, "paper"));
        const double b = value(*findCell(cells, s.name, "fast"));
        md << " | "
           << (std::isfinite(a) && std::isfinite(b) && b > 0 && key != "m_bar"
                   ? format("%.2f×", a / b)
                   : "–");
      }
      md << " |\n";
    }
  }

  // Table II.
  md << "\n## Table II — proportion of t_total per procedure\n\n";
  md << "Mean over solved trials of t_x / t_total, pooled over the scenes of this run";
  if (std::any_of(r.scenes.begin(), r.scenes.end(),
                  [](const SceneInfo& s) { return !s.clutter; }) &&
      std::any_of(r.scenes.begin(), r.scenes.end(),
                  [](const SceneInfo& s) { return s.clutter.has_value(); }))
    md << " (generated clutter scenes included)";
  md << ". RRT, SV and Place are independent of M, N and Grasp (the paper groups them the same "
        "way), "
        "so each group sums to at most 100%. The paper's row averages its three experiments.\n\n";
  md << "| | paper (2007)";
  for (const auto& m : r.modes) md << " | " << m.name;
  md << " |\n|---|---:";
  for (size_t i = 0; i < r.modes.size(); ++i) md << "|---:";
  md << "|\n";
  std::map<std::string, std::map<std::string, double>> pooled;
  std::map<std::string, int> pooled_n;
  for (const auto& m : r.modes) pooled[m.name] = pooledProportions(r, m.name, &pooled_n[m.name]);
  md << "| Total | 100%";
  for (const auto& m : r.modes) md << " | " << (pooled_n[m.name] ? "100%" : "–");
  md << " |\n";
  for (const auto& c : componentNames()) {
    md << "| " << table2Label(c) << " | " << percent(paperTable2().at(c));
    for (const auto& m : r.modes) {
      const auto& p = pooled[m.name];
      md << " | " << (p.count(c) ? percent(p.at(c)) : "–");
    }
    md << " |\n";
  }

  // Ablations: what each improvement buys.
  const bool any_ablation = std::any_of(r.modes.begin(), r.modes.end(), [](const Mode& m) {
    return m.name.rfind("ablate:", 0) == 0;
  });
  if (any_ablation) {
    md << "\n## What each improvement buys\n\n";
    md << "Each row switches one improvement off (everything else as in `fast`). Ratio: median "
          "(all) "
          "with it off over `fast`'s, same run.\n\n";
    md << "| scene | switched off | solved | median (all) | fast median (all) | ratio "
          "|\n|---|---|---:|---:|---:|---:|\n";
    for (const auto& s : r.scenes) {
      const CellSummary* base = findCell(cells, s.name, "fast");
      for (const auto& m : r.modes) {
        if (m.name.rfind("ablate:", 0) != 0) continue;
        const CellSummary& c = *findCell(cells, s.name, m.name);
        const Ratio q = ratioOfMedians(c, *base, r.time_limit);
        md << "| " << s.name << " | `" << m.name.substr(7) << "` | " << percent(c.success_rate)
           << " | " << (c.median_all ? seconds(*c.median_all) : "> limit") << " | "
           << (base->median_all ? seconds(*base->median_all) : "> limit") << " | "
           << (q.value ? (q.lower_bound ? "≥ " : "") + format("%.2f×", *q.value) : "–") << " |\n";
      }
    }
  }

  // Scaling study.
  std::set<int> ms, ks;
  for (const auto& s : r.scenes)
    if (s.clutter) {
      ms.insert(s.clutter->m);
      ks.insert(s.clutter->k);
    }
  if (!ms.empty()) {
    md << "\n## Scaling with clutter\n\n";
    md << "Generated scenes (rsc-make-clutter): m movable objects in all (the goal and the k "
          "blockers "
          "included), k of them blocking (direct: in the goal's Navigate or Manipulate path; "
          "indirect: in the way of grasping a blocker). Cells: median t_total over all trials "
          "(unsolved counted as infinitely slow), in seconds, with the success rate and the mean "
          "number of objects moved.\n\n";
    if (!plot_file.empty()) md << "![t_total against m](" << plot_file << ")\n\n";
    for (const auto& m : r.modes) {
      md << "Mode `" << m.name << "`:\n\n| m \\ k";
      for (int k : ks) md << " | k = " << k;
      md << " |\n|---:";
      for (size_t i = 0; i < ks.size(); ++i) md << "|---:";
      md << "|\n";
      for (int mm : ms) {
        md << "| " << mm;
        for (int k : ks) {
          const SceneInfo* sc = nullptr;
          for (const auto& s : r.scenes)
            if (s.clutter && s.clutter->m == mm && s.clutter->k == k) sc = &s;
          if (!sc) {
            md << " | ";
            continue;
          }
          const CellSummary& c = *findCell(cells, sc->name, m.name);
          md << " | " << (c.median_all ? seconds(*c.median_all) : "> limit") << " ("
             << format("%.0f%%", 100 * c.success_rate) << ", " << c.trials << " tr., m̄ "
             << (c.objects_moved_mean ? format("%.1f", *c.objects_moved_mean) : "–") << ")";
        }
        md << " |\n";
      }
      // Growth exponent a in t ~ m^a per k (least squares on log-log medians).
      md << "\nGrowth: ";
      bool first = true;
      for (int k : ks) {
        std::vector<std::pair<double, double>> pts;
        for (const auto& s : r.scenes) {
          if (!s.clutter || s.clutter->k != k) continue;
          const CellSummary& c = *findCell(cells, s.name, m.name);
          if (c.median_all && *c.median_all > 0)
            pts.emplace_back(std::log(static_cast<double>(s.clutter->m)), std::log(*c.median_all));
        }
        if (pts.size() < 2) continue;
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (auto [x, y] : pts) {
          sx += x;
          sy += y;
          sxx += x * x;
          sxy += x * y;
        }
        const double n = static_cast<double>(pts.size());
        const double den = n * sxx - sx * sx;
        if (den <= 0) continue;
        md << (first ? "" : "; ") << "k = " << k << ": t ∝ m^"
           << format("%.2f", (n * sxy - sx * sy) / den);
        first = false;
      }
      md << (first ? "not enough solved cells to fit." : " (fit over the solved cells).") << "\n\n";
    }
    md << "The paper's naive bound O(m!(pe)^m) grows by m!·(pe)^m; even with pe = 1, going from m "
          "= "
       << *ms.begin() << " to m = " << *ms.rbegin() << " multiplies it by "
       << format("%.3g", std::exp(std::lgamma(*ms.rbegin() + 1.0) - std::lgamma(*ms.begin() + 1.0)))
       << ".\n";
  }
  return md.str();
}

// --- SVG ---------------------------------------------------------------------

std::string scalingSvg(const BenchResults& r) {
  const std::vector<CellSummary> cells = summarizeAll(r);
  std::set<int> ms, ks;
  for (const auto& s : r.scenes)
    if (s.clutter) {
      ms.insert(s.clutter->m);
      ks.insert(s.clutter->k);
    }
  if (ms.empty()) return {};
  struct Point {
    int m;
    double t;
    bool censored;
  };
  // Series per (mode, k).
  std::vector<std::tuple<std::string, int, std::vector<Point>>> series;
  double ymin = std::numeric_limits<double>::infinity(), ymax = 0;
  for (size_t mi = 0; mi < r.modes.size(); ++mi) {
    for (int k : ks) {
      std::vector<Point> pts;
      for (int m : ms) {
        for (const auto& s : r.scenes) {
          if (!s.clutter || s.clutter->m != m || s.clutter->k != k) continue;
          const CellSummary& c = *findCell(cells, s.name, r.modes[mi].name);
          if (c.trials == 0) continue;
          const bool cens = !c.median_all.has_value();
          const double t = cens ? r.time_limit : std::max(*c.median_all, 1e-4);
          pts.push_back({m, t, cens});
          ymin = std::min(ymin, t);
          ymax = std::max(ymax, t);
        }
      }
      if (!pts.empty()) series.emplace_back(r.modes[mi].name, k, pts);
    }
  }
  if (series.empty()) return {};
  const double lo = std::pow(10.0, std::floor(std::log10(ymin)));
  double hi = std::pow(10.0, std::ceil(std::log10(ymax)));
  if (hi <= lo) hi = lo * 10;
  const double W = 760, H = 500, left = 80, right = 220, top = 40, bottom = 60;
  const double pw = W - left - right, ph = H - top - bottom;
  const double xm0 = std::log2(static_cast<double>(*ms.begin())),
               xm1 = std::log2(static_cast<double>(*ms.rbegin()));
  const double xspan = xm1 > xm0 ? xm1 - xm0 : 1;
  auto X = [&](double m) { return left + (std::log2(m) - xm0) / xspan * pw; };
  auto Y = [&](double t) {
    return top + ph - (std::log10(t) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) * ph;
  };
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                          "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  const char* dashes[] = {"", "6,4", "2,3", "8,3,2,3"};
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" viewBox=\"0 0 " << W << " " << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<defs><clipPath id=\"plot\"><rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw
      << "\" height=\"" << ph << "\"/></clipPath></defs>\n";
  svg << "<text x=\"" << left + pw / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">"
      << "rsc: median t_total against movable objects m (log-log)</text>\n";
  // Grid and axes.
  for (double d = lo; d <= hi * 1.0001; d *= 10) {
    const double y = Y(d);
    svg << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + pw << "\" y2=\"" << y
        << "\" stroke=\"#ddd\"/>\n";
    svg << "<text x=\"" << left - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
        << format("%g", d) << "</text>\n";
  }
  for (int m : ms) {
    const double x = X(m);
    svg << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << top + ph
        << "\" stroke=\"#eee\"/>\n";
    svg << "<text x=\"" << x << "\" y=\"" << top + ph + 18 << "\" text-anchor=\"middle\">" << m
        << "</text>\n";
  }
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
  svg << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 18 << "\" text-anchor=\"middle\">"
      << "movable objects m (goal and blockers included)</text>\n";
  svg << "<text transform=\"translate(22," << top + ph / 2
      << ") rotate(-90)\" text-anchor=\"middle\">"
      << "median t_total [s]</text>\n";
  // The time limit: censored medians are drawn on it.
  if (r.time_limit >= lo && r.time_limit <= hi) {
    const double y = Y(r.time_limit);
    svg << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + pw << "\" y2=\"" << y
        << "\" stroke=\"#c33\" stroke-dasharray=\"4,3\"/>\n";
    svg << "<text x=\"" << left + 6 << "\" y=\"" << y - 5 << "\" fill=\"#c33\">time limit "
        << format("%g", r.time_limit) << " s</text>\n";
  }
  // The naive bound's shape, m!, through the first point of the first series.
  {
    const auto& pts0 = std::get<2>(series.front());
    const double m0 = pts0.front().m, t0 = pts0.front().t;
    std::ostringstream path;
    bool first = true;
    for (double m = m0; m <= *ms.rbegin() * 1.0001; m *= 1.05) {
      const double t = t0 * std::exp(std::lgamma(m + 1) - std::lgamma(m0 + 1));
      if (t > hi * 1e3) break;
      path << (first ? "M" : " L") << format("%.1f", X(m)) << "," << format("%.1f", Y(t));
      first = false;
    }
    svg << "<path d=\"" << path.str() << "\" fill=\"none\" stroke=\"#888\" stroke-width=\"1.5\" "
        << "stroke-dasharray=\"1,4\" clip-path=\"url(#plot)\"/>\n";
  }
  // Series.
  double ly = top + 10;
  const double lx = left + pw + 16;
  for (const auto& [mode, k, pts] : series) {
    size_t mode_index = 0;
    for (size_t i = 0; i < r.modes.size(); ++i)
      if (r.modes[i].name == mode) mode_index = i;
    size_t k_index = 0;
    for (int kk : ks) {
      if (kk == k) break;
      ++k_index;
    }
    const char* color = colors[k_index % 8];
    const char* dash = dashes[mode_index % 4];
    // Lines join measured medians only; a censored one is a hollow marker.
    std::ostringstream path;
    bool pen_down = false;
    for (size_t i = 0; i < pts.size(); ++i) {
      if (pts[i].censored) {
        pen_down = false;
        continue;
      }
      path << (pen_down ? " L" : " M") << format("%.1f", X(pts[i].m)) << ","
           << format("%.1f", Y(pts[i].t));
      pen_down = true;
    }
    if (!path.str().empty())
      svg << "<path d=\"" << path.str().substr(1) << "\" fill=\"none\" stroke=\"" << color
          << "\" stroke-width=\"2\""
          << (*dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : "") << "/>\n";
    for (const auto& p : pts)
      svg << "<circle cx=\"" << format("%.1f", X(p.m)) << "\" cy=\"" << format("%.1f", Y(p.t))
          << "\" r=\"4\" fill=\"" << (p.censored ? "white" : color) << "\" stroke=\"" << color
          << "\" stroke-width=\"1.5\"/>\n";
    svg << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 28 << "\" y2=\"" << ly
        << "\" stroke=\"" << color << "\" stroke-width=\"2\""
        << (*dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : "") << "/>\n";
    svg << "<text x=\"" << lx + 34 << "\" y=\"" << ly + 4 << "\">k = " << k
        << (r.modes.size() > 1 ? " (" + mode + ")" : "") << "</text>\n";
    ly += 18;
  }
  svg << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 28 << "\" y2=\"" << ly
      << "\" stroke=\"#888\" stroke-width=\"1.5\" stroke-dasharray=\"1,4\"/>\n";
  svg << "<text x=\"" << lx + 34 << "\" y=\"" << ly + 4 << "\">m! growth (the bound</text>\n";
  svg << "<text x=\"" << lx + 34 << "\" y=\"" << ly + 18 << "\">O(m!(pe)^m), pe = 1)</text>\n";
  ly += 40;
  svg << "<circle cx=\"" << lx + 14 << "\" cy=\"" << ly
      << "\" r=\"4\" fill=\"white\" stroke=\"#333\"/>\n";
  svg << "<text x=\"" << lx + 34 << "\" y=\"" << ly + 4 << "\">half or more unsolved</text>\n";
  svg << "<text x=\"" << lx + 34 << "\" y=\"" << ly + 18 << "\">(drawn at the time limit)</text>\n";
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace rsc::bench
