#include "rsc/preprocess/preview_frames.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/raycast/rays.h"
#include "rsc/render/render.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

// The corridor frame of a grasp, built as the offline stage builds its query
// (preprocess.cpp: approach axis from the scene, width axis the end-effector
// axis least aligned with it).
Pose corridorFrame(const Scene& scene, const Pose& X_WG) {
  ApproachQuery q;
  q.X_WG = X_WG;
  q.approach_axis_G = scene.robot.approach_axis.normalized();
  const Eigen::Vector3d a = q.approach_axis_G;
  Eigen::Vector3d w = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  q.width_axis_G = (w - a * a.dot(w)).normalized();
  return approachCorridorFrame(q);
}

void addLine(std::vector<OverlayLine>& out, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Colour& c, float width, bool depth_test = false) {
  OverlayLine l;
  l.a = a;
  l.b = b;
  l.colour = c;
  l.width_px = width;
  l.depth_test = depth_test;
  out.push_back(l);
}

// The twelve edges of the corridor box (rays.h: x, y across, z in [-length, 0]).
void addCorridorBox(std::vector<OverlayLine>& out, const Scene& scene, const Pose& X_WC,
                    const Colour& c) {
  const double hw = 0.5 * scene.robot.approach_width, hh = 0.5 * scene.robot.approach_height;
  const double len = scene.robot.approach_length;
  auto p = [&](int i) {
    return X_WC * Eigen::Vector3d((i & 1) ? hw : -hw, (i & 2) ? hh : -hh, (i & 4) ? 0.0 : -len);
  };
  for (int i = 0; i < 8; ++i) {
    for (int bit : {1, 2, 4}) {
      if (!(i & bit)) addLine(out, p(i), p(i | bit), c, 2.0f);
    }
  }
}

// The corridor's axis, from where the approach starts to the grasp.
void addCorridorAxis(std::vector<OverlayLine>& out, const Scene& scene, const Pose& X_WC,
                     const Colour& c, float width) {
  addLine(out, X_WC * Eigen::Vector3d(0, 0, -scene.robot.approach_length), X_WC.translation(), c,
          width);
}

std::string fileSafe(const std::string& name) {
  std::string out;
  for (char ch : name)
    out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_') ? ch : '_';
  return out.empty() ? std::string("object") : out;
}

std::string fmt(const char* format, double a, double b = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

struct Counts {
  int placements = 0;
  int blocked = 0, approaches = 0;                  // over placements
  int initial_blocked = 0, initial_approaches = 0;  // at the initial pose
};

Counts countOf(const ObjectArtifacts& o) {
  Counts c;
  c.placements = static_cast<int>(o.placements.size());
  for (const auto& pc : o.placements) {
    for (auto f : pc.grasp_clear) {
      ++c.approaches;
      c.blocked += f == 0;
    }
  }
  for (auto f : o.initial_grasp_clear) {
    ++c.initial_approaches;
    c.initial_blocked += f == 0;
  }
  return c;
}

}  // namespace

