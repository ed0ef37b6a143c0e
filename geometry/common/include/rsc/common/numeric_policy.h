#pragma once
// One numeric-range policy for every input: scene, meshes, URDF, plan files and
// command lines. A number must be finite and within a stated bound (1 km for
// coordinates); a violation throws InputError naming the file, the field or
// option and the bound. Non-physical magnitudes (a vertex at 1e20 m) would
// otherwise reach Embree, FCL and the samplers, which assume sane geometry.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace rsc {

// A closed interval and what it bounds, for messages: "coordinates are bounded
// by 1 km".
struct NumericRange {
  double lo;
  double hi;
  const char* what;
};

// Positions (metres): scene poses, grasps, centres of gravity, mesh vertices
// after scaling, URDF origins and prismatic limits.
inline constexpr double kMaxCoordinate = 1000.0;
inline constexpr NumericRange kCoordinateRange{-kMaxCoordinate, kMaxCoordinate,
                                               "coordinates are bounded by 1 km"};
// Lengths and sizes (metres): approach corridor, URDF boxes and radii.
inline constexpr NumericRange kLengthRange{0.0, kMaxCoordinate, "lengths are bounded by 1 km"};
// Angles (radians): roll, pitch, yaw, revolute limits, joint values.
inline constexpr double kMaxAngle = 100.0;
inline constexpr NumericRange kAngleRange{-kMaxAngle, kMaxAngle, "angles are bounded by 100 rad"};
// Joint values (metres or radians): scene start, joint_values, plan waypoints.
inline constexpr NumericRange kJointValueRange{-kMaxCoordinate, kMaxCoordinate,
                                               "joint values are bounded by 1000 (m or rad)"};
// Quaternion components (normalized after reading).
inline constexpr NumericRange kQuaternionRange{-1e6, 1e6,
                                               "quaternion components are bounded by 1e6"};
// Time limits (seconds): any finite limit is accepted; the planner treats
// more than kMaxDuration (a year, a deadline that still fits the clock) as
// kMaxDuration.
inline constexpr double kMaxDuration = 3.15e7;
inline constexpr NumericRange kTimeLimitRange{0.0, std::numeric_limits<double>::max(),
                                              "a time limit is a finite number of seconds"};
// Clearances and paddings (metres).
inline constexpr NumericRange kPaddingRange{0.0, 1.0, "paddings are bounded by 1 m"};
// Mesh scale factors (each axis, by magnitude).
inline constexpr NumericRange kScaleRange{-1e6, 1e6, "scale factors are bounded by 1e6"};

// Where a number came from: the file (or "command line"), the line (1-based,
// -1 when unknown) and the element (key path, option name).
struct NumberSource {
  std::string file;
  std::string element;
  int line = -1;
};

// "" when `v` is finite and in `range`, else why not ("nan is not a finite
// number", "1e+20 is outside [-1000, 1000] (coordinates are bounded by 1 km)").
std::string rangeProblem(double v, const NumericRange& range);

// Throw InputError(source.file, reason, source.line, source.element).
void checkFinite(double v, const NumberSource& source);
double checkRange(double v, const NumericRange& range, const NumberSource& source);

// ceil(distance / step) as a count of at least 1: the number of equal steps
// of at most `step` that cover `distance`. nullopt when the count is not
// finite or exceeds `cap` (a tiny or NaN step, an infinite distance), so that
// no caller ever converts an out-of-range double to an integer.
std::optional<std::int64_t> checkedStepCount(double distance, double step, std::int64_t cap);

// A number as messages show it (6 significant digits, "nan", "inf").
std::string formatNumber(double v);

}  // namespace rsc
