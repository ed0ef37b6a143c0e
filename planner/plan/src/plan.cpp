#include "rsc/plan/plan.h"

#include <unistd.h>

#include <climits>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/common/numeric_policy.h"

namespace rsc {
namespace {

using nlohmann::ordered_json;

ordered_json poseToJson(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"xyz", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quat", {q.x(), q.y(), q.z(), q.w()}}};
}

ordered_json configToJson(const Eigen::VectorXd& q) {
  ordered_json a = ordered_json::array();
  for (int i = 0; i < q.size(); ++i) a.push_back(q[i]);
  return a;
}

// Reads keys with messages that name the file and the key path.
struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw InputError(source, why, -1, key);
  }
  const ordered_json& at(const ordered_json& j, const char* key, const std::string& path) const {
    if (!j.is_object()) fail(path, "expected an object");
    auto it = j.find(key);
    if (it == j.end()) fail(path.empty() ? key : path + "." + key, "missing key");
    return *it;
  }
  double number(const ordered_json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number");
    const double v = j.get<double>();
    checkFinite(v, {source, path});
    return v;
  }
  double number(const ordered_json& j, const std::string& path, const NumericRange& range) const {
    return checkRange(number(j, path), range, {source, path});
  }
  // A whole number in [0, hi]: `noun` is "a grasp index", "a count", ...
  double count(const ordered_json& j, const std::string& path, double hi,
               const std::string& noun) const {
    const double v = number(j, path, {0.0, hi, "indices and counts are whole numbers from 0"});
    if (v != std::floor(v)) fail(path, "expected " + noun + ", got " + formatNumber(v));
    return v;
  }
  std::string string(const ordered_json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string");
    return j.get<std::string>();
  }
  Eigen::VectorXd vector(const ordered_json& j, const std::string& path, int size,
                         const NumericRange& range) const {
    if (!j.is_array()) fail(path, "expected an array of numbers");
    if (size >= 0 && static_cast<int>(j.size()) != size)
      fail(path, "expected " + std::to_string(size) + " numbers, got " + std::to_string(j.size()));
    Eigen::VectorXd v(j.size());
    for (size_t i = 0; i < j.size(); ++i) {
      v[i] = number(j[i], path + "[" + std::to_string(i) + "]", range);
    }
    return v;
  }
  Pose pose(const ordered_json& j, const std::string& path) const {
    const Eigen::VectorXd xyz = vector(at(j, "xyz", path), path + ".xyz", 3, kCoordinateRange);
    const Eigen::VectorXd q = vector(at(j, "quat", path), path + ".quat", 4, kQuaternionRange);
    if (q.norm() < 1e-12) fail(path + ".quat", "zero quaternion");
    return poseFromXyzQuat(xyz, Eigen::Quaterniond(q[3], q[0], q[1], q[2]));
  }
};

}  // namespace

std::string planToJson(const Plan& plan, const PlanWriteOptions& options) {
  ordered_json j;
  j["scene"] = plan.scene;
  j["joints"] = plan.joints;
  j["status"] = plan.status;
  ordered_json steps = ordered_json::array();
  for (const PlanStep& s : plan.steps) {
    ordered_json js;
    js["op"] = s.op == PlanStep::Op::Navigate ? "navigate" : "manipulate";
    if (s.op == PlanStep::Op::Manipulate) {
      js["object"] = s.object;
      js["grasp"] = s.grasp;
    }
    ordered_json path = ordered_json::array();
    for (const auto& q : s.path) path.push_back(configToJson(q));
    js["path"] = std::move(path);
    if (s.op == PlanStep::Op::Manipulate) js["final_pose"] = poseToJson(s.final_pose);
    if (s.op == PlanStep::Op::Navigate && s.retreat_to >= 0) js["retreat_to"] = s.retreat_to;
    if (s.op == PlanStep::Op::Navigate && s.approach_from >= 0)
      js["approach_from"] = s.approach_from;
    steps.push_back(std::move(js));
  }
  j["steps"] = std::move(steps);
  j["objects_moved"] = plan.objects_moved;
  const PlanStats& st = plan.stats;
  const bool t = !options.omit_timings;
  j["stats"] = {{"seed", st.seed},
                {"t_total", t ? st.t_total : 0.0},
                {"t_rrt", t ? st.t_rrt : 0.0},
                {"t_sv", t ? st.t_sv : 0.0},
                {"t_place", t ? st.t_place : 0.0},
                {"t_M", t ? st.t_M : 0.0},
                {"t_N", t ? st.t_N : 0.0},
                {"t_grasp", t ? st.t_grasp : 0.0},
                {"rounds", st.rounds},
                {"nodes", st.nodes},
                {"rrt_calls", st.rrt_calls},
                {"rrt_iterations", st.rrt_iterations},
                {"collision_checks", st.collision_checks}};
  return j.dump(1) + "\n";
}

