#pragma once
// Writing output files so that a reader (or a crash) never sees half a file.
#include <filesystem>
#include <string>

namespace rsc {

// Writes `bytes` to a temporary file beside `path`, then renames it into
// place. Throws InputError naming `path` on failure, leaving no temporary file.
void writeFileAtomically(const std::filesystem::path& path, const std::string& bytes);

}  // namespace rsc
