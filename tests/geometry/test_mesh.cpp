// TriangleMesh: measures, primitives, cleaning, validation, writers and
// loadMesh over every format, the bad-input corpus and the third-party fixtures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/scenegen/shapes.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

fs::path meshData(const std::string& name) { return test::dataDir() / "meshes" / name; }

// Every face's normal points away from `inside` (valid for convex shapes).
void expectOutward(const TriangleMesh& m, const Eigen::Vector3d& inside) {
  for (int f = 0; f < static_cast<int>(m.triangles.size()); ++f) {
    const auto& t = m.triangles[f];
    const Eigen::Vector3d c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    EXPECT_GT(m.faceNormal(f).dot(c - inside), 0.0) << "face " << f;
  }
}

void expectBoxNear(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& lo,
                   const Eigen::Vector3d& hi, double tol) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(box.min()[k], lo[k], tol) << "min axis " << k;
    EXPECT_NEAR(box.max()[k], hi[k], tol) << "max axis " << k;
  }
}

// A mesh whose every triangle has its own three vertices, as an STL stores it.
TriangleMesh unwelded(const TriangleMesh& m) {
  TriangleMesh out;
  for (const auto& t : m.triangles) {
    const int base = static_cast<int>(out.vertices.size());
    for (int v : t) out.vertices.push_back(m.vertices[v]);
    out.triangles.push_back({base, base + 1, base + 2});
  }
  return out;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Text of the first <tag>...</tag> at or after `from`.
std::string textOf(const std::string& xml, const std::string& tag, std::size_t from) {
  const std::size_t open = xml.find("<" + tag + ">", from);
  if (open == std::string::npos) return {};
  const std::size_t start = open + tag.size() + 2;
  const std::size_t close = xml.find("</" + tag + ">", start);
  return close == std::string::npos ? std::string() : xml.substr(start, close - start);
}

Eigen::Vector3d parseVector3(const std::string& s) {
  std::istringstream is(s);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  is >> v.x() >> v.y() >> v.z();
  return v;
}

// ---------------------------------------------------------------------------
// Primitives and measures

TEST(MeshPrimitives, BoxHasExactAreaVolumeAndBounds) {
  const TriangleMesh box = makeBox({1.0, 2.0, 3.0});
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.triangles.size(), 12u);
  EXPECT_TRUE(box.isClosed());
  EXPECT_NEAR(box.surfaceArea(), 2.0 * (1 * 2 + 2 * 3 + 1 * 3), 1e-12);
  EXPECT_NEAR(box.signedVolume(), 6.0, 1e-12);
  expectBoxNear(box.bounds(), {-0.5, -1.0, -1.5}, {0.5, 1.0, 1.5}, 0.0);
  expectOutward(box, Eigen::Vector3d::Zero());
  EXPECT_LT((box.centroid() - Eigen::Vector3d::Zero()).norm(), 1e-12);
}

TEST(MeshPrimitives, CylinderMatchesItsPolygonalPrism) {
  const double r = 0.5, len = 2.0;
  const int n = 64;
  const TriangleMesh c = makeCylinder(r, len, n);
  EXPECT_TRUE(c.isClosed());
  const double polygon_area = 0.5 * n * r * r * std::sin(2.0 * M_PI / n);
  const double perimeter = n * 2.0 * r * std::sin(M_PI / n);
  EXPECT_NEAR(c.signedVolume(), polygon_area * len, 1e-12);
  EXPECT_NEAR(c.surfaceArea(), 2.0 * polygon_area + perimeter * len, 1e-12);
  expectBoxNear(c.bounds(), {-r, -r, -1.0}, {r, r, 1.0}, 1e-12);
  expectOutward(c, Eigen::Vector3d::Zero());
  for (const auto& v : c.vertices) {
    const double rho = std::hypot(v.x(), v.y());
    EXPECT_TRUE(rho < 1e-15 || std::abs(rho - r) < 1e-12) << rho;
  }
}

TEST(MeshPrimitives, IcosphereVerticesLieOnTheSphere) {
  const double r = 2.0;
  for (int s = 0; s <= 3; ++s) {
    const TriangleMesh sph = makeSphere(r, s);
    const std::size_t faces = 20u << (2 * s);
    EXPECT_EQ(sph.triangles.size(), faces);
    // Euler: V - E + F = 2 with E = 3F/2.
    EXPECT_EQ(sph.vertices.size(), faces / 2 + 2);
    EXPECT_TRUE(sph.isClosed());
    for (const auto& v : sph.vertices) EXPECT_NEAR(v.norm(), r, 1e-12);
    expectOutward(sph, Eigen::Vector3d::Zero());
    EXPECT_GT(sph.signedVolume(), 0.0);
    EXPECT_LT(sph.signedVolume(), 4.0 / 3.0 * M_PI * r * r * r);
  }
  // Fine enough to be within 2% of the true ball.
  EXPECT_NEAR(makeSphere(r, 3).signedVolume() / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 0.02);
}

