// Entry of the cache reader (rsc::cache): loadArtifacts on a whole file, or
// on fuzzed section payloads inside a valid container.
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_entries.h"
#include "fuzz_util.h"
#include "rsc/cache/artifacts.h"
#include "rsc/cache/cache_error.h"
#include "rsc/cache/cache_reader.h"
#include "rsc/cache/cache_writer.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"

namespace rsc::fuzz {
namespace {

namespace fs = std::filesystem;

// The sections saveArtifacts writes, in order; the fuzzed ones carry what the
// planner reads, the others must stay as written (the fingerprint covers the
// parameters).
const char* const kSections[] = {"params",       "regions",        "objects", "links",
                                 "link_spheres", "meshes",         "hulls",   "triangle_trees",
                                 "hull_covers",  "self_collision", "timings"};
bool fuzzed(const std::string& name) {
  return name == "regions" || name == "objects" || name == "links" || name == "link_spheres";
}
constexpr int kFuzzedSections = 4;

struct Base {
  Scene scene;
  Fingerprint fingerprint;
  std::vector<std::vector<std::uint8_t>> payloads;  // per kSections entry
};

// A small valid cache of tests/data/preprocess/table_box (one region, the
// box with two placements, every link), written and read back.
const Base& base() {
  static const Base b = [] {
    Base out;
    out.scene = loadScene(sourceDir() / "tests" / "data" / "preprocess" / "table_box");
    SceneArtifacts a;
    a.fingerprint = out.fingerprint = computeFingerprint(out.scene, a.params);
    SupportRegion r;
    r.owner = 0;
    r.surface = 0;
    r.height = 0.75;
    r.plane = {0, 0, 0.75};
    r.polygons = {Polygon2{{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}, {}}};
    r.area = 1.0;
    r.triangles = {
        {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(0.5, -0.5), Eigen::Vector2d(0.5, 0.5)},
        {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(-0.5, 0.5)}};
    a.regions.push_back(r);
    for (const MovableObject& m : out.scene.movables) {
      ObjectArtifacts o;
      o.name = m.name;
      o.hull = makeBox({0.1, 0.1, 0.1});
      o.initial_grasp_clear.assign(m.grasps.size(), 1);
      for (int k = 0; k < 2; ++k) {
        PlacementCandidate pc;
        pc.X_WO = m.X_WO;
        pc.region = 0;
        pc.grasp_clear.assign(m.grasps.size(), static_cast<std::uint8_t>(k));
        o.placements.push_back(pc);
      }
      a.objects.push_back(o);
    }
    for (int l = 0; l < out.scene.robot_model.numLinks(); ++l) {
      LinkArtifacts la;
      la.name = out.scene.robot_model.link(l).name;
      la.lever.assign(out.scene.robot_model.dof(), 0.5);
      a.links.push_back(la);
    }
    // One bounding sphere and one cover sphere per link (section link_spheres).
    SphereCover cover;
    cover.bounding.radius = 0.2;
    cover.spheres.push_back({Eigen::Vector3d(0, 0, 0.05), 0.1});
    a.link_spheres.assign(a.links.size(), cover);
    a.timings["support"] = 0.25;
    const fs::path file = workDir() / "base.rsccache";
    saveArtifacts(file, a);
    const CacheReader reader = CacheReader::open(file, kArtifactsFormatVersion, out.fingerprint);
    for (const char* name : kSections) {
      SectionReader s = reader.section(name);
      std::vector<std::uint8_t> bytes(s.size());
      s.getBytes(bytes.data(), bytes.size());
      out.payloads.push_back(std::move(bytes));
    }
    return out;
  }();
  return b;
}

bool load(const fs::path& file) {
  return accepted([&] { (void)loadArtifacts(file, base().scene); });
}

}  // namespace

bool fuzzCache(const std::uint8_t* data, std::size_t size) {
  const Base& b = base();
  const fs::path file = workDir() / "fuzz.rsccache";
  if (size == 0 || data[0] % 2 == 0) {
    writeBytes(file, data, size);
    return load(file);
  }
  // Section mode: [u32 length, payload] for regions, objects, links,
  // link_spheres (the last one takes what is left).
  std::size_t pos = 1;
  CacheWriter w(b.fingerprint, kArtifactsFormatVersion);
  int chunk = 0;
  for (std::size_t i = 0; i < std::size(kSections); ++i) {
    w.beginSection(kSections[i]);
    if (!fuzzed(kSections[i])) {
      w.putBytes(b.payloads[i].data(), b.payloads[i].size());
    } else {
      std::size_t n = size - pos;
      if (++chunk < kFuzzedSections && size - pos >= 4) {
        std::uint32_t len = 0;
        std::memcpy(&len, data + pos, 4);
        pos += 4;
        n = std::min<std::size_t>(len, size - pos);
      } else if (chunk < kFuzzedSections) {
        n = 0;
      }
      w.putBytes(data + pos, n);
      pos += n;
    }
    w.endSection();
  }
  w.commit(file);
  return load(file);
}

void writeCacheSeed(const fs::path& file) {
  const Base& b = base();
  std::vector<std::uint8_t> seed{1};
  for (std::size_t i = 0; i < std::size(kSections); ++i) {
    if (!fuzzed(kSections[i])) continue;
    const auto& p = b.payloads[i];
    if (std::string(kSections[i]) != "link_spheres") {  // the last takes the rest
      const auto len = static_cast<std::uint32_t>(p.size());
      const auto* l = reinterpret_cast<const std::uint8_t*>(&len);
      seed.insert(seed.end(), l, l + 4);
    }
    seed.insert(seed.end(), p.begin(), p.end());
  }
  writeBytes(file, seed.data(), seed.size());
}

}  // namespace rsc::fuzz
