#pragma once
// Procedural meshes for the shipped 3D scenes (issue #5, item 5): the tools of
// the paper's Fig. 1 (hammer, fan, gear) and the workshop of Fig. 6 (drill,
// pulley, door, benches, shelves, cabinet), plus the building blocks they are
// made of (extrusion, lathe revolution, union of boxes).
//
// Conventions shared by every generator:
// - metres, Z up, the object frame O; the object rests on z = 0 in its
//   upright pose (its lowest point is exactly at z = 0);
// - the origin is at the bottom centre: on the axis of symmetry for turned
//   objects (gear, pulley, fan base), at the centre of the bounding box in x
//   and y otherwise (stated per generator where it differs);
// - the front of furniture (the open side, the side with the handle) faces +x;
// - every mesh is closed, outward oriented (positive signed volume), a
//   2-manifold, free of degenerate triangles, and survives writeObj + loadMesh
//   unchanged (no welded vertices, no dropped faces). A mesh is either one
//   solid or, where said, several closed solids ("components") concatenated;
//   components may touch along faces or interpenetrate but never share a
//   vertex, so each stays a closed 2-manifold of its own. Where components
//   interpenetrate, signedVolume() and centroid() count the overlap twice.
//
// Bad parameters throw InputError("shape parameters", reason, -1, element),
// element naming the parameter ("gear.teeth").
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"

namespace rsc::shapes {

// ---------------------------------------------------------------------------
// Building blocks

// A planar region: one outer boundary and any number of holes, each a simple
// closed polygon (last vertex not repeated), in either orientation. Holes lie
// strictly inside the outer boundary and strictly apart from each other.
struct Polygon2 {
  std::vector<Eigen::Vector2d> outer;
  std::vector<std::vector<Eigen::Vector2d>> holes;
};

// A regular polygon with `segments` vertices on the circle, the first at
// angle `phase` (radians), counter-clockwise.
std::vector<Eigen::Vector2d> circle(double radius, int segments,
                                    const Eigen::Vector2d& centre = Eigen::Vector2d::Zero(),
                                    double phase = 0.0);

// Signed area (counter-clockwise positive) of a closed polygon.
double signedArea(const std::vector<Eigen::Vector2d>& ring);

// The prism over `section` from z = 0 to z = height: caps by a constrained
// Delaunay triangulation (CGAL) that uses the section's vertices only, walls
// one quad per edge. Volume = area(section) * height exactly. Throws for a
// ring with fewer than 3 vertices, an edge shorter than 1e-6 m, a ring that is
// not simple, rings that cross or touch, a hole outside the outer boundary or
// inside another hole, or height <= 0.
TriangleMesh extrude(const Polygon2& section, double height);

// The solid of revolution of the closed profile polygon `profile_rz` (points
// (r, z), r >= 0, either orientation) about the z axis, approximated by
// `segments` (>= 3) wedges, the first meridian at angle 0 (in the x-z plane).
// Profile vertices with r = 0 lie on the axis and become one vertex each; an
// edge along the axis is not swept, so an open lathe outline from (0, z0) to
// (0, z1) is a valid profile (its closing edge lies on the axis). Volume is
// Pappus' 2*pi*A*r_c times segments*sin(2*pi/segments)/(2*pi) exactly (the
// polygonal cross-section). Throws for r < 0, 0 < r < 1e-6, a profile that is
// not simple, or one that touches the axis at a single vertex (a cone tip: not
// a 2-manifold).
TriangleMesh revolve(const std::vector<Eigen::Vector2d>& profile_rz, int segments = 64);

// The union of axis-aligned boxes as one closed 2-manifold: the boundary of
// the occupied cells of the grid spanned by the box faces (no internal faces,
// volume = volume of the union). Box faces closer than 1e-6 m are snapped
// together. Throws for an empty list, a box thinner than 1e-6 m, or boxes
// whose union is not a 2-manifold (two boxes touching only along an edge or at
// a corner).
TriangleMesh unionOfBoxes(const std::vector<Eigen::AlignedBox3d>& boxes);

// An axis-aligned box given by its min and max corners.
TriangleMesh boxFromCorners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// The same box, closed and welded, with every face cut into a grid of
// near-square cells so that it has about `triangles` triangles (at least 12):
// a finely tessellated table for measuring what mesh size costs.
TriangleMesh tessellatedBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                            std::size_t triangles);

