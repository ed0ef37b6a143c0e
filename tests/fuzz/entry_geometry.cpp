// Entries of the loaders in rsc::geometry: scene YAML, URDF, meshes.
#include <cstring>
#include <string>

#include "fuzz_entries.h"
#include "fuzz_util.h"
#include "rsc/common/error.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"

namespace rsc::fuzz {
namespace {

namespace fs = std::filesystem;

// WORK/scene-root/tests/data/rsc/fuzz: the depth of tests/data/rsc/NAME, so
// that the test scenes' ../../../../scenes/... reach scene-root/scenes (a
// link to the source tree's scenes); robot/ and meshes/ beside scene.yaml are
// the shipped planar_cubicle's, ../robot and ../meshes tests/data/preprocess's.
fs::path prepareSceneRoot() {
  const fs::path root = workDir() / "scene-root";
  const fs::path rsc_dir = root / "tests" / "data" / "rsc";
  const fs::path dir = rsc_dir / "fuzz";
  const fs::path src = sourceDir();
  link(src / "scenes", root / "scenes");
  link(src / "scenes" / "planar_cubicle" / "robot", dir / "robot");
  link(src / "scenes" / "planar_cubicle" / "meshes", dir / "meshes");
  link(src / "tests" / "data" / "preprocess" / "robot", rsc_dir / "robot");
  link(src / "tests" / "data" / "preprocess" / "meshes", rsc_dir / "meshes");
  return dir;
}

}  // namespace

bool fuzzScene(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir = prepareSceneRoot();
  writeBytes(dir / "scene.yaml", data, size);
  return accepted([&] { (void)loadScene(dir); });
}

bool fuzzUrdf(const std::uint8_t* data, std::size_t size) {
  // Four levels below the work folder: loadUrdf looks for packages in the
  // URDF's folder and 3 ancestors, which then stay inside it.
  static const fs::path dir = [] {
    const fs::path d = workDir() / "urdf" / "a" / "b" / "c";
    link(sourceDir() / "tests" / "data" / "urdf" / "meshes", d / "meshes");
    return d;
  }();
  writeBytes(dir / "robot.urdf", data, size);
  UrdfLoadOptions options;
  options.package_path = {sourceDir() / "scenes" / "common"};
  return accepted([&] { (void)RobotModel::loadUrdf(dir / "robot.urdf", options); });
}

bool fuzzMesh(const std::uint8_t* data, std::size_t size) {
  auto startsWith = [&](const char* s) {
    return size >= std::strlen(s) && std::memcmp(data, s, std::strlen(s)) == 0;
  };
  std::uint32_t n = 0;
  if (size >= 84) std::memcpy(&n, data + 80, 4);
  const char* ext = startsWith("ply")                                               ? ".ply"
                    : startsWith("solid") || (size >= 84 && size == 84 + 50ull * n) ? ".stl"
                                                                                    : ".obj";
  const fs::path file = workDir() / (std::string("mesh") + ext);
  writeBytes(file, data, size);
  return accepted([&] { (void)loadMesh(file); });
}

}  // namespace rsc::fuzz
