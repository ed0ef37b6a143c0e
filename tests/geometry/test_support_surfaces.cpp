// Support-surface extraction: known areas, heights and headrooms of furniture
// built from boxes, robustness to mesh defects, and a real Gazebo mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "rsc/common/error.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/scenegen/shapes.h"
#include "rsc/surfaces/support.h"
#include "test_support.h"

// Under -DRSC_SANITIZE=ON, UBSan's vptr check rejects downcasts inside CGAL's
// arrangements, which the support-surface code uses (a known false positive;
// tests/data/support/ubsan.supp). The runtime reads this hook; otherwise unused.
extern "C" const char* __ubsan_default_options() {
  return "suppressions=" RSC_TEST_DATA_DIR "/support/ubsan.supp";
}

namespace rsc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Pose at(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// Axis-aligned box with the given size whose centre is at c.
TriangleMesh box(const Eigen::Vector3d& size, const Eigen::Vector3d& c) {
  return makeBox(size).transformed(at(c.x(), c.y(), c.z()));
}

// A table: a top of w x d x t whose upper face is at height h, on four legs
// of leg x leg at the corners, standing on z = 0.
TriangleMesh table(double w, double d, double h, double t = 0.04, double leg = 0.05) {
  TriangleMesh m = box({w, d, t}, {0, 0, h - t / 2});
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      m.append(
          box({leg, leg, h - t}, {sx * (w / 2 - leg / 2), sy * (d / 2 - leg / 2), (h - t) / 2}));
    }
  }
  return m;
}

// A tube (annulus in plan) with n segments, radii r < R, from z0 to z1;
// closed and outward-oriented.
TriangleMesh tube(double r, double R, double z0, double z1, int n) {
  TriangleMesh m;
  for (double z : {z0, z1}) {
    for (double rad : {R, r}) {
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        m.vertices.emplace_back(rad * std::cos(a), rad * std::sin(a), z);
      }
    }
  }
  auto ob = [&](int i) { return i % n; };
  auto ib = [&](int i) { return n + i % n; };
  auto ot = [&](int i) { return 2 * n + i % n; };
  auto it = [&](int i) { return 3 * n + i % n; };
  for (int i = 0; i < n; ++i) {
    const int j = i + 1;
    m.triangles.push_back({ot(i), ot(j), it(j)});  // top, facing up
    m.triangles.push_back({ot(i), it(j), it(i)});
    m.triangles.push_back({ob(i), ib(j), ob(j)});  // bottom, facing down
    m.triangles.push_back({ob(i), ib(i), ib(j)});
    m.triangles.push_back({ob(i), ob(j), ot(j)});  // outer wall
    m.triangles.push_back({ob(i), ot(j), ot(i)});
    m.triangles.push_back({ib(i), it(j), ib(j)});  // inner wall, facing the axis
    m.triangles.push_back({ib(i), it(i), it(j)});
  }
  return m;
}

double regularPolygonArea(double radius, int n) {
  return 0.5 * n * radius * radius * std::sin(2 * M_PI / n);
}

double triangleArea(const std::array<Eigen::Vector2d, 3>& t) {
  const Eigen::Vector2d a = t[1] - t[0], b = t[2] - t[0];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}

double relErr(double got, double want) { return std::abs(got - want) / std::abs(want); }

// Invariants every extraction must satisfy: the triangulation covers the
// polygons exactly, is counter-clockwise and inside; areas agree.
void expectConsistent(const std::vector<SupportRegion>& regions) {
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const SupportRegion& r = regions[i];
    SCOPED_TRACE("region " + std::to_string(i));
    ASSERT_FALSE(r.polygons.empty());
    double poly_area = 0.0;
    for (const Polygon2& p : r.polygons) poly_area += polygonArea(p);
    EXPECT_LT(relErr(poly_area, r.area), 1e-9);
    double tri_area = 0.0;
    for (const auto& t : r.triangles) {
      const double a = triangleArea(t);
      EXPECT_GT(a, 0.0);
      tri_area += a;
      const Eigen::Vector2d c = (t[0] + t[1] + t[2]) / 3.0;
      EXPECT_TRUE(regionContains(r, c)) << "triangle centroid " << c.transpose();
    }
    EXPECT_LT(relErr(tri_area, r.area), 1e-9);
    EXPECT_GT(r.headroom, 0.0);
  }
}

