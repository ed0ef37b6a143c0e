// The Panda with its fingers opened through robot.joint_values: the open
// fingers straddle a can during the straight approach of the plan's Navigate
// step (one finger on either side of the can's axis, each at least the can's
// radius from it, their tips below the can's top, 8 cm apart as opened), and
// rsc-view's replay data shows the fingers open (the page's joint values and
// its forward kinematics of the time line). The scene is written by the test:
// the shipped Panda mounted on a table, a 6.6 cm x 12 cm can (a 32-gon
// prism), grasps from tools/top_grasps.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/scene.h"
#include "rsc/plan/plan.h"
#include "rsc/planner/rsc.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/scenegen/shapes.h"
#include "rsc/scenegen/top_grasps.h"
#include "rsc/validate/validator.h"
#include "rsc/view/view.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace rsc {
namespace {

constexpr double kFinger = 0.04;  // panda_finger_joint1, fully open
constexpr double kCanRadius = 0.033, kCanHeight = 0.12;
constexpr double kTableTop = 0.4;
constexpr double kGap = 0.002;  // the can rests this far above the table
const Eigen::Vector2d kCanXY(0.5, 0.0);

std::string poseYaml(const Pose& X) {
  const Eigen::Vector3d t = X.translation(), rpy = rpyFromRotation(X.linear());
  std::ostringstream s;
  s.precision(7);
  s << "{xyz: [" << t.x() << ", " << t.y() << ", " << t.z() << "], rpy: [" << rpy.x() << ", "
    << rpy.y() << ", " << rpy.z() << "]}";
  return s.str();
}

// Writes the scene into `dir`.
void writeCanScene(const fs::path& dir) {
  fs::create_directories(dir / "meshes");
  const TriangleMesh can = shapes::extrude({shapes::circle(kCanRadius, 32), {}}, kCanHeight);
  writeBinaryStl(dir / "meshes/can.stl", can);
  writeBinaryStl(dir / "meshes/table.stl",
                 shapes::boxFromCorners({-0.3, -0.6, kTableTop - 0.04}, {0.9, 0.6, kTableTop}));
  shapes::TopGraspParams p;
  p.support_z = -kGap;
  const std::vector<Pose> grasps = shapes::topDownGrasps(can, shapes::pandaGripper(kFinger), p);
  ASSERT_FALSE(grasps.empty());
  std::ostringstream y;
  y << "name: panda_can\n"
    << "robot:\n"
    << "  urdf: " << (test::scenesDir() / "common/panda_description/urdf/panda.urdf").string()
    << "\n"
    << "  base_pose: {xyz: [0, 0, " << kTableTop << "], rpy: [0, 0, 0]}\n"
    << "  start: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]\n"
    << "  end_effector: panda_hand\n"
    << "  tool_frame: {xyz: [0, 0, 0.1034], rpy: [0, 0, 1.5707963267948966]}\n"
    << "  gripper_links: [panda_hand, panda_leftfinger, panda_rightfinger, rsc_tool_frame]\n"
    << "  joint_values: {panda_finger_joint1: " << kFinger << "}\n"
    << "  approach: {axis: [0, 0, 1], length: 0.06, width: 0.03, height: 0.03}\n"
    << "static:\n"
    << "  - {name: table, mesh: meshes/table.stl, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n"
    << "movable:\n"
    << "  - name: can\n"
    << "    mesh: meshes/can.stl\n"
    << "    pose: {xyz: [" << kCanXY.x() << ", " << kCanXY.y() << ", " << kTableTop + kGap
    << "], rpy: [0, 0, 0]}\n"
    << "    grasps:\n";
  for (const Pose& g : grasps) y << "      - " << poseYaml(g) << "\n";
  y << "goal:\n  object: can\n  pose: {xyz: [0.4, 0.3, " << kTableTop + kGap
    << "], rpy: [0, 0, 0]}\n";
  std::ofstream(dir / "scene.yaml") << y.str();
}

// The fingers at q: both link origins (on the pads' inner faces) straddle the
// can's axis, each at least the can's radius from it; 2 * kFinger apart.
void expectFingersStraddleCan(const Eigen::Vector3d& p_l, const Eigen::Vector3d& p_r,
                              const std::string& where) {
  const Eigen::Vector2d a = kCanXY;
  const Eigen::Vector2d l = p_l.head<2>() - a, r = p_r.head<2>() - a;
  EXPECT_GE(l.norm(), kCanRadius) << where;
  EXPECT_GE(r.norm(), kCanRadius) << where;
  // Opposite sides: the axis lies (within 5 mm) on the segment between them.
  EXPECT_LT(l.dot(r), 0.0) << where;
  const Eigen::Vector2d d = (r - l).normalized();
  const double off = std::abs(d.x() * l.y() - d.y() * l.x());
  EXPECT_LT(off, 0.005) << where << ": the can's axis is " << off
                        << " m off the line between the fingers";
  EXPECT_NEAR((p_l - p_r).norm(), 2.0 * kFinger, 1e-6) << where;
}

std::vector<float> decodeFloats(const std::string& b64) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<std::uint8_t> bytes;
  unsigned acc = 0;
  int bits = 0;
  for (char c : b64) {
    const int v = val(c);
    if (v < 0) continue;
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xff));
    }
  }
  std::vector<float> out(bytes.size() / sizeof(float));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
  return out;
}

