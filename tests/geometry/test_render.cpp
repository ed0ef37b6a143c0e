// The CPU renderer (geometry/render.h): pixel facts of scenes whose picture is
// known in advance, PNG round trips, overlays and the error paths.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "rsc/common/error.h"
#include "rsc/render/render.h"
#include "test_support.h"

namespace rsc {
namespace {

const Colour kRed(1, 0, 0);
const Colour kBlue(0, 0, 1);

bool isBackground(const Image& img, int x, int y, const RenderOptions& o) {
  return img.at(x, y) == toRgb8(o.background);
}

// A camera on +x looking at the origin, 200 x 150 pixels.
Camera frontCamera() {
  Camera cam;
  cam.eye = Eigen::Vector3d(2, 0, 0);
  cam.target = Eigen::Vector3d::Zero();
  cam.fov_y_deg = 40;
  cam.width = 200;
  cam.height = 150;
  return cam;
}

TEST(Render, RedBoxAppearsWhereItProjectsAndBackgroundElsewhere) {
  const TriangleMesh box = makeBox(Eigen::Vector3d(0.2, 0.2, 0.2));
  RenderScene scene;
  scene.items.push_back({&box, Pose::Identity(), kRed, 1.0f, ""});
  const Camera cam = frontCamera();
  RenderOptions opt;
  const Image img = renderScene(scene, cam, opt);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 150);

  // The front face (x = 0.1) spans +-0.1 at depth 1.9: half a side is
  // 0.1 / (1.9 tan 20 deg) of the half-height, about 10.8 pixels.
  const double half_px = 0.1 / (1.9 * std::tan(20 * M_PI / 180)) * 75;
  EXPECT_NEAR(half_px, 10.8, 0.1);
  Eigen::Vector2d corner;
  ASSERT_TRUE(projectPoint(cam, Eigen::Vector3d(0.1, 0.1, 0.1), &corner));
  // Looking down -x with z up, +y is to the right.
  EXPECT_NEAR(corner.x(), 100 + half_px, 1e-6);
  EXPECT_NEAR(corner.y(), 75 - half_px, 1e-6);

  // Inside the face (away from the outline): red, lit, no green or blue.
  for (int dx : {-7, 0, 7}) {
    for (int dy : {-7, 0, 7}) {
      const Rgb8 p = img.at(100 + dx, 75 + dy);
      EXPECT_GT(p.r, 120) << "at offset " << dx << "," << dy;
      EXPECT_LT(p.g, 20) << "at offset " << dx << "," << dy;
      EXPECT_LT(p.b, 20) << "at offset " << dx << "," << dy;
    }
  }
  // Outside the box's projection (the back face is hidden, the side faces
  // are seen edge-on): exactly the background.
  for (int dx : {-14, 14}) EXPECT_TRUE(isBackground(img, 100 + dx, 75, opt)) << dx;
  for (int dy : {-14, 14}) EXPECT_TRUE(isBackground(img, 100, 75 + dy, opt)) << dy;
  EXPECT_TRUE(isBackground(img, 0, 0, opt));
  EXPECT_TRUE(isBackground(img, 199, 149, opt));
  // Count red pixels: about the face's area (21.6^2 ~ 467).
  int red = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) red += img.at(x, y).r > 60 && img.at(x, y).g < 40;
  EXPECT_NEAR(red, 4 * half_px * half_px, 0.12 * 4 * half_px * half_px);
}

