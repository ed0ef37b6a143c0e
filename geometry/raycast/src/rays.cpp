#include "rsc/raycast/rays.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "rsc/common/error.h"

namespace rsc {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();

// Grid of the cross-section: n columns across the width, m rows across the height.
struct BundleGrid {
  int n = 1;
  int m = 1;
};

void checkQuery(const ApproachQuery& q) {
  if (!(q.length > 0) || !std::isfinite(q.length)) {
    throw std::invalid_argument("approach query: length must be finite and > 0, got " +
                                std::to_string(q.length));
  }
  if (!(q.width >= 0) || !std::isfinite(q.width) || !(q.height >= 0) || !std::isfinite(q.height)) {
    throw std::invalid_argument("approach query: width and height must be finite and >= 0");
  }
  if (q.width > 0 && q.rays_across < 2) {
    throw std::invalid_argument("approach query: rays_across must be >= 2, got " +
                                std::to_string(q.rays_across));
  }
  if (q.height > 0 && q.rays_high != 0 && q.rays_high < 2) {
    throw std::invalid_argument("approach query: rays_high must be 0 (automatic) or >= 2, got " +
                                std::to_string(q.rays_high));
  }
  if (!q.X_WG.matrix().allFinite() || !q.width_axis_G.allFinite()) {
    throw std::invalid_argument("approach query: grasp pose and width axis must be finite");
  }
}

BundleGrid bundleGrid(const ApproachQuery& q) {
  BundleGrid g;
  if (q.width > 0) g.n = q.rays_across;
  if (q.height > 0) {
    if (q.rays_high >= 2) {
      g.m = q.rays_high;
    } else if (q.width > 0) {
      // Fewest rows whose spacing does not exceed the spacing across the width.
      const double s = q.width / (g.n - 1);
      g.m = std::max(2, static_cast<int>(std::ceil(q.height / s - 1e-9)) + 1);
    } else {
      g.m = std::max(2, q.rays_across);
    }
  }
  return g;
}

// Offset of grid index i of count k over [-half, half].
double gridCoord(int i, int k, double half) {
  return k == 1 ? 0.0 : -half + 2.0 * half * i / (k - 1);
}

void fillRay(RTCRay& r, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_near,
             double t_far) {
  r.org_x = static_cast<float>(o.x());
  r.org_y = static_cast<float>(o.y());
  r.org_z = static_cast<float>(o.z());
  r.dir_x = static_cast<float>(d.x());
  r.dir_y = static_cast<float>(d.y());
  r.dir_z = static_cast<float>(d.z());
  r.tnear = static_cast<float>(t_near);
  r.tfar = std::isinf(t_far) ? kInfF : static_cast<float>(t_far);
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}

Eigen::Vector3d unitDirection(const Eigen::Vector3d& dir, const char* what) {
  const double len = dir.norm();
  if (!(len > 0) || !std::isfinite(len)) {
    throw std::invalid_argument(std::string(what) + ": direction must be finite and nonzero");
  }
  return dir / len;
}

void embreeErrorHandler(void* user, RTCError code, const char* str) {
  auto* last = static_cast<std::string*>(user);
  *last = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (str ? str : "");
}

}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  int mesh_count = 0;
  // Embree geometry id -> mesh index.
  std::vector<int> mesh_of_geom;
  // Per geometry: +1/-1 for a closed mesh (its orientation: outward/inward), 0 for open.
  std::vector<int> closed_sign;
  // Per geometry: unit face normals, for the winding number.
  std::vector<std::vector<Eigen::Vector3f>> normals;
  // Bounds of the closed meshes: no point outside is inside one.
  Eigen::AlignedBox3d closed_bounds;
  std::string last_error;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void throwIfError(const char* stage) const {
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
      throw std::runtime_error(std::string("RayScene: ") + stage + " failed: " + last_error);
    }
  }
};