// ---------------------------------------------------------------------------
// Where a parallel-jaw gripper can close on a generated object (object frame).
// The jaws close along close_O, squeezing `width` of material centred at p_OC;
// the part continues for length/2 either way along axis_O. For a tube (a hub)
// p_OC is on the axis, in the bore: the material is at p_OC +- close_O*width/2.
struct GraspSite {
  std::string name;
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_O = Eigen::Vector3d::UnitZ();   // unit, the part's long axis
  Eigen::Vector3d close_O = Eigen::Vector3d::UnitX();  // unit, perpendicular to axis_O
  double width = 0.0;
  double length = 0.0;
};

// ---------------------------------------------------------------------------
// Gear: a spur gear lying flat. Plate: involute teeth (module, pressure
// angle; addendum 1 module, dedendum 1.25 modules), a through bore, and
// `spokes` windows in the web that leave a rim of `rim_width` inside the root
// circle. Hub: a tube on top of the plate (same bore), rotated half a segment
// so that it shares no vertex with the plate: 2 components touching along the
// hub's bottom face. Origin on the gear axis; plate z in [0, thickness], hub
// z in [thickness, thickness + hub_height]. Tooth k is centred at angle
// 2*pi*k/teeth; window j at 2*pi*j/spokes, spoke j at 2*pi*(j + 0.5)/spokes.
// The windows reach from hub_radius + 0.01 (bore_radius + 0.01 without a hub)
// out to root radius - rim_width.
// Grasp sites: "rim" (on the +x axis, at tooth 0 in the middle of window 0:
// jaws close radially, one jaw in the window, squeezing rim and tooth; only
// with spokes > 0), "hub" (jaws close across the hub diameter; only with a
// hub).
struct GearParams {
  int teeth = 36;
  double module = 0.005;                       // pitch radius = module * teeth / 2 = 0.09
  double pressure_angle = 0.3490658503988659;  // 20 degrees
  double thickness = 0.03;                     // face width (z)
  double bore_radius = 0.01;
  double hub_radius = 0.025;
  double hub_height = 0.02;  // 0: no hub
  int spokes = 5;            // 0: solid web, no windows
  double spoke_width = 0.015;
  double rim_width = 0.02;  // root circle to the windows' outer edge
  int segments = 64;        // bore and hub circles
};
double gearPitchRadius(const GearParams& p);
double gearTipRadius(const GearParams& p);
double gearRootRadius(const GearParams& p);
// The plate's cross-section: toothed outer boundary, holes = bore then windows.
Polygon2 gearSection(const GearParams& p);
TriangleMesh gear(const GearParams& p = {});
std::vector<GraspSite> gearGraspSites(const GearParams& p = {});

// Pulley: a V-grooved wheel lying flat, turned from one lathe profile: a rim
// of axial `width` with a groove (flanks from `land` above the bottom / below
// the top to a flat groove bottom `groove_bottom` wide, `groove_depth` deep), a
// web recessed from the top face down to `web_top`, a hub of `hub_radius` rising
// to `hub_top`, a through bore. One component. Origin on the axis.
// Grasp site: "hub" (jaws close across the hub above the rim, z in
// [width, hub_top]).
struct PulleyParams {
  double radius = 0.07;
  double width = 0.035;
  double groove_depth = 0.012;
  double groove_bottom = 0.006;
  double land = 0.006;
  double rim_inner_radius = 0.045;
  double web_top = 0.02;
  double hub_radius = 0.02;
  double hub_top = 0.075;
  double bore_radius = 0.008;
  int segments = 64;
};
// The closed (r, z) profile, counter-clockwise, starting at (bore_radius, 0).
std::vector<Eigen::Vector2d> pulleyProfile(const PulleyParams& p);
TriangleMesh pulley(const PulleyParams& p = {});
std::vector<GraspSite> pulleyGraspSites(const PulleyParams& p = {});