TEST(MeshMeasures, FaceNormalOfDegenerateFaceIsZero) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}};
  EXPECT_EQ(m.faceNormal(0), Eigen::Vector3d::Zero());
  EXPECT_LT((m.faceNormal(1) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(MeshMeasures, OpenMeshHasAreaCentroid) {
  // Unit cube without its +z face: five unit squares.
  TriangleMesh box = makeBox({1, 1, 1});
  box.triangles.erase(box.triangles.begin() + 2, box.triangles.begin() + 4);
  EXPECT_FALSE(box.isClosed());
  EXPECT_LT((box.centroid() - Eigen::Vector3d(0, 0, -0.1)).norm(), 1e-12);
  // Closed: the volume centroid, wherever the box is.
  const Pose X = poseFromXyzRpy({1, -2, 3}, {0.3, 0.2, 0.1});
  const TriangleMesh moved = makeBox({1, 2, 3}).transformed(X);
  EXPECT_LT((moved.centroid() - X.translation()).norm(), 1e-12);
  // A cone-like solid: tetrahedron centroid is the vertex mean.
  TriangleMesh tet;
  tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_LT((tet.centroid() - Eigen::Vector3d(0.25, 0.25, 0.25)).norm(), 1e-15);
}

TEST(MeshMeasures, TransformedAndAppend) {
  const TriangleMesh box = makeBox({1, 2, 3});
  const Pose X_AB = poseFromXyzRpy({5, 0, -1}, {0, 0, M_PI / 2});
  const TriangleMesh moved = box.transformed(X_AB);
  EXPECT_NEAR(moved.signedVolume(), 6.0, 1e-12);
  EXPECT_NEAR(moved.surfaceArea(), 22.0, 1e-12);
  // 90 degrees about z: x extent becomes the y extent.
  expectBoxNear(moved.bounds(), {4.0, -0.5, -2.5}, {6.0, 0.5, 0.5}, 1e-12);
  for (int f = 0; f < 12; ++f) {
    EXPECT_LT((moved.faceNormal(f) - X_AB.linear() * box.faceNormal(f)).norm(), 1e-12);
  }

  TriangleMesh both = box;
  both.append(makeSphere(1.0, 1), Pose(Eigen::Translation3d(10, 0, 0)));
  EXPECT_EQ(both.vertices.size(), 8u + 42u);
  EXPECT_EQ(both.triangles.size(), 12u + 80u);
  EXPECT_TRUE(both.isClosed());
  EXPECT_NEAR(both.signedVolume(), 6.0 + makeSphere(1.0, 1).signedVolume(), 1e-12);
  expectBoxNear(both.bounds(), {-0.5, -1, -1.5}, {11, 1, 1.5}, 1e-12);
}

// ---------------------------------------------------------------------------
// Cleaning and validation

TEST(MeshClean, UnweldedBoxWeldsToEightVertices) {
  TriangleMesh m = unwelded(makeBox({1, 2, 3}));
  ASSERT_EQ(m.vertices.size(), 36u);
  EXPECT_FALSE(m.isClosed());
  const MeshCleanReport r = cleanMesh(m);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(r.welded_vertices, 28);
  EXPECT_EQ(r.degenerate_faces, 0);
  EXPECT_EQ(r.duplicate_faces, 0);
  EXPECT_EQ(r.unreferenced_vertices, 0);
  EXPECT_EQ(r.flipped_faces, 0);
  EXPECT_EQ(r.summary(), "welded 28 vertices");
  EXPECT_TRUE(m.isClosed());
  EXPECT_NEAR(m.signedVolume(), 6.0, 1e-12);
}

TEST(MeshClean, DropsDegenerateAndDuplicateFaces) {
  TriangleMesh m = makeBox({1, 1, 1});
  // Vertex 8: midpoint of edge 0-1, so face (0, 8, 1) has zero area.
  m.vertices.push_back(0.5 * (m.vertices[0] + m.vertices[1]));
  m.triangles.push_back({0, 0, 1});  // repeated index
  m.triangles.push_back({0, 8, 1});  // zero area
  const auto t3 = m.triangles[3], t5 = m.triangles[5];
  m.triangles.push_back({t3[1], t3[2], t3[0]});  // same face, rotated
  m.triangles.push_back({t5[0], t5[2], t5[1]});  // same face, reversed
  const MeshCleanReport r = cleanMesh(m);
  EXPECT_EQ(r.degenerate_faces, 2);
  EXPECT_EQ(r.duplicate_faces, 2);
  EXPECT_EQ(r.unreferenced_vertices, 1);
  EXPECT_EQ(r.welded_vertices, 0);
  EXPECT_EQ(r.flipped_faces, 0);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(m.isClosed());
  EXPECT_NEAR(m.signedVolume(), 1.0, 1e-12);
  EXPECT_EQ(r.summary(),
            "dropped 2 degenerate faces, dropped 2 duplicate faces, removed 1 unreferenced "
            "vertex");
}

TEST(MeshClean, ReorientsFlippedFacesOutward) {
  TriangleMesh m = makeBox({1, 2, 3});
  // Face 0 is among them, so the search starts from a wrong face.
  for (int f : {0, 5, 7}) std::swap(m.triangles[f][1], m.triangles[f][2]);
  EXPECT_LT(m.signedVolume(), 6.0 - 1e-9);
  const MeshCleanReport r = cleanMesh(m);
  EXPECT_EQ(r.flipped_faces, 3);
  EXPECT_NEAR(m.signedVolume(), 6.0, 1e-12);
  expectOutward(m, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.summary(), "flipped 3 faces");

  // Entirely inside out: every face is reversed.
  TriangleMesh inside_out = makeSphere(1.0, 2);
  for (auto& t : inside_out.triangles) std::swap(t[0], t[1]);
  EXPECT_LT(inside_out.signedVolume(), 0.0);
  EXPECT_EQ(cleanMesh(inside_out).flipped_faces, 320);
  EXPECT_GT(inside_out.signedVolume(), 0.0);
  expectOutward(inside_out, Eigen::Vector3d::Zero());
}

TEST(MeshClean, OpenComponentKeepsItsMajorityOrientation) {
  TriangleMesh m = makeBox({1, 1, 1});
  m.triangles.erase(m.triangles.begin() + 2, m.triangles.begin() + 4);  // open top
  std::swap(m.triangles[0][1], m.triangles[0][2]);  // the BFS seed is the odd one
  const MeshCleanReport r = cleanMesh(m);
  EXPECT_EQ(r.flipped_faces, 1);
  expectOutward(m, Eigen::Vector3d::Zero());
}

TEST(MeshClean, ComponentsAreOrientedIndependently) {
  TriangleMesh m = makeBox({1, 1, 1});
  TriangleMesh far = makeBox({1, 1, 1});
  for (auto& t : far.triangles) std::swap(t[1], t[2]);
  m.append(far, Pose(Eigen::Translation3d(5, 0, 0)));
  const MeshCleanReport r = cleanMesh(m);
  EXPECT_EQ(r.flipped_faces, 12);
  EXPECT_NEAR(m.signedVolume(), 2.0, 1e-12);
}

TEST(MeshClean, BoxesSharingAnEdgeAreNotReoriented) {
  // After welding, the edge x = y = 0.5 belongs to four faces; it says nothing
  // about relative orientation, so nothing may be flipped across it.
  TriangleMesh m = makeBox({1, 1, 1});
  m.append(makeBox({1, 1, 1}), Pose(Eigen::Translation3d(1, 1, 0)));
  const MeshCleanReport r = cleanMesh(m);
  EXPECT_EQ(r.welded_vertices, 2);
  EXPECT_EQ(r.flipped_faces, 0);
  EXPECT_NEAR(m.signedVolume(), 2.0, 1e-12);
}

TEST(MeshClean, WeldToleranceIsRespected) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-4, 0, 0}, {1, 1e-4, 0}, {0, 1, 1e-4}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  TriangleMesh exact = m;
  EXPECT_EQ(cleanMesh(exact).duplicate_faces, 0);
  EXPECT_EQ(exact.triangles.size(), 2u);
  MeshCleanOptions loose;
  loose.weld_tolerance = 1e-3;
  const MeshCleanReport r = cleanMesh(m, loose);
  EXPECT_EQ(r.welded_vertices, 3);
  EXPECT_EQ(r.duplicate_faces, 1);
  EXPECT_EQ(m.triangles.size(), 1u);
}

