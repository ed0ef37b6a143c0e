#include "rsc/render/render.h"

#include <embree3/rtcore.h>
#include <png.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"

namespace rsc {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();

// The classic 5x7 LCD font (columns left to right, bit 0 at the top; bit 7 is
// the descender row), printable ASCII 0x20..0x7e.
constexpr std::uint8_t kFont5x7[95][5] = {
    {0x00, 0x00, 0x00, 0x00, 0x00}, {0x00, 0x00, 0x5F, 0x00, 0x00}, {0x00, 0x07, 0x00, 0x07, 0x00},
    {0x14, 0x7F, 0x14, 0x7F, 0x14}, {0x24, 0x2A, 0x7F, 0x2A, 0x12}, {0x23, 0x13, 0x08, 0x64, 0x62},
    {0x36, 0x49, 0x56, 0x20, 0x50}, {0x00, 0x08, 0x07, 0x03, 0x00}, {0x00, 0x1C, 0x22, 0x41, 0x00},
    {0x00, 0x41, 0x22, 0x1C, 0x00}, {0x2A, 0x1C, 0x7F, 0x1C, 0x2A}, {0x08, 0x08, 0x3E, 0x08, 0x08},
    {0x00, 0x80, 0x70, 0x30, 0x00}, {0x08, 0x08, 0x08, 0x08, 0x08}, {0x00, 0x00, 0x60, 0x60, 0x00},
    {0x20, 0x10, 0x08, 0x04, 0x02}, {0x3E, 0x51, 0x49, 0x45, 0x3E}, {0x00, 0x42, 0x7F, 0x40, 0x00},
    {0x72, 0x49, 0x49, 0x49, 0x46}, {0x21, 0x41, 0x49, 0x4D, 0x33}, {0x18, 0x14, 0x12, 0x7F, 0x10},
    {0x27, 0x45, 0x45, 0x45, 0x39}, {0x3C, 0x4A, 0x49, 0x49, 0x31}, {0x41, 0x21, 0x11, 0x09, 0x07},
    {0x36, 0x49, 0x49, 0x49, 0x36}, {0x46, 0x49, 0x49, 0x29, 0x1E}, {0x00, 0x00, 0x14, 0x00, 0x00},
    {0x00, 0x40, 0x34, 0x00, 0x00}, {0x00, 0x08, 0x14, 0x22, 0x41}, {0x14, 0x14, 0x14, 0x14, 0x14},
    {0x00, 0x41, 0x22, 0x14, 0x08}, {0x02, 0x01, 0x59, 0x09, 0x06}, {0x3E, 0x41, 0x5D, 0x59, 0x4E},
    {0x7C, 0x12, 0x11, 0x12, 0x7C}, {0x7F, 0x49, 0x49, 0x49, 0x36}, {0x3E, 0x41, 0x41, 0x41, 0x22},
    {0x7F, 0x41, 0x41, 0x41, 0x3E}, {0x7F, 0x49, 0x49, 0x49, 0x41}, {0x7F, 0x09, 0x09, 0x09, 0x01},
    {0x3E, 0x41, 0x41, 0x51, 0x73}, {0x7F, 0x08, 0x08, 0x08, 0x7F}, {0x00, 0x41, 0x7F, 0x41, 0x00},
    {0x20, 0x40, 0x41, 0x3F, 0x01}, {0x7F, 0x08, 0x14, 0x22, 0x41}, {0x7F, 0x40, 0x40, 0x40, 0x40},
    {0x7F, 0x02, 0x1C, 0x02, 0x7F}, {0x7F, 0x04, 0x08, 0x10, 0x7F}, {0x3E, 0x41, 0x41, 0x41, 0x3E},
    {0x7F, 0x09, 0x09, 0x09, 0x06}, {0x3E, 0x41, 0x51, 0x21, 0x5E}, {0x7F, 0x09, 0x19, 0x29, 0x46},
    {0x26, 0x49, 0x49, 0x49, 0x32}, {0x03, 0x01, 0x7F, 0x01, 0x03}, {0x3F, 0x40, 0x40, 0x40, 0x3F},
    {0x1F, 0x20, 0x40, 0x20, 0x1F}, {0x3F, 0x40, 0x38, 0x40, 0x3F}, {0x63, 0x14, 0x08, 0x14, 0x63},
    {0x03, 0x04, 0x78, 0x04, 0x03}, {0x61, 0x59, 0x49, 0x4D, 0x43}, {0x00, 0x7F, 0x41, 0x41, 0x41},
    {0x02, 0x04, 0x08, 0x10, 0x20}, {0x00, 0x41, 0x41, 0x41, 0x7F}, {0x04, 0x02, 0x01, 0x02, 0x04},
    {0x40, 0x40, 0x40, 0x40, 0x40}, {0x00, 0x03, 0x07, 0x08, 0x00}, {0x20, 0x54, 0x54, 0x78, 0x40},
    {0x7F, 0x28, 0x44, 0x44, 0x38}, {0x38, 0x44, 0x44, 0x44, 0x28}, {0x38, 0x44, 0x44, 0x28, 0x7F},
    {0x38, 0x54, 0x54, 0x54, 0x18}, {0x00, 0x08, 0x7E, 0x09, 0x02}, {0x18, 0xA4, 0xA4, 0x9C, 0x78},
    {0x7F, 0x08, 0x04, 0x04, 0x78}, {0x00, 0x44, 0x7D, 0x40, 0x00}, {0x20, 0x40, 0x40, 0x3D, 0x00},
    {0x7F, 0x10, 0x28, 0x44, 0x00}, {0x00, 0x41, 0x7F, 0x40, 0x00}, {0x7C, 0x04, 0x78, 0x04, 0x78},
    {0x7C, 0x08, 0x04, 0x04, 0x78}, {0x38, 0x44, 0x44, 0x44, 0x38}, {0xFC, 0x18, 0x24, 0x24, 0x18},
    {0x18, 0x24, 0x24, 0x18, 0xFC}, {0x7C, 0x08, 0x04, 0x04, 0x08}, {0x48, 0x54, 0x54, 0x54, 0x24},
    {0x04, 0x04, 0x3F, 0x44, 0x24}, {0x3C, 0x40, 0x40, 0x20, 0x7C}, {0x1C, 0x20, 0x40, 0x20, 0x1C},
    {0x3C, 0x40, 0x30, 0x40, 0x3C}, {0x44, 0x28, 0x10, 0x28, 0x44}, {0x4C, 0x90, 0x90, 0x90, 0x7C},
    {0x44, 0x64, 0x54, 0x4C, 0x44}, {0x00, 0x08, 0x36, 0x41, 0x00}, {0x00, 0x00, 0x77, 0x00, 0x00},
    {0x00, 0x41, 0x36, 0x08, 0x00}, {0x02, 0x01, 0x02, 0x04, 0x02},
};
constexpr int kGlyphAdvance = 6;  // 5 columns + 1 of spacing
constexpr int kGlyphRows = 8;

// Camera basis: forward f, right r, true up u (right-handed: r = f x up).
struct CameraFrame {
  Eigen::Vector3d f, r, u;
  double tan_half = 0, aspect = 1, half_h = 1, half_w = 1;
  bool ortho = false;
};

CameraFrame cameraFrame(const Camera& cam) {
  if (cam.width <= 0 || cam.height <= 0) {
    throw std::invalid_argument("camera: image size must be positive, got " +
                                std::to_string(cam.width) + "x" + std::to_string(cam.height));
  }
  CameraFrame c;
  c.f = cam.target - cam.eye;
  if (!(c.f.norm() > 0) || !c.f.allFinite())
    throw std::invalid_argument("camera: eye equals target");
  c.f.normalize();
  Eigen::Vector3d up = cam.up;
  if (!(up.cross(c.f).norm() > 1e-9 * up.norm())) {
    // Looking along `up`: any perpendicular will do.
    up = std::abs(c.f.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  }
  c.r = c.f.cross(up).normalized();
  c.u = c.r.cross(c.f);
  c.aspect = static_cast<double>(cam.width) / cam.height;
  c.ortho = cam.projection == Camera::Projection::Orthographic;
  if (c.ortho) {
    if (!(cam.ortho_height > 0)) throw std::invalid_argument("camera: ortho_height must be > 0");
    c.half_h = 0.5 * cam.ortho_height;
    c.half_w = c.half_h * c.aspect;
  } else {
    if (!(cam.fov_y_deg > 0 && cam.fov_y_deg < 179)) {
      throw std::invalid_argument("camera: fov_y_deg must be in (0, 179)");
    }
    c.tan_half = std::tan(0.5 * cam.fov_y_deg * M_PI / 180.0);
  }
  return c;
}

// Ray through normalised device coordinates (x right, y up, both in [-1, 1]).
// For perspective the direction is not unit: its component along f is 1, so a
// hit's t is its view depth.
void cameraRay(const Camera& cam, const CameraFrame& c, double nx, double ny, Eigen::Vector3d& org,
               Eigen::Vector3d& dir) {
  if (c.ortho) {
    org = cam.eye + c.r * (nx * c.half_w) + c.u * (ny * c.half_h);
    dir = c.f;
  } else {
    org = cam.eye;
    dir = c.f + c.r * (nx * c.tan_half * c.aspect) + c.u * (ny * c.tan_half);
  }
}

bool project(const Camera& cam, const CameraFrame& c, const Eigen::Vector3d& p, Eigen::Vector2d& px,
             double& depth) {
  const Eigen::Vector3d d = p - cam.eye;
  depth = d.dot(c.f);
  double sx, sy;
  if (c.ortho) {
    sx = d.dot(c.r) / c.half_w;
    sy = d.dot(c.u) / c.half_h;
  } else {
    if (!(depth > 1e-9)) return false;
    sx = d.dot(c.r) / (depth * c.tan_half * c.aspect);
    sy = d.dot(c.u) / (depth * c.tan_half);
  }
  px = Eigen::Vector2d((sx + 1) * 0.5 * cam.width, (1 - sy) * 0.5 * cam.height);
  return std::isfinite(px.x()) && std::isfinite(px.y());
}

void embreeErrorHandler(void* user, RTCError code, const char* str) {
  auto* last = static_cast<std::string*>(user);
  *last = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (str ? str : "");
}

// Two Embree scenes over one device: opaque items (hits, shadows) and
// translucent ones (composited in front of the opaque hit, no shadows).
struct RayWorld {
  RTCDevice device = nullptr;
  RTCScene opaque = nullptr;
  RTCScene clear = nullptr;
  std::vector<int> item_of_opaque, item_of_clear;  // geometry id -> item
  std::string last_error;
  double scale = 1;  // scene size, for ray offsets

  RayWorld() = default;
  RayWorld(const RayWorld&) = delete;
  RayWorld& operator=(const RayWorld&) = delete;
  ~RayWorld() {
    if (opaque) rtcReleaseScene(opaque);
    if (clear) rtcReleaseScene(clear);
    if (device) rtcReleaseDevice(device);
  }
};

void buildWorld(const RenderScene& rs, RayWorld& w) {
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < rs.items.size(); ++i) {
    const RenderItem& item = rs.items[i];
    if (!item.mesh) continue;
    const TriangleMesh& m = *item.mesh;
    const int nv = static_cast<int>(m.vertices.size());
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
      if (!m.vertices[v].allFinite()) {
        throw InputError("", "vertex " + std::to_string(v) + " is not finite", -1,
                         "render item " + std::to_string(i) + " (" + item.label + ")");
      }
    }
    for (std::size_t f = 0; f < m.triangles.size(); ++f) {
      for (int v : m.triangles[f]) {
        if (v < 0 || v >= nv) {
          throw InputError("", "vertex index " + std::to_string(v) + " out of range", -1,
                           "render item " + std::to_string(i) + " face " + std::to_string(f));
        }
      }
    }
    if (!item.X_WM.matrix().allFinite()) {
      throw InputError("", "pose is not finite", -1, "render item " + std::to_string(i));
    }
  }

