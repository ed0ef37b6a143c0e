#pragma once
// Helpers for the tests that run the command-line tools as processes: shell
// quoting, reading a whole file, and running a command with its output
// (stdout and stderr together) captured.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rsc::test {

// `p` as one single-quoted shell word.
inline std::string shellQuote(const std::filesystem::path& p) {
  std::string out = "'";
  for (char c : p.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The bytes of a file; empty when it cannot be read.
inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The path of one of the project's programs in this build tree ("rsc-plan",
// "rsc-preprocess", "rsc-validate", "rsc-view", "rsc-bench", ...): where
// each CMakeLists puts it, known here only.
inline std::string program(const std::string& name) {
  const char* folder = name == "rsc-plan"         ? "planner"
                       : name == "rsc-preprocess" ? "preprocess"
                                                  : "tools";
  return std::string(RSC_BINARY_DIR) + "/" + folder + "/" + name;
}

struct RunResult {
  int code = -1;       // exit code, -1 for a signal
  std::string output;  // stdout and stderr together
};

// Runs `command` through the shell with stdout and stderr captured in a file
// under `scratch`.
inline RunResult run(const std::string& command, const std::filesystem::path& scratch) {
  static int counter = 0;
  const std::filesystem::path out = scratch / ("out_" + std::to_string(counter++) + ".txt");
  const int status = std::system((command + " > " + shellQuote(out) + " 2>&1").c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = readFile(out);
  return r;
}

}  // namespace rsc::test