TEST(MeshClean, HashGridWeldMatchesBruteForce) {
  const unsigned seed = 20240607u;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> centre(-1.0, 1.0), jitter(-0.004, 0.004);
  const double tol = 0.005;
  TriangleMesh m;
  for (int c = 0; c < 300; ++c) {
    const Eigen::Vector3d p(centre(rng), centre(rng), centre(rng));
    for (int k = 0; k < 4; ++k)
      m.vertices.push_back(p + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
  }
  std::shuffle(m.vertices.begin(), m.vertices.end(), rng);
  const int n = static_cast<int>(m.vertices.size());
  for (int i = 0; i + 2 < n; i += 3) m.triangles.push_back({i, i + 1, i + 2});
  // Greedy reference: a vertex is welded when an earlier kept vertex is within tol.
  std::vector<int> kept;
  int expected_welds = 0;
  for (int i = 0; i < n; ++i) {
    bool near = false;
    for (int j : kept) near = near || (m.vertices[i] - m.vertices[j]).norm() <= tol;
    if (near)
      ++expected_welds;
    else
      kept.push_back(i);
  }
  MeshCleanOptions opt;
  opt.weld_tolerance = tol;
  opt.fix_orientation = false;
  const MeshCleanReport r = cleanMesh(m, opt);
  EXPECT_EQ(r.welded_vertices, expected_welds) << "seed " << seed;
  for (const auto& t : m.triangles) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT((m.vertices[t[a]] - m.vertices[t[(a + 1) % 3]]).norm(), 0.0) << "seed " << seed;
    }
  }
}

