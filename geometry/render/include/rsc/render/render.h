#pragma once
// Still pictures of a scene on the CPU: Embree ray casting with Lambert +
// ambient shading, shadows from one directional light, silhouette and crease
// outlines, translucent items, and 2D overlays (lines, points, text) drawn on
// top. For the plan's key frames (rsc-view --frames, like the paper's Fig. 6)
// and the preprocessing pictures (rsc-preprocess --frames). Embree and libpng
// stay inside render.cpp.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"

namespace rsc {

struct Scene;
class RobotModel;

// Display colour, sRGB components in [0, 1] (the same numbers the HTML viewer
// gives three.js as hex colours, so pictures and replay agree).
using Colour = Eigen::Vector3f;

// "#rrggbb" (or "rrggbb"); throws std::invalid_argument for anything else.
Colour colourFromHex(const std::string& hex);
std::string colourToHex(const Colour& c);  // "#rrggbb", components clamped

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb8& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb8& o) const { return !(*this == o); }
};
Rgb8 toRgb8(const Colour& c);  // clamped, rounded

// 8-bit RGB image, row-major, top row first.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 * width * height

  Image() = default;
  Image(int w, int h, Rgb8 fill = {});
  Rgb8 at(int x, int y) const;
  void set(int x, int y, Rgb8 c);
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
};

// Look-at camera. Pixel (0, 0) is the top-left corner; `up` need only be
// roughly up (it is orthogonalised against the view direction).
struct Camera {
  enum class Projection { Perspective, Orthographic };
  Projection projection = Projection::Perspective;
  Eigen::Vector3d eye = Eigen::Vector3d(3, -3, 2);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_y_deg = 40.0;    // perspective: vertical field of view
  double ortho_height = 2.0;  // orthographic: metres the image spans vertically
  int width = 960;
  int height = 720;
};

// A camera that sees all of `box` (world) from direction `view_dir` (from the
// eye towards the box centre), with `margin` (fraction) around it. Throws
// std::invalid_argument for an empty box, a zero direction or a bad size.
Camera framingCamera(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& view_dir, int width,
                     int height, double fov_y_deg = 40.0, double margin = 0.08);
// The direction (eye towards target) of the default perspective view of a
// scene: from the front right, above. The HTML replay's initial camera
// (tools/view/viewer/src/viewer.js) uses the same one.
Eigen::Vector3d defaultViewDirection();
// Orthographic view straight down (-z) on `box`, +x to the right, +y up in the image.
Camera topDownCamera(const Eigen::AlignedBox3d& box, int width, int height, double margin = 0.06);

// One body to draw: a mesh in its own frame, placed at X_WM.
struct RenderItem {
  const TriangleMesh* mesh = nullptr;  // must outlive the render call
  Pose X_WM = Pose::Identity();
  Colour colour = Colour(0.7f, 0.7f, 0.7f);
  float opacity = 1.0f;          // < 1: translucent (seen through, casts no shadow)
  std::string label;             // placed near the top of its projected bounds when not empty
  int label_priority = 0;        // labels of higher priority are placed first
  bool label_highlight = false;  // label on a box of the item's colour: what a picture is about
};

// 2D marks placed in 3D, drawn after shading. With depth_test they hide behind
// opaque geometry (with a small tolerance); otherwise they are always on top.
struct OverlayLine {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  Colour colour = Colour(0, 0, 0);
  float width_px = 2.0f;
  bool depth_test = false;
};
struct OverlayPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Colour colour = Colour(0, 0, 0);
  float radius_px = 3.0f;  // filled disc with a dark rim
  bool depth_test = false;
};
struct OverlayText {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // text is centred on its projection when it fits
  std::string text;
  Colour colour = Colour(0.1f, 0.1f, 0.1f);
  int priority = 0;  // placed with the item labels, higher first
};

struct RenderScene {
  std::vector<RenderItem> items;
  std::vector<OverlayLine> lines;
  std::vector<OverlayPoint> points;
  std::vector<OverlayText> texts;
  // Lines of text in the top-left corner (title, counts), on a light box.
  std::vector<std::string> caption;
  // Optional legend: coloured swatches with names, bottom-left.
  // (RenderOptions::text_panel moves both below the picture.)
  std::vector<std::pair<Colour, std::string>> legend;
};

struct RenderOptions {
  Colour background = Colour(0.93f, 0.94f, 0.96f);
  // Direction towards the light (world); zero: a default from above, over the
  // camera's left shoulder.
  Eigen::Vector3d light_dir_W = Eigen::Vector3d::Zero();
  float ambient = 0.38f;
  bool shadows = true;
  bool outlines = true;  // silhouettes between items and creases within one
  int supersample = 2;   // rays per pixel = supersample^2 (1..4)
  int text_scale = 2;    // pixel size of the 5x7 font's dots
  // Caption and legend on a white band below the picture (the image grows
  // by its height) instead of over the scene's corners.
  bool text_panel = false;
  // Fill RenderReport::item_at (which item each pixel's centre ray hit).
  bool item_ids = false;
};