TEST(SupportSurfaces, BoxTableGivesOneRegionOfItsTopArea) {
  const double w = 1.2, d = 0.8, h = 0.75;
  const auto regions = extractSupportRegions({table(w, d, h)});
  ASSERT_EQ(regions.size(), 1u);
  const SupportRegion& r = regions[0];
  EXPECT_EQ(r.owner, 0);
  EXPECT_LT(relErr(r.area, w * d), 1e-9);
  EXPECT_LT(relErr(r.height, h), 1e-9);
  EXPECT_EQ(r.plane.x(), 0.0);
  EXPECT_EQ(r.plane.y(), 0.0);
  EXPECT_EQ(r.plane.z(), r.height);
  EXPECT_EQ(r.headroom, kInf);
  ASSERT_EQ(r.polygons.size(), 1u);
  EXPECT_TRUE(r.polygons[0].holes.empty());
  EXPECT_GT(polygonArea(r.polygons[0]), 0.0);  // outer boundary counter-clockwise
  for (const auto& p : r.polygons[0].outer) {
    EXPECT_NEAR(std::abs(p.x()), w / 2, 1e-12);
    EXPECT_NEAR(std::abs(p.y()), d / 2, 1e-12);
  }
  EXPECT_TRUE(regionContains(r, {0.5, 0.3}));
  EXPECT_FALSE(regionContains(r, {0.7, 0.0}));
  expectConsistent(regions);
}

TEST(SupportSurfaces, FloorUnderTableIsSplitByHeadroomAndLegsAreHoles) {
  const double w = 1.2, d = 0.8, h = 0.75, t = 0.04, leg = 0.05, floor = 4.0;
  const std::vector<TriangleMesh> statics = {box({floor, floor, 0.1}, {0, 0, -0.05}),
                                             table(w, d, h, t, leg)};
  const auto regions = extractSupportRegions(statics);
  ASSERT_EQ(regions.size(), 3u);
  // Ordered by owner, then height, then headroom.
  const SupportRegion& under = regions[0];
  const SupportRegion& open = regions[1];
  const SupportRegion& top = regions[2];
  EXPECT_EQ(under.owner, 0);
  EXPECT_EQ(open.owner, 0);
  EXPECT_EQ(under.surface, open.surface);  // one floor, two headrooms
  EXPECT_EQ(top.owner, 1);
  EXPECT_NEAR(under.height, 0.0, 1e-12);
  EXPECT_LT(relErr(under.headroom, h - t), 1e-9);
  EXPECT_EQ(open.headroom, kInf);
  EXPECT_EQ(top.headroom, kInf);
  EXPECT_LT(relErr(under.area, w * d - 4 * leg * leg), 1e-9);
  EXPECT_LT(relErr(open.area, floor * floor - w * d), 1e-9);
  EXPECT_LT(relErr(top.area, w * d), 1e-9);
  // A leg's footprint is nowhere.
  const Eigen::Vector2d in_leg(w / 2 - leg / 2, d / 2 - leg / 2);
  for (const auto& r : regions) {
    if (r.owner == 0) {
      EXPECT_FALSE(regionContains(r, in_leg));
    }
  }
  EXPECT_TRUE(regionContains(under, {0, 0}));
  EXPECT_TRUE(regionContains(open, {1.5, 1.5}));
  expectConsistent(regions);
}

