// rsc::pipeline (issue 16): loadOrBuildArtifacts under each cache policy, and
// planning as a library call with cancel and progress hooks.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "rsc/cache/cache_error.h"
#include "rsc/cache/cache_reader.h"
#include "rsc/cache/cache_writer.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/scene.h"
#include "rsc/pipeline/pipeline.h"
#include "rsc/planner/feasibility.h"
#include "rsc/planner/rsc.h"
#include "rsc/proximity/collision.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

class Pipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(loadScene(test::scenesDir() / "planar_cubicle"));
  }
  static void TearDownTestSuite() { delete scene_; }
  void SetUp() override { dir_ = test::tempDir("pipeline"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  static Scene* scene_;
  fs::path dir_;
};
Scene* Pipeline::scene_ = nullptr;

TEST_F(Pipeline, BuildsAMissingCacheOnceThenLoadsIt) {
  const fs::path cache = dir_ / "a.rsccache";
  std::vector<std::string> stages;
  const ArtifactsLoad first = loadOrBuildArtifacts(
      *scene_, {}, cache, CachePolicy::kBuildIfNeeded,
      [&](const std::string& stage, const std::string&) { stages.push_back(stage); });
  EXPECT_TRUE(first.built);
  EXPECT_EQ(first.reason, "missing");
  EXPECT_EQ(first.path, cache);
  EXPECT_TRUE(fs::exists(cache));
  EXPECT_FALSE(stages.empty());
  const ArtifactsLoad second = loadOrBuildArtifacts(*scene_, {}, cache);
  EXPECT_FALSE(second.built);
  EXPECT_EQ(second.artifacts.fingerprint, first.artifacts.fingerprint);
  EXPECT_EQ(second.artifacts.regions.size(), first.artifacts.regions.size());

  // Other parameters: rebuilt; kLoadOnly takes whatever the cache holds.
  PreprocessParams fewer;
  fewer.placements_per_object = 20;
  const ArtifactsLoad other = loadOrBuildArtifacts(*scene_, fewer, cache);
  EXPECT_TRUE(other.built);
  EXPECT_EQ(other.reason, "built with other parameters");
  EXPECT_EQ(other.artifacts.params.placements_per_object, 20);
  EXPECT_FALSE(loadOrBuildArtifacts(*scene_, {}, cache, CachePolicy::kLoadOnly).built);
  EXPECT_TRUE(loadOrBuildArtifacts(*scene_, fewer, cache, CachePolicy::kRebuild).built);
}

TEST_F(Pipeline, LoadOnlyRaisesCacheErrorsAndBuildRepairsThem) {
  const fs::path cache = dir_ / "b.rsccache";
  try {
    loadOrBuildArtifacts(*scene_, {}, cache, CachePolicy::kLoadOnly);
    FAIL() << "no error for a missing cache";
  } catch (const CacheError& e) {
    EXPECT_EQ(e.kind(), CacheErrorKind::kNotFound);
    EXPECT_EQ(e.file(), cache.string());
  }
  {
    std::ofstream out(cache, std::ios::binary);
    out << "not a cache at all, just some bytes that are long enough to have a header......";
  }
  EXPECT_THROW(loadOrBuildArtifacts(*scene_, {}, cache, CachePolicy::kLoadOnly), CacheError);
  const ArtifactsLoad repaired = loadOrBuildArtifacts(*scene_, {}, cache);
  EXPECT_TRUE(repaired.built);
  EXPECT_NE(repaired.reason.find("bad-magic"), std::string::npos) << repaired.reason;
}

TEST_F(Pipeline, PlanningReportsProgressAndStopsWhenCancelled) {
  const SceneArtifacts art = loadOrBuildArtifacts(*scene_, {}, dir_ / "c.rsccache").artifacts;
  PlannerOptions opt;
  std::vector<PlannerProgress> seen;
  opt.progress = [&](const PlannerProgress& p) { seen.push_back(p); };
  const PlanResult solved = planWithChecks(*scene_, art, opt);
  ASSERT_EQ(solved.status, PlanStatus::Solved) << solved.message;
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.front().round, 1);
  EXPECT_EQ(seen.size(), static_cast<size_t>(solved.plan.stats.rounds));

  int polls = 0;
  opt.progress = nullptr;
  opt.cancel = [&] { return ++polls > 3; };
  const PlanResult cancelled = planWithChecks(*scene_, art, opt);
  EXPECT_EQ(cancelled.status, PlanStatus::Cancelled);
  EXPECT_NE(cancelled.message.find("cancelled"), std::string::npos) << cancelled.message;
  EXPECT_STREQ(toString(cancelled.status), "cancelled");
  EXPECT_TRUE(cancelled.plan.steps.empty());
}