TEST(Render, TopDownViewPutsEachBoxAtItsPosition) {
  const TriangleMesh box = makeBox(Eigen::Vector3d(0.2, 0.2, 0.2));
  RenderScene scene;
  scene.items.push_back({&box, Pose(Eigen::Translation3d(0.5, 0, 0)), kRed, 1.0f, ""});
  scene.items.push_back({&box, Pose(Eigen::Translation3d(-0.5, 0.3, 0)), kBlue, 1.0f, ""});
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(-1, -1, -0.1), Eigen::Vector3d(1, 1, 0.1));
  const Camera cam = topDownCamera(bounds, 160, 160, 0.0);
  RenderOptions opt;
  opt.shadows = false;
  const Image img = renderScene(scene, cam, opt);
  // 2 m over 160 pixels: x = 0.5 -> column 120, y = 0 -> row 80; (-0.5, 0.3) -> (40, 56).
  Eigen::Vector2d p;
  ASSERT_TRUE(projectPoint(cam, Eigen::Vector3d(0.5, 0, 0.1), &p));
  EXPECT_NEAR(p.x(), 120, 1e-6);
  EXPECT_NEAR(p.y(), 80, 1e-6);
  const Rgb8 a = img.at(120, 80), b = img.at(40, 56);
  EXPECT_GT(a.r, 150);
  EXPECT_LT(a.b, 20);
  EXPECT_GT(b.b, 150);
  EXPECT_LT(b.r, 20);
  // Mirror positions (a wrong handedness would put the boxes there) are empty.
  EXPECT_TRUE(isBackground(img, 40, 80, opt));
  EXPECT_TRUE(isBackground(img, 40, 104, opt));
  EXPECT_TRUE(isBackground(img, 80, 80, opt));
}

TEST(Render, ABoxShadowsTheFloorUnderALightFromAbove) {
  const TriangleMesh floor = makeBox(Eigen::Vector3d(2, 2, 0.02));
  const TriangleMesh box = makeBox(Eigen::Vector3d(0.4, 0.4, 0.1));
  RenderScene scene;
  scene.items.push_back(
      {&floor, Pose(Eigen::Translation3d(0, 0, -0.01)), Colour(0.8f, 0.8f, 0.8f), 1.0f, ""});
  // A box hovering over the floor, seen from a camera tilted so that the
  // floor below the box's centre is hidden but its shadow at the side is not.
  scene.items.push_back({&box, Pose(Eigen::Translation3d(0, 0, 0.5)), kBlue, 1.0f, ""});
  Camera cam;
  cam.eye = Eigen::Vector3d(0, -3, 3);
  cam.target = Eigen::Vector3d::Zero();
  cam.width = 240;
  cam.height = 180;
  RenderOptions opt;
  opt.light_dir_W = Eigen::Vector3d(0, 0, 1);
  const Image img = renderScene(scene, cam, opt);
  Eigen::Vector2d under, open;
  ASSERT_TRUE(projectPoint(cam, Eigen::Vector3d(0, 0, 0), &under));
  ASSERT_TRUE(projectPoint(cam, Eigen::Vector3d(0.7, 0.6, 0), &open));
  // The floor at the origin is visible (the box is higher up in the image).
  Eigen::Vector2d box_px;
  ASSERT_TRUE(projectPoint(cam, Eigen::Vector3d(0, 0, 0.55), &box_px));
  ASSERT_LT(box_px.y(), under.y() - 15);
  const Rgb8 s = img.at(static_cast<int>(under.x()), static_cast<int>(under.y()));
  const Rgb8 l = img.at(static_cast<int>(open.x()), static_cast<int>(open.y()));
  EXPECT_EQ(s.r, s.b);  // grey floor, not the blue box
  EXPECT_LT(s.r + 40, l.r) << "shadowed floor " << int(s.r) << " vs lit floor " << int(l.r);
  opt.shadows = false;
  const Image flat = renderScene(scene, cam, opt);
  const Rgb8 u = flat.at(static_cast<int>(under.x()), static_cast<int>(under.y()));
  // Only the camera fill light differs between the two points.
  EXPECT_NEAR(u.r, l.r, 5);
}

