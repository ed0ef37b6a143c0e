#include "rsc/cache/artifacts.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <set>
#include <system_error>
#include <tuple>

#include "rsc/cache/cache_error.h"
#include "rsc/cache/cache_reader.h"
#include "rsc/cache/cache_writer.h"
#include "rsc/model/scene.h"

namespace rsc {
namespace {

// Every parameter, by name: the same list feeds the fingerprint and the
// "params" section, so the two cannot drift apart.
template <class F>
void forEachParam(PreprocessParams& p, F&& f) {
  f("support.normal_tolerance_deg", p.support.normal_tolerance_deg);
  f("support.height_tolerance", p.support.height_tolerance);
  f("support.min_region_area", p.support.min_region_area);
  f("support.min_headroom", p.support.min_headroom);
  f("support.headroom_resolution", p.support.headroom_resolution);
  f("support.headroom_relative_resolution", p.support.headroom_relative_resolution);
  f("support.max_headroom_levels", p.support.max_headroom_levels);
  f("support.clean_input", p.support.clean_input);
  f("support.max_triangles", p.support.max_triangles);
  f("placements_per_object", p.placements_per_object);
  f("max_placement_attempts", p.max_placement_attempts);
  f("seed", p.seed);
  f("rejection_sampler", p.rejection_sampler);
  f("approach_rays", p.approach_rays);
  f("constrained_samples", p.constrained_samples);
  f("placement_gap", p.placement_gap);
  f("resting_tolerance", p.resting_tolerance);
  f("self_collision.samples", p.self_collision_samples);
  f("self_collision.always_fraction", p.self_collision_always);
}

void putRegion(CacheWriter& w, const SupportRegion& r) {
  w.putI32(r.owner);
  w.putI32(r.surface);
  w.putF64(r.height);
  w.putF64(r.area);
  w.putF64(r.headroom);
  w.putVector3(r.plane);
  w.putU64(r.polygons.size());
  auto putRing = [&](const std::vector<Eigen::Vector2d>& ring) {
    std::vector<double> xy;
    xy.reserve(2 * ring.size());
    for (const auto& p : ring) {
      xy.push_back(p.x());
      xy.push_back(p.y());
    }
    w.putF64Vector(xy);
  };
  for (const auto& poly : r.polygons) {
    putRing(poly.outer);
    w.putU64(poly.holes.size());
    for (const auto& h : poly.holes) putRing(h);
  }
  std::vector<double> tri;
  tri.reserve(6 * r.triangles.size());
  for (const auto& t : r.triangles)
    for (const auto& p : t) {
      tri.push_back(p.x());
      tri.push_back(p.y());
    }
  w.putF64Vector(tri);
}

SupportRegion getRegion(SectionReader& s) {
  SupportRegion r;
  r.owner = s.getI32();
  r.surface = s.getI32();
  r.height = s.getF64();
  r.area = s.getF64();
  r.headroom = s.getF64();
  r.plane = s.getVector3();
  auto getRing = [&]() {
    const std::vector<double> xy = s.getF64Vector();
    if (xy.size() % 2) s.fail("odd coordinate count in a polygon ring");
    std::vector<Eigen::Vector2d> ring;
    for (size_t i = 0; i < xy.size(); i += 2) ring.emplace_back(xy[i], xy[i + 1]);
    return ring;
  };
  const std::uint64_t np = s.getU64();
  if (np > s.remaining()) s.fail("polygon count larger than the section");
  for (std::uint64_t i = 0; i < np; ++i) {
    Polygon2 poly;
    poly.outer = getRing();
    const std::uint64_t nh = s.getU64();
    if (nh > s.remaining()) s.fail("hole count larger than the section");
    for (std::uint64_t h = 0; h < nh; ++h) poly.holes.push_back(getRing());
    r.polygons.push_back(std::move(poly));
  }
  const std::vector<double> tri = s.getF64Vector();
  if (tri.size() % 6) s.fail("triangle coordinate count not a multiple of 6");
  for (size_t i = 0; i < tri.size(); i += 6)
    r.triangles.push_back({Eigen::Vector2d(tri[i], tri[i + 1]),
                           Eigen::Vector2d(tri[i + 2], tri[i + 3]),
                           Eigen::Vector2d(tri[i + 4], tri[i + 5])});
  return r;
}

void putInts(CacheWriter& w, const std::vector<int>& v) {
  w.putI32Vector(std::vector<std::int32_t>(v.begin(), v.end()));
}
std::vector<int> getInts(SectionReader& s) {
  const auto v = s.getI32Vector();
  return std::vector<int>(v.begin(), v.end());
}

// Section "link_spheres" (format 5): u64 count (0 or one per link), then per
// link its bounding sphere, u64 n, n spheres; a sphere is centre x y z and
// radius (f64 each).
void putSphere(CacheWriter& w, const Sphere& s) {
  w.putF64(s.center.x());
  w.putF64(s.center.y());
  w.putF64(s.center.z());
  w.putF64(s.radius);
}
Sphere getSphere(SectionReader& s) {
  Sphere sp;
  sp.center.x() = s.getF64();
  sp.center.y() = s.getF64();
  sp.center.z() = s.getF64();
  sp.radius = s.getF64();
  if (!sp.center.allFinite() || !std::isfinite(sp.radius) || sp.radius < 0) s.fail("bad sphere");
  return sp;
}
void putLinkSpheres(CacheWriter& w, const std::vector<SphereCover>& covers) {
  w.beginSection("link_spheres");
  w.putU64(covers.size());
  for (const auto& c : covers) {
    putSphere(w, c.bounding);
    w.putU64(c.spheres.size());
    for (const auto& sp : c.spheres) putSphere(w, sp);
  }
  w.endSection();
}
std::vector<SphereCover> getLinkSpheres(const CacheReader& reader, std::size_t links) {
  SectionReader s = reader.section("link_spheres");
  const std::uint64_t n = s.getU64();
  // None (artefacts made without computeLinkSpheres), or one per link.
  if (n != 0 && n != links) s.fail("link count does not match the links section");
  std::vector<SphereCover> out(n);
  for (auto& c : out) {
    c.bounding = getSphere(s);
    const std::uint64_t k = s.getU64();
    if (k > s.remaining() / 32) s.fail("sphere count larger than the section");
    for (std::uint64_t i = 0; i < k; ++i) c.spheres.push_back(getSphere(s));
  }
  s.expectEnd();
  return out;
}

// Section "meshes" (format 7): u64 count, then per mesh its record name,
// the 16 bytes of its content hash, its scale (3 f64) and the mesh.
void putMeshes(CacheWriter& w, const std::vector<CachedMesh>& meshes) {
  w.beginSection("meshes");
  w.putU64(meshes.size());
  for (const CachedMesh& m : meshes) {
    w.putString(m.file);
    w.putBytes(m.content.bytes.data(), m.content.bytes.size());
    w.putVector3(m.scale);
    w.putMesh(m.mesh ? *m.mesh : TriangleMesh());
  }
  w.endSection();
}
std::vector<CachedMesh> getMeshes(const CacheReader& reader) {
  SectionReader s = reader.section("meshes");
  const std::uint64_t n = s.getU64();
  if (n > s.remaining()) s.fail("mesh count larger than the section");
  std::vector<CachedMesh> out;
  for (std::uint64_t i = 0; i < n; ++i) {
    CachedMesh m;
    m.file = s.getString();
    s.getBytes(m.content.bytes.data(), m.content.bytes.size());
    m.scale = s.getVector3();
    m.mesh = std::make_shared<const TriangleMesh>(s.getMesh());
    out.push_back(std::move(m));
  }
  s.expectEnd();
  return out;
}

// Section "hulls" (format 7): u64 count, then per hull its input's point
// count (u64), the 16 bytes of its input hash, and the hull.
void putHulls(CacheWriter& w, const std::vector<CachedHull>& hulls) {
  w.beginSection("hulls");
  w.putU64(hulls.size());
  for (const CachedHull& h : hulls) {
    w.putU64(h.points);
    w.putBytes(h.hash.data(), h.hash.size());
    w.putMesh(h.hull);
  }
  w.endSection();
}
std::vector<CachedHull> getHulls(const CacheReader& reader) {
  SectionReader s = reader.section("hulls");
  const std::uint64_t n = s.getU64();
  if (n > s.remaining()) s.fail("hull count larger than the section");
  std::vector<CachedHull> out(n);
  for (CachedHull& h : out) {
    h.points = s.getU64();
    s.getBytes(h.hash.data(), h.hash.size());
    h.hull = s.getMesh();
  }
  s.expectEnd();
  return out;
}

// Section "triangle_trees" (format 8): u64 count, then per tree its mesh's
// hash, vertex and triangle counts (u64 each), its order and its topology.
void putTrees(CacheWriter& w, const std::vector<CachedTriangleTree>& trees) {
  w.beginSection("triangle_trees");
  w.putU64(trees.size());
  for (const CachedTriangleTree& t : trees) {
    w.putU64(t.mesh_hash);
    w.putU64(t.vertices);
    w.putU64(t.triangles);
    w.putI32Vector(t.order);
    w.putI32Vector(t.topology);
  }
  w.endSection();
}
std::vector<CachedTriangleTree> getTrees(const CacheReader& reader) {
  SectionReader s = reader.section("triangle_trees");
  const std::uint64_t n = s.getU64();
  if (n > s.remaining()) s.fail("tree count larger than the section");
  std::vector<CachedTriangleTree> out(n);
  for (CachedTriangleTree& t : out) {
    t.mesh_hash = s.getU64();
    t.vertices = s.getU64();
    t.triangles = s.getU64();
    t.order = s.getI32Vector();
    t.topology = s.getI32Vector();
    if (t.order.size() != t.triangles) s.fail("tree order of another length than its triangles");
  }
  s.expectEnd();
  return out;
}

// Section "hull_covers" (format 8): u64 count, then per entry the hull, its
// cover's bounding sphere, u64 n and n spheres.
void putHullCovers(CacheWriter& w, const std::vector<CachedHullCover>& covers) {
  w.beginSection("hull_covers");
  w.putU64(covers.size());
  for (const CachedHullCover& c : covers) {
    w.putMesh(c.hull);
    putSphere(w, c.cover.bounding);
    w.putU64(c.cover.spheres.size());
    for (const Sphere& sp : c.cover.spheres) putSphere(w, sp);
  }
  w.endSection();
}
std::vector<CachedHullCover> getHullCovers(const CacheReader& reader) {
  SectionReader s = reader.section("hull_covers");
  const std::uint64_t n = s.getU64();
  if (n > s.remaining()) s.fail("cover count larger than the section");
  std::vector<CachedHullCover> out(n);
  for (CachedHullCover& c : out) {
    c.hull = s.getMesh();
    c.cover.bounding = getSphere(s);
    const std::uint64_t k = s.getU64();
    if (k > s.remaining() / 32) s.fail("sphere count larger than the section");
    for (std::uint64_t i = 0; i < k; ++i) c.cover.spheres.push_back(getSphere(s));
  }
  s.expectEnd();
  return out;
}

std::filesystem::path canonicalOrSelf(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
  return ec ? p : c;
}

}  // namespace

std::string meshRecordName(const std::filesystem::path& path,
                           const std::filesystem::path& scene_dir) {
  return fileRecordName(canonicalOrSelf(path), canonicalOrSelf(scene_dir));
}

std::vector<CachedMesh> sceneMeshes(const Scene& scene) {
  std::vector<CachedMesh> out;
  std::set<std::tuple<std::string, double, double, double>> seen;
  const auto add = [&](const std::filesystem::path& path, const Eigen::Vector3d& scale,
                       std::shared_ptr<const TriangleMesh> mesh) {
    CachedMesh m;
    m.file = meshRecordName(path, scene.dir);
    if (!seen.emplace(m.file, scale.x(), scale.y(), scale.z()).second) return;
    m.content = hashFileContent(path);
    m.scale = scale;
    m.mesh = std::move(mesh);
    out.push_back(std::move(m));
  };
  for (const StaticObject& o : scene.statics)
    add(o.mesh_path, o.mesh_scale, std::make_shared<const TriangleMesh>(o.mesh));
  for (const MovableObject& o : scene.movables)
    add(o.mesh_path, o.mesh_scale, std::make_shared<const TriangleMesh>(o.mesh));
  const RobotModel& robot = scene.robot_model;
  for (int i = 0; i < robot.numLinks(); ++i)
    for (const Shape& shape : robot.link(i).collision)
      if (shape.kind == Shape::Kind::Mesh && shape.mesh)
        add(shape.mesh_file, shape.mesh_scale, shape.mesh);
  return out;
}

CachedMeshes::CachedMeshes(std::vector<CachedMesh> meshes, std::filesystem::path scene_dir)
    : meshes_(std::move(meshes)), scene_dir_(std::move(scene_dir)) {}

std::shared_ptr<const TriangleMesh> CachedMeshes::find(const std::filesystem::path& path,
                                                       const MeshLoadOptions& options) const {
  const MeshCleanOptions defaults;
  if (meshes_.empty() || !options.clean ||
      options.clean_options.weld_tolerance != defaults.weld_tolerance ||
      options.clean_options.fix_orientation != defaults.fix_orientation)
    return nullptr;
  const std::string name = meshRecordName(path, scene_dir_);
  for (const CachedMesh& m : meshes_) {
    if (m.file != name || m.scale != options.scale || !m.mesh) continue;
    // The file as it is now: an edited mesh is parsed again.
    try {
      if (hashFileContent(path) != m.content) return nullptr;
    } catch (const InputError&) {
      return nullptr;  // loadMesh reports the unreadable file
    }
    return m.mesh;
  }
  return nullptr;
}

std::filesystem::path sceneDirOf(const std::filesystem::path& scene_path) {
  std::error_code ec;
  std::filesystem::path file = std::filesystem::absolute(scene_path, ec);
  if (ec) file = scene_path;
  file = file.lexically_normal();
  if (std::filesystem::is_directory(file, ec)) file = (file / "scene.yaml").lexically_normal();
  return file.parent_path();
}

std::filesystem::path defaultCachePathFor(const std::filesystem::path& scene_path) {
  return sceneDirOf(scene_path) / ".rsc-cache" / "artifacts.rsccache";
}

EarlyCache openEarlyCache(const std::filesystem::path& path,
                          const std::filesystem::path& scene_dir) {
  EarlyCache out;
  try {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return out;
    const CacheHeader header = CacheReader::peekHeader(path);
    auto reader = std::make_shared<const CacheReader>(
        CacheReader::open(path, kArtifactsFormatVersion, header.fingerprint));
    out.meshes = CachedMeshes(getMeshes(*reader), scene_dir);
    out.reader = std::move(reader);
  } catch (const CacheError&) {
    return EarlyCache();  // loadArtifacts reports it
  }
  return out;
}

Fingerprint computeFingerprint(const Scene& scene, const PreprocessParams& params) {
  FingerprintBuilder fb;
  // inputFiles() lists scene.file canonical (symlinks resolved); compare alike.
  std::error_code ec;
  std::filesystem::path scene_file = std::filesystem::weakly_canonical(scene.file, ec);
  if (ec) scene_file = scene.file;
  for (const auto& f : scene.inputFiles()) {
    if (f == scene_file) {
      // Preprocessing never reads the goals (approachWarnings runs on the
      // scene at hand, not on the cache) nor the planner's settings: editing
      // them must not send rsc-plan back to rsc-preprocess.
      fb.addFileContent(fileRecordName(f, scene.dir),
                        sceneTextWithout(f, {"goal", "goals", "planner"}));
    } else {
      fb.addFileRelative(f, scene.dir);
    }
  }
  PreprocessParams p = params;
  forEachParam(p, [&](const char* key, auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, double>)
      fb.addDouble(key, v);
    else
      fb.addInt(key, static_cast<std::int64_t>(v));
  });
  fb.addInt("artifacts_format_version", kArtifactsFormatVersion);
  return fb.finish();
}