Pose poseFromJson(const nlohmann::json& j) {
  return poseFromXyzQuat({j[0].get<double>(), j[1].get<double>(), j[2].get<double>()},
                         Eigen::Quaterniond(j[6].get<double>(), j[3].get<double>(),
                                            j[4].get<double>(), j[5].get<double>()));
}

// The page's forward kinematics (tools/view/viewer/src/viewer.js) on its own data.
std::vector<Pose> pageForwardKinematics(const nlohmann::json& robot, const std::vector<double>& q) {
  std::vector<Pose> X(robot["links"].size(), Pose::Identity());
  X[robot["root"].get<int>()] = poseFromJson(robot["base"]);
  for (const auto& j : robot["joints"]) {
    const int qi = j["q"].get<int>();
    const double v =
        qi >= 0 ? j.value("mult", 1.0) * q[qi] + j.value("offset", 0.0) : j["value"].get<double>();
    const Eigen::Vector3d axis(j["axis"][0].get<double>(), j["axis"][1].get<double>(),
                               j["axis"][2].get<double>());
    Pose motion = Pose::Identity();
    const std::string type = j["type"];
    if (type == "revolute")
      motion.linear() = Eigen::AngleAxisd(v, axis.normalized()).toRotationMatrix();
    else if (type == "prismatic")
      motion.translation() = v * axis;
    X[j["child"].get<int>()] = X[j["parent"].get<int>()] * poseFromJson(j["origin"]) * motion;
  }
  return X;
}