// Hammer lying on its side: a handle of square-ish section along +x and a head
// across it (along y) at the +x end, both resting on z = 0. The head is a
// striking block centred on the handle axis, (head_length - claw_length) long
// in y, plus a claw on its +y side split by a horizontal slot (two tines, one
// above the other). One component (a union of boxes). Origin at the bottom
// centre of the bounding box, so the handle axis is at y = -claw_length/2.
// Grasp site: "handle" (centre of the free handle, axis x, jaws close along y).
struct HammerParams {
  double length = 0.30;         // handle end to the head's far face (x)
  double handle_width = 0.032;  // y: what the jaws squeeze
  double thickness = 0.03;      // z: handle and head
  double head_length = 0.13;    // y, including the claw
  double head_depth = 0.035;    // x
  double claw_length = 0.05;    // y; 0: no claw
  double claw_slot = 0.006;     // z gap between the tines
};
TriangleMesh hammer(const HammerParams& p = {});
std::vector<GraspSite> hammerGraspSites(const HammerParams& p = {});

// Cordless drill standing on its battery: a battery box, a pistol grip (a
// slanted prism whose top leans forward, +x, by grip_tilt) and, on top, one
// lathe part along +x: motor housing (radius body_radius, back edge chamfered
// by body_chamfer), chuck and bit. 3 components: the grip stands on the
// battery (touching) and reaches up to the body axis (interpenetrating the
// body). Origin at the bottom centre of the bounding box.
// Grasp site: "grip" (centre of the visible grip, axis along the slanted grip,
// jaws close along y).
struct DrillParams {
  double battery_length = 0.10;           // x
  double battery_width = 0.075;           // y
  double battery_height = 0.05;           // z
  double grip_depth = 0.045;              // x (horizontal section)
  double grip_width = 0.035;              // y: what the jaws squeeze
  double grip_height = 0.10;              // visible grip, battery top to body bottom (z)
  double grip_tilt = 0.2617993877991494;  // 15 degrees
  double body_radius = 0.035;
  double body_length = 0.17;
  double body_back = 0.05;  // body extends this far behind the grip's top centre
  double body_chamfer = 0.012;
  double chuck_radius = 0.018;
  double chuck_length = 0.045;
  double bit_radius = 0.004;
  double bit_length = 0.06;  // 0: no bit
  int segments = 48;
};
TriangleMesh drill(const DrillParams& p = {});
std::vector<GraspSite> drillGraspSites(const DrillParams& p = {});

// Desk fan facing +x: a base disc and a vertical stand (one lathe part), a
// motor housing with a spinner along +x at axis_height (one lathe part), flat
// pitched blades around the spinner (one extruded trapezoid each), a guard
// ring around the blades and struts from the housing to the ring (boxes).
// Components: base+stand, motor, each blade, ring, each strut; the stand,
// blades and struts interpenetrate the parts they attach to. Origin on the
// stand axis. Motor axis: the line y = 0, z = axis_height.
// Grasp site: "stand" (between base and motor, axis z, jaws close along y).
struct FanParams {
  double base_radius = 0.1;
  double base_height = 0.025;
  double stand_radius = 0.015;
  double axis_height = 0.26;
  double motor_radius = 0.045;
  double motor_length = 0.095;
  double motor_back = 0.05;  // back face of the housing at x = -motor_back
  double spinner_radius = 0.025;
  double spinner_length = 0.04;
  int blades = 4;
  double blade_root = 0.015;  // radius where a blade starts (inside the spinner)
  double blade_tip = 0.1;
  double blade_root_width = 0.016;
  double blade_tip_width = 0.05;
  double blade_thickness = 0.004;
  double blade_pitch = 0.4363323129985824;  // 25 degrees about the blade's radial axis
  double guard_radius = 0.12;               // outer radius of the ring
  double guard_width = 0.006;               // radial
  double guard_depth = 0.05;                // axial (x)
  double guard_front = 0.085;               // x of the ring's front face
  int struts = 3;
  double strut_size = 0.008;
  int segments = 48;
};
TriangleMesh fan(const FanParams& p = {});
std::vector<GraspSite> fanGraspSites(const FanParams& p = {});