TEST(Render, TranslucentItemsLetTheOpaqueOneShowThrough) {
  const TriangleMesh box = makeBox(Eigen::Vector3d(0.2, 0.2, 0.2));
  const TriangleMesh pane = makeBox(Eigen::Vector3d(0.01, 1, 1));
  RenderScene scene;
  scene.items.push_back({&box, Pose::Identity(), kRed, 1.0f, ""});
  scene.items.push_back({&pane, Pose(Eigen::Translation3d(0.5, 0, 0)), Colour(0, 1, 0), 0.5f, ""});
  RenderOptions opt;
  const Image img = renderScene(scene, frontCamera(), opt);
  const Rgb8 centre = img.at(100, 75);
  EXPECT_GT(centre.r, 40);
  EXPECT_GT(centre.g, 60);
  const Rgb8 side = img.at(100 + 30, 75);  // pane over the background
  EXPECT_GT(side.g, side.r);
  EXPECT_FALSE(isBackground(img, 130, 75, opt));
}

TEST(Render, OverlaysDrawOnTopOrHideBehindGeometry) {
  const TriangleMesh box = makeBox(Eigen::Vector3d(0.2, 0.2, 0.2));
  RenderScene scene;
  scene.items.push_back({&box, Pose::Identity(), kRed, 1.0f, ""});
  // A line across the view behind the box (x = -0.5) and one in front (x = 0.5).
  OverlayLine behind;
  behind.a = Eigen::Vector3d(-0.5, 1, 0);
  behind.b = Eigen::Vector3d(-0.5, -1, 0);
  behind.colour = Colour(0, 0, 0);
  behind.width_px = 3;
  behind.depth_test = true;
  scene.lines.push_back(behind);
  OverlayPoint dot;
  dot.p = Eigen::Vector3d(0.5, 0, 0.2);
  dot.colour = Colour(0, 1, 0);
  dot.radius_px = 4;
  scene.points.push_back(dot);
  const Camera cam = frontCamera();
  RenderOptions opt;
  const Image img = renderScene(scene, cam, opt);
  // Where the box hides the line: still red. Beside the box: the line.
  EXPECT_GT(img.at(100, 75).r, 120);
  EXPECT_LT(img.at(100, 75).g, 20);
  const Rgb8 line = img.at(30, 75);
  EXPECT_LT(line.r + line.g + line.b, 60);
  Eigen::Vector2d p;
  ASSERT_TRUE(projectPoint(cam, dot.p, &p));
  const Rgb8 d = img.at(static_cast<int>(p.x()), static_cast<int>(p.y()));
  EXPECT_GT(d.g, 200);
  EXPECT_LT(d.r, 30);
  // The same line without the depth test crosses the box.
  scene.lines[0].depth_test = false;
  const Image over = renderScene(scene, cam, opt);
  const Rgb8 c = over.at(100, 75);
  EXPECT_LT(c.r + c.g + c.b, 60);
}

TEST(Render, TextUsesTheBuiltInFont) {
  Image img(100, 30, Rgb8{255, 255, 255});
  drawText(img, 2, 2, "Ab1", Rgb8{0, 0, 0}, 2);
  EXPECT_EQ(textWidth("Ab1", 2), 36);
  int dark = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) dark += img.at(x, y).r == 0;
  // 'A' has 16 dots, 'b' 16, '1' 10 in the 5x7 font; each dot is 2x2 pixels.
  EXPECT_EQ(dark, (16 + 16 + 10) * 4);
  // Nothing right of the three glyphs.
  for (int y = 0; y < img.height; ++y) EXPECT_EQ(img.at(40, y).r, 255);
}

TEST(Render, PngRoundTripIsExact) {
  Image img(37, 21);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      img.set(x, y,
              Rgb8{static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 11),
                   static_cast<std::uint8_t>((x + y) * 3)});
  const std::filesystem::path dir = test::tempDir("render_png");
  const std::filesystem::path file = dir / "img.png";
  writePng(file, img);
  const Image back = readPng(file);
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_THROW_MSG(decodePng("not a png", "bogus.png"), InputError, "bogus.png");
  EXPECT_THROW_MSG(readPng(dir / "missing.png"), InputError, "missing.png");
  std::filesystem::remove_all(dir);
}

TEST(Render, ColoursRoundTripThroughHex) {
  EXPECT_EQ(colourToHex(colourFromHex("#1f77b4")), "#1f77b4");
  EXPECT_EQ(colourToHex(colourFromHex("E8B10E")), "#e8b10e");
  EXPECT_THROW(colourFromHex("#12345"), std::invalid_argument);
  EXPECT_THROW(colourFromHex("#zz0000"), std::invalid_argument);
}

