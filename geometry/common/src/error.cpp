#include "rsc/common/error.h"

namespace rsc {
namespace {
std::string formatMessage(const std::string& file, const std::string& reason, int line,
                          const std::string& element) {
  // The absent parts left out: "ELEMENT: REASON" for an option of no file.
  std::string msg = file;
  if (!file.empty() && line > 0) msg += ":" + std::to_string(line);
  if (!msg.empty()) msg += ": ";
  if (!element.empty()) msg += element + ": ";
  msg += reason;
  return msg;
}
}  // namespace

InputError::InputError(std::string file, std::string reason, int line, std::string element)
    : std::runtime_error(formatMessage(file, reason, line, element)),
      file_(std::move(file)),
      reason_(std::move(reason)),
      element_(std::move(element)),
      line_(line) {}

}  // namespace rsc