// Two sides, N boards between them, a top panel resting on the sides.
struct Bookshelf {
  double inner_width = 0.8, depth = 0.3, side = 0.02, board = 0.02, height = 1.6;
  std::vector<double> board_bottoms = {0.0, 0.35, 0.75, 1.2};
  TriangleMesh mesh() const {
    TriangleMesh m;
    const double sx = inner_width / 2 + side / 2;
    m.append(box({side, depth, height}, {-sx, 0, height / 2}));
    m.append(box({side, depth, height}, {sx, 0, height / 2}));
    for (double z : board_bottoms)
      m.append(box({inner_width, depth, board}, {0, 0, z + board / 2}));
    m.append(box({inner_width + 2 * side, depth, board}, {0, 0, height + board / 2}));
    return m;
  }
};

TEST(SupportSurfaces, BookshelfGivesBoardsWithGapsAsHeadroomAndAnOpenTop) {
  Bookshelf shelf;
  const auto regions = extractSupportRegions({shelf.mesh()});
  const std::size_t n = shelf.board_bottoms.size();
  ASSERT_EQ(regions.size(), n + 1);
  for (std::size_t k = 0; k < n; ++k) {
    SCOPED_TRACE("board " + std::to_string(k));
    const double top = shelf.board_bottoms[k] + shelf.board;
    const double next = k + 1 < n ? shelf.board_bottoms[k + 1] : shelf.height;
    EXPECT_LT(relErr(regions[k].height, top), 1e-9);
    EXPECT_LT(relErr(regions[k].headroom, next - top), 1e-9);
    EXPECT_LT(relErr(regions[k].area, shelf.inner_width * shelf.depth), 1e-9);
  }
  // The top panel; the tops of the sides under it are covered at zero height.
  EXPECT_LT(relErr(regions[n].height, shelf.height + shelf.board), 1e-9);
  EXPECT_EQ(regions[n].headroom, kInf);
  EXPECT_LT(relErr(regions[n].area, (shelf.inner_width + 2 * shelf.side) * shelf.depth), 1e-9);
  expectConsistent(regions);
}

// Cost cap (SupportParams::max_triangles): a finely tessellated table with a
// board above half of it, each of 20,000 triangles, gives the same regions
// with a budget of 1000 triangles as without one: heights exact, areas and
// headroom within 1 %.
TEST(SupportSurfaces, MeshOverTheTriangleBudgetIsSimplifiedKeepingItsRegions) {
  const TriangleMesh top = shapes::tessellatedBox({-0.6, -0.4, 0.70}, {0.6, 0.4, 0.75}, 20000);
  const TriangleMesh board = shapes::tessellatedBox({0.0, -0.4, 1.05}, {0.6, 0.4, 1.08}, 20000);
  ASSERT_GE(top.triangles.size(), 19000u);
  SupportParams exact;
  exact.max_triangles = 0;
  SupportParams capped;
  capped.max_triangles = 1000;
  const auto want = extractSupportRegions({top, board}, exact);
  const auto got = extractSupportRegions({top, board}, capped);
  ASSERT_EQ(want.size(), 3u);  // under the board, beside it, the board's top
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    SCOPED_TRACE("region " + std::to_string(k));
    EXPECT_EQ(got[k].owner, want[k].owner);
    EXPECT_NEAR(got[k].height, want[k].height, 1e-9);
    EXPECT_LT(relErr(got[k].area, want[k].area), 0.01) << got[k].area << " vs " << want[k].area;
    if (std::isfinite(want[k].headroom))
      EXPECT_LT(relErr(got[k].headroom, want[k].headroom), 0.01);
    else
      EXPECT_EQ(got[k].headroom, kInf);
  }
  expectConsistent(got);
  capped.max_triangles = -1;
  EXPECT_THROW_MSG(extractSupportRegions({top}, capped), InputError, "max_triangles");
}

