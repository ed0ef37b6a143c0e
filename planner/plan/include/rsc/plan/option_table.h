#pragma once
// Options declared once (issue 24): a table row per option of an options
// struct, with its name (the Python keyword and JSON key), its command-line
// spelling, its help text, its bounds and the struct member it sets (the
// default is that member's value in a default-constructed struct). The
// command lines (cli_options.h), the Python module and the library's checked
// entry points are all built from and checked against the same rows, so
// they cannot drift. The problem texts name the value and the bound, never
// the option: each interface prefixes its own spelling ("--time-limit: ...",
// "time_limit: ...").
#include <cstdint>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/common/numeric_policy.h"

namespace rsc {

// The value types an option may have, from its member: double (a real),
// int (an integer), std::uint64_t (a seed, 0..2^64-1), bool (a flag),
// std::string (one of a list of choices).
struct OptionBounds {
  // Real and integer options: [lo, hi], or (lo, hi] with above_lo.
  NumericRange range{0.0, 0.0, ""};
  bool above_lo = false;
  const char* unit = "";
  // String options: the values accepted and a line describing one (nullptr: none).
  const std::vector<std::string>& (*choices)() = nullptr;
  std::string (*describe_choice)(const std::string&) = nullptr;
};

template <class Options>
struct OptionSpec {
  const char* name;  // "time_limit": the Python keyword and the JSON key
  // The command line's spelling ("--time-limit"); for a flag whose default
  // is true, the flag that switches it off ("--no-simplify"). nullptr: a
  // library-only option (checked, on no command line and no keyword).
  const char* flag;
  // What the option does when set (for a flag: when true; the command
  // line's flag that switches a default-true one off says "off: HELP").
  const char* help;
  OptionBounds bounds;
  std::variant<double Options::*, int Options::*, std::uint64_t Options::*, bool Options::*,
               std::string Options::*>
      field;
};

// "finite, > 0 s", "in [0, 1] m", "an integer in [1, 1e+09]", "an integer in
// [0, 18446744073709551615]", "true or false", "one of: rsc, rsc-buffers".
std::string realBounds(const OptionBounds& b);
std::string integerBounds(const OptionBounds& b);
std::string seedBounds();
std::string choiceBounds(const OptionBounds& b);
// "" when the value is acceptable, else why not, with the bound: "nan is not
// a finite number (finite, > 0 s)", "0 is not above 0 (a time limit is ...)",
// "1e+100 is outside [0, 1] (paddings are bounded by 1 m)".
std::string realProblem(double v, const OptionBounds& b);
std::string integerProblem(long long v, const OptionBounds& b);
// `what` names the kind of value in the message ("unknown planner 'x' (known:
// a, b)"), followed, when the bounds describe their choices, by a line per
// choice ("\n  a: what a does").
std::string choiceProblem(const std::string& v, const OptionBounds& b, const std::string& what);

template <class Options>
std::string boundsOf(const OptionSpec<Options>& spec) {
  return std::visit(
      [&](auto member) -> std::string {
        using T = std::decay_t<decltype(std::declval<Options&>().*member)>;
        if constexpr (std::is_same_v<T, double>)
          return realBounds(spec.bounds);
        else if constexpr (std::is_same_v<T, int>)
          return integerBounds(spec.bounds);
        else if constexpr (std::is_same_v<T, std::uint64_t>)
          return seedBounds();
        else if constexpr (std::is_same_v<T, bool>)
          return "true or false";
        else
          return choiceBounds(spec.bounds);
      },
      spec.field);
}

// "real", "integer", "seed", "flag", "choice".
template <class Options>
const char* typeOf(const OptionSpec<Options>& spec) {
  static constexpr const char* kNames[] = {"real", "integer", "seed", "flag", "choice"};
  return kNames[spec.field.index()];
}

// The member's value as text ("30", "0.01", "true", "rsc-buffers").
template <class Options>
std::string valueText(const OptionSpec<Options>& spec, const Options& o) {
  return std::visit(
      [&](auto member) -> std::string {
        const auto& v = o.*member;
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
          return formatNumber(v);
        else if constexpr (std::is_same_v<T, bool>)
          return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>)
          return v;
        else
          return std::to_string(v);
      },
      spec.field);
}

// Why the member's value in `o` is refused ("" when it is not).
template <class Options>
std::string optionProblem(const OptionSpec<Options>& spec, const Options& o) {
  return std::visit(
      [&](auto member) -> std::string {
        const auto& v = o.*member;
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
          return realProblem(v, spec.bounds);
        else if constexpr (std::is_same_v<T, int>)
          return integerProblem(v, spec.bounds);
        else if constexpr (std::is_same_v<T, std::string>) {
          return spec.bounds.choices ? choiceProblem(v, spec.bounds, spec.name) : std::string();
        } else
          return std::string();
      },
      spec.field);
}

// Every row of the table: InputError(no file, the problem, element: the
// option's name) for the first value refused.
template <class Options>
void checkOptions(const Options& o, const std::vector<OptionSpec<Options>>& table) {
  for (const OptionSpec<Options>& spec : table)
    if (const std::string problem = optionProblem(spec, o); !problem.empty())
      throw InputError("", problem, -1, spec.name);
}

}  // namespace rsc