  w.device = rtcNewDevice(nullptr);
  if (!w.device) throw std::runtime_error("renderScene: rtcNewDevice failed");
  rtcSetDeviceErrorFunction(w.device, embreeErrorHandler, &w.last_error);
  w.opaque = rtcNewScene(w.device);
  w.clear = rtcNewScene(w.device);
  for (std::size_t i = 0; i < rs.items.size(); ++i) {
    const RenderItem& item = rs.items[i];
    if (!item.mesh || item.mesh->empty() || !(item.opacity > 0)) continue;
    const TriangleMesh& m = *item.mesh;
    const bool opaque = item.opacity >= 1.0f;
    RTCGeometry geom = rtcNewGeometry(w.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices.size()));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), m.triangles.size()));
    if (!vb || !ib) {
      rtcReleaseGeometry(geom);
      throw std::runtime_error("renderScene: allocating geometry buffers failed: " + w.last_error);
    }
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
      const Eigen::Vector3d p = item.X_WM * m.vertices[v];
      box.extend(p);
      for (int k = 0; k < 3; ++k) vb[3 * v + k] = static_cast<float>(p[k]);
    }
    for (std::size_t f = 0; f < m.triangles.size(); ++f) {
      for (int k = 0; k < 3; ++k) ib[3 * f + k] = static_cast<unsigned>(m.triangles[f][k]);
    }
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(opaque ? w.opaque : w.clear, geom);
    rtcReleaseGeometry(geom);
    std::vector<int>& map = opaque ? w.item_of_opaque : w.item_of_clear;
    if (id >= map.size()) map.resize(id + 1, -1);
    map[id] = static_cast<int>(i);
  }
  rtcCommitScene(w.opaque);
  rtcCommitScene(w.clear);
  if (rtcGetDeviceError(w.device) != RTC_ERROR_NONE) {
    throw std::runtime_error("renderScene: building the ray scene failed: " + w.last_error);
  }
  if (!box.isEmpty()) w.scale = std::max(1e-3, box.diagonal().norm());
}