RayScene::RayScene(const std::vector<TriangleMesh>& meshes_in_world)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.mesh_count = static_cast<int>(meshes_in_world.size());
  // Validate before touching Embree so bad input never reaches it.
  for (std::size_t mi = 0; mi < meshes_in_world.size(); ++mi) {
    const TriangleMesh& mesh = meshes_in_world[mi];
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (!mesh.vertices[v].allFinite()) {
        throw InputError("", "vertex " + std::to_string(v) + " is not finite", -1,
                         "ray scene mesh " + std::to_string(mi));
      }
    }
    const int nv = static_cast<int>(mesh.vertices.size());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      for (int v : mesh.triangles[f]) {
        if (v < 0 || v >= nv) {
          throw InputError("", "vertex index " + std::to_string(v) + " out of range", -1,
                           "ray scene mesh " + std::to_string(mi) + " face " + std::to_string(f));
        }
      }
    }
  }

  s.device = rtcNewDevice(nullptr);
  if (!s.device) {
    throw std::runtime_error("RayScene: rtcNewDevice failed with error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))));
  }
  rtcSetDeviceErrorFunction(s.device, embreeErrorHandler, &s.last_error);
  s.scene = rtcNewScene(s.device);
  // Robust mode: no hit is lost on a shared edge, which the corridor's edge rays rely on.
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(s.scene, RTC_BUILD_QUALITY_HIGH);

  for (std::size_t mi = 0; mi < meshes_in_world.size(); ++mi) {
    const TriangleMesh& mesh = meshes_in_world[mi];
    if (mesh.triangles.empty()) continue;
    RTCGeometry geom = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                           mesh.vertices.size()));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    if (!vb || !ib) {
      rtcReleaseGeometry(geom);
      s.throwIfError("allocating geometry buffers");
      throw std::runtime_error("RayScene: allocating geometry buffers failed");
    }
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      for (int k = 0; k < 3; ++k) vb[3 * v + k] = static_cast<float>(mesh.vertices[v][k]);
    }
    std::vector<Eigen::Vector3f> normals(mesh.triangles.size());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const auto& t = mesh.triangles[f];
      for (int k = 0; k < 3; ++k) ib[3 * f + k] = static_cast<unsigned>(t[k]);
      const Eigen::Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                    .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      normals[f] =
          n.norm() > 0 ? Eigen::Vector3f(n.normalized().cast<float>()) : Eigen::Vector3f::Zero();
    }
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(s.scene, geom);
    rtcReleaseGeometry(geom);
    if (id >= s.mesh_of_geom.size()) {
      s.mesh_of_geom.resize(id + 1, -1);
      s.closed_sign.resize(id + 1, 0);
      s.normals.resize(id + 1);
    }
    s.mesh_of_geom[id] = static_cast<int>(mi);
    s.closed_sign[id] = mesh.isClosed() ? (mesh.signedVolume() < 0 ? -1 : 1) : 0;
    if (s.closed_sign[id] != 0) s.closed_bounds.extend(mesh.bounds());
    s.normals[id] = std::move(normals);
  }
  rtcCommitScene(s.scene);
  s.throwIfError("building the scene");
}

RayScene::~RayScene() = default;
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

int RayScene::meshCount() const { return impl_->mesh_count; }

RayHit RayScene::intersect(const Eigen::Vector3d& p_WO, const Eigen::Vector3d& dir_W, double t_near,
                           double t_far) const {
  const Eigen::Vector3d d = unitDirection(dir_W, "RayScene::intersect");
  RayHit out;
  if (!(t_far >= t_near)) return out;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fillRay(rh.ray, p_WO, d, std::max(0.0, t_near), t_far);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.t = rh.ray.tfar;
  out.mesh = impl_->mesh_of_geom.at(rh.hit.geomID);
  out.triangle = static_cast<int>(rh.hit.primID);
  return out;
}

double RayScene::castRay(const Eigen::Vector3d& p_WO, const Eigen::Vector3d& dir_W, double t_near,
                         double t_far) const {
  return intersect(p_WO, dir_W, t_near, t_far).t;
}

bool RayScene::insideClosedMesh(const Eigen::Vector3d& p_W) const {
  const Impl& s = *impl_;
  // Empty when there is no closed mesh. The margin covers float rounding.
  if (s.closed_bounds.isEmpty()) return false;
  const double scale = std::max(s.closed_bounds.min().cwiseAbs().maxCoeff(),
                                s.closed_bounds.max().cwiseAbs().maxCoeff());
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1e-6 * (1 + scale));
  if (!Eigen::AlignedBox3d(s.closed_bounds.min() - margin, s.closed_bounds.max() + margin)
           .contains(p_W)) {
    return false;
  }
  // A fixed direction unlikely to run along the edges or faces of modelled
  // (axis-aligned, round-numbered) geometry.
  const Eigen::Vector3f dir = Eigen::Vector3f(0.2718281f, 0.5772157f, 0.7702709f).normalized();
  std::vector<int> winding(s.closed_sign.size(), 0);
  float t_near = 0.0f;
  // Each step skips past the last hit; a hit on an edge shared by two faces
  // reports both at (nearly) the same t, and the skip counts it once.
  for (int step = 0; step < 100000; ++step) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    fillRay(rh.ray, p_W, dir.cast<double>(), t_near, std::numeric_limits<double>::infinity());
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(s.scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
    const unsigned g = rh.hit.geomID;
    if (s.closed_sign[g] != 0) {
      const float c = s.normals[g][rh.hit.primID].dot(dir);
      // Leaving an outward mesh counts +1, entering it -1.
      if (c > 0) winding[g] += s.closed_sign[g];
      if (c < 0) winding[g] -= s.closed_sign[g];
    }
    const float t = rh.ray.tfar;
    t_near = t + std::max(1e-6f, 1e-6f * t);
  }
  for (int w : winding) {
    if (w > 0) return true;
  }
  return false;
}