std::filesystem::path defaultCachePath(const Scene& scene) {
  return scene.dir / ".rsc-cache" / "artifacts.rsccache";
}

void saveArtifacts(const std::filesystem::path& path, const SceneArtifacts& a) {
  CacheWriter w(a.fingerprint, kArtifactsFormatVersion);
  w.beginSection("params");
  PreprocessParams p = a.params;
  forEachParam(p, [&](const char*, auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, double>)
      w.putF64(v);
    else
      w.putI64(static_cast<std::int64_t>(v));
  });
  w.endSection();

  w.beginSection("regions");
  w.putU64(a.regions.size());
  for (const auto& r : a.regions) putRegion(w, r);
  w.endSection();

  w.beginSection("objects");
  w.putU64(a.objects.size());
  for (const auto& o : a.objects) {
    w.putString(o.name);
    w.putMesh(o.hull);
    w.putU8Vector(o.initial_grasp_clear);
    putInts(w, o.rests_on);
    putInts(w, o.supports);
    w.putU64(o.placements.size());
    for (const auto& pc : o.placements) {
      w.putPose(pc.X_WO);
      w.putI32(pc.region);
      w.putVectorX(pc.free_values);
      w.putU8Vector(pc.grasp_clear);
    }
  }
  w.endSection();

  w.beginSection("links");
  w.putU64(a.links.size());
  for (const auto& l : a.links) {
    w.putString(l.name);
    w.putMesh(l.hull);
    w.putF64Vector(l.lever);
  }
  w.endSection();
  putLinkSpheres(w, a.link_spheres);
  putMeshes(w, a.meshes);
  putHulls(w, a.hulls);
  putTrees(w, a.trees);
  putHullCovers(w, a.hull_covers);

  // By link name, so that a reader can check them against its robot.
  w.beginSection("self_collision");
  w.putI64(a.self_collision.samples);
  w.putU64(a.self_collision.pairs.size());
  for (const SelfCollisionPair& p : a.self_collision.pairs) {
    w.putString(p.link_a >= 0 && p.link_a < static_cast<int>(a.links.size())
                    ? a.links[p.link_a].name
                    : std::string());
    w.putString(p.link_b >= 0 && p.link_b < static_cast<int>(a.links.size())
                    ? a.links[p.link_b].name
                    : std::string());
    w.putU8(static_cast<std::uint8_t>(p.reason));
    w.putF64(p.fraction);
  }
  w.endSection();

  w.beginSection("timings");
  w.putU64(a.timings.size());
  for (const auto& [k, v] : a.timings) {
    w.putString(k);
    w.putF64(v);
  }
  w.endSection();
  w.commit(path);
}

