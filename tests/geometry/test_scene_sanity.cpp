// The scene sanity report (scene_sanity.h; issue #18 item 13): one test per
// kind of nonsense a scene can state, each built in a temporary directory
// from the planar_cubicle robot and table with one object changed, and the
// programs' exit codes and --strict. The shipped scenes have no findings.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/scene_sanity.h"
#include "rsc/surfaces/hull.h"
#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using test::RunResult;
using test::shellQuote;

// rsc-preprocess / rsc-plan of this build with `args`, in `dir`.
RunResult preprocess(const std::string& args, const fs::path& dir) {
  return test::run(test::program("rsc-preprocess") + " -q " + args, dir);
}
RunResult plan(const std::string& args, const fs::path& dir) {
  return test::run(test::program("rsc-plan") + " " + args, dir);
}

const char* kGrasps = R"(    grasps:
      - {xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0]}
      - {xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}
)";

// One movable entry of scene.yaml: the 10 cm box of planar_cubicle (or
// `mesh`) at `xyz`, with optional extra lines (cog, scale).
std::string movable(const std::string& name, const std::string& xyz, const std::string& mesh = "",
                    const std::string& extra = "") {
  const std::string m =
      mesh.empty() ? (test::scenesDir() / "planar_cubicle/meshes/box.stl").string() : mesh;
  return "  - name: " + name + "\n    mesh: " + m + "\n    pose: {xyz: [" + xyz +
         "], rpy: [0, 0, 0]}\n" + extra + kGrasps;
}

// The planar_cubicle arm and table (top at z = 0), the goal box resting on
// it at x = 0.95, plus `movables` and `statics` entries; written to a fresh
// directory `name`.
fs::path writeScene(const std::string& name, const std::string& movables,
                    const std::string& statics = "") {
  const fs::path dir = test::tempDir("sanity_" + name);
  const fs::path pc = test::scenesDir() / "planar_cubicle";
  std::ofstream f(dir / "scene.yaml");
  f << "name: " << name << "\nrobot:\n  urdf: " << (pc / "robot/planar3.urdf").string()
    << "\n  start: [-1.2, 0.5, 0.5]\n  end_effector: tool\n  gripper_links: [link3, tool]\n"
    << "static:\n  - {name: table, mesh: " << (pc / "meshes/table.stl").string()
    << ", pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n"
    << statics << "movable:\n"
    << movable("goal_box", "0.95, 0, 0.051") << movables
    << "goal:\n  object: goal_box\n  pose: {xyz: [0.95, 0.3, 0.051], rpy: [0, 0, 0]}\n";
  return dir;
}

// `mesh` written as NAME.stl to a fresh directory; its absolute path.
std::string meshFile(const std::string& name, const TriangleMesh& mesh) {
  const fs::path file = test::tempDir("sanity_mesh_" + name) / (name + ".stl");
  writeBinaryStl(file, mesh);
  return file.string();
}

std::vector<SanityFinding> findings(const fs::path& dir) {
  const Scene scene = loadScene(dir);
  const CollisionWorld world(scene, 0.0);
  std::vector<TriangleMesh> hulls;
  for (const auto& m : scene.movables) hulls.push_back(convexHull(m.mesh));
  return checkSceneSanity(world, hulls);
}

// The finding about `object` whose message contains `what`, or null.
const SanityFinding* find(const std::vector<SanityFinding>& all, const std::string& object,
                          const std::string& what) {
  for (const SanityFinding& f : all)
    if (f.object == object && contains(f.message, what)) return &f;
  return nullptr;
}

std::string list(const std::vector<SanityFinding>& all) {
  std::string s;
  for (const SanityFinding& f : all)
    s += (f.severity == SanityFinding::Severity::Error ? "E " : "W ") + f.text() + "\n";
  return s;
}

using Severity = SanityFinding::Severity;

TEST(SceneSanity, ShippedScenesHaveNoFindings) {
  std::vector<fs::path> dirs;
  for (const char* s : {"planar_cubicle", "tools", "workshop", "panda_table", "planar_swap",
                        "panda_rearrange", "ur5_shelf", "crowd_k08", "crowd_k16", "crowd_k32"})
    dirs.push_back(test::scenesDir() / s);
  for (const auto& e : fs::directory_iterator(test::dataDir() / "rsc")) dirs.push_back(e.path());
  for (const char* s : {"resting", "unreachable_goal", "approach_down"})
    dirs.push_back(test::dataDir() / "start_check" / s);
  for (const fs::path& dir : dirs) {
    const auto all = findings(dir);
    EXPECT_TRUE(all.empty()) << dir << ":\n" << list(all);
  }
}

