#pragma once
// One exception type for bad user input, and the exit codes every program uses.
#include <stdexcept>
#include <string>

namespace rsc {

// Exit codes of every rsc program (DESIGN.md, "Exit codes").
enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,
  kExitBadInput = 2,
  kExitNoPlan = 3,
};

// Bad user input: a file that cannot be read or parsed, a key with the wrong
// type, a mesh without triangles. Carries the file, an optional line (1-based)
// and element (key path, object name, face index) and the reason. what() is
// "FILE:LINE: ELEMENT: REASON" with the absent parts left out.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string reason, int line = -1, std::string element = {});

  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }
  const std::string& element() const { return element_; }
  int line() const { return line_; }

 private:
  std::string file_;
  std::string reason_;
  std::string element_;
  int line_;
};

}  // namespace rsc