SceneArtifacts loadArtifacts(const std::filesystem::path& path, const Scene& scene,
                             const CacheReader* opened) {
  removeStaleCacheTemps(path);
  if (!opened && !std::filesystem::exists(path))
    throw CacheError(CacheErrorKind::kNotFound, path.string(),
                     "no cache here: run rsc-preprocess on the scene first");
  // The fingerprint covers the parameters stored inside, so validate the
  // container against its own header first, then recompute it from the
  // current inputs and those parameters.
  std::optional<CacheReader> own;
  if (!opened) {
    const CacheHeader header = CacheReader::peekHeader(path);
    own.emplace(CacheReader::open(path, kArtifactsFormatVersion, header.fingerprint));
  }
  const CacheReader& reader = opened ? *opened : *own;
  const CacheHeader& header = reader.header();
  SceneArtifacts a;
  a.fingerprint = header.fingerprint;
  {
    SectionReader s = reader.section("params");
    forEachParam(a.params, [&](const char*, auto& v) {
      using T = std::decay_t<decltype(v)>;
      if constexpr (std::is_same_v<T, double>)
        v = s.getF64();
      else
        v = static_cast<T>(s.getI64());
    });
    s.expectEnd();
  }
  const Fingerprint current = computeFingerprint(scene, a.params);
  if (current != header.fingerprint)
    throw CacheError(CacheErrorKind::kStaleFingerprint, path.string(),
                     "stale cache: the scene's inputs changed since it was built (fingerprint " +
                         header.fingerprint.hex() + ", inputs now " + current.hex() +
                         "): run rsc-preprocess --force, or rsc-plan --rebuild-cache");
  {
    SectionReader s = reader.section("regions");
    const std::uint64_t n = s.getU64();
    if (n > s.remaining()) s.fail("region count larger than the section");
    for (std::uint64_t i = 0; i < n; ++i) a.regions.push_back(getRegion(s));
    s.expectEnd();
  }
  {
    SectionReader s = reader.section("objects");
    const std::uint64_t n = s.getU64();
    if (n != scene.movables.size()) s.fail("object count does not match the scene");
    for (std::uint64_t i = 0; i < n; ++i) {
      ObjectArtifacts o;
      o.name = s.getString();
      o.hull = s.getMesh();
      o.initial_grasp_clear = s.getU8Vector();
      o.rests_on = getInts(s);
      o.supports = getInts(s);
      const std::uint64_t np = s.getU64();
      if (np > s.remaining()) s.fail("placement count larger than the section");
      for (std::uint64_t k = 0; k < np; ++k) {
        PlacementCandidate pc;
        pc.X_WO = s.getPose();
        pc.region = s.getI32();
        pc.free_values = s.getVectorX();
        pc.grasp_clear = s.getU8Vector();
        o.placements.push_back(std::move(pc));
      }
      a.objects.push_back(std::move(o));
    }
    s.expectEnd();
  }
  {
    SectionReader s = reader.section("links");
    const std::uint64_t n = s.getU64();
    if (n > s.remaining()) s.fail("link count larger than the section");
    for (std::uint64_t i = 0; i < n; ++i) {
      LinkArtifacts l;
      l.name = s.getString();
      l.hull = s.getMesh();
      l.lever = s.getF64Vector();
      a.links.push_back(std::move(l));
    }
    s.expectEnd();
  }
  a.link_spheres = getLinkSpheres(reader, a.links.size());
  a.meshes = getMeshes(reader);
  a.hulls = getHulls(reader);
  a.trees = getTrees(reader);
  a.hull_covers = getHullCovers(reader);
  {
    SectionReader s = reader.section("self_collision");
    a.self_collision.samples = static_cast<int>(s.getI64());
    const std::uint64_t n = s.getU64();
    if (n > s.remaining()) s.fail("pair count larger than the section");
    const auto index = [&](const std::string& name) {
      for (std::size_t i = 0; i < a.links.size(); ++i)
        if (a.links[i].name == name) return static_cast<int>(i);
      s.fail("link '" + name + "' is not one of the cache's links");
    };
    for (std::uint64_t i = 0; i < n; ++i) {
      SelfCollisionPair p;
      p.link_a = index(s.getString());
      p.link_b = index(s.getString());
      const std::uint8_t r = s.getU8();
      if (r >= kNumSelfCollisionReasons) s.fail("unknown reason " + std::to_string(r));
      p.reason = static_cast<SelfCollisionReason>(r);
      p.fraction = s.getF64();
      if (p.link_a >= p.link_b) s.fail("pair not in (lower, higher) link order");
      if (!a.self_collision.pairs.empty()) {
        const SelfCollisionPair& q = a.self_collision.pairs.back();
        if (std::make_pair(q.link_a, q.link_b) >= std::make_pair(p.link_a, p.link_b))
          s.fail("pairs not sorted");
      }
      a.self_collision.pairs.push_back(p);
    }
    s.expectEnd();
  }
  {
    SectionReader s = reader.section("timings");
    const std::uint64_t n = s.getU64();
    if (n > s.remaining()) s.fail("timing count larger than the section");
    for (std::uint64_t i = 0; i < n; ++i) {
      std::string k = s.getString();
      a.timings[k] = s.getF64();
    }
    s.expectEnd();
  }
  return a;
}

SelfCollisionParams selfCollisionParams(const PreprocessParams& params) {
  SelfCollisionParams p;
  p.samples = params.self_collision_samples;
  p.always_fraction = params.self_collision_always;
  p.seed = params.seed;
  return p;
}

void useCachedSelfCollision(Scene& scene, const SceneArtifacts& artifacts) {
  // The cache's links are the model's, in order (the fingerprint covers the
  // URDF; loadArtifacts checked the names against the cache's own list).
  const RobotModel& robot = scene.robot_model;
  for (const SelfCollisionPair& p : artifacts.self_collision.pairs)
    if (p.link_b >= robot.numLinks() ||
        robot.link(p.link_a).name != artifacts.links[p.link_a].name ||
        robot.link(p.link_b).name != artifacts.links[p.link_b].name)
      throw CacheError(CacheErrorKind::kMalformed, defaultCachePath(scene).string(),
                       "malformed cache: section 'self_collision': its links are not the robot's");
  scene.self_collision = artifacts.self_collision;
}

}  // namespace rsc