TEST(SupportSurfaces, BoardTooCloseBelowAnotherIsRemoved) {
  Bookshelf shelf;
  shelf.board_bottoms = {0.0, 0.035, 0.5};  // 15 mm over the first board
  SupportParams params;
  params.min_headroom = 0.02;
  const auto regions = extractSupportRegions({shelf.mesh()}, params);
  ASSERT_EQ(regions.size(), 3u);
  EXPECT_LT(relErr(regions[0].height, 0.055), 1e-9);
  EXPECT_LT(relErr(regions[1].height, 0.52), 1e-9);
  // With a smaller limit, the low gap is kept as headroom.
  params.min_headroom = 0.01;
  const auto more = extractSupportRegions({shelf.mesh()}, params);
  ASSERT_EQ(more.size(), 4u);
  EXPECT_LT(relErr(more[0].headroom, 0.015), 1e-9);
}

TEST(SupportSurfaces, AnnulusAreaIsOuterMinusInner) {
  const double r = 0.2, R = 0.5, z1 = 0.3;
  const int n = 48;
  const TriangleMesh m = tube(r, R, 0.0, z1, n);
  ASSERT_GT(m.signedVolume(), 0.0);
  const auto regions = extractSupportRegions({m});
  ASSERT_EQ(regions.size(), 1u);
  const SupportRegion& reg = regions[0];
  EXPECT_LT(relErr(reg.area, regularPolygonArea(R, n) - regularPolygonArea(r, n)), 1e-9);
  EXPECT_LT(relErr(reg.height, z1), 1e-9);
  ASSERT_EQ(reg.polygons.size(), 1u);
  ASSERT_EQ(reg.polygons[0].holes.size(), 1u);
  EXPECT_LT(polygonArea({reg.polygons[0].holes[0], {}}), 0.0);  // holes clockwise
  EXPECT_FALSE(regionContains(reg, {0, 0}));
  EXPECT_TRUE(regionContains(reg, {0.35, 0}));
  expectConsistent(regions);
}

TEST(SupportSurfaces, TiltBeyondToleranceGivesNothingWithinGivesTheProjection) {
  const double w = 1.0, d = 0.6;
  for (double deg : {3.5, 5.0, 30.0, 60.0}) {
    Pose X = at(0, 0, 1);
    X.linear() = rotationFromRpy({deg * M_PI / 180, 0, 0});
    EXPECT_TRUE(extractSupportRegions({makeBox({w, d, 0.1}).transformed(X)}).empty())
        << deg << " degrees";
  }
  const double deg = 2.0, th = deg * M_PI / 180;
  Pose X = at(0.3, -0.2, 1);
  X.linear() = rotationFromRpy({th, 0, 0});
  const TriangleMesh m = makeBox({w, d, 0.1}).transformed(X);
  const auto regions = extractSupportRegions({m});
  ASSERT_EQ(regions.size(), 1u);
  // The top's projection: w x d cos(tilt).
  EXPECT_LT(relErr(regions[0].area, w * d * std::cos(th)), 1e-9);
  // The plane passes through the top's corners.
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      const Eigen::Vector3d p = X * Eigen::Vector3d(sx * w / 2, sy * d / 2, 0.05);
      EXPECT_NEAR(regions[0].heightAt(p.head<2>()), p.z(), 1e-12);
    }
  }
  expectConsistent(regions);
}

void expectSameRegions(const std::vector<SupportRegion>& got,
                       const std::vector<SupportRegion>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_LT(relErr(got[i].area, want[i].area), 1e-12) << "region " << i;
    EXPECT_EQ(got[i].height, want[i].height) << "region " << i;
    EXPECT_EQ(got[i].headroom, want[i].headroom) << "region " << i;
  }
}