// Start-up from the cache (issues 26/27 point 6): the cache holds every mesh
// file of the scene as loaded; a scene loaded through it parses no mesh file
// and has the same meshes to the bit; the new sections load back as saved.
TEST(StartupCache, SceneLoadsFromTheCacheWithNoMeshParsedAndTheSameMeshes) {
  const fs::path dir = test::tempDir("startup_cache");
  const fs::path scene_dir = test::scenesDir() / "panda_table";
  const Scene parsed = loadScene(scene_dir);
  const fs::path cache = dir / "a.rsccache";
  const ArtifactsLoad built = loadOrBuildArtifacts(parsed, {}, cache, CachePolicy::kRebuild);
  // Every mesh file: statics', movables', the robot's collision meshes.
  std::set<std::string> files;
  for (const auto& s : parsed.statics) files.insert(meshRecordName(s.mesh_path, parsed.dir));
  for (const auto& m : parsed.movables) files.insert(meshRecordName(m.mesh_path, parsed.dir));
  int robot_meshes = 0;
  for (int i = 0; i < parsed.robot_model.numLinks(); ++i)
    for (const Shape& shape : parsed.robot_model.link(i).collision)
      if (shape.kind == Shape::Kind::Mesh) {
        files.insert(meshRecordName(shape.mesh_file, parsed.dir));
        ++robot_meshes;
      }
  ASSERT_GT(robot_meshes, 0);
  std::set<std::string> cached_files;
  for (const CachedMesh& m : built.artifacts.meshes) cached_files.insert(m.file);
  EXPECT_EQ(cached_files, files);
  EXPECT_FALSE(built.artifacts.hulls.empty());

  const EarlyCache early = openEarlyCache(cache, sceneDirOf(scene_dir));
  ASSERT_TRUE(early.reader);
  EXPECT_EQ(early.meshes.size(), built.artifacts.meshes.size());
  SceneLoadOptions options;
  options.urdf.mesh_source = &early.meshes;
  const std::uint64_t parsed_before = meshFilesParsed();
  const Scene cached = loadScene(scene_dir, options);
  EXPECT_EQ(meshFilesParsed(), parsed_before) << "a mesh file was parsed";
  ASSERT_EQ(cached.statics.size(), parsed.statics.size());
  for (std::size_t i = 0; i < parsed.statics.size(); ++i) {
    EXPECT_EQ(cached.statics[i].mesh.vertices, parsed.statics[i].mesh.vertices);
    EXPECT_EQ(cached.statics[i].mesh.triangles, parsed.statics[i].mesh.triangles);
  }
  for (std::size_t i = 0; i < parsed.movables.size(); ++i) {
    EXPECT_EQ(cached.movables[i].mesh.vertices, parsed.movables[i].mesh.vertices);
    EXPECT_EQ(cached.movables[i].p_OCog, parsed.movables[i].p_OCog);
  }
  ASSERT_EQ(cached.robot_model.numLinks(), parsed.robot_model.numLinks());
  for (int i = 0; i < parsed.robot_model.numLinks(); ++i) {
    const auto& a = parsed.robot_model.link(i).collision;
    const auto& b = cached.robot_model.link(i).collision;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (a[k].kind != Shape::Kind::Mesh) continue;
      EXPECT_EQ(b[k].mesh->vertices, a[k].mesh->vertices);
      EXPECT_EQ(b[k].mesh->triangles, a[k].mesh->triangles);
    }
  }

  // The sections round-trip bit for bit, through the reader opened early.
  const SceneArtifacts loaded = loadArtifacts(cache, cached, early.reader.get());
  ASSERT_EQ(loaded.meshes.size(), built.artifacts.meshes.size());
  for (std::size_t i = 0; i < loaded.meshes.size(); ++i) {
    const CachedMesh& a = built.artifacts.meshes[i];
    const CachedMesh& b = loaded.meshes[i];
    EXPECT_EQ(b.file, a.file);
    EXPECT_EQ(b.content, a.content);
    EXPECT_EQ(b.content, hashFileContent(scene_dir / b.file));
    EXPECT_EQ(b.scale, a.scale);
    EXPECT_EQ(b.mesh->vertices, a.mesh->vertices);
    EXPECT_EQ(b.mesh->triangles, a.mesh->triangles);
  }
  ASSERT_EQ(loaded.hulls.size(), built.artifacts.hulls.size());
  for (std::size_t i = 0; i < loaded.hulls.size(); ++i) {
    EXPECT_EQ(loaded.hulls[i].points, built.artifacts.hulls[i].points);
    EXPECT_EQ(loaded.hulls[i].hash, built.artifacts.hulls[i].hash);
    EXPECT_EQ(loaded.hulls[i].hull.vertices, built.artifacts.hulls[i].hull.vertices);
    EXPECT_EQ(loaded.hulls[i].hull.triangles, built.artifacts.hulls[i].hull.triangles);
  }
  // Without a source every mesh file is parsed (the counter counts).
  const Scene again = loadScene(scene_dir);
  EXPECT_GE(meshFilesParsed(), parsed_before + files.size());
  if (!HasFailure()) fs::remove_all(dir);
}