void initRayHit(RTCRayHit& rh, const Eigen::Vector3d& o, const Eigen::Vector3d& d, float tnear,
                float tfar) {
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = tnear;
  rh.ray.tfar = tfar;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// One sample of the hi-resolution buffer.
struct Sample {
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();  // opaque surface or background
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // facing the camera
  Eigen::Vector3f over = Eigen::Vector3f::Zero();    // translucent layers, premultiplied
  float transmit = 1.0f;                             // what the layers let through
  float depth = kInfF;
  int item = -1;
};

Eigen::Vector3f shade(const Colour& albedo, const Eigen::Vector3f& n, const Eigen::Vector3f& L,
                      const Eigen::Vector3f& view, float ambient, bool lit) {
  const float key = std::max(0.0f, n.dot(L)) * (lit ? 1.0f : 0.3f);
  const float fill = std::max(0.0f, n.dot(view));
  const float d = 0.75f * key + 0.25f * fill;
  return albedo * (ambient + (1.0f - ambient) * d);
}

Rgb8 blend(Rgb8 dst, const Colour& src, float alpha) {
  alpha = std::clamp(alpha, 0.0f, 1.0f);
  auto mix = [alpha](std::uint8_t d, float s) {
    const float v = (1 - alpha) * d + alpha * 255.0f * std::clamp(s, 0.0f, 1.0f);
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f)));
  };
  return {mix(dst.r, src.x()), mix(dst.g, src.y()), mix(dst.b, src.z())};
}

void blendPixel(Image& img, int x, int y, const Colour& c, float alpha) {
  if (!img.contains(x, y) || alpha <= 0) return;
  img.set(x, y, blend(img.at(x, y), c, alpha));
}

// Depth of the nearest opaque surface per output pixel, for depth-tested marks.
struct DepthBuffer {
  int width = 0, height = 0;
  std::vector<float> z;
  float at(int x, int y) const { return z[static_cast<std::size_t>(y) * width + x]; }
};

// A pixel coordinate as an int; points projected far outside the image (near
// the eye plane) are clamped so that the conversion is defined.
int toPixel(double v) { return static_cast<int>(std::clamp(v, -1e7, 1e7)); }

bool visibleAt(const DepthBuffer& db, int x, int y, double depth) {
  const float zb = db.at(x, y);
  if (!std::isfinite(zb)) return true;
  return depth <= zb + 0.01 * std::abs(zb) + 0.004;
}

// Antialiased thick segment; depth is interpolated in screen space (1/z for
// perspective).
void drawSegment(Image& img, const DepthBuffer* db, const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b, double za, double zb, bool perspective, const Colour& c,
                 float width) {
  const double hw = 0.5 * std::max(0.5f, width);
  const int x0 = toPixel(std::floor(std::min(a.x(), b.x()) - hw - 1));
  const int x1 = toPixel(std::ceil(std::max(a.x(), b.x()) + hw + 1));
  const int y0 = toPixel(std::floor(std::min(a.y(), b.y()) - hw - 1));
  const int y1 = toPixel(std::ceil(std::max(a.y(), b.y()) + hw + 1));
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  for (int y = std::max(0, y0); y <= std::min(img.height - 1, y1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(img.width - 1, x1); ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double dist = (p - (a + s * ab)).norm();
      const double cover = std::clamp(hw + 0.5 - dist, 0.0, 1.0);
      if (cover <= 0) continue;
      if (db) {
        const double z = perspective ? 1.0 / ((1 - s) / za + s / zb) : (1 - s) * za + s * zb;
        if (!visibleAt(*db, x, y, z)) continue;
      }
      blendPixel(img, x, y, c, static_cast<float>(cover));
    }
  }
}

void drawLine(Image& img, const DepthBuffer& db, const Camera& cam, const CameraFrame& cf,
              const OverlayLine& line) {
  Eigen::Vector3d a = line.a, b = line.b;
  if (!cf.ortho) {
    // Clip to a near plane in front of the eye.
    const double near = 1e-3;
    const double da = (a - cam.eye).dot(cf.f), dbz = (b - cam.eye).dot(cf.f);
    if (da < near && dbz < near) return;
    if (da < near) a = a + (b - a) * ((near - da) / (dbz - da));
    if (dbz < near) b = b + (a - b) * ((near - dbz) / (da - dbz));
  }
  Eigen::Vector2d pa, pb;
  double za, zb;
  if (!project(cam, cf, a, pa, za) || !project(cam, cf, b, pb, zb)) return;
  drawSegment(img, line.depth_test ? &db : nullptr, pa, pb, za, zb, !cf.ortho, line.colour,
              line.width_px);
}

void drawPoint(Image& img, const DepthBuffer& db, const Camera& cam, const CameraFrame& cf,
               const OverlayPoint& pt) {
  Eigen::Vector2d p;
  double z;
  if (!project(cam, cf, pt.p, p, z)) return;
  const double r = std::max(0.5f, pt.radius_px);
  const Colour rim = pt.colour * 0.35f;
  if (p.x() < -r - 2 || p.y() < -r - 2 || p.x() > img.width + r + 2 || p.y() > img.height + r + 2)
    return;
  for (int y = toPixel(p.y() - r - 2); y <= toPixel(p.y() + r + 2); ++y) {
    for (int x = toPixel(p.x() - r - 2); x <= toPixel(p.x() + r + 2); ++x) {
      if (!img.contains(x, y)) continue;
      if (pt.depth_test && !visibleAt(db, x, y, z)) continue;
      const double d = (Eigen::Vector2d(x + 0.5, y + 0.5) - p).norm();
      const double outer = std::clamp(r + 0.5 - d, 0.0, 1.0);
      if (outer <= 0) continue;
      const double inner = std::clamp(r - 0.5 - d, 0.0, 1.0);
      blendPixel(img, x, y, rim, static_cast<float>(outer));
      blendPixel(img, x, y, pt.colour, static_cast<float>(inner));
    }
  }
}

