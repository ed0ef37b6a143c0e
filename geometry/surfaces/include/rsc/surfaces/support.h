#pragma once
// Support surfaces (DESIGN.md, offline artefact 3): the upward-facing parts of
// static obstacles where a movable object may be put down, as exact planar
// regions in world coordinates (rsc/mesh/support_region.h: the data and the
// run-time queries). CGAL does the polygon work in support.cpp; this header
// speaks Eigen and std only.
#include <vector>

#include "rsc/mesh/mesh.h"
#include "rsc/mesh/support_region.h"

namespace rsc {

// Support regions of static obstacles given in world coordinates (one mesh per
// obstacle; SupportRegion::owner indexes this vector). Ordered by owner, then
// height, then surface, then headroom. Throws InputError for non-finite
// vertices, face indices out of range or nonsensical parameters.
std::vector<SupportRegion> extractSupportRegions(const std::vector<TriangleMesh>& statics_in_world,
                                                 const SupportParams& params = {});

}  // namespace rsc
