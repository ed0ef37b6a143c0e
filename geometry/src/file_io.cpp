#include "rsc/geometry/file_io.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "rsc/geometry/error.h"

namespace rsc {

// Writes `bytes` to a temp file beside `path`, then renames it into place, so a
// reader never sees a half-written file.
void writeFileAtomically(const std::filesystem::path& path, const std::string& bytes) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string(), "cannot open temporary file for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw InputError(path.string(), "write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw InputError(path.string(), "cannot rename temporary file into place: " + ec.message());
  }
}

}  // namespace rsc
