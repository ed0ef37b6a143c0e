#pragma once
// Independent replay of a plan (DESIGN.md "Validity"): exact meshes, no hulls,
// no padding, at a resolution much finer than the planner's. It shares only
// the scene loader and the collision world with the planner, never the
// planner's shortcuts.
#include <cstdint>
#include <string>
#include <vector>

#include "rsc/plan/option_table.h"
#include "rsc/plan/plan.h"

namespace rsc {

struct Scene;

struct ValidateOptions {
  // Largest joint change (radians or metres) between checked states.
  double resolution = 0.002;
  // Most states one validation may check: a plan and resolution that need
  // more are refused (InputError, element "resolution") before any is.
  long long max_states = 10000000;
  // Two waypoints are the same when no joint differs by more than this.
  double continuity_tolerance = 1e-6;
  // A grasp matches a declared one within these.
  double grasp_position_tolerance = 1e-3;
  double grasp_rotation_tolerance = 1e-2;
  // Placement: lowest point this close above an upward static face (metres),
  // faces within this angle of +z (degrees).
  double resting_max_gap = 0.005;
  // Resting contact: an object may rest up to this far into its support
  // (mesh noise), at a placement and while the carried object is within
  // lift_zone of where its step starts or ends (lift-off and set-down).
  double resting_max_penetration = 0.002;
  double lift_zone = 0.01;
  // Elsewhere the carried object may touch what it slides over (a planar arm
  // carries objects over the table they rest on) by at most this much.
  double touch_depth = 1e-5;
  double support_normal_tolerance_deg = 5.0;
  // Goal pose match, for every goal object where the plan leaves it.
  double goal_position_tolerance = 1e-3;
  double goal_rotation_tolerance = 1e-2;
  // The gripper links may overlap the object they approach or leave by at
  // most this much (metres), and only on the straight approach: the end
  // effector within approach_line_tolerance of the grasp's approach line,
  // turned by at most approach_rotation_tolerance (radians).
  double contact_depth = 0.002;
  double approach_line_tolerance = 1e-3;
  double approach_rotation_tolerance = 5e-3;
  // Constrained objects: largest deviation from the constraint (m / rad).
  double constraint_tolerance = 1e-3;
  // Stop at the first violation.
  bool stop_at_first = true;
  // Link pairs in contact in the default state or in at least
  // always_fraction of these sampled configurations may touch (the
  // self-collision matrix's "default" and "always" pairs, decided for a
  // pair in contact the way rsc-preprocess decides them, with its defaults;
  // the "never" pairs are tested like any other).
  int self_collision_samples = 10000;
  double self_collision_always = 0.95;
  std::uint64_t self_collision_seed = 1;
};

struct Violation {
  int step = -1;        // index into plan.steps, -1 for the plan as a whole
  int segment = -1;     // waypoint i -> i + 1 of the step's path, -1 if not on a segment
  double s = 0.0;       // interpolation parameter within the segment
  std::string rule;     // "collision", "joint-limit", "self-collision", "grasp", "placement", ...
  std::string message;  // full sentence with bodies and values
};

struct ValidationResult {
  bool valid = true;
  std::vector<Violation> violations;
  long long states_checked = 0;
};

// rsc-validate's options (--resolution, --all) and the keywords of the Python
// module's rsc.validate, declared once (option_table.h).
const std::vector<OptionSpec<ValidateOptions>>& validateOptionTable();

// Throws InputError (no file, element: the option) for options the table
// refuses (a resolution of 0, -1 or nan), and (element "resolution") when
// the plan needs more than options.max_states states at options.resolution.
ValidationResult validatePlan(const Scene& scene, const Plan& plan,
                              const ValidateOptions& options = {});

// "step 3 (manipulate 'box1'), segment 4 at s=0.25: collision: ..." for messages.
std::string describe(const Violation& v, const Plan& plan);

}  // namespace rsc