TEST(SupportSurfaces, DuplicatedOrFlippedFacesDoNotChangeTheAnswer) {
  const std::vector<TriangleMesh> base = {box({3, 3, 0.1}, {0, 0, -0.05}), table(1.2, 0.8, 0.75)};
  const auto want = extractSupportRegions(base);
  ASSERT_EQ(want.size(), 3u);

  auto isTop = [](const TriangleMesh& m, int f) {
    return m.faceNormal(f).z() > 0.99 && std::abs(m.vertices[m.triangles[f][0]].z() - 0.75) < 1e-9;
  };
  {  // every top triangle twice
    auto s = base;
    const int nf = static_cast<int>(s[1].triangles.size());
    for (int f = 0; f < nf; ++f) {
      if (isTop(s[1], f)) s[1].triangles.push_back(s[1].triangles[f]);
    }
    SCOPED_TRACE("duplicated");
    expectSameRegions(extractSupportRegions(s), want);
  }
  {  // a reversed copy of every top triangle (a double-sided top)
    auto s = base;
    const int nf = static_cast<int>(s[1].triangles.size());
    for (int f = 0; f < nf; ++f) {
      if (!isTop(s[1], f)) continue;
      auto t = s[1].triangles[f];
      std::swap(t[1], t[2]);
      s[1].triangles.push_back(t);
    }
    SCOPED_TRACE("double-sided");
    expectSameRegions(extractSupportRegions(s), want);
  }
  {  // one top triangle wound the wrong way
    auto s = base;
    for (int f = 0; f < static_cast<int>(s[1].triangles.size()); ++f) {
      if (isTop(s[1], f)) {
        std::swap(s[1].triangles[f][1], s[1].triangles[f][2]);
        break;
      }
    }
    SCOPED_TRACE("one flipped");
    expectSameRegions(extractSupportRegions(s), want);
  }
  {  // both meshes inside out, and their vertices unwelded
    std::vector<TriangleMesh> s;
    for (const auto& m : base) {
      TriangleMesh soup;
      for (auto t : m.triangles) {
        const int k = static_cast<int>(soup.vertices.size());
        for (int v : t) soup.vertices.push_back(m.vertices[v]);
        soup.triangles.push_back({k, k + 2, k + 1});
      }
      s.push_back(soup);
    }
    SCOPED_TRACE("inside out, unwelded");
    expectSameRegions(extractSupportRegions(s), want);
  }
}

TEST(SupportSurfaces, SomethingRestingOrBuiltOnASurfaceCutsItsFootprint) {
  const double w = 1.2, d = 0.8, h = 0.75, s = 0.2;
  const double top_area = w * d, footprint = s * s;
  auto withBoxAt = [&](double bottom) {
    return std::vector<TriangleMesh>{table(w, d, h), box({s, s, s}, {0.1, 0.1, bottom + s / 2})};
  };
  {  // resting exactly: a hole in the table, and the box top
    const auto regions = extractSupportRegions(withBoxAt(h));
    ASSERT_EQ(regions.size(), 2u);
    EXPECT_LT(relErr(regions[0].area, top_area - footprint), 1e-9);
    EXPECT_EQ(regions[0].headroom, kInf);
    ASSERT_EQ(regions[0].polygons.size(), 1u);
    EXPECT_EQ(regions[0].polygons[0].holes.size(), 1u);
    EXPECT_FALSE(regionContains(regions[0], {0.1, 0.1}));
    EXPECT_LT(relErr(regions[1].height, h + s), 1e-9);
    expectConsistent(regions);
  }
  {  // sunk 5 mm into the top: its vertical walls cross the plane
    const auto regions = extractSupportRegions(withBoxAt(h - 0.005));
    ASSERT_EQ(regions.size(), 2u);
    EXPECT_LT(relErr(regions[0].area, top_area - footprint), 1e-9);
    EXPECT_EQ(regions[0].headroom, kInf);
  }
  {  // hovering 1 cm above: less than min_headroom, so no room either
    const auto regions = extractSupportRegions(withBoxAt(h + 0.01));
    ASSERT_EQ(regions.size(), 2u);
    EXPECT_LT(relErr(regions[0].area, top_area - footprint), 1e-9);
  }
  {  // hovering 10 cm above: the part under it has 10 cm headroom
    const auto regions = extractSupportRegions(withBoxAt(h + 0.1));
    ASSERT_EQ(regions.size(), 3u);
    EXPECT_LT(relErr(regions[0].area, footprint), 1e-9);
    EXPECT_LT(relErr(regions[0].headroom, 0.1), 1e-9);
    EXPECT_LT(relErr(regions[1].area, top_area - footprint), 1e-9);
    EXPECT_EQ(regions[1].headroom, kInf);
    EXPECT_EQ(regions[0].surface, regions[1].surface);
    expectConsistent(regions);
  }
  {  // a post through a board, as one obstacle: the board loses the post's section
    TriangleMesh m = box({1.0, 0.5, 0.02}, {0, 0, 0.5});
    m.append(box({0.1, 0.1, 1.0}, {0.2, 0, 0.5}));
    const auto regions = extractSupportRegions({m});
    ASSERT_EQ(regions.size(), 2u);
    EXPECT_LT(relErr(regions[0].area, 0.5 - 0.01), 1e-9);
    EXPECT_LT(relErr(regions[0].height, 0.51), 1e-9);
    EXPECT_LT(relErr(regions[1].height, 1.0), 1e-9);  // the post's top
    EXPECT_LT(relErr(regions[1].area, 0.01), 1e-9);
  }
}