Plan planFromJson(const std::string& text, const std::string& source) {
  ordered_json j;
  try {
    j = ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source, std::string("malformed JSON: ") + e.what());
  } catch (const nlohmann::json::out_of_range& e) {
    // A number no double holds (1e999) is out_of_range (406), not a parse error.
    throw InputError(source, std::string("number out of range (not a finite double): ") + e.what());
  }
  const Reader r{source};
  Plan plan;
  plan.scene = r.string(r.at(j, "scene", ""), "scene");
  const auto& joints = r.at(j, "joints", "");
  if (!joints.is_array()) r.fail("joints", "expected an array of strings");
  for (size_t i = 0; i < joints.size(); ++i)
    plan.joints.push_back(r.string(joints[i], "joints[" + std::to_string(i) + "]"));
  plan.status = r.string(r.at(j, "status", ""), "status");
  const auto& steps = r.at(j, "steps", "");
  if (!steps.is_array()) r.fail("steps", "expected an array");
  const int dof = static_cast<int>(plan.joints.size());
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string p = "steps[" + std::to_string(i) + "]";
    PlanStep s;
    const std::string op = r.string(r.at(steps[i], "op", p), p + ".op");
    if (op == "navigate") {
      s.op = PlanStep::Op::Navigate;
    } else if (op == "manipulate") {
      s.op = PlanStep::Op::Manipulate;
      s.object = r.string(r.at(steps[i], "object", p), p + ".object");
      s.grasp = static_cast<int>(
          r.count(r.at(steps[i], "grasp", p), p + ".grasp", INT_MAX, "a grasp index"));
      s.final_pose = r.pose(r.at(steps[i], "final_pose", p), p + ".final_pose");
    } else {
      r.fail(p + ".op", "unknown op '" + op + "' (expected navigate or manipulate)");
    }
    const auto& path = r.at(steps[i], "path", p);
    if (!path.is_array() || path.empty())
      r.fail(p + ".path", "expected a non-empty array of waypoints");
    for (size_t k = 0; k < path.size(); ++k)
      s.path.push_back(
          r.vector(path[k], p + ".path[" + std::to_string(k) + "]", dof, kJointValueRange));
    // The optional indices of the straight approach and retreat (navigate only).
    for (const auto& [key, field] :
         {std::pair<const char*, int*>{"approach_from", &s.approach_from},
          {"retreat_to", &s.retreat_to}}) {
      auto it = steps[i].find(key);
      if (it == steps[i].end()) continue;
      const std::string kp = p + "." + key;
      if (s.op != PlanStep::Op::Navigate) r.fail(kp, "only a navigate step has one");
      const double k = r.count(*it, kp, INT_MAX, "a waypoint index");
      if (k >= static_cast<double>(s.path.size()))
        r.fail(kp, "expected a waypoint index of the step's path (0.." +
                       std::to_string(s.path.size() - 1) + ")");
      *field = static_cast<int>(k);
    }
    plan.steps.push_back(std::move(s));
  }
  if (auto it = j.find("objects_moved"); it != j.end() && it->is_array()) {
    for (const auto& o : *it)
      if (o.is_string()) plan.objects_moved.push_back(o.get<std::string>());
  }
  if (auto it = j.find("stats"); it != j.end() && it->is_object()) {
    // Optional numbers: a timing (finite), or a count up to `hi`.
    auto num = [&](const char* k, double hi = 0.0) {
      auto f = it->find(k);
      if (f == it->end() || !f->is_number()) return 0.0;
      const std::string path = std::string("stats.") + k;
      return hi > 0.0 ? r.count(*f, path, hi, "a count") : r.number(*f, path);
    };
    PlanStats& st = plan.stats;
    if (auto f = it->find("seed"); f != it->end() && f->is_number_unsigned()) {
      st.seed = f->get<std::uint64_t>();
    } else {
      st.seed = static_cast<std::uint64_t>(num("seed", 9007199254740992.0));
    }
    st.t_total = num("t_total");
    st.t_rrt = num("t_rrt");
    st.t_sv = num("t_sv");
    st.t_place = num("t_place");
    st.t_M = num("t_M");
    st.t_N = num("t_N");
    st.t_grasp = num("t_grasp");
    st.rounds = static_cast<int>(num("rounds", INT_MAX));
    st.nodes = static_cast<int>(num("nodes", INT_MAX));
    st.rrt_calls = static_cast<int>(num("rrt_calls", INT_MAX));
    st.rrt_iterations = static_cast<long long>(num("rrt_iterations", 9007199254740992.0));
    st.collision_checks = static_cast<long long>(num("collision_checks", 9007199254740992.0));
  }
  return plan;
}

void writePlan(const std::filesystem::path& path, const Plan& plan,
               const PlanWriteOptions& options) {
  writeFileAtomically(path, planToJson(plan, options));
}

Plan readPlan(const std::filesystem::path& path) {
  return planFromJson(readInputFile(path, "plan file"), path.string());
}

}  // namespace rsc
