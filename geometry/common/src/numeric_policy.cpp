#include "rsc/common/numeric_policy.h"

#include <cmath>
#include <sstream>

#include "rsc/common/error.h"

namespace rsc {

std::string formatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

namespace {
std::string notFinite(double v) { return formatNumber(v) + " is not a finite number"; }
}  // namespace

std::string rangeProblem(double v, const NumericRange& range) {
  if (!std::isfinite(v)) return notFinite(v);
  if (v < range.lo || v > range.hi) {
    return formatNumber(v) + " is outside [" + formatNumber(range.lo) + ", " +
           formatNumber(range.hi) + "] (" + range.what + ")";
  }
  return {};
}

void checkFinite(double v, const NumberSource& source) {
  if (!std::isfinite(v)) {
    throw InputError(source.file, notFinite(v), source.line, source.element);
  }
}

double checkRange(double v, const NumericRange& range, const NumberSource& source) {
  const std::string problem = rangeProblem(v, range);
  if (!problem.empty()) throw InputError(source.file, problem, source.line, source.element);
  return v;
}

std::optional<std::int64_t> checkedStepCount(double distance, double step, std::int64_t cap) {
  const double n = std::ceil(std::abs(distance) / step);
  // Written so that NaN fails too.
  if (!(n <= static_cast<double>(cap))) return std::nullopt;
  return n < 1.0 ? std::int64_t{1} : static_cast<std::int64_t>(n);
}

}  // namespace rsc