Pose approachCorridorFrame(const ApproachQuery& q) {
  const Eigen::Vector3d a = unitDirection(q.approach_axis_G, "approach query approach_axis_G");
  Eigen::Vector3d e1 = q.width_axis_G - q.width_axis_G.dot(a) * a;
  if (!(e1.norm() > 1e-9)) {
    int least = 0;
    a.cwiseAbs().minCoeff(&least);
    const Eigen::Vector3d u = Eigen::Vector3d::Unit(least);
    e1 = u - u.dot(a) * a;
  }
  e1.normalize();
  const Eigen::Vector3d e2 = a.cross(e1);
  Eigen::Matrix3d R_GC;
  R_GC.col(0) = e1;
  R_GC.col(1) = e2;
  R_GC.col(2) = a;
  Pose X_GC = Pose::Identity();
  X_GC.linear() = R_GC;
  return q.X_WG * X_GC;
}

double approachRaySpacing(const ApproachQuery& q) {
  checkQuery(q);
  const BundleGrid g = bundleGrid(q);
  const double sx = g.n > 1 ? q.width / (g.n - 1) : 0.0;
  const double sy = g.m > 1 ? q.height / (g.m - 1) : 0.0;
  return std::max(sx, sy);
}

bool RayScene::approachBlocked(const ApproachQuery& q) const {
  checkQuery(q);
  const Pose X_WC = approachCorridorFrame(q);
  const BundleGrid g = bundleGrid(q);
  const Eigen::Matrix3d& R = X_WC.linear();
  const Eigen::Vector3d x_W = R.col(0), y_W = R.col(1), z_W = R.col(2);
  const double hw = 0.5 * q.width, hh = 0.5 * q.height;
  auto p_W = [&](double x, double y, double z) -> Eigen::Vector3d {
    return X_WC * Eigen::Vector3d(x, y, z);
  };

  // One coherent stream of every ray: measured ~25% faster than rtcOccluded1
  // per ray with an early exit, on free and blocked corridors alike.
  std::vector<RTCRay> bundle;
  bundle.reserve(g.n * g.m + 2 * (g.n + g.m));
  auto add = [&bundle](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double len) {
    bundle.emplace_back();
    fillRay(bundle.back(), o, d, 0.0, len);
  };
  // Long rays from the far end: the grid, its corners being the side edges.
  for (int i = 0; i < g.n; ++i) {
    for (int j = 0; j < g.m; ++j)
      add(p_W(gridCoord(i, g.n, hw), gridCoord(j, g.m, hh), -q.length), z_W, q.length);
  }
  // Rows and columns on both end faces: catch what crosses an end face only,
  // and connect every grid point for the containment test below.
  for (double z : {-q.length, 0.0}) {
    if (q.width > 0) {
      for (int j = 0; j < g.m; ++j) add(p_W(-hw, gridCoord(j, g.m, hh), z), x_W, q.width);
    }
    if (q.height > 0) {
      for (int i = 0; i < g.n; ++i) add(p_W(gridCoord(i, g.n, hw), -hh, z), y_W, q.height);
    }
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded1M(impl_->scene, &ctx, bundle.data(), static_cast<unsigned>(bundle.size()),
                sizeof(RTCRay));
  for (const RTCRay& r : bundle) {
    // Embree marks an occluded ray by setting tfar to -inf.
    if (r.tfar < 0) return true;
  }
  // No surface crosses the rays, and the rays connect every grid point, so the
  // corridor is either wholly inside a closed mesh or clear of it.
  return insideClosedMesh(p_W(-hw, -hh, -q.length));
}

}  // namespace rsc