std::vector<fs::path> writePreprocessFrames(const Scene& scene, const SceneArtifacts& artifacts,
                                            const fs::path& dir, const PreviewFrameOptions& options,
                                            OutputFiles* outputs) {
  if (artifacts.objects.size() != scene.movables.size()) {
    throw std::invalid_argument(
        "writePreprocessFrames: artefacts do not match the scene's objects");
  }
  OutputFiles local;
  OutputFiles& out = outputs ? *outputs : local;
  out.createDirectories(dir, "frames");

  const ScenePalette pal = scenePalette(scene);
  const std::vector<TriangleMesh> link_meshes = robotLinkMeshes(scene.robot_model);
  std::vector<Pose> X_WO;
  for (const auto& m : scene.movables) X_WO.push_back(m.X_WO);
  const std::vector<RenderItem> base = sceneItems(scene, link_meshes, X_WO, scene.robot.start);

  Eigen::AlignedBox3d box;
  for (const RenderItem& it : base) {
    for (const auto& v : it.mesh->vertices) box.extend(it.X_WM * v);
  }
  const Camera top = topDownCamera(box, options.width, options.height);
  const Camera persp =
      framingCamera(box, defaultViewDirection(), options.width, options.height, 40.0, 0.02);
  RenderOptions ro;
  ro.supersample = options.supersample;
  ro.text_scale = options.width >= 800 ? 2 : 1;
  ro.text_panel = true;

  // Support regions as translucent sheets just above their planes, with outlines.
  std::vector<TriangleMesh> sheets;
  std::vector<OverlayLine> region_lines;
  std::vector<OverlayText> region_labels;
  const Colour outline = kColourClear * 0.7f;
  double total_area = 0;
  for (std::size_t r = 0; r < artifacts.regions.size(); ++r) {
    const SupportRegion& reg = artifacts.regions[r];
    total_area += reg.area;
    // Below the objects, which rest placement_gap (1 mm) above their support.
    const double lift = 0.0005;
    TriangleMesh sheet;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    double area = 0;
    for (const auto& t : reg.triangles) {
      const int base_index = static_cast<int>(sheet.vertices.size());
      for (const auto& p : t) sheet.vertices.emplace_back(p.x(), p.y(), reg.heightAt(p) + lift);
      sheet.triangles.push_back({base_index, base_index + 1, base_index + 2});
      const double a = 0.5 * std::abs((t[1] - t[0]).x() * (t[2] - t[0]).y() -
                                      (t[1] - t[0]).y() * (t[2] - t[0]).x());
      centroid += a * (t[0] + t[1] + t[2]) / 3.0;
      area += a;
    }
    sheets.push_back(std::move(sheet));
    auto loop = [&](const std::vector<Eigen::Vector2d>& ring) {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const Eigen::Vector2d& a = ring[i];
        const Eigen::Vector2d& b = ring[(i + 1) % ring.size()];
        addLine(region_lines, Eigen::Vector3d(a.x(), a.y(), reg.heightAt(a) + lift),
                Eigen::Vector3d(b.x(), b.y(), reg.heightAt(b) + lift), outline, 1.5f, true);
      }
    };
    for (const Polygon2& poly : reg.polygons) {
      loop(poly.outer);
      for (const auto& hole : poly.holes) loop(hole);
    }
    if (area > 0) {
      centroid /= area;
      OverlayText label;
      label.p = Eigen::Vector3d(centroid.x(), centroid.y(), reg.heightAt(centroid) + lift);
      label.text = "R" + std::to_string(r) +
                   (std::isfinite(reg.headroom) ? fmt(" h%.2f", reg.headroom) : std::string(""));
      label.colour = outline * 0.8f;
      region_labels.push_back(label);
    }
  }

  auto baseScene = [&]() {
    RenderScene rs;
    rs.items = base;
    for (const TriangleMesh& sheet : sheets) {
      if (sheet.empty()) continue;
      RenderItem it;
      it.mesh = &sheet;
      it.colour = kColourSupport;
      it.opacity = 0.55f;
      rs.items.push_back(it);
    }
    rs.lines = region_lines;
    return rs;
  };

  std::vector<fs::path> files;
  auto emit = [&](const RenderScene& rs, const Camera& cam, const std::string& name) {
    const fs::path file = dir / name;
    out.write(file, encodePng(renderScene(rs, cam, ro)));
    files.push_back(file);
  };
  const std::vector<std::pair<Colour, std::string>> marks = {{kColourSupport, "support region"},
                                                             {kColourBlocked, "blocked approach"},
                                                             {kColourClear, "clear approach"}};

  // Overview: every object's placements as dots with a heading tick, every
  // blocked approach as a red line, the initial corridors as boxes.
  {
    RenderScene rs = baseScene();
    rs.texts = region_labels;
    int placements = 0, blocked = 0, approaches = 0;
    for (std::size_t i = 0; i < scene.movables.size(); ++i) {
      const MovableObject& obj = scene.movables[i];
      const ObjectArtifacts& oa = artifacts.objects[i];
      const Counts c = countOf(oa);
      placements += c.placements;
      blocked += c.blocked + c.initial_blocked;
      approaches += c.approaches + c.initial_approaches;
      const double tick = 0.4 * obj.mesh.bounds().sizes().head<2>().maxCoeff();
      for (const PlacementCandidate& pc : oa.placements) {
        OverlayPoint pt;
        pt.p = pc.X_WO.translation();
        pt.colour = pal.movables[i];
        pt.radius_px = 2.5f;
        rs.points.push_back(pt);
        addLine(rs.lines, pt.p, pt.p + pc.X_WO.linear().col(0) * tick, pal.movables[i] * 0.7f,
                1.0f);
        for (std::size_t g = 0; g < pc.grasp_clear.size() && g < obj.grasps.size(); ++g) {
          if (!pc.grasp_clear[g]) {
            addCorridorAxis(rs.lines, scene, corridorFrame(scene, pc.X_WO * obj.grasps[g]),
                            kColourBlocked, 1.5f);
          }
        }
      }
      for (std::size_t g = 0; g < oa.initial_grasp_clear.size() && g < obj.grasps.size(); ++g) {
        addCorridorBox(rs.lines, scene, corridorFrame(scene, obj.X_WO * obj.grasps[g]),
                       oa.initial_grasp_clear[g] ? kColourClear : kColourBlocked);
      }
      rs.legend.emplace_back(pal.movables[i],
                             obj.name + ": " + std::to_string(c.placements) + " placements, " +
                                 std::to_string(c.blocked + c.initial_blocked) + "/" +
                                 std::to_string(c.approaches + c.initial_approaches) +
                                 " approaches blocked");
    }
    rs.legend.insert(rs.legend.end(), marks.begin(), marks.end());
    rs.caption = {scene.name + ": " + std::to_string(artifacts.regions.size()) +
                      " support regions, " + fmt("%.3f m^2", total_area),
                  std::to_string(placements) + " placements, " + std::to_string(blocked) + " of " +
                      std::to_string(approaches) + " grasp approaches blocked"};
    emit(rs, top, "overview_top.png");
    RenderScene rp = rs;
    rp.texts.clear();  // region labels crowd the perspective view
    emit(rp, persp, "overview_perspective.png");
  }

  // Per object: its placements with footprints, and every approach, clear or blocked.
  for (std::size_t i = 0; i < scene.movables.size(); ++i) {
    const MovableObject& obj = scene.movables[i];
    const ObjectArtifacts& oa = artifacts.objects[i];
    const Counts c = countOf(oa);
    RenderScene rs = baseScene();
    const Eigen::AlignedBox3d ob = obj.mesh.bounds();
    const double z0 = ob.min().z();
    const Eigen::Vector3d corners[4] = {{ob.min().x(), ob.min().y(), z0},
                                        {ob.max().x(), ob.min().y(), z0},
                                        {ob.max().x(), ob.max().y(), z0},
                                        {ob.min().x(), ob.max().y(), z0}};
    for (const PlacementCandidate& pc : oa.placements) {
      for (int k = 0; k < 4; ++k) {
        addLine(rs.lines, pc.X_WO * corners[k], pc.X_WO * corners[(k + 1) % 4],
                pal.movables[i] * 0.8f, 1.0f);
      }
      OverlayPoint pt;
      pt.p = pc.X_WO.translation();
      pt.colour = pal.movables[i];
      pt.radius_px = 2.5f;
      rs.points.push_back(pt);
      for (std::size_t g = 0; g < pc.grasp_clear.size() && g < obj.grasps.size(); ++g) {
        const bool clear = pc.grasp_clear[g] != 0;
        addCorridorAxis(rs.lines, scene, corridorFrame(scene, pc.X_WO * obj.grasps[g]),
                        clear ? kColourClear : kColourBlocked, clear ? 1.0f : 1.5f);
      }
    }
    for (std::size_t g = 0; g < oa.initial_grasp_clear.size() && g < obj.grasps.size(); ++g) {
      addCorridorBox(rs.lines, scene, corridorFrame(scene, obj.X_WO * obj.grasps[g]),
                     oa.initial_grasp_clear[g] ? kColourClear : kColourBlocked);
    }
    rs.caption = {
        scene.name + " / " + obj.name + ": " + std::to_string(c.placements) + " placements",
        "approaches blocked: " + std::to_string(c.initial_blocked) + " of " +
            std::to_string(c.initial_approaches) + " at the start, " + std::to_string(c.blocked) +
            " of " + std::to_string(c.approaches) + " at placements"};
    rs.legend = {{pal.movables[i], obj.name + " placements"}};
    rs.legend.insert(rs.legend.end(), marks.begin(), marks.end());
    const std::string stem = fileSafe(obj.name);
    emit(rs, top, stem + "_top.png");
    emit(rs, persp, stem + "_perspective.png");
  }
  local.commit();
  return files;
}

}  // namespace rsc