void fillRect(Image& img, int x0, int y0, int x1, int y1, const Colour& c, float alpha) {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) blendPixel(img, x, y, c, alpha);
}

}  // namespace

// --- colours and images ------------------------------------------------------

Colour colourFromHex(const std::string& hex) {
  std::string h = hex;
  if (!h.empty() && h[0] == '#') h = h.substr(1);
  if (h.size() != 6 || h.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    throw std::invalid_argument("colour: expected #rrggbb, got '" + hex + "'");
  }
  const unsigned long v = std::stoul(h, nullptr, 16);
  return Colour(((v >> 16) & 0xff) / 255.0f, ((v >> 8) & 0xff) / 255.0f, (v & 0xff) / 255.0f);
}

Rgb8 toRgb8(const Colour& c) {
  auto q = [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return {q(c.x()), q(c.y()), q(c.z())};
}

std::string colourToHex(const Colour& c) {
  const Rgb8 p = toRgb8(c);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", p.r, p.g, p.b);
  return buf;
}

Image::Image(int w, int h, Rgb8 fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw std::invalid_argument("Image: negative size");
  rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

Rgb8 Image::at(int x, int y) const {
  if (!contains(x, y)) throw std::out_of_range("Image::at: pixel outside the image");
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::set(int x, int y, Rgb8 c) {
  if (!contains(x, y)) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  rgb[i] = c.r;
  rgb[i + 1] = c.g;
  rgb[i + 2] = c.b;
}

void drawText(Image& image, int x, int y, const std::string& text, Rgb8 colour, int scale) {
  scale = std::max(1, scale);
  int pen = x;
  for (unsigned char ch : text) {
    const int g = (ch >= 0x20 && ch <= 0x7e) ? ch - 0x20 : '?' - 0x20;
    for (int col = 0; col < 5; ++col) {
      const std::uint8_t bits = kFont5x7[g][col];
      for (int row = 0; row < kGlyphRows; ++row) {
        if (!(bits & (1u << row))) continue;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx)
            image.set(pen + col * scale + sx, y + row * scale + sy, colour);
      }
    }
    pen += kGlyphAdvance * scale;
  }
}

int textWidth(const std::string& text, int scale) {
  return static_cast<int>(text.size()) * kGlyphAdvance * std::max(1, scale);
}

// --- cameras -----------------------------------------------------------------

Camera framingCamera(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& view_dir, int width,
                     int height, double fov_y_deg, double margin) {
  if (box.isEmpty()) throw std::invalid_argument("framingCamera: empty box");
  if (!(view_dir.norm() > 0) || !view_dir.allFinite()) {
    throw std::invalid_argument("framingCamera: zero view direction");
  }
  if (width <= 0 || height <= 0) throw std::invalid_argument("framingCamera: bad image size");
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.fov_y_deg = fov_y_deg;
  cam.up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d f = view_dir.normalized();
  cam.target = box.center();
  cam.eye = cam.target - f;
  const CameraFrame cf = cameraFrame(cam);
  const double tan_y = cf.tan_half * (1 - margin);
  const double tan_x = cf.tan_half * cf.aspect * (1 - margin);
  // Fit the eight corners tightly rather than the bounding sphere: centre the
  // box's angular extent across the view, then back off until every corner is
  // inside the (margin-reduced) frustum. Two rounds settle the centring.
  auto corner = [&box](int c) {
    return box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
  };
  auto fitDistance = [&](const Eigen::Vector3d& target) {
    double dist = 1e-3;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d d = corner(c) - target;
      const double along = d.dot(cf.f);
      dist = std::max(dist, std::abs(d.dot(cf.r)) / tan_x - along);
      dist = std::max(dist, std::abs(d.dot(cf.u)) / tan_y - along);
    }
    return dist;
  };
  Eigen::Vector3d target = box.center();
  double dist = fitDistance(target);
  for (int round = 0; round < 2; ++round) {
    double lo_r = 1e300, hi_r = -1e300, lo_u = 1e300, hi_u = -1e300;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d d = corner(c) - target;
      const double depth = dist + d.dot(cf.f);
      lo_r = std::min(lo_r, d.dot(cf.r) / depth);
      hi_r = std::max(hi_r, d.dot(cf.r) / depth);
      lo_u = std::min(lo_u, d.dot(cf.u) / depth);
      hi_u = std::max(hi_u, d.dot(cf.u) / depth);
    }
    target += cf.r * (0.5 * (lo_r + hi_r) * dist) + cf.u * (0.5 * (lo_u + hi_u) * dist);
    dist = fitDistance(target);
  }
  cam.target = target;
  cam.eye = target - f * dist;
  return cam;
}

Eigen::Vector3d defaultViewDirection() { return Eigen::Vector3d(-0.55, 1.0, -0.85).normalized(); }

Camera topDownCamera(const Eigen::AlignedBox3d& box, int width, int height, double margin) {
  if (box.isEmpty()) throw std::invalid_argument("topDownCamera: empty box");
  if (width <= 0 || height <= 0) throw std::invalid_argument("topDownCamera: bad image size");
  Camera cam;
  cam.projection = Camera::Projection::Orthographic;
  cam.width = width;
  cam.height = height;
  const Eigen::Vector3d c = box.center();
  const Eigen::Vector3d size = box.sizes();
  cam.target = c;
  cam.eye = c + Eigen::Vector3d(0, 0, 0.5 * size.z() + 1.0 + size.head<2>().norm());
  cam.up = Eigen::Vector3d::UnitY();
  const double aspect = static_cast<double>(width) / height;
  cam.ortho_height = std::max(1e-3, std::max(size.y(), size.x() / aspect)) * (1 + 2 * margin);
  return cam;
}

bool projectPoint(const Camera& camera, const Eigen::Vector3d& p_W, Eigen::Vector2d* pixel,
                  double* depth) {
  const CameraFrame cf = cameraFrame(camera);
  Eigen::Vector2d px;
  double z;
  const bool ok = project(camera, cf, p_W, px, z);
  if (pixel) *pixel = px;
  if (depth) *depth = z;
  return ok;
}

// --- labels ------------------------------------------------------------------

