#pragma once
// One triangle-mesh type for everything: metres, Z up, in the frame of the
// body that owns it. Loading goes through assimp (mesh_io.cpp) and cleans.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rsc/common/pose.h"

namespace rsc {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;

  bool empty() const { return triangles.empty(); }
  // The same vertices and triangles, to the bit.
  bool operator==(const TriangleMesh& o) const {
    return vertices == o.vertices && triangles == o.triangles;
  }
  bool operator!=(const TriangleMesh& o) const { return !(*this == o); }
  double surfaceArea() const;
  // Signed volume (positive for a closed, outward-oriented mesh).
  double signedVolume() const;
  Eigen::AlignedBox3d bounds() const;
  Eigen::Vector3d faceNormal(int face) const;  // unit; zero for a degenerate face
  // Volume centroid for a closed mesh; area centroid when it is not closed.
  Eigen::Vector3d centroid() const;
  // Every edge shared by exactly two faces.
  bool isClosed() const;

  TriangleMesh transformed(const Pose& X_AB) const;  // this mesh in B, result in A
  void append(const TriangleMesh& other, const Pose& X_thisOther = Pose::Identity());
};

// What cleaning changed; everything is a count.
struct MeshCleanReport {
  int welded_vertices = 0;        // vertices merged into an earlier one
  int degenerate_faces = 0;       // faces with repeated vertices or zero area, dropped
  int duplicate_faces = 0;        // same vertex set as an earlier face, dropped
  int unreferenced_vertices = 0;  // removed after face removal
  int flipped_faces = 0;          // faces reversed to make orientation consistent
  bool anyChange() const;
  std::string summary() const;  // "welded 12 vertices, dropped 2 degenerate faces" or "clean"
};

struct MeshCleanOptions {
  // Vertices closer than this (metres) are welded.
  double weld_tolerance = 1e-9;
  // Reorient each edge-connected component consistently, and closed
  // components outward (positive signed volume).
  bool fix_orientation = true;
};

// Welds, drops degenerate/duplicate faces, removes unreferenced vertices and
// (optionally) makes orientation consistent. Never throws.
MeshCleanReport cleanMesh(TriangleMesh& mesh, const MeshCleanOptions& options = {});

// At most `max_triangles` triangles standing for `mesh` (a bound on the cost
// of what reads it: support extraction), by vertex clustering on a grid
// (Rossignac-Borrel) that keeps planes and sharp edges: each triangle corner
// joins the cluster of its grid cell and of the axis direction its face's
// normal is nearest to (so the top and the bottom of a thin board stay
// apart), and a cluster's vertex minimises the squared distances to the face
// planes of its vertices (Lindstrom's quadric), within its cell. A flat face
// keeps its plane and a box its corners; curved parts move by up to a cell.
// Triangles whose corners fall into fewer than three clusters, or that turn
// over, are dropped; the result may be open along former edges (cracks
// between clusters of different directions). The grid is refined as far as
// the budget allows. Returns the mesh itself when it is within the budget.
TriangleMesh simplifyMesh(const TriangleMesh& mesh, std::size_t max_triangles);

// Throws InputError(source, ...) for a mesh that cannot be used: no triangles,
// non-finite coordinates, indices out of range.
void validateMesh(const TriangleMesh& mesh, const std::string& source);

struct MeshLoadOptions {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // applied after unit conversion
  bool clean = true;
  MeshCleanOptions clean_options;
};

// Loads OBJ, STL (ASCII/binary), PLY, DAE, glTF/GLB (anything assimp reads),
// merging every mesh of the file's node hierarchy with its node transforms.
// Units and up axis as ROS tools read them: a COLLADA <unit meter> is applied,
// its <up_axis> is ignored (coordinates are used as they are, Z up). Missing or
// broken materials/textures never stop the geometry from loading.
// Throws InputError naming the file for an unreadable file or unusable mesh.
TriangleMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options = {},
                      MeshCleanReport* report = nullptr);

// How many mesh files loadMesh has parsed in this process so far (every call
// that reaches the parser counts, failed ones included): lets a test show
// that a scene came from a cache of meshes without parsing any.
std::uint64_t meshFilesParsed();

// What loadScene and RobotModel::loadUrdf ask for a mesh before they parse
// the file with loadMesh: the (scaled, cleaned) mesh loadMesh(path, options)
// would return, or null when the source does not have it (then the file is
// parsed). A cache of meshes parsed before implements it (rsc/cache
// artifacts.h, CachedMeshes).
class MeshSource {
 public:
  virtual ~MeshSource() = default;
  virtual std::shared_ptr<const TriangleMesh> find(const std::filesystem::path& path,
                                                   const MeshLoadOptions& options) const = 0;
};

// Writers for generated geometry (tools/ and tests). Atomic: temp file + rename.
void writeObj(const std::filesystem::path& path, const TriangleMesh& mesh);
void writeBinaryStl(const std::filesystem::path& path, const TriangleMesh& mesh);

// The part of a convex polygon (its vertices in order) with x[axis] <= bound
// (keep_below) or >= bound: Sutherland-Hodgman against one plane; points
// made on the plane lie exactly on it. Empty when nothing is left.
std::vector<Eigen::Vector3d> clipPolygonToAxisPlane(const std::vector<Eigen::Vector3d>& poly,
                                                    int axis, double bound, bool keep_below);

// Closed, outward-oriented primitives centred at the origin.
TriangleMesh makeBox(const Eigen::Vector3d& size);
TriangleMesh makeCylinder(double radius, double length, int segments = 32);  // axis z
TriangleMesh makeSphere(double radius, int subdivisions = 2);                // icosphere

}  // namespace rsc
