#pragma once
// Convex covers of a mesh's surface (issue 26): a few convex pieces whose
// union holds every point of every triangle. Tighter than the mesh's one
// convex hull for a bent or hollow body (an arm link with a joint housing at
// each end, a shelf), and still a quick first test: two bodies whose covers
// do not meet have surfaces that do not cross.
#include <cstddef>
#include <vector>

#include "rsc/mesh/mesh.h"

namespace rsc {

struct SurfaceCoverOptions {
  // At most 2^max_depth pieces.
  int max_depth = 2;
  // The pieces of a bisection stay when their hulls add up to at most
  // (1 - min_gain) of the volume of the hull they replace.
  double min_gain = 0.05;
  // Pieces of fewer triangles (clipped polygons) are not split.
  std::size_t min_triangles = 8;
  // A closed mesh whose hull is at most this much larger than its volume
  // is convex enough: its one hull.
  double convex_slack = 0.05;
};

// Convex hulls (closed, outward-oriented; fastConvexHull) whose union holds
// the surface of `mesh`. Each is the hull of the mesh's triangles clipped to
// one box of a recursive bisection (across the longest side of each piece's
// box), so it holds those triangles' pieces, and together the pieces make up
// every triangle. Bisections are undone, bottom up, where they do not gain
// min_gain of the volume; a closed mesh within convex_slack of its hull's
// volume (a convex one) gets its one hull. (Hull volumes decide, not the
// mesh's: a piece covers the surface only, so that a cell of a solid body's
// interior needs none.) Nothing is claimed about the interior of a closed mesh. Empty for an
// empty mesh.
std::vector<TriangleMesh> convexSurfaceCover(const TriangleMesh& mesh,
                                             const SurfaceCoverOptions& options = {});

}  // namespace rsc