// The triangle trees of a scene's large meshes (the UR5's 40,000-triangle
// hand) and the sphere covers of its link hulls are in the cache and load
// back as saved.
TEST(StartupCache, LargeMeshTreesAreCachedAndLoadBack) {
  const fs::path dir = test::tempDir("startup_trees");
  const Scene scene = loadScene(test::scenesDir() / "ur5_shelf");
  const fs::path cache = dir / "a.rsccache";
  const ArtifactsLoad built = loadOrBuildArtifacts(scene, {}, cache, CachePolicy::kRebuild);
  const auto& trees = built.artifacts.trees;
  ASSERT_FALSE(trees.empty());
  std::size_t largest = 0;
  for (const CachedTriangleTree& t : trees) {
    EXPECT_GE(t.triangles, kCachedTreeMinTriangles);
    EXPECT_EQ(t.order.size(), t.triangles);
    EXPECT_FALSE(t.topology.empty());
    largest = std::max<std::size_t>(largest, t.triangles);
  }
  EXPECT_GE(largest, 40000u);  // the hand's base link
  const SceneArtifacts loaded = loadArtifacts(cache, scene);
  ASSERT_EQ(loaded.trees.size(), trees.size());
  for (std::size_t i = 0; i < trees.size(); ++i) {
    EXPECT_EQ(loaded.trees[i].mesh_hash, trees[i].mesh_hash);
    EXPECT_EQ(loaded.trees[i].vertices, trees[i].vertices);
    EXPECT_EQ(loaded.trees[i].triangles, trees[i].triangles);
    EXPECT_EQ(loaded.trees[i].order, trees[i].order);
    EXPECT_EQ(loaded.trees[i].topology, trees[i].topology);
  }
  // And the sphere filter's covers of the link hulls.
  const auto& covers = built.artifacts.hull_covers;
  ASSERT_FALSE(covers.empty());
  ASSERT_EQ(loaded.hull_covers.size(), covers.size());
  for (std::size_t i = 0; i < covers.size(); ++i) {
    EXPECT_EQ(loaded.hull_covers[i].hull.vertices, covers[i].hull.vertices);
    ASSERT_EQ(loaded.hull_covers[i].cover.spheres.size(), covers[i].cover.spheres.size());
    for (std::size_t k = 0; k < covers[i].cover.spheres.size(); ++k) {
      EXPECT_EQ(loaded.hull_covers[i].cover.spheres[k].center, covers[i].cover.spheres[k].center);
      EXPECT_EQ(loaded.hull_covers[i].cover.spheres[k].radius, covers[i].cover.spheres[k].radius);
    }
  }
  if (!HasFailure()) fs::remove_all(dir);
}

// A cache that cannot be opened early (missing, not a cache, written by a
// build of format 6) serves nothing, and loadArtifacts reports it as before.
TEST(StartupCache, UnusableCacheServesNoMeshAndIsReportedByLoadArtifacts) {
  const fs::path dir = test::tempDir("startup_unusable");
  const fs::path scene_dir = test::scenesDir() / "planar_cubicle";
  const Scene scene = loadScene(scene_dir);
  const auto kindOf = [&](const fs::path& cache) {
    const EarlyCache early = openEarlyCache(cache, scene_dir);
    EXPECT_FALSE(early.reader) << cache;
    EXPECT_EQ(early.meshes.size(), 0u) << cache;
    try {
      loadArtifacts(cache, scene, early.reader.get());
    } catch (const CacheError& e) {
      return e.kind();
    }
    ADD_FAILURE() << "loadArtifacts accepted " << cache;
    return CacheErrorKind::kIo;
  };
  EXPECT_EQ(kindOf(dir / "missing.rsccache"), CacheErrorKind::kNotFound);
  std::ofstream(dir / "junk.rsccache", std::ios::binary)
      << "not a cache at all, just some bytes that are long enough to have a header......";
  EXPECT_EQ(kindOf(dir / "junk.rsccache"), CacheErrorKind::kBadMagic);
  CacheWriter old(Fingerprint{}, kArtifactsFormatVersion - 1);
  old.beginSection("params");
  old.endSection();
  old.commit(dir / "old.rsccache");
  EXPECT_EQ(kindOf(dir / "old.rsccache"), CacheErrorKind::kVersionMismatch);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace rsc