// --- labels --------------------------------------------------------------
// Item labels and overlay texts are placed greedily so that no two overlap:
// each tries its spot above (or on, for texts) its anchor, then boxes at
// growing distances in eight directions around it, joined to the anchor by
// a leader line; one that finds no free spot is abbreviated, and dropped if
// that does not fit either. Every box lies inside the picture and clear of
// the caption and legend boxes and of the other labels' anchors and leaders.

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open: [x0, x1) x [y0, y1)
  bool overlaps(const PixelRect& o) const {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
  bool inside(int width, int height) const {
    return x0 >= 0 && y0 >= 0 && x1 <= width && y1 <= height;
  }
};

struct LabelRequest {
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();  // pixel the label names
  std::string text;
  bool centred = false;  // first try the box centred on the anchor (else just above it)
};

struct PlacedLabel {
  int request = -1;            // index into the requests
  std::string text;            // as drawn: the request's text or its abbreviation
  PixelRect box;               // the text with its padding (what is kept clear)
  int text_x = 0, text_y = 0;  // top-left corner of the text
  bool leader = false;         // moved off its anchor: a line joins box and anchor
  Eigen::Vector2d leader_end = Eigen::Vector2d::Zero();  // where the leader meets the box
};

// Places labels in request order (put the important ones first). Requests
// whose anchor is outside the image, or that fit nowhere, are left out of
// the result. `keep_clear`: boxes no label may cover (caption, legend).
std::vector<PlacedLabel> placeLabels(const std::vector<LabelRequest>& requests, int width,
                                     int height, int text_scale,
                                     const std::vector<PixelRect>& keep_clear = {});

// What a render drew, for tests and callers that lay out around it.
struct RenderReport {
  std::vector<PlacedLabel> labels;
  // Per placed label: the item (index into RenderScene::items) it names, or
  // -1 - k for RenderScene::texts[k].
  std::vector<int> label_source;
  int labels_dropped = 0;  // labels that found no place (or anchor off the picture)
  int labels_abbreviated = 0;
  std::vector<PixelRect> keep_clear;  // the caption and legend boxes inside the picture
  // With RenderOptions::item_ids: per pixel of the picture (row-major,
  // without the text panel), the item its centre ray hits first (opaque
  // items only), -1 for the background.
  std::vector<int> item_at;
};

// Renders the scene. Items with a null or empty mesh are skipped. Throws
// std::invalid_argument for a non-positive image size or bad options,
// InputError for a mesh with non-finite vertices or bad indices.
Image renderScene(const RenderScene& scene, const Camera& camera, const RenderOptions& options = {},
                  RenderReport* report = nullptr);

// Pixel position (x right, y down, in pixels) and view depth of a world point;
// false when the point is behind the camera.
bool projectPoint(const Camera& camera, const Eigen::Vector3d& p_W, Eigen::Vector2d* pixel,
                  double* depth = nullptr);

// Text with the built-in 5x7 font (printable ASCII; anything else draws as '?'),
// top-left corner at (x, y), each font dot `scale` pixels wide.
void drawText(Image& image, int x, int y, const std::string& text, Rgb8 colour, int scale = 2);
int textWidth(const std::string& text, int scale = 2);  // pixels

// PNG (8-bit RGB) bytes of an image, and a file written atomically.
std::string encodePng(const Image& image);
void writePng(const std::filesystem::path& path, const Image& image);
// Reads a PNG of any bit depth and colour type into 8-bit RGB (alpha is
// composited over white). Throws InputError naming the file.
Image readPng(const std::filesystem::path& path);
Image decodePng(const std::string& bytes, const std::string& source);

// --- scene helpers shared by the replay and the pictures -------------------

// The colours of a scene's bodies: the HTML replay and every PNG use these.
// Goal objects are gold (the first goal's #e8b10e, further goals other golds
// and ambers, in goal order), other movables take a categorical palette in
// scene order (never red or green: those mark blocked and clear), statics are
// muted neutrals, robot links alternate two slate tones.
struct ScenePalette {
  std::vector<Colour> statics;
  std::vector<Colour> movables;
  std::vector<Colour> links;  // per robot link
};
ScenePalette scenePalette(const Scene& scene);
// Colours of the marks in pictures and replay.
inline const Colour kColourBlocked = Colour(0.84f, 0.15f, 0.16f);  // #d62728
inline const Colour kColourClear = Colour(0.17f, 0.63f, 0.17f);    // #2ca02c
inline const Colour kColourSupport = Colour(0.60f, 0.87f, 0.54f);  // #98df8a

// Per robot link, its collision shapes as one mesh in the link frame (empty
// for a link without geometry).
std::vector<TriangleMesh> robotLinkMeshes(const RobotModel& robot);

// Items for the whole scene in one state: statics at their poses, movables at
// X_WO_movables (one per Scene::movables), the robot at joint values q with
// link meshes from robotLinkMeshes. Labels are the object names (links: none).
// Pointers into `scene` and `link_meshes` are kept: both must outlive the items.
std::vector<RenderItem> sceneItems(const Scene& scene, const std::vector<TriangleMesh>& link_meshes,
                                   const std::vector<Pose>& X_WO_movables, const Eigen::VectorXd& q,
                                   bool label_movables = true);

}  // namespace rsc