TEST(Render, BadInputIsRejected) {
  const TriangleMesh box = makeBox(Eigen::Vector3d(0.2, 0.2, 0.2));
  RenderScene scene;
  scene.items.push_back({&box, Pose::Identity(), kRed, 1.0f, "box"});
  Camera cam = frontCamera();
  cam.width = 0;
  EXPECT_THROW(renderScene(scene, cam), std::invalid_argument);
  cam = frontCamera();
  cam.target = cam.eye;
  EXPECT_THROW(renderScene(scene, cam), std::invalid_argument);
  RenderOptions opt;
  opt.supersample = 9;
  EXPECT_THROW(renderScene(scene, frontCamera(), opt), std::invalid_argument);
  TriangleMesh bad = box;
  bad.vertices[0].x() = std::numeric_limits<double>::quiet_NaN();
  scene.items[0].mesh = &bad;
  EXPECT_THROW_MSG(renderScene(scene, frontCamera()), InputError, "not finite");
  bad = box;
  bad.triangles[0][1] = 99;
  EXPECT_THROW_MSG(renderScene(scene, frontCamera()), InputError, "out of range");
  // Nothing to draw is fine: all background.
  RenderScene empty;
  const Image img = renderScene(empty, frontCamera(), opt = RenderOptions{});
  EXPECT_TRUE(isBackground(img, 100, 75, opt));
}

// Ten labelled 1 cm cubes whose label anchors lie within 2 cm of each other:
// drawn naively (each above its anchor, as the renderer did before) their
// boxes overlap; placed, none overlaps another, the caption or the legend,
// all lie inside the picture, and each box holds its label's ink.
TEST(Render, CrowdedLabelsNeitherOverlapNorLeaveThePicture) {
  const TriangleMesh cube = makeBox(Eigen::Vector3d(0.01, 0.01, 0.01));
  RenderScene scene;
  const Colour palette[] = {Colour(0.12f, 0.47f, 0.71f), Colour(1.0f, 0.5f, 0.05f),
                            Colour(0.58f, 0.4f, 0.74f), Colour(0.55f, 0.34f, 0.29f),
                            Colour(0.09f, 0.75f, 0.81f)};
  std::vector<Eigen::Vector3d> anchors;
  for (int i = 0; i < 10; ++i) {
    // A 5 x 2 grid, 4 mm apart across and 8 mm deep: every anchor within
    // 2 cm of every other.
    const Pose X =
        Pose(Eigen::Translation3d(0.004 * (i % 5) - 0.008, 0.008 * (i / 5) - 0.004, 0.0));
    scene.items.push_back({&cube, X, palette[i % 5], 1.0f, "object_" + std::to_string(i)});
    anchors.push_back(X.translation() + Eigen::Vector3d(0, 0, 0.005));
  }
  for (const auto& a : anchors)
    for (const auto& b : anchors) ASSERT_LE((a - b).norm(), 0.02);
  scene.caption = {"ten labels within 2 cm"};
  scene.legend = {{palette[0], "object_0"}, {palette[1], "object_1"}};
  Camera cam;
  cam.eye = Eigen::Vector3d(0.25, -0.35, 0.3);
  cam.target = Eigen::Vector3d::Zero();
  cam.width = 480;
  cam.height = 360;
  RenderOptions opt;
  RenderReport report;
  const Image img = renderScene(scene, cam, opt, &report);
  const int ts = opt.text_scale;

  // The naive boxes: centred above each anchor.
  std::vector<PixelRect> naive;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    Eigen::Vector2d p;
    ASSERT_TRUE(projectPoint(cam, anchors[i], &p));
    const int w = textWidth(scene.items[i].label, ts);
    naive.push_back({static_cast<int>(p.x()) - w / 2, static_cast<int>(p.y()) - 10 * ts,
                     static_cast<int>(p.x()) + w / 2, static_cast<int>(p.y()) - 2 * ts});
  }
  int naive_overlaps = 0;
  for (std::size_t i = 0; i < naive.size(); ++i)
    for (std::size_t j = i + 1; j < naive.size(); ++j)
      naive_overlaps += naive[i].overlaps(naive[j]);
  EXPECT_GE(naive_overlaps, 9) << "the scene no longer crowds its labels";

  ASSERT_EQ(report.labels.size(), 10u) << report.labels_dropped << " dropped";
  EXPECT_EQ(report.labels_dropped, 0);
  ASSERT_EQ(report.keep_clear.size(), 2u);
  std::vector<bool> named(10, false);
  for (std::size_t i = 0; i < report.labels.size(); ++i) {
    const PlacedLabel& l = report.labels[i];
    const PixelRect& b = l.box;
    EXPECT_TRUE(b.inside(img.width, img.height))
        << l.text << " at " << b.x0 << "," << b.y0 << ".." << b.x1 << "," << b.y1;
    EXPECT_GT(b.x1 - b.x0, 0);
    for (std::size_t j = i + 1; j < report.labels.size(); ++j) {
      EXPECT_FALSE(b.overlaps(report.labels[j].box))
          << l.text << " overlaps " << report.labels[j].text;
    }
    for (const PixelRect& k : report.keep_clear)
      EXPECT_FALSE(b.overlaps(k)) << l.text << " covers the caption or legend";
    const int item = report.label_source[i];
    ASSERT_GE(item, 0);
    ASSERT_LT(item, 10);
    named[item] = true;
    // The box holds its text in the label's ink (the item's colour, darker).
    const Rgb8 ink = toRgb8(scene.items[item].colour * 0.55f);
    int inked = 0;
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) inked += img.at(x, y) == ink;
    EXPECT_GT(inked, 10 * ts * ts) << l.text;
  }
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(named[i]) << "object_" << i << " has no label";
}

