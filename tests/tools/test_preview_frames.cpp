// rsc-preprocess --frames (preprocess/preview_frames.h): the pictures of
// support regions, placements and grasp approaches exist, and show a blocked
// approach exactly when the offline stage found one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/preprocess/preview_frames.h"
#include "rsc/render/render.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

// The blocked-approach red, and nothing else in the pictures: the object
// palette has no red, and shading only darkens. Only the picture's rows count
// (the legend band below has a red swatch).
bool hasBlockedRed(const Image& img, int rows) {
  const Rgb8 red = toRgb8(kColourBlocked);
  for (int y = 0; y < std::min(rows, img.height); ++y) {
    for (int x = 0; x < img.width; ++x) {
      const Rgb8 p = img.at(x, y);
      if (std::abs(p.r - red.r) < 40 && p.g < 90 && p.b < 90 && p.r > p.g + 100) return true;
    }
  }
  return false;
}

TEST(PreviewFrames, ShowBlockedApproachesExactlyWhereTheyAre) {
  const Scene scene = loadScene(test::scenesDir() / "planar_cubicle");
  PreprocessParams params;
  params.placements_per_object = 40;
  const SceneArtifacts a = preprocessScene(scene, params);
  const fs::path dir = test::tempDir("preview_frames");
  PreviewFrameOptions opt;
  opt.width = 480;
  opt.height = 360;
  const auto files = writePreprocessFrames(scene, a, dir / "frames", opt);
  ASSERT_EQ(files.size(), 2 + 2 * scene.movables.size());
  for (const auto& f : files) {
    const Image img = readPng(f);
    EXPECT_EQ(img.width, 480) << f;
    EXPECT_GT(img.height, 360) << f << ": the text band is below the picture";
  }
  // In the cubicle the goal box's approaches from the sides and back are
  // blocked by its walls; out on the table most objects have none blocked.
  int with = 0, without = 0;
  for (std::size_t i = 0; i < scene.movables.size(); ++i) {
    int blocked = 0;
    for (auto f : a.objects[i].initial_grasp_clear) blocked += f == 0;
    for (const auto& pc : a.objects[i].placements)
      for (auto f : pc.grasp_clear) blocked += f == 0;
    (blocked ? with : without)++;
    const Image top = readPng(dir / "frames" / (scene.movables[i].name + "_top.png"));
    EXPECT_EQ(hasBlockedRed(top, opt.height), blocked > 0)
        << scene.movables[i].name << " has " << blocked << " blocked approaches";
  }
  EXPECT_GT(with, 0);
  EXPECT_GT(without + with, 1);
  EXPECT_TRUE(hasBlockedRed(readPng(dir / "frames" / "overview_top.png"), opt.height));
  fs::remove_all(dir);
}

TEST(PreviewFrames, AFolderThatCannotBeMadeIsAnInputError) {
  const Scene scene = loadScene(test::scenesDir() / "planar_cubicle");
  PreprocessParams params;
  params.placements_per_object = 2;
  const SceneArtifacts a = preprocessScene(scene, params);
  const fs::path dir = test::tempDir("preview_frames_bad");
  { std::ofstream(dir / "file") << "x"; }
  EXPECT_THROW_MSG(writePreprocessFrames(scene, a, dir / "file" / "frames"), InputError, "frames");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rsc
