#include "rsc/plan/option_table.h"

#include <cmath>
#include <limits>
#include <string>

namespace rsc {
namespace {

std::string withUnit(std::string text, const OptionBounds& b) {
  if (b.unit && *b.unit) text += std::string(" ") + b.unit;
  return text;
}

bool unbounded(const OptionBounds& b) { return b.range.hi >= std::numeric_limits<double>::max(); }

std::string integerText(double v) {
  // Bounds of integer options are integers; 1e9 reads better than 1000000000.
  return std::abs(v) < 1e6 ? std::to_string(static_cast<long long>(v)) : formatNumber(v);
}

}  // namespace

std::string realBounds(const OptionBounds& b) {
  const std::string lo = (b.above_lo ? "> " : ">= ") + formatNumber(b.range.lo);
  if (unbounded(b)) return withUnit("finite, " + lo, b);
  return withUnit(std::string(b.above_lo ? "in (" : "in [") + formatNumber(b.range.lo) + ", " +
                      formatNumber(b.range.hi) + "]",
                  b);
}

std::string integerBounds(const OptionBounds& b) {
  return "an integer in [" + integerText(b.range.lo) + ", " + integerText(b.range.hi) + "]";
}

std::string seedBounds() { return "an integer in [0, 18446744073709551615]"; }

std::string choiceBounds(const OptionBounds& b) {
  std::string out = "one of: ";
  if (b.choices) {
    bool first = true;
    for (const std::string& c : b.choices()) {
      out += (first ? "" : ", ") + c;
      first = false;
    }
  }
  return out;
}

std::string realProblem(double v, const OptionBounds& b) {
  if (!std::isfinite(v))
    return formatNumber(v) + " is not a finite number (the bound: " + realBounds(b) + ")";
  const bool low = b.above_lo ? !(v > b.range.lo) : v < b.range.lo;
  if (unbounded(b) && low)
    return formatNumber(v) + " is not " + (b.above_lo ? "above " : "at least ") +
           formatNumber(b.range.lo) + " (the bound: " + realBounds(b) + "; " + b.range.what + ")";
  if (low || v > b.range.hi)
    return formatNumber(v) + " is outside " + (b.above_lo ? "(" : "[") + formatNumber(b.range.lo) +
           ", " + formatNumber(b.range.hi) + "] (" + b.range.what + ")";
  return {};
}

std::string integerProblem(long long v, const OptionBounds& b) {
  const double d = static_cast<double>(v);
  if (d < b.range.lo || d > b.range.hi)
    return std::to_string(v) + " is outside [" + integerText(b.range.lo) + ", " +
           integerText(b.range.hi) + "] (" + b.range.what + ")";
  return {};
}

std::string choiceProblem(const std::string& v, const OptionBounds& b, const std::string& what) {
  if (!b.choices) return {};
  for (const std::string& c : b.choices())
    if (c == v) return {};
  std::string known;
  for (const std::string& c : b.choices()) known += (known.empty() ? "" : ", ") + c;
  std::string problem = "unknown " + what + " '" + v + "' (known: " + known + ")";
  // With descriptions (the planners): one line per choice.
  if (b.describe_choice) {
    problem += ":";
    for (const std::string& c : b.choices()) problem += "\n  " + c + ": " + b.describe_choice(c);
  }
  return problem;
}

}  // namespace rsc
