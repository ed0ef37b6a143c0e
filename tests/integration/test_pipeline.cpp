// rsc::pipeline (issue 16): loadOrBuildArtifacts under each cache policy, and
// planning as a library call with cancel and progress hooks.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "rsc/cache/cache_error.h"
#include "rsc/model/scene.h"
#include "rsc/pipeline/pipeline.h"
#include "rsc/planner/feasibility.h"
#include "rsc/planner/rsc.h"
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

}  // namespace
}  // namespace rsc