TEST(SupportSurfaces, TinyRegionsAreDropped) {
  // A 5 mm post on the floor has a 25 mm^2 top: below the default 1 cm^2.
  const std::vector<TriangleMesh> statics = {box({1, 1, 0.1}, {0, 0, -0.05}),
                                             box({0.005, 0.005, 0.5}, {0, 0, 0.25})};
  const auto regions = extractSupportRegions(statics);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_EQ(regions[0].owner, 0);
  EXPECT_LT(relErr(regions[0].area, 1.0 - 0.005 * 0.005), 1e-9);
  SupportParams params;
  params.min_region_area = 1e-6;
  EXPECT_EQ(extractSupportRegions(statics, params).size(), 2u);
}

TEST(SupportSurfaces, BadInputThrowsInputError) {
  TriangleMesh m = makeBox({1, 1, 1});
  TriangleMesh nan = m;
  nan.vertices[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_MSG(extractSupportRegions({m, nan}), InputError, "static obstacle 1");
  TriangleMesh bad_index = m;
  bad_index.triangles[2][1] = 99;
  EXPECT_THROW_MSG(extractSupportRegions({bad_index}), InputError, "face 2");
  SupportParams params;
  params.normal_tolerance_deg = 95;
  EXPECT_THROW_MSG(extractSupportRegions({m}, params), InputError, "normal_tolerance_deg");
  EXPECT_TRUE(extractSupportRegions({}).empty());
  EXPECT_TRUE(extractSupportRegions({TriangleMesh{}}).empty());
}

// Height of the lowest face of `mesh` above (x, y, z), or +inf: a brute-force
// vertical ray cast, independent of the extraction.
double freeHeightAbove(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = kInf;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-15) continue;
    const double u = ((p.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (p.y() - a.y())) / det;
    const double v = ((b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y())) / det;
    if (u < 0 || v < 0 || u + v > 1) continue;
    const double z = a.z() + u * (b.z() - a.z()) + v * (c.z() - a.z());
    if (z > p.z()) best = std::min(best, z - p.z());
  }
  return best;
}

