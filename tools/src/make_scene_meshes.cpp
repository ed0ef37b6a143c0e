// rsc-make-scene-meshes: writes the meshes of the shipped scenes. The shipped
// scenes use only geometry that this tool generates, so they can be rebuilt
// (and changed) from code: `rsc-make-scene-meshes scenes`.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "rsc/geometry/error.h"
#include "rsc/geometry/mesh.h"
#include "rsc/geometry/pose.h"

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace rsc {
namespace {

// An axis-aligned box given by its min and max corners.
TriangleMesh boxFromCorners(const Vector3d& lo, const Vector3d& hi) {
  TriangleMesh m = makeBox(hi - lo);
  Pose X = Pose::Identity();
  X.translation() = 0.5 * (lo + hi);
  return m.transformed(X);
}

void write(const fs::path& dir, const std::string& name, const TriangleMesh& mesh) {
  fs::create_directories(dir);
  writeObj(dir / name, mesh);
  std::printf("  %s (%zu triangles)\n", (dir / name).string().c_str(), mesh.triangles.size());
}

// Paper Fig. 7: table, a cubicle open towards -x, and 10 cm boxes.
void planarCubicle(const fs::path& scene_dir) {
  const fs::path dir = scene_dir / "meshes";
  // Table slab: top at z = 0.
  write(dir, "table.obj", boxFromCorners({-1.0, -1.2, -0.05}, {1.4, 1.2, 0.0}));
  // Cubicle walls standing on the table: back wall and two side walls, 15 cm tall.
  TriangleMesh cubicle;
  cubicle.append(boxFromCorners({1.05, -0.16, 0.0}, {1.10, 0.16, 0.15}));
  cubicle.append(boxFromCorners({0.76, 0.11, 0.0}, {1.05, 0.16, 0.15}));
  cubicle.append(boxFromCorners({0.76, -0.16, 0.0}, {1.05, -0.11, 0.15}));
  write(dir, "cubicle.obj", cubicle);
  write(dir, "box.obj", makeBox({0.1, 0.1, 0.1}));
}

}  // namespace
}  // namespace rsc

int main(int argc, char** argv) {
  CLI::App app{"Writes the generated meshes of the shipped scenes."};
  std::string scenes_dir = "scenes";
  std::string only;
  app.add_option("SCENES_DIR", scenes_dir, "the scenes/ folder")->capture_default_str();
  app.add_option("--scene", only, "only this scene");
  CLI11_PARSE(app, argc, argv);

  const std::map<std::string, std::function<void(const fs::path&)>> generators = {
      {"planar_cubicle", rsc::planarCubicle},
  };
  try {
    for (const auto& [name, gen] : generators) {
      if (!only.empty() && only != name) continue;
      std::printf("%s:\n", name.c_str());
      gen(fs::path(scenes_dir) / name);
    }
  } catch (const rsc::InputError& e) {
    std::fprintf(stderr, "rsc-make-scene-meshes: %s\n", e.what());
    return rsc::kExitBadInput;
  }
  return rsc::kExitOk;
}