namespace {

// Does segment a-b cross (or touch) the rectangle?
bool segmentHitsRect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const PixelRect& r) {
  // Liang-Barsky clipping against [x0, x1] x [y0, y1].
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - r.x0, r.x1 - a.x(), a.y() - r.y0, r.y1 - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0)
        t0 = std::max(t0, t);
      else
        t1 = std::min(t1, t);
      if (t0 > t1) return false;
    }
  }
  return true;
}

PixelRect grown(const PixelRect& r, int by) { return {r.x0 - by, r.y0 - by, r.x1 + by, r.y1 + by}; }

// A shorter form of a label that did not fit: its first half (at least
// three characters) and a full stop; empty when there is nothing to shorten.
std::string abbreviation(const std::string& text) {
  if (text.size() <= 4) return {};
  return text.substr(0, std::max<std::size_t>(3, text.size() / 2)) + ".";
}

}  // namespace

std::vector<PlacedLabel> placeLabels(const std::vector<LabelRequest>& requests, int width,
                                     int height, int text_scale,
                                     const std::vector<PixelRect>& keep_clear) {
  const int ts = std::max(1, text_scale);
  const int pad = ts;               // box padding around the text
  const int gap = std::max(1, ts);  // free pixels between two boxes
  // A small square around every anchor: no label hides what another names.
  // Anchors closer than two label heights to another are crowded: no box
  // comes near them (a wider square), so that their leaders, radiating from
  // the cluster, have room to pass between the boxes.
  const int label_h = 8 * ts + 2 * pad;
  const int crowd_r = label_h;  // half-size of a crowded anchor's free square
  std::vector<PixelRect> anchors;
  std::vector<char> crowded(requests.size(), 0);
  for (std::size_t i = 0; i < requests.size(); ++i) {
    for (std::size_t j = 0; j < requests.size() && !crowded[i]; ++j) {
      crowded[i] = j != i && (requests[i].anchor - requests[j].anchor).norm() < 2.0 * label_h;
    }
    const int x = toPixel(requests[i].anchor.x()), y = toPixel(requests[i].anchor.y());
    const int r = crowded[i] ? crowd_r : ts;
    anchors.push_back({x - r, y - r, x + r + 1, y + r + 1});
  }
  struct Leader {
    Eigen::Vector2d a, b;
  };
  std::vector<PlacedLabel> placed;
  std::vector<Leader> leaders;
  // Directions around the anchor: up first (labels sit above their object),
  // then the diagonals above, the sides, below; the eight in between for
  // the outer rings.
  std::vector<Eigen::Vector2d> dirs8, dirs16;
  for (const auto& d : {Eigen::Vector2d(0, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(-1, -1),
                        Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 1),
                        Eigen::Vector2d(-1, 1), Eigen::Vector2d(0, 1)}) {
    dirs8.push_back(d.normalized());
  }
  dirs16 = dirs8;
  for (int k = 0; k < 8; ++k) {
    const double a = (k + 0.5) * M_PI / 4;
    dirs16.emplace_back(std::cos(a), std::sin(a));
  }
  const int radii[] = {3, 8, 14, 22, 32, 46, 64, 90, 125};

  for (std::size_t ri = 0; ri < requests.size(); ++ri) {
    const LabelRequest& req = requests[ri];
    const Eigen::Vector2d a = req.anchor;
    if (!(a.x() >= 0 && a.y() >= 0 && a.x() < width && a.y() < height)) continue;
    auto fits = [&](const PixelRect& box, bool leader, const Eigen::Vector2d& end) {
      if (!box.inside(width, height)) return false;
      for (const PixelRect& k : keep_clear)
        if (box.overlaps(k)) return false;
      for (const PlacedLabel& p : placed)
        if (grown(box, gap).overlaps(p.box)) return false;
      for (std::size_t j = 0; j < anchors.size(); ++j)
        if ((j != ri || crowded[j]) && box.overlaps(anchors[j])) return false;
      for (const Leader& l : leaders)
        if (segmentHitsRect(l.a, l.b, box)) return false;
      if (leader) {
        for (const PlacedLabel& p : placed)
          if (segmentHitsRect(a, end, p.box)) return false;
        for (const PixelRect& k : keep_clear)
          if (segmentHitsRect(a, end, k)) return false;
      }
      return true;
    };
    bool done = false;
    for (const std::string& text : {req.text, abbreviation(req.text)}) {
      if (text.empty() || done) continue;
      const int w = textWidth(text, ts) - ts + 2 * pad;  // the last glyph's spacing is not ink
      const int h = 8 * ts + 2 * pad;
      const Eigen::Vector2d half(0.5 * w, 0.5 * h);
      std::vector<Eigen::Vector2d> centres;
      auto ring = [&](int i) {
        const double r = radii[i] * ts;
        for (const Eigen::Vector2d& d : i < 3 ? dirs8 : dirs16) {
          // The box sits just beyond distance r from the anchor along d.
          const double m = std::max(std::abs(d.x()), std::abs(d.y()));
          centres.push_back(a + d * r +
                            Eigen::Vector2d(half.x() * d.x() / m, half.y() * d.y() / m));
        }
      };
      // Columns of boxes right and left of the anchor, stacked up and down
      // from its height: the leaders of a cluster fan out between the
      // cluster and the columns, where no box stands.
      auto columns = [&]() {
        const int rows = height / (h + gap) + 1;
        for (int k = 0; k <= rows; ++k) {
          for (int sign : {1, -1}) {
            if (k == 0 && sign < 0) continue;
            for (double dx : {crowd_r + 4.0 * ts, crowd_r + 40.0 * ts}) {
              for (int side : {1, -1}) {
                centres.emplace_back(a.x() + side * (dx + half.x()), a.y() + sign * k * (h + gap));
              }
            }
          }
        }
      };
      if (!crowded[ri]) {
        // At the anchor (texts) or just above it (labels of items), then close around it.
        centres.push_back(req.centred ? a : Eigen::Vector2d(a.x(), a.y() - 2 * ts - half.y()));
        for (int i = 0; i < 3; ++i) ring(i);
      }
      columns();
      for (int i = 3; i < static_cast<int>(std::size(radii)); ++i) ring(i);
      for (const Eigen::Vector2d& c : centres) {
        PixelRect box;
        box.x0 = toPixel(std::lround(c.x() - half.x()));
        box.y0 = toPixel(std::lround(c.y() - half.y()));
        // Pushed back inside the picture rather than given up.
        box.x0 = std::clamp(box.x0, 0, std::max(0, width - w));
        box.y0 = std::clamp(box.y0, 0, std::max(0, height - h));
        box.x1 = box.x0 + w;
        box.y1 = box.y0 + h;
        const Eigen::Vector2d end(std::clamp(a.x(), double(box.x0), double(box.x1)),
                                  std::clamp(a.y(), double(box.y0), double(box.y1)));
        const bool leader = (end - a).norm() > 4.0 * ts;
        if (!fits(box, leader, end)) continue;
        PlacedLabel p;
        p.request = static_cast<int>(ri);
        p.text = text;
        p.box = box;
        p.text_x = box.x0 + pad;
        p.text_y = box.y0 + pad;
        p.leader = leader;
        p.leader_end = end;
        placed.push_back(p);
        if (leader) leaders.push_back({a, end});
        done = true;
        break;
      }
    }
  }
  return placed;
}

