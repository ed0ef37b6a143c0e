#pragma once
// Support regions (DESIGN.md, offline artefact 3) as data: exact planar
// regions in world coordinates where a movable object may be put down, and
// the double-precision queries the run-time stages ask of them. They are
// built offline by extractSupportRegions (rsc/surfaces/support.h, CGAL).
#include <Eigen/Core>
#include <array>
#include <limits>
#include <vector>

namespace rsc {

// Parameters of extractSupportRegions (rsc/surfaces/support.h); data here so
// that the cache can fingerprint them without CGAL.
struct SupportParams {
  // A face supports when the angle between its normal and +z is at most this.
  double normal_tolerance_deg = 3.0;
  // Level upward faces whose heights differ by at most this (single linkage),
  // and upward edge neighbours within this of each other's plane, form one
  // plane; also the slack for "in the plane" in the cover tests below.
  double height_tolerance = 1e-4;
  // Polygons (connected pieces) smaller than this (m^2) are dropped, and a
  // region left without polygons with them.
  double min_region_area = 1e-4;
  // Static geometry less than this far above a surface removes the part of the
  // surface under it (nothing can be put there).
  double min_headroom = 0.02;
  // Covers above a surface are grouped into headroom levels: a level starting
  // at gap g takes the covers with gap <= g + max(headroom_resolution,
  // headroom_relative_resolution * g), and its headroom is g (conservative).
  // After max_headroom_levels levels the last one takes all remaining covers.
  // This bounds the regions per surface when something curved hangs above it.
  double headroom_resolution = 0.01;
  double headroom_relative_resolution = 0.5;
  int max_headroom_levels = 6;
  // Weld, drop duplicate faces and make orientation consistent and outward
  // (cleanMesh) on a copy of each obstacle first, so that duplicated or flipped
  // faces do not change the answer. Only an open mesh whose faces mostly point
  // the wrong way stays wrong.
  bool clean_input = true;
  // Cost cap: an obstacle with more triangles than this is simplified to at
  // most this many (simplifyMesh, before cleaning) before anything else, so
  // that support extraction takes seconds, not minutes, on a scanned or
  // finely tessellated mesh; its flat faces keep their planes and corners,
  // so the regions found change little. 0: no limit.
  int max_triangles = 100000;
};

// A polygon with holes in the world xy plane. CGAL's convention: the outer
// boundary is counter-clockwise, holes are clockwise, no repeated closing
// vertex; boundaries may touch at single vertices (as Boolean operations
// leave them), never cross.
struct Polygon2 {
  std::vector<Eigen::Vector2d> outer;
  std::vector<std::vector<Eigen::Vector2d>> holes;
};

// A (nearly) horizontal patch of supporting area with one headroom.
//
// Construction (extractSupportRegions):
//  1. Upward faces (normal within normal_tolerance_deg of +z) of each static
//     obstacle are grouped into planes: edge neighbours whose corners lie on
//     each other's plane (within height_tolerance), and level faces of one
//     obstacle at the same height (single linkage). The xy projections of one
//     plane are united (CGAL join); each connected component of that union is
//     one *surface*.
//  2. Covers: every static triangle, of any obstacle including the owner,
//     with a non-vertical normal and an xy bounding box overlapping the
//     surface's, that
//      - rises above the plane (a corner more than height_tolerance above it):
//        its part above the plane covers with gap = the lowest height of that
//        part above the plane. This is conservative: a sloped cover counts as
//        if it were flat at its lowest point.
//      - or lies in the plane facing down: the underside of something resting
//        on the surface, gap 0. (This trusts orientation: a reversed copy of
//        the surface would remove it. Cleaning drops exact reversed copies.)
//     Upward faces in the plane are support, never covers; upward faces of
//     closed components are skipped too (a downward face of the same solid, or
//     its cross-section in step 3, is always below them).
//  3. Removed (CGAL difference): the projections of covers with
//     gap < min_headroom (under a board too low, under an object resting on
//     the surface), and the cross-section just above the plane of every closed
//     (every edge on an even number of faces) mesh component that reaches
//     through it (a post through a board, a box
//     sunk into a table), found by ray parity: the symmetric difference of the
//     projections of the component's faces above that level.
//  4. The rest is split by headroom: covers are sorted by gap and grouped into
//     levels (see SupportParams); level by level, the part of what is left
//     that lies under the level's covers becomes a region whose headroom is the
//     level's smallest gap. What no cover overlaps has headroom +inf. So
//     headroom never exceeds the free height above any point of the region; it
//     falls short of it by at most the level's width plus the rise of a
//     sloped cover.
//  5. Pieces below min_region_area are dropped; each region is triangulated
//     (CGAL constrained Delaunay triangulation, faces marked inside by nesting
//     level).
// All polygon operations and areas use CGAL's exact kernel
// (Exact_predicates_exact_constructions_kernel); coordinates and areas are
// rounded to double only at the end.
struct SupportRegion {
  int owner = -1;       // index of the static obstacle in the input vector
  int surface = -1;     // regions with the same surface id together form one connected surface
  double height = 0.0;  // world z of the plane at the area centroid of its faces
  // The plane z = plane.x() * x + plane.y() * y + plane.z(); exactly
  // (0, 0, height) for level faces, tilted by at most normal_tolerance_deg.
  Eigen::Vector3d plane = Eigen::Vector3d::Zero();
  // Disjoint pieces (a surface may be cut apart by things resting on it).
  std::vector<Polygon2> polygons;
  double area = 0.0;  // exact area of the polygons, rounded once to double
  double headroom = std::numeric_limits<double>::infinity();  // free height above, +inf if open
  // Constrained triangulation of the polygons, counter-clockwise, in world xy.
  // Their areas sum to `area` up to rounding of the vertices.
  std::vector<std::array<Eigen::Vector2d, 3>> triangles;

  // World z of the surface above p_xy.
  double heightAt(const Eigen::Vector2d& p_xy) const {
    return plane.x() * p_xy.x() + plane.y() * p_xy.y() + plane.z();
  }
};

// Signed area by the shoelace formula (outer minus holes), in double; for
// checks and consumers that do not need exactness.
double polygonArea(const Polygon2& polygon);

// Whether p_xy lies in one of the region's polygons (boundary points may go
// either way).
bool regionContains(const SupportRegion& region, const Eigen::Vector2d& p_xy);

}  // namespace rsc