TEST(SupportSurfaces, HeadroomUnderACurvedCoverIsNeverTooHigh) {
  // A faceted ball hanging over a table: the table splits into headroom
  // levels, at most max_headroom_levels of them plus the open part.
  const double h = 0.75, radius = 0.3, centre_z = 1.2;
  Pose X = at(0.1, 0, centre_z);
  const TriangleMesh ball = makeSphere(radius, 3).transformed(X);
  const std::vector<TriangleMesh> statics = {table(1.4, 1.0, h), ball};
  for (int max_levels : {1, 3, 6}) {
    SCOPED_TRACE("max_headroom_levels " + std::to_string(max_levels));
    SupportParams params;
    params.max_headroom_levels = max_levels;
    const auto regions = extractSupportRegions(statics, params);
    std::vector<const SupportRegion*> table_regions;
    double shadow = 0.0;
    for (const auto& r : regions) {
      if (r.owner != 0) continue;
      table_regions.push_back(&r);
      if (r.headroom < kInf) shadow += r.area;
    }
    EXPECT_GE(static_cast<int>(table_regions.size()), 2);
    EXPECT_LE(static_cast<int>(table_regions.size()), max_levels + 1);
    // The ball's shadow: a little less than the disc of its radius.
    EXPECT_GT(shadow, 0.9 * M_PI * radius * radius);
    EXPECT_LT(shadow, M_PI * radius * radius);
    expectConsistent(regions);
    // Every triangle corner and centroid (pulled slightly inwards) has at
    // least the region's headroom above it; open regions have nothing above.
    for (const SupportRegion* r : table_regions) {
      for (const auto& t : r->triangles) {
        const Eigen::Vector2d c = (t[0] + t[1] + t[2]) / 3.0;
        for (const Eigen::Vector2d& q : {c, t[0], t[1], t[2]}) {
          const Eigen::Vector2d p = q + 1e-6 * (c - q);
          const double free = freeHeightAbove(ball, {p.x(), p.y(), r->height});
          if (r->headroom == kInf) {
            EXPECT_EQ(free, kInf) << p.transpose();
          } else {
            EXPECT_GE(free, r->headroom - 1e-9) << p.transpose();
          }
        }
      }
    }
  }
}

TEST(SupportSurfaces, SameInputSameOutput) {
  Pose X = at(0.1, 0, 1.2);
  const std::vector<TriangleMesh> statics = {table(1.4, 1.0, 0.75),
                                             makeSphere(0.3, 2).transformed(X)};
  const auto a = extractSupportRegions(statics);
  const auto b = extractSupportRegions(statics);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].area, b[i].area);
    ASSERT_EQ(a[i].triangles.size(), b[i].triangles.size());
    for (std::size_t k = 0; k < a[i].triangles.size(); ++k) {
      for (int j = 0; j < 3; ++j) EXPECT_EQ(a[i].triangles[k][j], b[i].triangles[k][j]);
    }
  }
}

// The <box> collisions of a Gazebo model.sdf: name -> (pose of the box
// centre in the model frame, size). Only what these fixtures use.
struct SdfBox {
  Pose X_MB = Pose::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};