// --- rendering ---------------------------------------------------------------

Image renderScene(const RenderScene& scene, const Camera& camera, const RenderOptions& options,
                  RenderReport* report) {
  const CameraFrame cf = cameraFrame(camera);
  if (options.supersample < 1 || options.supersample > 4) {
    throw std::invalid_argument("renderScene: supersample must be 1..4");
  }
  RayWorld world;
  buildWorld(scene, world);
  const bool any_clear = !world.item_of_clear.empty();

  const int W = camera.width, H = camera.height;
  Eigen::Vector3d L = options.light_dir_W;
  if (!(L.norm() > 0) || !L.allFinite()) {
    L = Eigen::Vector3d::UnitZ() * 1.0 - cf.f * 0.5 - cf.r * 0.35;
  }
  const Eigen::Vector3f Lf = L.normalized().cast<float>();
  const Colour bg = options.background;
  const float eps = static_cast<float>(1e-5 * world.scale);

  // One camera ray: the opaque surface shaded (with its shadow ray) or the
  // background, and the translucent layers in front of it, front to back.
  auto trace = [&](double px, double py) {
    Sample s;
    const double nx = px / W * 2 - 1;
    const double ny = 1 - py / H * 2;
    Eigen::Vector3d org, dir;
    cameraRay(camera, cf, nx, ny, org, dir);
    const Eigen::Vector3f view = (-dir.normalized()).cast<float>();
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    initRayHit(rh, org, dir, 0.0f, kInfF);
    rtcIntersect1(world.opaque, &ctx, &rh);
    float t_opaque = kInfF;
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      t_opaque = rh.ray.tfar;
      const int item = world.item_of_opaque[rh.hit.geomID];
      Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
      n = n.norm() > 0 ? n.normalized() : Eigen::Vector3f(view);
      if (n.dot(view) < 0) n = -n;
      bool lit = true;
      if (options.shadows && n.dot(Lf) > 0) {
        const Eigen::Vector3d p = org + dir * static_cast<double>(t_opaque);
        const Eigen::Vector3d o = p + n.cast<double>() * static_cast<double>(eps) * 4;
        RTCRayHit sh;
        initRayHit(sh, o, Lf.cast<double>(), eps, kInfF);
        RTCIntersectContext sctx;
        rtcInitIntersectContext(&sctx);
        rtcOccluded1(world.opaque, &sctx, &sh.ray);
        lit = !(sh.ray.tfar < 0);
      }
      s.colour = shade(scene.items[item].colour, n, Lf, view, options.ambient, lit);
      s.normal = n;
      s.depth = t_opaque;
      s.item = item;
    } else {
      s.colour = bg;
    }
    float tnear = 0.0f;
    for (int layer = 0; any_clear && layer < 8 && s.transmit > 0.02f; ++layer) {
      RTCIntersectContext tctx;
      rtcInitIntersectContext(&tctx);
      RTCRayHit th;
      initRayHit(th, org, dir, tnear, t_opaque);
      rtcIntersect1(world.clear, &tctx, &th);
      if (th.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
      const RenderItem& it = scene.items[world.item_of_clear[th.hit.geomID]];
      Eigen::Vector3f n(th.hit.Ng_x, th.hit.Ng_y, th.hit.Ng_z);
      n = n.norm() > 0 ? n.normalized() : Eigen::Vector3f(view);
      if (n.dot(view) < 0) n = -n;
      const Eigen::Vector3f c =
          shade(it.colour, n, Lf, view, std::max(0.6f, options.ambient), true);
      s.over += s.transmit * it.opacity * c;
      s.transmit *= 1.0f - it.opacity;
      tnear = th.ray.tfar + eps * 10;
    }
    return s;
  };

  // Pass 1: one ray through each pixel centre.
  std::vector<Sample> buf(static_cast<std::size_t>(W) * H);
  tbb::parallel_for(tbb::blocked_range<int>(0, H), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < W; ++x)
        buf[static_cast<std::size_t>(y) * W + x] = trace(x + 0.5, y + 0.5);
  });

  // Outlines: silhouettes on the nearer side of an item boundary, creases
  // where the face normal turns sharply within one item. Pixels on either
  // kind of edge (or next to a translucent layer's edge) are supersampled.
  std::vector<float> darken(buf.size(), 1.0f);
  std::vector<char> refine(buf.size(), 0);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * W + x;
      const Sample& s = buf[i];
      float d = 1.0f;
      const int nbr[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
      for (const auto& q : nbr) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= W || q[1] >= H) continue;
        const Sample& o = buf[static_cast<std::size_t>(q[1]) * W + q[0]];
        if (o.item != s.item) {
          refine[i] = 1;
          if (s.item >= 0 && (o.item < 0 || o.depth >= s.depth)) d = std::min(d, 0.45f);
        } else if (s.item >= 0 && s.normal.dot(o.normal) < 0.9f) {
          refine[i] = 1;
          d = std::min(d, 0.72f);
        } else if (std::abs(o.transmit - s.transmit) > 0.01f ||
                   (o.colour - s.colour).cwiseAbs().maxCoeff() > 0.08f) {
          // A translucent layer's edge, or a shadow's.
          refine[i] = 1;
        }
      }
      if (options.outlines) darken[i] = d;
    }
  }

  // Pass 2: supersample the edge pixels; everything else keeps its one ray.
  Image img(W, H);
  DepthBuffer db;
  db.width = W;
  db.height = H;
  db.z.assign(buf.size(), kInfF);
  const int ss = options.supersample;
  tbb::parallel_for(tbb::blocked_range<int>(0, H), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      for (int x = 0; x < W; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * W + x;
        const Sample& c = buf[i];
        Eigen::Vector3f acc = c.over + c.transmit * c.colour;
        float zmin = c.depth;
        if (ss > 1 && refine[i]) {
          acc = Eigen::Vector3f::Zero();
          for (int sy = 0; sy < ss; ++sy) {
            for (int sx = 0; sx < ss; ++sx) {
              const Sample s = trace(x + (sx + 0.5) / ss, y + (sy + 0.5) / ss);
              acc += s.over + s.transmit * s.colour;
              zmin = std::min(zmin, s.depth);
            }
          }
          acc /= static_cast<float>(ss * ss);
        }
        // Translucent layers do not hide marks: only opaque depth counts.
        img.set(x, y, toRgb8(acc * darken[i]));
        db.z[i] = zmin;
      }
    }
  });
  // The depth buffer holds view depth: t along a direction whose forward
  // component is 1 (perspective), or along the unit forward (orthographic,
  // measured from the eye plane), matching project().

  for (const OverlayLine& l : scene.lines) drawLine(img, db, camera, cf, l);
  for (const OverlayPoint& p : scene.points) drawPoint(img, db, camera, cf, p);

  const int ts = std::max(1, options.text_scale);
  const int lh = 10 * ts;
  const bool panel = options.text_panel && (!scene.caption.empty() || !scene.legend.empty());
  // The caption (top left) and legend (bottom left) boxes over the picture:
  // labels keep clear of them.
  PixelRect caption_box, legend_box;
  std::vector<PixelRect> keep_clear;
  if (!panel && !scene.caption.empty()) {
    int w = 0;
    for (const auto& line : scene.caption) w = std::max(w, textWidth(line, ts));
    caption_box = {4, 4, 4 + w + 8 * ts, 4 + static_cast<int>(scene.caption.size()) * lh + 4 * ts};
    keep_clear.push_back(caption_box);
  }
  if (!panel && !scene.legend.empty()) {
    int w = 0;
    for (const auto& e : scene.legend) w = std::max(w, textWidth(e.second, ts));
    const int n = static_cast<int>(scene.legend.size());
    legend_box = {4, camera.height - 4 - n * lh - 4 * ts, 4 + w + 20 * ts, camera.height - 4};
    keep_clear.push_back(legend_box);
  }

  // Item labels (anchored at the top centre of the item's bounds) and
  // overlay texts, by priority, placed so that none overlaps another.
  struct Source {
    int priority, source;
    LabelRequest request;
    Colour colour;
    bool highlight = false;
    Colour fill = Colour(1, 1, 1);
  };
  std::vector<Source> sources;
  int unprojected = 0;
  for (std::size_t i = 0; i < scene.items.size(); ++i) {
    const RenderItem& item = scene.items[i];
    if (item.label.empty() || !item.mesh || item.mesh->empty()) continue;
    Eigen::AlignedBox3d b;
    for (const auto& v : item.mesh->vertices) b.extend(item.X_WM * v);
    const Eigen::Vector3d top(b.center().x(), b.center().y(), b.max().z());
    Eigen::Vector2d px;
    double z;
    if (!project(camera, cf, top, px, z)) {
      ++unprojected;
      continue;
    }
    sources.push_back({item.label_priority,
                       static_cast<int>(i),
                       {px, item.label, false},
                       item.colour * 0.55f,
                       item.label_highlight,
                       item.colour});
  }
  for (std::size_t k = 0; k < scene.texts.size(); ++k) {
    const OverlayText& t = scene.texts[k];
    Eigen::Vector2d px;
    double z;
    if (t.text.empty()) continue;
    if (!project(camera, cf, t.p, px, z)) {
      ++unprojected;
      continue;
    }
    sources.push_back({t.priority, -1 - static_cast<int>(k), {px, t.text, true}, t.colour});
  }
  std::stable_sort(sources.begin(), sources.end(),
                   [](const Source& a, const Source& b) { return a.priority > b.priority; });
  std::vector<LabelRequest> requests;
  for (const Source& s : sources) requests.push_back(s.request);
  const std::vector<PlacedLabel> placed = placeLabels(requests, W, H, ts, keep_clear);
  for (const PlacedLabel& l : placed) {
    const Source& s = sources[l.request];
    const Colour ink = s.colour;
    if (l.leader) {
      drawSegment(img, nullptr, s.request.anchor, l.leader_end, 1, 1, false, Colour(1, 1, 1), 3.0f);
      drawSegment(img, nullptr, s.request.anchor, l.leader_end, 1, 1, false, ink, 1.2f);
      for (int y = toPixel(s.request.anchor.y()) - 1; y <= toPixel(s.request.anchor.y()) + 1; ++y)
        for (int x = toPixel(s.request.anchor.x()) - 1; x <= toPixel(s.request.anchor.x()) + 1; ++x)
          blendPixel(img, x, y, ink, 1.0f);
    }
    if (s.highlight) {
      // Text in white or near black, whichever reads better on the colour.
      const float luma = 0.299f * s.fill.x() + 0.587f * s.fill.y() + 0.114f * s.fill.z();
      fillRect(img, l.box.x0, l.box.y0, l.box.x1, l.box.y1, s.fill, 1.0f);
      drawText(img, l.text_x, l.text_y, l.text,
               luma > 0.55f ? Rgb8{20, 20, 25} : Rgb8{255, 255, 255}, ts);
    } else {
      fillRect(img, l.box.x0, l.box.y0, l.box.x1, l.box.y1, Colour(1, 1, 1), 0.78f);
      drawText(img, l.text_x, l.text_y, l.text, toRgb8(ink), ts);
    }
  }
  if (report) {
    report->labels = placed;
    report->label_source.clear();
    report->labels_abbreviated = 0;
    for (const PlacedLabel& l : placed) {
      report->label_source.push_back(sources[l.request].source);
      report->labels_abbreviated += l.text != sources[l.request].request.text;
    }
    report->labels_dropped = unprojected + static_cast<int>(sources.size() - placed.size());
    report->keep_clear = keep_clear;
    report->item_at.clear();
    if (options.item_ids) {
      report->item_at.reserve(buf.size());
      for (const Sample& s : buf) report->item_at.push_back(s.item);
    }
  }

  if (panel) {
    // Caption lines, then the legend in as many columns as fit, on a white
    // band below the picture.
    int colw = 0;
    for (const auto& e : scene.legend)
      colw = std::max(colw, 14 * ts + textWidth(e.second, ts) + 12 * ts);
    const int cols = std::max(1, colw > 0 ? (camera.width - 8) / colw : 1);
    const int legend_rows = (static_cast<int>(scene.legend.size()) + cols - 1) / cols;
    const int rows = static_cast<int>(scene.caption.size()) + legend_rows;
    Image out(camera.width, camera.height + rows * lh + 6 * ts, Rgb8{255, 255, 255});
    std::copy(img.rgb.begin(), img.rgb.end(), out.rgb.begin());
    int y = camera.height + 3 * ts;
    for (const auto& line : scene.caption) {
      drawText(out, 4 + 2 * ts, y, line, Rgb8{20, 20, 25}, ts);
      y += lh;
    }
    for (std::size_t i = 0; i < scene.legend.size(); ++i) {
      const int cx = 4 + static_cast<int>(i % cols) * colw;
      const int cy = y + static_cast<int>(i / cols) * lh;
      fillRect(out, cx + 2 * ts, cy, cx + 10 * ts, cy + 7 * ts, scene.legend[i].first, 1.0f);
      drawText(out, cx + 13 * ts, cy, scene.legend[i].second, Rgb8{20, 20, 25}, ts);
    }
    img = std::move(out);
  } else {
    if (!scene.caption.empty()) {
      fillRect(img, caption_box.x0, caption_box.y0, caption_box.x1, caption_box.y1, Colour(1, 1, 1),
               0.8f);
      for (std::size_t i = 0; i < scene.caption.size(); ++i) {
        drawText(img, 4 + 4 * ts, 4 + 3 * ts + static_cast<int>(i) * lh, scene.caption[i],
                 Rgb8{20, 20, 25}, ts);
      }
    }
    if (!scene.legend.empty()) {
      fillRect(img, legend_box.x0, legend_box.y0, legend_box.x1, legend_box.y1, Colour(1, 1, 1),
               0.8f);
      for (int i = 0; i < static_cast<int>(scene.legend.size()); ++i) {
        const int y = legend_box.y0 + 2 * ts + i * lh;
        fillRect(img, 4 + 3 * ts, y, 4 + 11 * ts, y + 7 * ts, scene.legend[i].first, 1.0f);
        drawText(img, 4 + 14 * ts, y, scene.legend[i].second, Rgb8{20, 20, 25}, ts);
      }
    }
  }
  return img;
}