TEST(SceneSanity, ObjectRestingOnTheTableIsClean) {
  const auto all = findings(writeScene("clean", movable("box", "0.6, 0, 0.051")));
  EXPECT_TRUE(all.empty()) << list(all);
}

TEST(SceneSanity, ObjectSunkHalfwayIntoTheTableIsAnError) {
  const auto all = findings(writeScene("sunk", movable("box", "0.6, 0, 0.0")));
  const SanityFinding* f = find(all, "movable 'box'", "static 'table'");
  ASSERT_NE(f, nullptr) << list(all);
  EXPECT_EQ(f->severity, Severity::Error);
  EXPECT_TRUE(contains(f->message, "at the start")) << f->text();
}

TEST(SceneSanity, ObjectEmbeddedInAWallIsAnError) {
  const std::string wall = "  - {name: wall, mesh: " + meshFile("wall", makeBox({0.05, 1.0, 0.5})) +
                           ", pose: {xyz: [0.6, 0, 0.25], rpy: [0, 0, 0]}}\n";
  const auto all = findings(writeScene("wall", movable("box", "0.6, 0, 0.051"), wall));
  const SanityFinding* f = find(all, "movable 'box'", "static 'wall'");
  ASSERT_NE(f, nullptr) << list(all);
  EXPECT_EQ(f->severity, Severity::Error);
}

TEST(SceneSanity, ObjectFloatingHalfAMetreUpIsAWarningNamingTheGap) {
  const auto all = findings(writeScene("floating", movable("box", "0.6, 0, 0.551")));
  ASSERT_EQ(all.size(), 1u) << list(all);
  EXPECT_EQ(all[0].object, "movable 'box'");
  EXPECT_EQ(all[0].severity, Severity::Warning);
  EXPECT_TRUE(contains(all[0].message, "floats 500.")) << all[0].text();
  EXPECT_TRUE(contains(all[0].message, "above static 'table'")) << all[0].text();
  // Beyond the table's edge there is nothing at all below it.
  const auto off = findings(writeScene("off_table", movable("box", "30, 0, 0.551")));
  ASSERT_NE(find(off, "movable 'box'", "floats: nothing below it"), nullptr) << list(off);
}

TEST(SceneSanity, ObjectOnAnotherObjectIsSupported) {
  const auto all = findings(
      writeScene("stacked", movable("low", "0.6, 0, 0.051") + movable("high", "0.6, 0, 0.151")));
  EXPECT_TRUE(all.empty()) << list(all);
}

TEST(SceneSanity, TwoMovablesAtOnePoseAreAnError) {
  const auto all = findings(
      writeScene("same_pose", movable("a", "0.6, 0, 0.051") + movable("b", "0.6, 0, 0.051")));
  const SanityFinding* f = find(all, "movable 'a'", "movable 'b'");
  ASSERT_NE(f, nullptr) << list(all);
  EXPECT_EQ(f->severity, Severity::Error);
  EXPECT_TRUE(contains(f->message, "(both at the same pose)")) << f->text();
}

TEST(SceneSanity, CentreOfGravityTenMetresOutsideItsObjectIsAnError) {
  const auto all =
      findings(writeScene("cog", movable("box", "0.6, 0, 0.051", "", "    cog: [10, 0, 0]\n")));
  const SanityFinding* f = find(all, "movable 'box'", "centre of gravity [10.000 0.000 0.000]");
  ASSERT_NE(f, nullptr) << list(all);
  EXPECT_EQ(f->severity, Severity::Error);
  EXPECT_TRUE(contains(f->message, "lies 9.950 m outside its convex hull")) << f->text();
}