TEST(MeshClean, SummaryNamesEveryChange) {
  MeshCleanReport r;
  EXPECT_FALSE(r.anyChange());
  EXPECT_EQ(r.summary(), "clean");
  r.welded_vertices = 12;
  r.degenerate_faces = 2;
  r.duplicate_faces = 1;
  r.flipped_faces = 3;
  EXPECT_TRUE(r.anyChange());
  EXPECT_EQ(r.summary(),
            "welded 12 vertices, dropped 2 degenerate faces, dropped 1 duplicate face, "
            "flipped 3 faces");
  TriangleMesh box = makeBox({1, 1, 1});
  EXPECT_EQ(cleanMesh(box).summary(), "clean");
}

TEST(MeshValidate, RejectsUnusableMeshes) {
  EXPECT_THROW_MSG(validateMesh(TriangleMesh{}, "empty.obj"), InputError,
                   "empty.obj: mesh has no triangles");
  TriangleMesh bad_index = makeBox({1, 1, 1});
  bad_index.triangles[4][2] = 8;
  EXPECT_THROW_MSG(validateMesh(bad_index, "idx.obj"), InputError,
                   "idx.obj: face 4: vertex index 8 out of range");
  TriangleMesh negative = makeBox({1, 1, 1});
  negative.triangles[0][0] = -1;
  EXPECT_THROW_MSG(validateMesh(negative, "neg.obj"), InputError, "out of range");
  TriangleMesh nan = makeBox({1, 1, 1});
  nan.vertices[3].y() = std::nan("");
  EXPECT_THROW_MSG(validateMesh(nan, "nan.obj"), InputError, "nan.obj: vertex 3: non-finite");
  nan.vertices[3].y() = INFINITY;
  EXPECT_THROW_MSG(validateMesh(nan, "inf.obj"), InputError, "non-finite");
  // Cleaning never throws on such input and keeps the problem visible.
  TriangleMesh nan_clean = nan;
  EXPECT_NO_THROW(cleanMesh(nan_clean));
  EXPECT_THROW_MSG(validateMesh(nan_clean, "inf.obj"), InputError, "non-finite");
  TriangleMesh idx_clean = bad_index;
  EXPECT_NO_THROW(cleanMesh(idx_clean));
  EXPECT_THROW_MSG(validateMesh(idx_clean, "idx.obj"), InputError, "out of range");
  EXPECT_NO_THROW(validateMesh(makeBox({1, 1, 1}), "box"));
}

// ---------------------------------------------------------------------------
// Writers and round trips