// Door panel (thickness along x) with a bar handle on its +x face near the
// free edge (-y); the hinge edge is +y. One component (a union of boxes).
// Origin at the bottom centre of the PANEL: the panel spans x in
// [-thickness/2, thickness/2], y in [-width/2, width/2], z in [0, height];
// the handle stands off the +x face by handle_clearance.
// Grasp site: "handle" (the bar between its posts, axis z, jaws close along y).
struct DoorParams {
  double width = 0.6;
  double height = 0.8;
  double thickness = 0.02;
  double handle_length = 0.12;      // bar length (z)
  double handle_bar = 0.024;        // square section of bar and posts
  double handle_clearance = 0.035;  // door face to the bar
  double handle_inset = 0.06;       // free edge to the bar's centre line (y)
  double handle_height = 0.4;       // bar centre above the door bottom
};
TriangleMesh door(const DoorParams& p = {});
std::vector<GraspSite> doorGraspSites(const DoorParams& p = {});
// The hinge frame H in the door frame: origin at the inner (-x) face on the
// hinge edge, (-thickness/2, width/2, 0), axes parallel to the door's. A
// positive rotation about H's z swings the free edge out towards +x (opens).
Pose doorHingeFrame(const DoorParams& p);

// Workbench: a top whose upper face is at `height`, four square legs inset
// from the corners; open underneath. One component. Origin at the bottom
// centre (floor level).
struct BenchParams {
  double length = 1.2;   // x
  double width = 0.6;    // y
  double height = 0.75;  // top surface
  double top_thickness = 0.04;
  double leg_size = 0.05;
  double leg_inset = 0.03;  // table edge to the leg's outer face
};
TriangleMesh workbench(const BenchParams& p = {});

// Shelf unit open at the front (+x): two sides, a back panel between them (the
// full height), and `boards` boards between the sides, evenly spaced from the
// bottom one (its top at bottom_clearance + board_thickness) to the top one
// (its top at height). One component. Origin at the bottom centre.
struct ShelfParams {
  double width = 0.8;   // y
  double depth = 0.35;  // x
  double height = 1.0;
  double board_thickness = 0.02;
  double side_thickness = 0.02;
  double back_thickness = 0.01;
  int boards = 3;
  double bottom_clearance = 0.08;
};
// The z of each board's top surface, bottom to top.
std::vector<double> shelfBoardHeights(const ShelfParams& p);
TriangleMesh shelfUnit(const ShelfParams& p = {});

// Cabinet open at the front (+x): sides, top, bottom, back and shelves (their
// top faces at shelf_heights, set back from the front by shelf_setback), all
// `panel` thick. One component. Origin at the bottom centre. The front is
// closed by an overlay door (cabinetDoor) hinged on the +y side: closed, it
// stands door_gap in front of the cabinet and door_gap above the floor.
struct CabinetParams {
  double width = 0.6;   // y
  double depth = 0.45;  // x
  double height = 0.8;
  double panel = 0.02;
  std::vector<double> shelf_heights = {0.4};
  double shelf_setback = 0.02;
  double door_thickness = 0.02;
  double door_gap = 0.004;
};
TriangleMesh cabinet(const CabinetParams& p = {});
// The door that closes the cabinet (full width, height - door_gap tall,
// handle at half its height), and its pose in the cabinet frame when closed,
// X_CD. The hinge axis in the cabinet frame is X_CD * doorHingeFrame(door):
// the vertical line x = depth/2 + door_gap, y = width/2.
DoorParams cabinetDoor(const CabinetParams& p = {});
Pose cabinetDoorPose(const CabinetParams& p = {});

}  // namespace rsc::shapes