TEST(PandaGrasp, OpenFingersStraddleTheCanDuringTheApproachAndTheReplayShowsThemOpen) {
  const fs::path dir = test::tempDir("panda_can");
  writeCanScene(dir);
  if (HasFatalFailure()) return;
  const Scene scene = loadScene(dir);
  const RobotModel& robot = scene.robot_model;
  const int left = robot.linkIndex("panda_leftfinger"),
            right = robot.linkIndex("panda_rightfinger");
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  PreprocessParams params;
  params.placements_per_object = 40;
  const SceneArtifacts art = preprocessScene(scene, params);
  PlannerOptions opt;
  opt.seed = 1;
  opt.max_rounds = 200;  // bounded by effort; the time limit is a safety net
  opt.time_limit = 3600.0;
  const PlanResult r = planRsc(scene, art, opt);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  const ValidationResult v = validatePlan(scene, r.plan);
  for (const auto& violation : v.violations) ADD_FAILURE() << describe(violation, r.plan);
  EXPECT_TRUE(v.valid);

  // The Navigate step that ends at the can's grasp, from approach_from on.
  const Plan& plan = r.plan;
  int nav = -1;
  for (std::size_t k = 0; k + 1 < plan.steps.size(); ++k)
    if (plan.steps[k].op == PlanStep::Op::Navigate &&
        plan.steps[k + 1].op == PlanStep::Op::Manipulate && plan.steps[k + 1].object == "can")
      nav = static_cast<int>(k);
  ASSERT_GE(nav, 0) << "no Navigate step before the can's Manipulate step";
  const PlanStep& step = plan.steps[nav];
  ASSERT_GE(step.approach_from, 0);
  ASSERT_LT(step.approach_from, static_cast<int>(step.path.size()));
  const double can_top = kTableTop + kGap + kCanHeight;
  std::vector<Pose> X_WL;
  for (std::size_t w = step.approach_from; w < step.path.size(); ++w) {
    robot.forwardKinematics(step.path[w], X_WL);
    expectFingersStraddleCan(X_WL[left].translation(), X_WL[right].translation(),
                             "plan waypoint " + std::to_string(w));
  }
  // At the grasp the fingertips (5.38 cm below the finger frames along the
  // approach) are beside the can, below its top.
  const Pose& X_WF = X_WL[left];
  const double tip_z = (X_WF * Eigen::Vector3d(0, 0, 0.0538)).z();
  EXPECT_LT(tip_z, can_top - 0.005);
  EXPECT_GT(tip_z, kTableTop + 0.01);

  // The replay page's data: finger joints at the open value, and its forward
  // kinematics of the same waypoints puts the fingers 8 cm apart around the can.
  const fs::path stub = dir / "viewer-stub.js";
  std::ofstream(stub) << "// no viewer: the test reads the page's data only\n";
  ReplayOptions ropt;
  ropt.viewer_script = stub;
  const std::string html = replayHtml(scene, plan, (dir / "plan.json").string(), ropt, nullptr);
  const std::string open_tag = "<script type=\"application/json\" id=\"rsc-data\">";
  const std::size_t a = html.find(open_tag);
  ASSERT_NE(a, std::string::npos);
  const std::size_t b = html.find("</script>", a);
  ASSERT_NE(b, std::string::npos);
  const nlohmann::json data =
      nlohmann::json::parse(html.substr(a + open_tag.size(), b - a - open_tag.size()));
  const nlohmann::json& K = data["robot"];
  int seen = 0;
  for (const auto& j : K["joints"]) {
    const std::string name = j.value("name", "");
    if (name != "panda_finger_joint1" && name != "panda_finger_joint2") continue;
    ++seen;
    EXPECT_EQ(j["q"].get<int>(), -1) << name;
    EXPECT_NEAR(j["value"].get<double>(), kFinger, 1e-12) << name << " on the page";
  }
  EXPECT_EQ(seen, 2);
  const int dof = K["dof"].get<int>();
  const std::vector<float> qs = decodeFloats(data["timeline"]["q"].get<std::string>());
  ASSERT_EQ(qs.size(), data["timeline"]["count"].get<std::size_t>() * dof);
  const int w0 = data["steps"][nav]["w0"].get<int>();
  for (std::size_t w = step.approach_from; w < step.path.size(); ++w) {
    std::vector<double> q(dof);
    for (int i = 0; i < dof; ++i) q[i] = qs[(w0 + w) * dof + i];
    const std::vector<Pose> X = pageForwardKinematics(K, q);
    // The page's joint values are float32: agreement to a tenth of a millimetre.
    robot.forwardKinematics(step.path[w], X_WL);
    EXPECT_LT((X[left].translation() - X_WL[left].translation()).norm(), 1e-4);
    EXPECT_LT((X[right].translation() - X_WL[right].translation()).norm(), 1e-4);
    expectFingersStraddleCan(X[left].translation(), X[right].translation(),
                             "page waypoint " + std::to_string(w0 + w));
  }
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace rsc
