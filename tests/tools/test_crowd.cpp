// The crowd family of rsc-make-clutter (issue 25, tools/scenegen/src/crowd.cpp): the
// same seed writes the same files; every object rests on the table; the gaps
// between neighbours are 1.5-3 cm; x-min-moves is the number of objects that
// the gripper meets at every side grasp of the target (plus the target), and
// taking those away outermost first works (each has a top grasp 2 mm clear
// of the objects still standing, then the target's side grasp is); the
// shipped scenes are what the generator writes.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "rsc/scenegen/crowd.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace rsc {
namespace {

const fs::path kPanda = test::scenesDir() / "common" / "panda_description";
constexpr double kTableTop = 0.75;

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The relative paths whose bytes differ between two listings, or that only
// one has ("" when they agree).
std::string differences(const std::map<std::string, std::string>& a,
                        const std::map<std::string, std::string>& b) {
  std::string out;
  for (const auto& [name, bytes] : a)
    if (!b.count(name) || b.at(name) != bytes) out += " " + name;
  for (const auto& [name, bytes] : b)
    if (!a.count(name)) out += " " + name;
  return out;
}

// Relative path -> bytes of every file under `dir`.
std::map<std::string, std::string> filesUnder(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = readAll(e.path());
  return out;
}

std::vector<int> allBut(int n, const std::set<int>& gone) {
  std::vector<int> v;
  for (int i = 0; i < n; ++i)
    if (!gone.count(i)) v.push_back(i);
  return v;
}

// The world footprint (x, y box) of a movable at its start.
Eigen::AlignedBox2d footprint(const MovableObject& m) {
  Eigen::AlignedBox2d b;
  for (const auto& v : m.mesh.vertices) b.extend((m.X_WO * v).head<2>());
  return b;
}

TEST(Crowd, SameSeedWritesTheSameFiles) {
  const fs::path a = test::tempDir("crowd_a"), b = test::tempDir("crowd_b");
  crowd::writeCrowdScene(a, 8, 3, kPanda);
  crowd::writeCrowdScene(b, 8, 3, kPanda);
  const auto fa = filesUnder(a / "crowd_k08"), fb = filesUnder(b / "crowd_k08");
  EXPECT_GT(fa.size(), 9u);  // scene.yaml, the table, the target and 8 objects
  EXPECT_EQ(differences(fa, fb), "");
  crowd::writeCrowdScene(b, 8, 4, kPanda);
  EXPECT_NE(readAll(a / "crowd_k08/scene.yaml"), readAll(b / "crowd_k08/scene.yaml"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Crowd, BadSizeIsRefusedAndLeavesTheEarlierScene) {
  const fs::path dir = test::tempDir("crowd_bad");
  crowd::writeCrowdScene(dir, 4, 1, kPanda);
  const std::string before = readAll(dir / "crowd_k04/scene.yaml");
  EXPECT_THROW_MSG(crowd::writeCrowdScene(dir, 0, 1, kPanda), InputError, "1..35");
  EXPECT_THROW_MSG(crowd::writeCrowdScene(dir, 36, 1, kPanda), InputError, "1..35");
  EXPECT_THROW_MSG(crowd::writeCrowdScene(dir, 4, 1, dir / "no_such_panda"), InputError, "--panda");
  EXPECT_EQ(readAll(dir / "crowd_k04/scene.yaml"), before);
  fs::remove_all(dir);
}

class CrowdScene : public ::testing::TestWithParam<int> {
 protected:
  static fs::path dirFor(int k) { return test::scenesDir() / crowd::sceneName(k); }
};

TEST_P(CrowdScene, EveryObjectRestsOnTheTable) {
  const Scene s = loadScene(dirFor(GetParam()));
  ASSERT_EQ(static_cast<int>(s.movables.size()), GetParam() + 1);
  for (const MovableObject& m : s.movables) {
    double lo = 1e9;
    for (const auto& v : m.mesh.vertices) lo = std::min(lo, (m.X_WO * v).z());
    EXPECT_NEAR(lo, kTableTop, 1e-6) << m.name;
    EXPECT_NEAR(m.X_WO.linear()(2, 2), 1.0, 1e-9) << m.name << " is not upright";
  }
}

// Neighbours along a row (the same x) and across rows (footprints that
// overlap along y): 1.5-3 cm apart.
TEST_P(CrowdScene, GapsBetweenNeighboursAreOneAndAHalfToThreeCentimetres) {
  const Scene s = loadScene(dirFor(GetParam()));
  const int n = static_cast<int>(s.movables.size());
  int along = 0, across = 0;
  for (int a = 0; a < n; ++a) {
    const auto A = footprint(s.movables[a]);
    double nearest_along = 1e9, nearest_across = 1e9;
    for (int b = 0; b < n; ++b) {
      if (a == b) continue;
      const auto B = footprint(s.movables[b]);
      const bool same_row = std::abs(A.center().x() - B.center().x()) < 1e-6;
      const bool y_overlap = A.min().y() < B.max().y() && B.min().y() < A.max().y();
      const double gx = std::max(B.min().x() - A.max().x(), A.min().x() - B.max().x());
      const double gy = std::max(B.min().y() - A.max().y(), A.min().y() - B.max().y());
      EXPECT_GT(std::max(gx, gy), 0.0149) << s.movables[a].name << " and " << s.movables[b].name;
      if (same_row) nearest_along = std::min(nearest_along, gy);
      if (y_overlap && !same_row) nearest_across = std::min(nearest_across, gx);
    }
    if (nearest_along < 1e9) {
      ++along;
      EXPECT_GE(nearest_along, 0.015 - 1e-6) << s.movables[a].name;
      EXPECT_LE(nearest_along, 0.030 + 1e-6) << s.movables[a].name;
    }
    if (nearest_across < 0.05) {
      ++across;
      EXPECT_GE(nearest_across, 0.015 - 1e-6) << s.movables[a].name;
      EXPECT_LE(nearest_across, 0.030 + 1e-6) << s.movables[a].name;
    }
  }
  EXPECT_EQ(along, n);  // every object has a neighbour in its row
  EXPECT_GT(across, 0);
}

// x-min-moves: the crowd objects that the gripper meets (exact geometry) at
// every side grasp of the target, plus the target; and clearing them,
// outermost first, works at 2 mm clearance.
TEST_P(CrowdScene, MinMovesIsTheCorridorAndClearingItWorks) {
  const Scene s = loadScene(dirFor(GetParam()));
  const YAML::Node root = YAML::LoadFile(s.file.string());
  ASSERT_TRUE(root["x-min-moves"]);
  ASSERT_TRUE(root["x-generator"]);
  const int n = static_cast<int>(s.movables.size());
  const int target = s.movableIndex("target");
  ASSERT_GE(target, 0);
  const crowd::RigidGripper g = crowd::rigidGripper(s);
  std::set<std::string> names;
  for (int l : g.links) names.insert(s.robot_model.link(l).name);
  for (const char* l : {"panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_link7"})
    EXPECT_TRUE(names.count(l)) << l;
  EXPECT_FALSE(names.count("panda_link6"));

  const CollisionWorld exact(s, 0.0), tight(s, 0.002);
  std::set<int> N;
  bool first = true;
  for (int i = 0; i < static_cast<int>(s.movables[target].grasps.size()); ++i) {
    const auto b = crowd::graspBlockers(s, exact, g, target, i, allBut(n, {}));
    if (first)
      N = {b.begin(), b.end()};
    else {
      std::set<int> both;
      for (int o : b)
        if (N.count(o)) both.insert(o);
      N = both;
    }
    first = false;
  }
  EXPECT_FALSE(N.empty());
  EXPECT_EQ(root["x-min-moves"].as<int>(), static_cast<int>(N.size()) + 1);

  std::vector<int> order(N.begin(), N.end());
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return s.movables[a].X_WO.translation().x() < s.movables[b].X_WO.translation().x() - 1e-9;
  });
  std::set<int> gone;
  for (int o : order) {
    bool free = false;
    for (int i = 0; i < static_cast<int>(s.movables[o].grasps.size()) && !free; ++i)
      free = crowd::graspBlockers(s, tight, g, o, i, allBut(n, gone)).empty();
    EXPECT_TRUE(free) << s.movables[o].name
                      << " has no free top grasp once the objects before it are gone";
    gone.insert(o);
  }
  bool target_free = false;
  for (int i = 0; i < static_cast<int>(s.movables[target].grasps.size()); ++i)
    target_free =
        target_free || crowd::graspBlockers(s, tight, g, target, i, allBut(n, gone)).empty();
  EXPECT_TRUE(target_free);
}

// Every crowd object has a top grasp (gripper and straight approach 2 mm
// clear) once the objects farther from the target than it are gone.
TEST_P(CrowdScene, EveryObjectCanBeTakenFromAboveOnceTheOuterOnesAreGone) {
  const Scene s = loadScene(dirFor(GetParam()));
  const int n = static_cast<int>(s.movables.size());
  const int target = s.movableIndex("target");
  const crowd::RigidGripper g = crowd::rigidGripper(s);
  const CollisionWorld tight(s, 0.002);
  const Eigen::Vector2d p_t = s.movables[target].X_WO.translation().head<2>();
  auto dist = [&](int o) { return (s.movables[o].X_WO.translation().head<2>() - p_t).norm(); };
  int free_at_start = 0;
  for (int o = 0; o < n; ++o) {
    if (o == target) continue;
    for (const Pose& X_OG : s.movables[o].grasps)
      EXPECT_NEAR(X_OG.linear()(2, 2), -1.0, 1e-6) << "not top-down";
    std::set<int> outer;
    for (int q = 0; q < n; ++q)
      if (q != target && dist(q) > dist(o) + 1e-9) outer.insert(q);
    bool free = false, free_now = false;
    for (int i = 0; i < static_cast<int>(s.movables[o].grasps.size()); ++i) {
      free = free || crowd::graspBlockers(s, tight, g, o, i, allBut(n, outer)).empty();
      free_now = free_now || crowd::graspBlockers(s, tight, g, o, i, allBut(n, {})).empty();
    }
    EXPECT_TRUE(free) << s.movables[o].name;
    free_at_start += free_now ? 1 : 0;
  }
  // The target's grasps are all from the side: blocked while the crowd stands.
  for (const Pose& X_OG : s.movables[target].grasps) EXPECT_NEAR(X_OG.linear()(2, 2), 0.0, 1e-6);
  RecordProperty("free_at_start", free_at_start);
}

// The shipped scene is what its x-generator line writes.
TEST_P(CrowdScene, ShippedSceneIsWhatTheGeneratorWrites) {
  const YAML::Node root = YAML::LoadFile((dirFor(GetParam()) / "scene.yaml").string());
  std::istringstream cmd(root["x-generator"].as<std::string>());
  std::string word, seed;
  while (cmd >> word)
    if (word == "--seed") cmd >> seed;
  ASSERT_FALSE(seed.empty());
  const fs::path out = test::tempDir("crowd_shipped");
  crowd::writeCrowdScene(out, GetParam(), std::stoull(seed), kPanda);
  auto shipped = filesUnder(dirFor(GetParam()));
  for (auto it = shipped.begin(); it != shipped.end();)
    it = it->first.rfind(".rsc-cache", 0) == 0 ? shipped.erase(it) : std::next(it);
  EXPECT_EQ(differences(filesUnder(out / crowd::sceneName(GetParam())), shipped), "")
      << "regenerate: rsc-make-clutter scenes --crowd --k " << GetParam() << " --seed " << seed;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Shipped, CrowdScene, ::testing::Values(8, 16, 32));

}  // namespace
}  // namespace rsc