// --- PNG ---------------------------------------------------------------------
// libpng's simplified API (1.6): no setjmp in our code.

std::string encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("encodePng: image has no pixels or a wrong buffer size");
  }
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.rgb.data(), 0, nullptr)) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw std::runtime_error("encodePng: " + msg);
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.rgb.data(), 0, nullptr)) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw std::runtime_error("encodePng: " + msg);
  }
  out.resize(size);
  return out;
}

void writePng(const std::filesystem::path& path, const Image& image) {
  writeFileAtomically(path, encodePng(image));
}

Image decodePng(const std::string& bytes, const std::string& source) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw InputError(source, "not a readable PNG: " + msg);
  }
  png.format = PNG_FORMAT_RGB;
  Image img(static_cast<int>(png.width), static_cast<int>(png.height));
  png_color white{255, 255, 255};
  if (!png_image_finish_read(&png, &white, img.rgb.data(), 0, nullptr)) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw InputError(source, "PNG decoding failed: " + msg);
  }
  return img;
}

Image readPng(const std::filesystem::path& path) {
  return decodePng(readInputFile(path, "PNG file"), path.string());
}

// --- scene helpers -----------------------------------------------------------

ScenePalette scenePalette(const Scene& scene) {
  // Tableau 10 without red and green (they mark blocked and clear).
  static const char* kMovable[] = {"#1f77b4", "#ff7f0e", "#9467bd", "#8c564b",
                                   "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  static const char* kStatic[] = {"#c9c1b3", "#aab4c0", "#b9ad9a", "#c4c8cc", "#a99f92"};
  static const char* kLink[] = {"#56677d", "#8393a8"};
  // Golds and ambers: every goal object reads as one, each its own shade so
  // that its goal-pose outline can be told from the others'.
  static const char* kGoal[] = {"#e8b10e", "#b8860b", "#f3d36b", "#8c6a08"};
  ScenePalette p;
  for (std::size_t i = 0; i < scene.statics.size(); ++i)
    p.statics.push_back(colourFromHex(kStatic[i % 5]));
  int k = 0;
  for (std::size_t i = 0; i < scene.movables.size(); ++i) {
    if (const int g = scene.goalOf(static_cast<int>(i)); g >= 0) {
      p.movables.push_back(colourFromHex(kGoal[g % 4]));
    } else {
      p.movables.push_back(colourFromHex(kMovable[k++ % 8]));
    }
  }
  const RobotModel& robot = scene.robot_model;
  for (int l = 0; l < robot.numLinks(); ++l) p.links.push_back(colourFromHex(kLink[l % 2]));
  return p;
}

std::vector<TriangleMesh> robotLinkMeshes(const RobotModel& robot) {
  std::vector<TriangleMesh> out(robot.numLinks());
  for (int l = 0; l < robot.numLinks(); ++l) {
    for (const Shape& s : robot.link(l).collision) out[l].append(s.toMesh());
  }
  return out;
}

std::vector<RenderItem> sceneItems(const Scene& scene, const std::vector<TriangleMesh>& link_meshes,
                                   const std::vector<Pose>& X_WO_movables, const Eigen::VectorXd& q,
                                   bool label_movables) {
  if (X_WO_movables.size() != scene.movables.size()) {
    throw std::invalid_argument("sceneItems: one pose per movable object expected");
  }
  const ScenePalette pal = scenePalette(scene);
  std::vector<RenderItem> items;
  for (std::size_t i = 0; i < scene.statics.size(); ++i) {
    RenderItem it;
    it.mesh = &scene.statics[i].mesh;
    it.X_WM = scene.statics[i].X_WO;
    it.colour = pal.statics[i];
    items.push_back(it);
  }
  for (std::size_t i = 0; i < scene.movables.size(); ++i) {
    RenderItem it;
    it.mesh = &scene.movables[i].mesh;
    it.X_WM = X_WO_movables[i];
    it.colour = pal.movables[i];
    if (label_movables) it.label = scene.movables[i].name;
    items.push_back(it);
  }
  std::vector<Pose> X_WL;
  scene.robot_model.forwardKinematics(q, X_WL);
  for (int l = 0; l < scene.robot_model.numLinks() && l < static_cast<int>(link_meshes.size());
       ++l) {
    if (link_meshes[l].empty()) continue;
    RenderItem it;
    it.mesh = &link_meshes[l];
    it.X_WM = X_WL[l];
    it.colour = pal.links[l];
    items.push_back(it);
  }
  return items;
}

}  // namespace rsc
