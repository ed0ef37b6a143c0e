// The sphere filter (sphere_filter.h) proves a link and a box apart only
// when they are: far boxes are cleared, and a box touching the link's
// surface, inside the link, or around it is never cleared (spheres cover
// surfaces only; the containment test must catch the other two).
#include <gtest/gtest.h>

#include "rsc/mesh/mesh.h"
#include "rsc/proximity/fast_hull.h"
#include "rsc/proximity/sphere_filter.h"

namespace rsc {
namespace {

// A 20 cm cube link at the origin (link frame = world). `surface_only`:
// spheres of 5 mm around the surface only (coverWithSpheres without a hull
// places no centre inside), so that nothing but the containment test can
// tell a box inside the cube from one outside.
LinkSphereModel cubeLink(bool surface_only = false) {
  std::vector<Eigen::Vector3d> pts;
  for (int c = 0; c < 8; ++c)
    pts.emplace_back(c & 1 ? 0.1 : -0.1, c & 2 ? 0.1 : -0.1, c & 4 ? 0.1 : -0.1);
  const TriangleMesh hull = fastConvexHull(pts);
  if (!surface_only) return makeLinkSphereModel({hull});
  SphereCoverParams params;
  params.margin = 0.005;
  const SphereCover cover = coverWithSpheres(hull, TriangleMesh(), params);
  return makeLinkSphereModel({hull}, &cover);
}

bool clear(const LinkSphereModel& link, const Eigen::Vector3d& c, const Eigen::Vector3d& h,
           double reach, const Pose& X_WB = Pose::Identity()) {
  const FilterBoxes boxes = filterBoxesOf({{c, h}});
  SphereFilterScratch s;
  return sphereFilterClear(link, Pose::Identity(), boxes, X_WB, reach, s);
}

TEST(SphereFilter, ClearsFarBoxesOnly) {
  const LinkSphereModel link = cubeLink();
  ASSERT_FALSE(link.empty());
  const Eigen::Vector3d small = Eigen::Vector3d::Constant(0.01);
  // Far beyond the bounding ball.
  EXPECT_TRUE(clear(link, {1.0, 0.0, 0.0}, small, 0.01));
  // Beside a face, 3 cm away, reach 0: beyond the spheres (5 mm margin) too.
  EXPECT_TRUE(clear(link, {0.1 + 0.03 + 0.01, 0.0, 0.0}, small, 0.0));
  // The same box with a reach of 3 cm: within reach of the surface.
  EXPECT_FALSE(clear(link, {0.1 + 0.03 + 0.01, 0.0, 0.0}, small, 0.03));
  // Touching the face.
  EXPECT_FALSE(clear(link, {0.1 + 0.01, 0.0, 0.0}, small, 0.0));
  // Wholly inside the link, far from its surface: no sphere meets it.
  EXPECT_FALSE(clear(link, {0.0, 0.0, 0.0}, small, 0.0));
  // A box around the whole link.
  EXPECT_FALSE(clear(link, {0.0, 0.0, 0.0}, Eigen::Vector3d::Constant(0.5), 0.0));
  // The box's own frame counts: a box 1 m away along its x axis, turned to
  // face the link's corner diagonal.
  Pose X_WB = Pose::Identity();
  X_WB.translation() = Eigen::Vector3d(0.0, 0.0, 0.0);
  X_WB.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(clear(link, {1.0, 0.0, 0.0}, small, 0.0, X_WB));
  EXPECT_FALSE(clear(link, {0.05, 0.0, 0.0}, small, 0.0, X_WB));
}

TEST(SphereFilter, ContainmentNeedsAPointOutsideTheHull) {
  const LinkSphereModel link = cubeLink(/*surface_only=*/true);
  const Eigen::Vector3d small = Eigen::Vector3d::Constant(0.01);
  // No sphere reaches a box at the centre: only the containment test keeps
  // it from being "clear".
  EXPECT_FALSE(clear(link, {0.0, 0.0, 0.0}, small, 0.0));
  EXPECT_FALSE(clear(link, {0.05, -0.04, 0.03}, small, 0.0));
  // Outside the cube, as far from its surface: clear.
  EXPECT_TRUE(clear(link, {0.0, 0.0, 0.19}, small, 0.0));
}

TEST(SphereFilter, TriangleClustersCoverEveryTriangle) {
  // A 1 m plate of 200 triangles below the link: clear at 5 cm, not when
  // the link's reach spans the gap.
  TriangleMesh plate;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      plate.vertices.emplace_back(-0.5 + 0.1 * i, -0.5 + 0.1 * j, -0.15);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      const int a = 11 * i + j;
      plate.triangles.push_back({a, a + 11, a + 1});
      plate.triangles.push_back({a + 1, a + 11, a + 12});
    }
  std::vector<int> tris;
  for (const auto& t : plate.triangles) tris.insert(tris.end(), t.begin(), t.end());
  const FilterBoxes boxes = filterBoxesOfTriangles(plate.vertices.data(), tris.data(),
                                                   static_cast<int>(plate.triangles.size()));
  const LinkSphereModel link = cubeLink();
  SphereFilterScratch s;
  EXPECT_GT(boxes.cx.size(), 1);
  EXPECT_TRUE(sphereFilterClear(link, Pose::Identity(), boxes, Pose::Identity(), 0.0, s));
  EXPECT_FALSE(sphereFilterClear(link, Pose::Identity(), boxes, Pose::Identity(), 0.06, s));
  Pose low = Pose::Identity();
  low.translation().z() = -0.051;  // the plate 1 mm above the cube's bottom face
  EXPECT_FALSE(sphereFilterClear(link, low, boxes, Pose::Identity(), 0.0, s));
}

}  // namespace
}  // namespace rsc

namespace rsc {
namespace {

// The covers rsc-preprocess caches are the ones the filter computes, and a
// cover that misses its hull's vertices is not taken.
TEST(SphereFilter, PreloadedHullCoversAreCheckedBeforeUse) {
  const TriangleMesh hull = fastConvexHull(makeBox(Eigen::Vector3d(0.3, 0.2, 0.1)));
  const SphereCover good = hullSurfaceCover(hull);
  ASSERT_FALSE(good.spheres.empty());
  for (const Eigen::Vector3d& v : hull.vertices) EXPECT_TRUE(insideSomeSphere(good.spheres, v));
  SphereCover bad;
  bad.spheres.push_back({Eigen::Vector3d(100, 100, 100), 0.01});
  const TriangleMesh other = fastConvexHull(makeBox(Eigen::Vector3d(0.31, 0.2, 0.1)));
  EXPECT_EQ(preloadHullCovers({{other, bad}}), 0u);
  EXPECT_EQ(preloadHullCovers({{hull, good}}), 1u);
  EXPECT_EQ(preloadHullCovers({{hull, good}}), 0u);  // already there
  // A model built without a cover has the preloaded spheres.
  const LinkSphereModel m = makeLinkSphereModel({hull});
  ASSERT_EQ(static_cast<std::size_t>(m.x.size()), good.spheres.size());
}

}  // namespace
}  // namespace rsc