// placeLabels on its own: thirty labels on one anchor in a small picture and
// one in a corner. Boxes stay apart and inside; what cannot fit is
// abbreviated or dropped, never stacked.
TEST(Render, LabelPlacementDropsWhatDoesNotFit) {
  std::vector<LabelRequest> requests{{Eigen::Vector2d(1, 1), "corner", false}};
  for (int i = 0; i < 30; ++i)
    requests.push_back({Eigen::Vector2d(60, 50), "a_long_label_" + std::to_string(i), false});
  const std::vector<PixelRect> keep{{0, 90, 40, 100}};
  const std::vector<PlacedLabel> placed = placeLabels(requests, 160, 100, 1, keep);
  ASSERT_FALSE(placed.empty());
  EXPECT_LT(placed.size(), requests.size());
  bool corner = false, abbreviated = false;
  for (std::size_t i = 0; i < placed.size(); ++i) {
    EXPECT_TRUE(placed[i].box.inside(160, 100));
    EXPECT_FALSE(placed[i].box.overlaps(keep[0]));
    for (std::size_t j = i + 1; j < placed.size(); ++j)
      EXPECT_FALSE(placed[i].box.overlaps(placed[j].box));
    corner |= placed[i].text == "corner";
    abbreviated |= placed[i].text != requests[placed[i].request].text;
    if (placed[i].leader) {
      // The leader ends on the box's boundary.
      const Eigen::Vector2d e = placed[i].leader_end;
      EXPECT_TRUE(e.x() >= placed[i].box.x0 && e.x() <= placed[i].box.x1 &&
                  e.y() >= placed[i].box.y0 && e.y() <= placed[i].box.y1);
    }
  }
  EXPECT_TRUE(corner) << "a label anchored in the corner is pushed inside, not dropped";
  EXPECT_TRUE(abbreviated) << "long labels that no longer fit are shortened first";
  // Anchors off the picture get no label.
  EXPECT_TRUE(placeLabels({{Eigen::Vector2d(-5, 10), "off", false}}, 160, 100, 1).empty());
}

}  // namespace
}  // namespace rsc