TEST(MeshIo, ObjRoundTripKeepsGeometry) {
  const fs::path dir = test::tempDir("mesh_obj");
  const TriangleMesh m = makeSphere(0.3, 2).transformed(poseFromXyzRpy({1, 2, 3}, {0.1, 0.2, 0.3}));
  writeObj(dir / "s.obj", m);
  MeshCleanReport r;
  const TriangleMesh back = loadMesh(dir / "s.obj", {}, &r);
  // assimp hands out one vertex per face corner; welding restores the sharing.
  EXPECT_EQ(r.degenerate_faces + r.duplicate_faces + r.flipped_faces, 0);
  ASSERT_EQ(back.vertices.size(), m.vertices.size());
  ASSERT_EQ(back.triangles.size(), m.triangles.size());
  EXPECT_TRUE(back.isClosed());
  // assimp stores single-precision floats.
  EXPECT_NEAR(back.surfaceArea(), m.surfaceArea(), 1e-6);
  EXPECT_NEAR(back.signedVolume(), m.signedVolume(), 1e-6);
  expectBoxNear(back.bounds(), m.bounds().min(), m.bounds().max(), 1e-6);
  for (const auto& v : back.vertices) {
    double nearest = INFINITY;
    for (const auto& w : m.vertices) nearest = std::min(nearest, (v - w).norm());
    EXPECT_LT(nearest, 1e-6);
  }
  // Only the file itself is left in the directory, no temporary.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(MeshIo, BinaryStlRoundTripWeldsBack) {
  const fs::path dir = test::tempDir("mesh_stl");
  const TriangleMesh box =
      makeBox({0.1, 0.2, 0.3}).transformed(poseFromXyzRpy({1, 0, 0}, {0, 0, 0.5}));
  writeBinaryStl(dir / "b.stl", box);
  EXPECT_EQ(fs::file_size(dir / "b.stl"), 84u + 50u * 12u);
  MeshCleanReport r;
  const TriangleMesh back = loadMesh(dir / "b.stl", {}, &r);
  EXPECT_EQ(r.welded_vertices, 28);
  EXPECT_EQ(back.vertices.size(), 8u);
  EXPECT_EQ(back.triangles.size(), 12u);
  EXPECT_TRUE(back.isClosed());
  // Single-precision floats in the file.
  EXPECT_NEAR(back.signedVolume(), box.signedVolume(), 1e-7);
  EXPECT_NEAR(back.surfaceArea(), box.surfaceArea(), 1e-6);
  expectBoxNear(back.bounds(), box.bounds().min(), box.bounds().max(), 1e-6);
  // Without cleaning the raw STL soup comes back.
  MeshLoadOptions raw;
  raw.clean = false;
  EXPECT_EQ(loadMesh(dir / "b.stl", raw).vertices.size(), 36u);

  // Overwriting replaces the file.
  writeBinaryStl(dir / "b.stl", makeSphere(1.0, 0));
  EXPECT_EQ(loadMesh(dir / "b.stl").triangles.size(), 20u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(MeshIo, WritersReportFailure) {
  const fs::path missing_dir = test::tempDir("mesh_wfail") / "no" / "such" / "dir";
  EXPECT_THROW_MSG(writeObj(missing_dir / "x.obj", makeBox({1, 1, 1})), InputError, "x.obj");
  EXPECT_THROW_MSG(writeBinaryStl(missing_dir / "x.stl", makeBox({1, 1, 1})), InputError, "x.stl");
  fs::remove_all(test::tempDir("mesh_wfail"));
}

TEST(MeshIo, ScaleOptionAppliesAndKeepsOrientation) {
  const fs::path dir = test::tempDir("mesh_scale");
  writeObj(dir / "box.obj", makeBox({1, 1, 1}));
  MeshLoadOptions opt;
  opt.scale = {2, 3, 4};
  const TriangleMesh big = loadMesh(dir / "box.obj", opt);
  expectBoxNear(big.bounds(), {-1, -1.5, -2}, {1, 1.5, 2}, 1e-12);
  EXPECT_NEAR(big.signedVolume(), 24.0, 1e-12);
  // A mirroring scale must not turn the mesh inside out.
  opt.scale = {-1, 1, 1};
  EXPECT_NEAR(loadMesh(dir / "box.obj", opt).signedVolume(), 1.0, 1e-12);
  fs::remove_all(dir);
}

TEST(MeshIo, AsciiPlyTetrahedron) {
  const TriangleMesh m = loadMesh(meshData("tetra.ply"));
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_TRUE(m.isClosed());
  EXPECT_NEAR(m.surfaceArea(), 1.5 + std::sqrt(3.0) / 2.0, 1e-6);
  EXPECT_NEAR(m.signedVolume(), 1.0 / 6.0, 1e-7);
}

TEST(MeshIo, AsciiStlWithUpperCaseExtension) {
  // The solid's name contains keywords; only the geometry counts.
  MeshCleanReport r;
  const TriangleMesh m = loadMesh(meshData("TETRA_ASCII.STL"), {}, &r);
  EXPECT_EQ(r.welded_vertices, 8);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_TRUE(m.isClosed());
  EXPECT_NEAR(m.surfaceArea(), 1.5 + std::sqrt(3.0) / 2.0, 1e-6);
  EXPECT_NEAR(m.signedVolume(), 1.0 / 6.0, 1e-7);
}

TEST(MeshIo, GltfWithEmbeddedBufferAppliesNodeTransform) {
  // The node scales the unit tetrahedron by 2 and moves it to (1, 2, 3).
  const TriangleMesh m = loadMesh(meshData("tetra_scaled.gltf"));
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(m.surfaceArea(), 4.0 * (1.5 + std::sqrt(3.0) / 2.0), 1e-5);
  EXPECT_NEAR(m.signedVolume(), 8.0 / 6.0, 1e-6);
  expectBoxNear(m.bounds(), {1, 2, 3}, {3, 4, 5}, 1e-6);
}

TEST(MeshIo, ColladaUnitAppliedUpAxisIgnored) {
  // 10 x 20 x 30 cm box at x = 5 cm, declared Y_UP: ROS keeps z as it is.
  for (const char* name :
       {"box_cm_yup.dae", "box_missing_texture.dae", "box_image_no_source.dae"}) {
    SCOPED_TRACE(name);
    MeshCleanReport r;
    const TriangleMesh m = loadMesh(meshData(name), {}, &r);
    EXPECT_EQ(m.vertices.size(), 8u);
    EXPECT_EQ(m.triangles.size(), 12u);
    // assimp computes in single precision.
    expectBoxNear(m.bounds(), {0.05, 0, 0}, {0.15, 0.2, 0.3}, 1e-7);
    EXPECT_NEAR(m.signedVolume(), 0.1 * 0.2 * 0.3, 1e-9);
    EXPECT_TRUE(m.isClosed());
  }
  // assimp 5.2 by default rotates Z_UP files (not Y_UP ones) to Y up; the
  // rotation must not happen here either.
  const TriangleMesh mm = loadMesh(meshData("box_mm_zup.dae"));
  expectBoxNear(mm.bounds(), {0.005, 0, 0}, {0.015, 0.02, 0.03}, 1e-8);
  EXPECT_NEAR(mm.signedVolume(), 0.01 * 0.02 * 0.03, 1e-12);
  // options.scale comes after the unit.
  MeshLoadOptions opt;
  opt.scale = {10, 10, 10};
  expectBoxNear(loadMesh(meshData("box_cm_yup.dae"), opt).bounds(), {0.5, 0, 0}, {1.5, 2, 3}, 1e-6);
}

TEST(MeshIo, ObjWithMissingMaterialLoads) {
  const TriangleMesh m = loadMesh(meshData("missing_mtl.obj"));
  EXPECT_EQ(m.triangles.size(), 2u);  // the quad, triangulated
  EXPECT_NEAR(m.surfaceArea(), 1.0, 1e-12);
}

// ---------------------------------------------------------------------------
// Bad input: every message names the file and says what is wrong.

TEST(MeshIo, BadInputCorpus) {
  const fs::path bad = test::dataDir() / "meshes" / "bad";
  struct Case {
    const char* file;
    const char* message;
  };
  const Case cases[] = {
      {"truncated.stl", "truncated binary STL: header declares 12 triangles"},
      {"nan.obj", "non-finite vertex coordinate"},
      {"no_faces.stl", "mesh has no triangles"},
      {"index_out_of_range.obj", "index out of range"},
      {"garbage.ply", "PLY: missing 'ply' magic"},
      {"garbage.dae", "cannot load mesh: Unable to read file, malformed XML"},
      {"truncated_header.ply", "PLY: header has no end_header line"},
      {"face_without_vertices.ply", "PLY: face without vertices"},
      {"bad_number.stl", "bad_number.stl:5: ASCII STL: expected three numbers after 'vertex'"},
      {"bad_unit.dae", "COLLADA <unit meter=\"one hundredth\"> is not a positive number"},
      {"two_vertex_facet.stl", "two_vertex_facet.stl:7: ASCII STL: facet with 2 vertices"},
      {"empty.obj", "mesh file is empty"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const fs::path p = bad / c.file;
    ASSERT_TRUE(fs::exists(p));
    EXPECT_THROW_MSG(loadMesh(p), InputError, c.message);
    EXPECT_THROW_MSG(loadMesh(p), InputError, p.string());
  }
  EXPECT_THROW_MSG(loadMesh(bad / "no_such_mesh.stl"), InputError,
                   (bad / "no_such_mesh.stl").string() + ": mesh file does not exist");
  EXPECT_THROW_MSG(loadMesh(bad), InputError, "not a regular file");
}

TEST(MeshIo, NonTriangleGeometryIsDropped) {
  // A mesh of only lines has no triangles.
  const fs::path dir = test::tempDir("mesh_lines");
  std::ofstream(dir / "lines.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n";
  EXPECT_THROW_MSG(loadMesh(dir / "lines.obj"), InputError, "no triangles");
  std::ofstream(dir / "mixed.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nl 1 4\nf 1 2 3\n";
  const TriangleMesh m = loadMesh(dir / "mixed.obj");
  EXPECT_EQ(m.triangles.size(), 1u);
  EXPECT_NEAR(m.surfaceArea(), 0.5, 1e-12);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------
// Third-party fixtures (skipped when ../shared/fixtures is absent)

bool isMeshFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".stl" || ext == ".dae" || ext == ".obj" || ext == ".ply" || ext == ".gltf" ||
         ext == ".glb";
}

TEST(MeshFixtures, EveryMeshFileLoads) {
  RSC_REQUIRE_FIXTURES(fixtures);
  int count = 0;
  for (const char* sub : {"objects", "robots"}) {
    if (!fs::is_directory(fixtures / sub)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(fixtures / sub)) {
      if (!entry.is_regular_file() || !isMeshFile(entry.path())) continue;
      ++count;
      SCOPED_TRACE(entry.path().string());
      try {
        const TriangleMesh m = loadMesh(entry.path());
        EXPECT_FALSE(m.empty());
        EXPECT_TRUE(m.bounds().min().allFinite() && m.bounds().max().allFinite());
        EXPECT_GT(m.surfaceArea(), 0.0);
        if (m.isClosed()) {
          EXPECT_GT(m.signedVolume(), 0.0);
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
      }
    }
  }
  EXPECT_GT(count, 50) << "fixture meshes found";
}

TEST(MeshFixtures, CafeTableTopMatchesItsSdf) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path model = fixtures / "objects/gazebo_models/cafe_table";
  const std::string sdf = readText(model / "model.sdf");
  // The collision box "surface": its pose z plus half its height is the top.
  const std::size_t surface = sdf.find("<collision name=\"surface\">");
  ASSERT_NE(surface, std::string::npos);
  const Eigen::Vector3d pose_xyz = parseVector3(textOf(sdf, "pose", surface));
  const Eigen::Vector3d size = parseVector3(textOf(sdf, "size", surface));
  ASSERT_GT(size.z(), 0.0);
  const double top = pose_xyz.z() + 0.5 * size.z();
  // The visual mesh is used unscaled and without a pose.
  const std::size_t visual = sdf.find("<visual");
  ASSERT_NE(visual, std::string::npos);
  EXPECT_EQ(sdf.find("<scale>", visual), std::string::npos);
  EXPECT_EQ(sdf.find("<pose>", visual), std::string::npos);

  const TriangleMesh table = loadMesh(model / "meshes/cafe_table.dae");
  const Eigen::AlignedBox3d b = table.bounds();
  EXPECT_NEAR(b.max().z(), top, 0.005);
  EXPECT_NEAR(b.min().z(), 0.0, 0.005);
  EXPECT_NEAR(b.max().x() - b.min().x(), size.x(), 0.01);
  EXPECT_NEAR(b.max().y() - b.min().y(), size.y(), 0.01);
}

TEST(MeshFixtures, CordlessDrillDaeMatchesStl) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path dir = fixtures / "objects/gazebo_models/cordless_drill/meshes";
  // The DAE says Y_UP and centimetre-ish units; the STL is plain metres, Z up.
  const TriangleMesh dae = loadMesh(dir / "cordless_drill.dae");
  const TriangleMesh stl = loadMesh(dir / "cordless_drill.stl");
  expectBoxNear(dae.bounds(), stl.bounds().min(), stl.bounds().max(), 1e-3);
  EXPECT_NEAR(dae.surfaceArea(), stl.surfaceArea(), 0.02 * stl.surfaceArea());
}

TEST(MeshFixtures, YcbDrillHasPlausibleSize) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path dir = fixtures / "objects/ycb/ycb/035_power_drill/google_16k";
  for (const char* name : {"textured.obj", "textured_vhacd.stl"}) {
    SCOPED_TRACE(name);
    const Eigen::Vector3d extent = loadMesh(dir / name).bounds().sizes();
    // A power drill is about 19 cm long and 5 cm thick.
    EXPECT_GT(extent.maxCoeff(), 0.15);
    EXPECT_LT(extent.maxCoeff(), 0.25);
    EXPECT_GT(extent.minCoeff(), 0.03);
  }
}

TEST(MeshFixtures, PumaStlInInchesScalesToMetres) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path root = fixtures / "robots/puma560_description";
  const std::string urdf = readText(root / "urdf/puma560_robot.urdf");
  int checked = 0;
  // Each visual: <mesh filename=".../meshes/puma_linkN.stl" scale="sx sy sz"/>.
  for (std::size_t at = urdf.find("meshes/puma_link"); at != std::string::npos;
       at = urdf.find("meshes/puma_link", at + 1)) {
    const std::size_t name_end = urdf.find('"', at);
    const std::size_t tag_end = urdf.find("/>", at);
    const std::size_t scale_at = urdf.find("scale=\"", at);
    ASSERT_TRUE(name_end != std::string::npos && scale_at != std::string::npos &&
                scale_at < tag_end);
    const std::string file = urdf.substr(at + 7, name_end - at - 7);
    const std::size_t scale_end = urdf.find('"', scale_at + 7);
    const Eigen::Vector3d scale = parseVector3(urdf.substr(scale_at + 7, scale_end - scale_at - 7));
    SCOPED_TRACE(file);
    EXPECT_NEAR(scale.x(), 0.0254, 1e-12);
    const TriangleMesh raw = loadMesh(root / "meshes" / file);
    MeshLoadOptions opt;
    opt.scale = scale;
    const TriangleMesh metres = loadMesh(root / "meshes" / file, opt);
    const Eigen::Vector3d raw_size = raw.bounds().sizes();
    const Eigen::Vector3d size = metres.bounds().sizes();
    EXPECT_LT((size - raw_size.cwiseProduct(scale)).norm(), 1e-6);
    // Puma links are centimetres to most of a metre; in inches they look huge.
    EXPECT_GT(raw_size.maxCoeff(), 1.0);
    EXPECT_GT(size.maxCoeff(), 0.01);
    EXPECT_LT(size.maxCoeff(), 1.0);
    ++checked;
  }
  EXPECT_GE(checked, 7);
  // The big upper arm: 0.5 m or so, like the metre-unit DAE of the same link.
  MeshLoadOptions opt;
  opt.scale = Eigen::Vector3d::Constant(0.0254);
  const double arm = loadMesh(root / "meshes/puma_link3.stl", opt).bounds().sizes().maxCoeff();
  const double arm_dae = loadMesh(root / "meshes/puma560_link3.dae").bounds().sizes().maxCoeff();
  EXPECT_NEAR(arm, arm_dae, 0.1 * arm_dae);
}

}  // namespace
}  // namespace rsc

