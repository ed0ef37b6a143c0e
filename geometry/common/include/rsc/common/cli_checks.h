#pragma once
// Command-line checks shared by every rsc program, on the numeric policy of
// numeric_policy.h: CLI11 validators that refuse NaN, infinities, numbers out
// of their stated range, signed or overflowing seeds and empty file names.
// CLI11 prefixes the option ("--padding: nan is not a finite number"), and
// the programs exit 2. Header-only: only programs (which link CLI11) use it.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "rsc/common/error.h"
#include "rsc/common/numeric_policy.h"

namespace rsc::cli {

// A real number in `range`; `unit` follows the bounds in the help text.
inline CLI::Validator number(const NumericRange& range, const std::string& unit = "") {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(begin, &end);
        if (text.empty() || end != begin + text.size())
          return "expected a number, got '" + text + "'";
        return rangeProblem(v, range);
      },
      (range.hi < std::numeric_limits<double>::max()
           ? "in [" + formatNumber(range.lo) + ", " + formatNumber(range.hi) + "]"
           : "finite, >= " + formatNumber(range.lo)) +
          (unit.empty() ? "" : " " + unit));
}

// A finite real number > 0 (a time limit): "0 is not allowed: must be > 0"
// (CLI11 prefixes the option). CLI::PositiveNumber would say "Value 0 not in
// range 0.000000 to " and the 309 digits of the largest double.
inline CLI::Validator positive(const std::string& unit = "") {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (text.empty() || end != begin + text.size())
          return "expected a number, got '" + text + "'";
        if (!std::isfinite(v)) return text + " is not a finite number";
        if (!(v > 0.0)) return text + " is not allowed: must be > 0";
        return {};
      },
      std::string("> 0") + (unit.empty() ? "" : " " + unit));
}

// An integer in [lo, hi]: decimal digits, or a number such as 2e3 that is a
// whole number (rewritten as its digits for CLI11's conversion). Messages say
// "0 is not allowed: must be at least 1" or "2e9 is not allowed: must be at
// most 20000 (why)"; `why` (optional) says where the upper bound comes from.
inline CLI::Validator integer(long long lo, long long hi = std::numeric_limits<int>::max(),
                              const std::string& why = "") {
  return CLI::Validator(
      [lo, hi, why](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (text.empty() || end != begin + text.size() || !std::isfinite(v) || v != std::floor(v))
          return "expected a whole number, got '" + text + "'";
        if (v < static_cast<double>(lo))
          return text + " is not allowed: must be at least " + std::to_string(lo);
        if (v > static_cast<double>(hi))
          return text + " is not allowed: must be at most " + std::to_string(hi) +
                 (why.empty() ? "" : " (" + why + ")");
        text = std::to_string(static_cast<long long>(v));
        return {};
      },
      hi == std::numeric_limits<int>::max()
          ? ">= " + std::to_string(lo)
          : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

// An unsigned 64-bit integer (a seed): decimal digits only, at most
// 18446744073709551615. strtoull would take "-1" as 2^64 - 1 and saturate
// anything larger.
inline CLI::Validator unsigned64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return "expected an integer from 0 to 18446744073709551615, got '" + text + "'";
        }
        errno = 0;
        (void)std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE) return text + " is larger than 18446744073709551615";
        return {};
      },
      "0..2^64-1");
}

// A file name that is not empty (-o '' would otherwise be "no output").
inline CLI::Validator nonEmptyPath() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "empty file name" : std::string();
      },
      "");
}

// The exit-code contract every program keeps (DESIGN.md "Exit codes").
// Parses the command line: nullopt when the program should go on, else the
// exit code (0 after --help, 2 for bad usage; CLI11 has printed why).
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
}

// Runs a program's body: an InputError (bad scene, mesh, URDF, cache, plan or
// option) or a file-system error on the user's paths is "PROGRAM: message"
// and exit 2; anything else is "PROGRAM: internal error: ..." and exit 1.
inline int run(const char* program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", program, e.what());
    return kExitInternal;
  }
}

}  // namespace rsc::cli
