#pragma once
// rsc-bench --motion (issue 26, point 7): the MotionBenchMaker problem set as
// VAMP ships it (MoveIt PlanningScene + MotionPlanRequest YAML per problem),
// planned in one process by rsc's own RRT-Connect (Primitives::planTransit,
// what RSC's Navigate calls, in the planner's collision world) and by plain
// OMPL RRT-Connect with a validity checker of its own that calls FCL on the
// links' meshes and the exact primitives (an independent baseline). Every
// path of either is replayed at a fine resolution by that FCL checker; an
// invalid path counts as a failure.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rsc/model/moveit_scene.h"

namespace rsc::bench {

struct MotionBenchConfig {
  // A folder of <scenario>_panda/ folders (sceneNNNN.yaml, requestNNNN.yaml),
  // one holding such a problems/ folder, or one holding problems.tar.bz2
  // (unpacked with tar into a temporary folder, removed afterwards).
  std::filesystem::path problems_dir;
  std::vector<std::string> scenarios;  // empty: every one found
  int problems = 0;                    // per scenario, the first N; 0: all
  std::filesystem::path robot_urdf;
  std::string end_effector = "panda_hand";
  std::uint64_t seed = 1;
  // Per problem: OMPL's CPU seconds; rsc stops after rrt_iterations, with a
  // wall-clock safety net of 10 x this.
  double time_limit = 10.0;
  // rsc (PlannerOptions): padding of the planner's world, displacement between
  // checks, RRT iterations per call, shortcutting.
  double padding = 0.0;
  double check_step = 0.02;
  int rrt_iterations = 10000;
  bool simplify = true;
  // OMPL's state validity checking resolution (fraction of the space's
  // extent); <= 0: the one whose worst-case displacement between checks
  // equals check_step (check_step / |lever weights|_2 / extent).
  double ompl_resolution = 0.0;
  // Replay of every path: largest displacement of any robot point between
  // checked states (metres, lever-arm bound).
  double validate_step = 0.001;
  // Random states per problem for the isolated per-check cost of both
  // checkers (and their agreement); 0: none.
  int check_samples = 200;
  bool quiet = false;
};

struct PlannerRun {
  bool solved = false;  // the planner says so
  bool valid = false;   // solved and the replay found no collision
  // Planning (and shortcutting), not the world's setup: CPU seconds of the
  // planning thread (a shared machine's other processes do not count).
  double seconds = 0;
  long long checks = 0;       // state validity checks while planning
  double check_seconds = -1;  // time inside the checks (baseline); < 0: not measured
  int waypoints = 0;
  long long replay_states = 0;
  std::string failure;  // why not solved or not valid; empty when valid
};

struct MotionRecord {
  std::string scenario;
  int index = 0;  // NNNN of sceneNNNN.yaml
  int statics = 0;
  PlannerRun rsc, ompl;
  double rsc_setup_seconds = 0;    // SearchContext + Workspace (collision world)
  std::vector<std::string> notes;  // from makeMotionProblem
};

// Both checkers on the same random states (uniform within the joint limits).
struct CheckSample {
  long long states = 0;
  double rsc_seconds = 0, fcl_seconds = 0;
  long long rsc_colliding = 0, fcl_colliding = 0;
  long long disagreements = 0;  // states the two checkers answer differently
};

struct MotionBenchResults {
  MotionBenchConfig config;
  std::string command;
  std::string started;
  double wall_seconds = 0;
  double ompl_resolution = 0;  // the one used
  std::string cpu;
  double load_start = 0, load_end = 0;  // 1-min load averages
  std::vector<std::string> scenarios;   // in run order
  std::vector<MotionRecord> records;
  std::map<std::string, CheckSample> samples;  // per scenario
};

// One problem: sceneNNNN.yaml and requestNNNN.yaml of a scenario folder.
struct MotionProblemFiles {
  std::string scenario;
  int index = 0;
  std::filesystem::path scene, request;
};
// The problems of `dir` (a folder of <scenario>_panda/ folders), scenarios in
// the VAMP order (table_pick, table_under_pick, box, bookshelf_small,
// bookshelf_tall, bookshelf_thin, cage, then any other alphabetically),
// problems by number. `scenarios` (names with or without "_panda") selects;
// an unknown one throws BenchInputError naming the ones found.
std::vector<MotionProblemFiles> findMotionProblems(const std::filesystem::path& dir,
                                                   const std::vector<std::string>& scenarios,
                                                   int per_scenario);

// The independent checker: FCL on the robot's collision shapes (meshes as
// OBBRSS BVHs) against the exact primitives, plus self-collision of the
// pairs neither adjacent nor allowed by the scene. Not thread-safe.
class FclChecker {
 public:
  explicit FclChecker(const MotionProblem& problem);
  ~FclChecker();
  FclChecker(const FclChecker&) = delete;
  FclChecker& operator=(const FclChecker&) = delete;
  bool valid(const Eigen::VectorXd& q);
  long long checks() const { return checks_; }
  double seconds() const { return seconds_; }
  void resetCounters() {
    checks_ = 0;
    seconds_ = 0;
  }
  // Time every check (steady clock) into seconds().
  void setTiming(bool on) { timing_ = on; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long long checks_ = 0;
  double seconds_ = 0;
  bool timing_ = false;
};

// Per planning joint: how far (metres) any point of the robot moves per unit
// of that joint (computeLinkArtifacts' lever arms), as RSC weighs joints.
Eigen::VectorXd leverWeights(const RobotModel& robot);

// Every state along the path's segments, at most `step` of lever-weighted L1
// displacement apart (both ends included), is valid. Returns the number of
// states checked, negated when one is invalid.
long long replayPath(const std::vector<Eigen::VectorXd>& path, FclChecker& checker,
                     const Eigen::VectorXd& weights, double step);

// The two planners on one problem (the record's rsc and ompl runs).
MotionRecord runMotionProblem(const MotionProblem& problem, const MotionBenchConfig& config,
                              const Eigen::VectorXd& weights, double ompl_resolution,
                              CheckSample* sample = nullptr);

// OMPL's resolution for the config (MotionBenchConfig::ompl_resolution).
double omplResolution(const RobotModel& robot, const MotionBenchConfig& config,
                      const Eigen::VectorXd& weights);

// The whole run; progress on stderr unless config.quiet.
MotionBenchResults runMotionBench(const MotionBenchConfig& config);

std::string motionToMarkdown(const MotionBenchResults& results);
std::string motionToJson(const MotionBenchResults& results);

}  // namespace rsc::bench
