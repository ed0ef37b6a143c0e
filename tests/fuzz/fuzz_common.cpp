#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "fuzz_entries.h"
#include "fuzz_util.h"

// Third-party leaks on bad input, not ours (every binary with the entries:
// the fuzz targets and test_fuzz_regressions): urdfdom's parseURDF drops the
// links it made when it gives up (as in test_robot.cpp); assimp 5.2 drops the
// placeholder mesh of its SkeletonMeshBuilder when a file it half-read (an
// ASCII STL whose facets do not parse) fails validation; Debian's libassimp
// has no symbols, so it is named by module.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:urdf::parseURDF\nleak:libassimp.so\n";
}

namespace rsc::fuzz {

std::filesystem::path workDir() {
  static const std::filesystem::path dir = [] {
    const char* env = std::getenv("RSC_FUZZ_WORK");
    std::filesystem::path d = env && *env ? std::filesystem::path(env)
                                          : std::filesystem::temp_directory_path() / "rsc-fuzz";
    d /= std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void writeBytes(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();  // the harness itself failed: not a finding about rsc
}

void link(const std::filesystem::path& target, const std::filesystem::path& at) {
  std::error_code ec;
  if (std::filesystem::is_symlink(at, ec)) return;
  std::filesystem::create_directories(at.parent_path());
  std::filesystem::create_directory_symlink(target, at);
}

std::filesystem::path sourceDir() { return RSC_FUZZ_SOURCE_DIR; }

}  // namespace rsc::fuzz
