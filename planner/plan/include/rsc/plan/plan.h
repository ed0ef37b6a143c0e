#pragma once
// The plan file (DESIGN.md "Plan file"): joint-space paths of Navigate and
// Manipulate steps in execution order, with timing statistics.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"

namespace rsc {

struct PlanStep {
  enum class Op { Navigate, Manipulate };
  Op op = Op::Navigate;
  std::string object;                  // Manipulate: the carried object
  int grasp = -1;                      // Manipulate: index into the object's grasps
  std::vector<Eigen::VectorXd> path;   // joint-space waypoints, linear in between
  Pose final_pose = Pose::Identity();  // Manipulate: object pose at the end
  // Navigate: index of the waypoint where the straight approach to the next
  // grasp starts (it runs to the last waypoint), and of the waypoint where the
  // straight retreat from the grasp just released ends (it runs from the
  // first); -1 when the step has none. Optional in the file.
  int approach_from = -1;
  int retreat_to = -1;

  static PlanStep navigate(std::vector<Eigen::VectorXd> path, int retreat_to, int approach_from) {
    PlanStep n;
    n.path = std::move(path);
    n.retreat_to = retreat_to;
    n.approach_from = approach_from;
    return n;
  }
  static PlanStep manipulate(std::string object, int grasp, std::vector<Eigen::VectorXd> path,
                             const Pose& final_pose) {
    PlanStep m;
    m.op = Op::Manipulate;
    m.object = std::move(object);
    m.grasp = grasp;
    m.path = std::move(path);
    m.final_pose = final_pose;
    return m;
  }
};

// Seconds per component, the columns of the paper's Table I, plus counters.
struct PlanStats {
  std::uint64_t seed = 0;
  double t_total = 0, t_rrt = 0, t_sv = 0, t_place = 0, t_M = 0, t_N = 0, t_grasp = 0;
  // Counters (deterministic for a seed).
  int rounds = 0;  // sampling rounds of the whole search (1 = first try)
  int nodes = 0;   // RSC nodes expanded
  int rrt_calls = 0;
  long long rrt_iterations = 0;
  long long collision_checks = 0;
};

struct Plan {
  std::string scene;
  std::vector<std::string> joints;
  std::string status = "solved";  // "solved" or "failed"
  std::vector<PlanStep> steps;
  // One entry per Manipulate step, in execution order: an object moved
  // twice is named twice.
  std::vector<std::string> objects_moved;
  PlanStats stats;
};

struct PlanWriteOptions {
  // Write 0 for the wall-clock timings so that the file depends only on the
  // scene and the seed (byte-identical across runs).
  bool omit_timings = false;
};

std::string planToJson(const Plan& plan, const PlanWriteOptions& options = {});
// Throws InputError naming `source` and the offending key.
Plan planFromJson(const std::string& text, const std::string& source);
// Atomic: temporary file, then rename.
void writePlan(const std::filesystem::path& path, const Plan& plan,
               const PlanWriteOptions& options = {});
Plan readPlan(const std::filesystem::path& path);

}  // namespace rsc
