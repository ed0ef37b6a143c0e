#pragma once
// The command-line options of an option table (option_table.h): one CLI11
// option or flag per row with a flag, its help text with the bounds and the
// default, and a validator that refuses what the table refuses, with the
// table's message ("--padding: 2 is outside [0, 1] (paddings are bounded by
// 1 m)"). Header-only: only programs (which link CLI11) use it.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "rsc/common/cli_checks.h"
#include "rsc/plan/option_table.h"

namespace rsc::cli {

template <class Options>
CLI::Validator tableValidator(const OptionSpec<Options>& spec) {
  return std::visit(
      [&](auto member) -> CLI::Validator {
        using T = std::decay_t<decltype(std::declval<Options&>().*member)>;
        const OptionBounds b = spec.bounds;
        const std::string what = spec.name;
        if constexpr (std::is_same_v<T, double>) {
          return CLI::Validator(
              [b](std::string& text) -> std::string {
                const char* begin = text.c_str();
                char* end = nullptr;
                const double v = std::strtod(begin, &end);
                if (text.empty() || end != begin + text.size())
                  return "expected a number, got '" + text + "'";
                return realProblem(v, b);
              },
              realBounds(b));
        } else if constexpr (std::is_same_v<T, int>) {
          return CLI::Validator(
              [b](std::string& text) -> std::string {
                const char* begin = text.c_str();
                char* end = nullptr;
                errno = 0;
                const long long v = std::strtoll(begin, &end, 10);
                if (text.empty() || end != begin + text.size())
                  return "expected " + integerBounds(b) + ", got '" + text + "'";
                if (errno == ERANGE) return text + " is too large (" + integerBounds(b) + ")";
                return integerProblem(v, b);
              },
              integerBounds(b));
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          return unsigned64();
        } else {
          return CLI::Validator(
              [b, what](std::string& text) -> std::string { return choiceProblem(text, b, what); },
              choiceBounds(b));
        }
      },
      spec.field);
}

// The help line of a row: its help, then the bounds; a choice lists its
// values (with their descriptions).
template <class Options>
std::string tableHelp(const OptionSpec<Options>& spec) {
  std::string help = spec.help;
  if (spec.bounds.choices) {
    help += ":";
    for (const std::string& c : spec.bounds.choices()) {
      help += "\n  " + c;
      if (spec.bounds.describe_choice) help += ": " + spec.bounds.describe_choice(c);
    }
  }
  return help;
}

// Adds every row with a flag, storing into `target` (whose values are the
// defaults shown). A flag whose default is true is one that turns it off.
template <class Options>
void addTableOptions(CLI::App& app, Options& target,
                     const std::vector<OptionSpec<Options>>& table) {
  for (const OptionSpec<Options>& spec : table) {
    if (!spec.flag) continue;
    std::visit(
        [&](auto member) {
          auto& value = target.*member;
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, bool>) {
            if (value)
              app.add_flag("!" + std::string(spec.flag), value,
                           "switch off: " + std::string(spec.help));
            else
              app.add_flag(spec.flag, value, spec.help);
          } else {
            app.add_option(spec.flag, value, tableHelp(spec))
                ->capture_default_str()
                ->check(tableValidator(spec));
          }
        },
        spec.field);
  }
}

}  // namespace rsc::cli
