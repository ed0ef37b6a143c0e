// Sphere models of the robot's links (issue 26, point 1): computed offline,
// stored in the cache (section link_spheres), not used by the planner yet.
#include <algorithm>
#include <cmath>

#include "rsc/mesh/sphere_cover.h"
#include "rsc/model/robot.h"
#include "rsc/preprocess/preprocess.h"

namespace rsc {

TriangleMesh linkCoveringMesh(const Link& link) {
  TriangleMesh all;
  for (const Shape& s : link.collision) {
    TriangleMesh m = s.toMesh();
    if (s.kind == Shape::Kind::Cylinder || s.kind == Shape::Kind::Sphere) {
      // toMesh's polyhedra have their vertices on the surface, so they lie
      // inside it: scaled about the shape's centre until every face plane is
      // at least the radius out (radially only, for a cylinder).
      const TriangleMesh local =
          s.kind == Shape::Kind::Cylinder ? makeCylinder(s.radius, s.length) : makeSphere(s.radius);
      double inradius = s.radius;
      for (int f = 0; f < static_cast<int>(local.triangles.size()); ++f) {
        const Eigen::Vector3d n = local.faceNormal(f);
        // A cylinder's caps are exact already.
        if (s.kind == Shape::Kind::Cylinder && std::abs(n.z()) > 0.5) continue;
        inradius = std::min(inradius, std::abs(n.dot(local.vertices[local.triangles[f][0]])));
      }
      const double k = inradius > 0 ? s.radius / inradius : 1.0;
      TriangleMesh grown = local;
      for (auto& v : grown.vertices) {
        v.x() *= k;
        v.y() *= k;
        if (s.kind == Shape::Kind::Sphere) v.z() *= k;
      }
      m = grown.transformed(s.X_LS);
    }
    all.append(m);
  }
  return all;
}

std::vector<SphereCover> computeLinkSpheres(const RobotModel& robot,
                                            const std::vector<LinkArtifacts>& links,
                                            const SphereCoverParams& params) {
  std::vector<SphereCover> out(robot.numLinks());
  for (int i = 0; i < robot.numLinks(); ++i) {
    const TriangleMesh mesh = linkCoveringMesh(robot.link(i));
    if (mesh.empty()) continue;
    const TriangleMesh* hull = i < static_cast<int>(links.size()) ? &links[i].hull : nullptr;
    out[i] = coverWithSpheres(mesh, hull ? *hull : TriangleMesh(), params);
  }
  return out;
}

SphereCoverStats sphereCoverStats(const SphereCover& cover, const TriangleMesh& hull) {
  SphereCoverStats s;
  s.spheres = static_cast<int>(cover.spheres.size());
  s.bounding_radius = cover.bounding.radius;
  s.hull_volume = hull.empty() ? 0.0 : hull.signedVolume();
  s.sphere_volume_sum = sphereVolumeSum(cover.spheres);
  s.union_volume = sphereUnionVolume(cover.spheres);
  return s;
}

}  // namespace rsc