namespace rsc {
namespace {

// A valid binary PLY (double coordinates; the workshop's vise, 48 triangles)
// that assimp 5.2 turns into faces without indices, which crashed its
// post-processing: the loader validates the importer's output first, so the
// file either loads as the closed mesh it is or fails with an InputError that
// names the file; never a crash.
TEST(MeshIo, BinaryPlyThatAssimpMisreadsFailsCleanly) {
  const fs::path p = test::dataDir() / "meshes" / "vise_binary_double.ply";
  try {
    const TriangleMesh m = loadMesh(p);
    EXPECT_EQ(m.triangles.size(), 48u);
    EXPECT_GT(m.signedVolume(), 0.0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Validation failed"), std::string::npos) << e.what();
    std::printf("  assimp cannot read it: %s\n", e.what());
  }
}

// simplifyMesh keeps what support extraction needs of a box: its corners,
// its planes, its volume; within the budget it changes nothing.
TEST(SimplifyMesh, TessellatedBoxBecomesACoarseBoxWithinTheBudget) {
  const Eigen::Vector3d lo(-0.6, -0.4, 0.7), hi(0.6, 0.4, 0.75);
  const TriangleMesh dense = shapes::tessellatedBox(lo, hi, 20000);
  ASSERT_GE(dense.triangles.size(), 19000u);
  ASSERT_TRUE(dense.isClosed());
  EXPECT_NEAR(dense.signedVolume(), 1.2 * 0.8 * 0.05, 1e-12);
  for (std::size_t budget : {1000u, 200u}) {
    SCOPED_TRACE("budget " + std::to_string(budget));
    const TriangleMesh m = simplifyMesh(dense, budget);
    EXPECT_LE(m.triangles.size(), budget);
    EXPECT_GE(m.triangles.size(), 12u);
    EXPECT_TRUE(m.bounds().min().isApprox(lo, 1e-9)) << m.bounds().min().transpose();
    EXPECT_TRUE(m.bounds().max().isApprox(hi, 1e-9)) << m.bounds().max().transpose();
    // Every vertex stays on the box's surface.
    for (const auto& v : m.vertices) {
      const double d = std::min({v.x() - lo.x(), hi.x() - v.x(), v.y() - lo.y(), hi.y() - v.y(),
                                 v.z() - lo.z(), hi.z() - v.z()});
      EXPECT_NEAR(d, 0.0, 1e-9) << v.transpose();
    }
    // Upward area: the top, nearly all of it.
    double up = 0.0;
    for (int f = 0; f < static_cast<int>(m.triangles.size()); ++f)
      if (m.faceNormal(f).z() > 0.999) {
        const auto& t = m.triangles[f];
        up +=
            0.5 *
            (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
      }
    EXPECT_NEAR(up, 1.2 * 0.8, 0.01 * 1.2 * 0.8);
  }
  const TriangleMesh same = simplifyMesh(dense, dense.triangles.size());
  EXPECT_EQ(same.triangles, dense.triangles);
}

}  // namespace
}  // namespace rsc