std::map<std::string, SdfBox> sdfCollisionBoxes(const std::filesystem::path& sdf_path) {
  std::ifstream in(sdf_path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string sdf = ss.str();
  // Text between `open` and `close` inside [from, to), or "" if absent.
  auto between = [&](const std::string& open, const std::string& close, std::size_t from,
                     std::size_t to) {
    const std::size_t a = sdf.find(open, from);
    if (a == std::string::npos || a >= to) return std::string();
    const std::size_t b = sdf.find(close, a + open.size());
    if (b == std::string::npos || b > to) return std::string();
    return sdf.substr(a + open.size(), b - a - open.size());
  };
  std::map<std::string, SdfBox> boxes;
  const std::string tag = "<collision name=\"";
  for (std::size_t at = sdf.find(tag); at != std::string::npos; at = sdf.find(tag, at + 1)) {
    const std::size_t end = sdf.find("</collision>", at);
    if (end == std::string::npos) break;
    const std::string name = between(tag, "\"", at, end);
    const std::string pose_text = between("<pose>", "</pose>", at, end);
    const std::string box_text = between("<box>", "</box>", at, end);
    const std::string size_text = between("<size>", "</size>", at, end);
    if (name.empty() || box_text.empty() || size_text.empty()) continue;  // boxes only
    std::istringstream pose(pose_text.empty() ? "0 0 0 0 0 0" : pose_text), size(size_text);
    Eigen::Vector3d xyz, rpy;
    SdfBox b;
    pose >> xyz.x() >> xyz.y() >> xyz.z() >> rpy.x() >> rpy.y() >> rpy.z();
    size >> b.size.x() >> b.size.y() >> b.size.z();
    b.X_MB = poseFromXyzRpy(xyz, rpy);
    boxes[name] = b;
  }
  return boxes;
}

// The Gazebo cafe table's visual mesh: its top must be where model.sdf's
// "surface" collision box puts it (pose z + half its height).
TEST(SupportSurfaces, GazeboCafeTableTopIsAtTheSdfHeight) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const auto dir = fixtures / "objects" / "gazebo_models" / "cafe_table";
  if (!std::filesystem::exists(dir / "model.sdf")) GTEST_SKIP() << "no cafe_table in fixtures";
  const auto boxes = sdfCollisionBoxes(dir / "model.sdf");
  ASSERT_EQ(boxes.count("surface"), 1u) << "unexpected model.sdf layout";
  const SdfBox& surface = boxes.at("surface");
  const double top_z = surface.X_MB.translation().z() + surface.size.z() / 2;  // 0.755 + 0.02
  // The visual has no <pose> or <scale>: the mesh is used as it is.
  const TriangleMesh mesh = loadMesh(dir / "meshes" / "cafe_table.dae");
  const auto regions = extractSupportRegions({mesh});
  // The top only: the column's top is under it and the base is a sloped frustum.
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_NEAR(regions[0].height, top_z, 0.001);
  EXPECT_EQ(regions[0].headroom, kInf);
  // The visual top is 0.9144 m (36 in) square, the collision box 0.913 m.
  EXPECT_NEAR(regions[0].area, surface.size.x() * surface.size.y(), 0.01);
  const Eigen::AlignedBox3d bounds = mesh.bounds();
  EXPECT_LT(relErr(regions[0].height, bounds.max().z()), 1e-12);
  expectConsistent(regions);
}

// The Gazebo bookshelf (box collisions): bottom, two shelves and a top. The
// boards reach 5 mm into the back panel, which therefore cuts a strip off
// each; the top joins the tops of the sides and the back.
TEST(SupportSurfaces, GazeboBookshelfGivesFourRegionsWithTheGapsAsHeadroom) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const auto sdf = fixtures / "objects" / "gazebo_models" / "bookshelf" / "model.sdf";
  if (!std::filesystem::exists(sdf)) GTEST_SKIP() << "no bookshelf in fixtures";
  const auto boxes = sdfCollisionBoxes(sdf);
  ASSERT_EQ(boxes.size(), 7u) << "unexpected model.sdf layout";
  TriangleMesh shelf;
  for (const auto& [name, b] : boxes) shelf.append(makeBox(b.size), b.X_MB);
  const auto regions = extractSupportRegions({shelf});
  ASSERT_EQ(regions.size(), 4u);
  auto top = [&](const char* n) {
    return boxes.at(n).X_MB.translation().z() + boxes.at(n).size.z() / 2;
  };
  auto bottom = [&](const char* n) {
    return boxes.at(n).X_MB.translation().z() - boxes.at(n).size.z() / 2;
  };
  const char* boards[] = {"bottom", "low_shelf", "high_shelf", "top"};
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(boards[k]);
    EXPECT_NEAR(regions[k].height, top(boards[k]), 1e-9);
    if (k < 3) {
      EXPECT_NEAR(regions[k].headroom, bottom(boards[k + 1]) - top(boards[k]), 1e-9);
      EXPECT_NEAR(regions[k].area, 0.88 * 0.395, 1e-9);
    } else {
      EXPECT_EQ(regions[k].headroom, kInf);
      // x in [-0.46, 0.46], y in [-0.395, 0.005], plus the back's 5 mm beyond.
      EXPECT_NEAR(regions[k].area, 0.92 * 0.4 + 0.9 * 0.005, 1e-9);
    }
  }
  expectConsistent(regions);
}

}  // namespace
}  // namespace rsc