TEST(SceneSanity, ZeroVolumeMovableIsAnError) {
  TriangleMesh square;
  square.vertices = {{-0.05, -0.05, 0}, {0.05, -0.05, 0}, {0.05, 0.05, 0}, {-0.05, 0.05, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto all =
      findings(writeScene("flat", movable("sheet", "0.6, 0, 0.001", meshFile("square", square))));
  const SanityFinding* f = find(all, "movable 'sheet'", "has no volume");
  ASSERT_NE(f, nullptr) << list(all);
  EXPECT_EQ(f->severity, Severity::Error);
}

TEST(SceneSanity, OpenMeshIsAWarning) {
  TriangleMesh box = makeBox({0.1, 0.1, 0.1});
  box.triangles.pop_back();  // one triangle short of closed
  const auto all =
      findings(writeScene("open", movable("cup", "0.6, 0, 0.051", meshFile("open_box", box))));
  const SanityFinding* f = find(all, "movable 'cup'", "open_box.stl is not watertight");
  ASSERT_NE(f, nullptr) << list(all);
  EXPECT_EQ(f->severity, Severity::Warning);
}

TEST(SceneSanity, MeshInMillimetresIsAWarningWithAHint) {
  // A 100 mm box read as millimetres (100 m across) and a table 400 times too
  // large (coordinates beyond 1 km are refused by the loader, with the same
  // hint: see Hostile.Item01_*).
  const std::string big_table =
      "  - {name: big_table, mesh: " +
      (test::scenesDir() / "planar_cubicle/meshes/table.stl").string() +
      ", pose: {xyz: [0, 0, -50], rpy: [0, 0, 0]}, scale: [400, 400, 1]}\n";
  const auto all = findings(writeScene(
      "mm", movable("crate", "300, 0, 50.001", meshFile("box_mm", makeBox({100, 100, 100}))),
      big_table));
  for (const std::string object : {"movable 'crate'", "static 'big_table'"}) {
    const SanityFinding* f = find(all, object, "implausibly large");
    ASSERT_NE(f, nullptr) << object << "\n" << list(all);
    EXPECT_EQ(f->severity, Severity::Warning);
    EXPECT_TRUE(contains(f->message, "millimetres?")) << f->text();
  }
}

TEST(SceneSanity, MeshBeyondOneKilometreInMillimetresIsRefusedWithTheHint) {
  const std::string huge_table =
      "  - {name: huge_table, mesh: " +
      (test::scenesDir() / "planar_cubicle/meshes/table.stl").string() +
      ", pose: {xyz: [0, 0, -50], rpy: [0, 0, 0]}, scale: [1000, 1000, 1]}\n";
  const fs::path dir = writeScene("mm_huge", movable("box", "0.6, 0, 0.051"), huge_table);
  EXPECT_THROW_MSG(
      loadScene(dir), InputError,
      "(coordinates are bounded by 1 km); a mesh in millimetres? (scale: [0.001, 0.001, 0.001])");
}

TEST(SceneSanity, RequireSaneSceneThrowsOnErrorsAndWithStrictOnWarnings) {
  const Scene floating = loadScene(writeScene("req_floating", movable("box", "0.6, 0, 0.551")));
  const CollisionWorld world(floating, 0.0);
  std::vector<TriangleMesh> hulls;
  for (const auto& m : floating.movables) hulls.push_back(convexHull(m.mesh));
  const auto warnings = requireSaneScene(world, hulls, false);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(contains(warnings[0], "movable 'box': floats")) << warnings[0];
  EXPECT_THROW_MSG(requireSaneScene(world, hulls, true), InputError, "movable 'box': floats");
  EXPECT_THROW_MSG(requireSaneScene(world, hulls, true), InputError, "(--strict)");
  EXPECT_THROW_MSG(requireSaneScene(world, hulls, true), InputError, floating.file.string());
}

// --- the programs ---------------------------------------------------------

TEST(SceneSanityCli, PreprocessAndPlanExitTwoOnErrorsAndWarnOtherwise) {
  const fs::path cog =
      writeScene("cli_cog", movable("box", "0.6, 0, 0.051", "", "    cog: [10, 0, 0]\n"));
  RunResult r = preprocess(shellQuote(cog) + " --out " + shellQuote(cog / "c.rsccache"), cog);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "scene sanity: movable 'box': centre of gravity")) << r.output;
  EXPECT_FALSE(fs::exists(cog / "c.rsccache"));

  const fs::path fl = writeScene("cli_floating", movable("box", "0.6, 0, 0.551"));
  const std::string cache = shellQuote(fl / "c.rsccache");
  r = preprocess(shellQuote(fl) + " --out " + cache, fl);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "rsc-preprocess: warning: movable 'box': floats 500."))
      << r.output;
  r = preprocess("--strict --force " + shellQuote(fl) + " --out " + shellQuote(fl / "s.rsccache"),
                 fl);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "movable 'box': floats 500.")) << r.output;
  EXPECT_TRUE(contains(r.output, "(--strict)")) << r.output;
  EXPECT_FALSE(fs::exists(fl / "s.rsccache"));

  r = plan(shellQuote(fl) + " --cache " + cache + " --time-limit 5", fl);
  EXPECT_NE(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "rsc-plan: warning: movable 'box': floats 500.")) << r.output;
  r = plan("-q --strict " + shellQuote(fl) + " --cache " + cache, fl);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "(--strict)")) << r.output;
}

}  // namespace
}  // namespace rsc
