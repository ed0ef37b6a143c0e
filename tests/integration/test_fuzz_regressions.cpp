// Every input the fuzzers kept (tests/data/fuzz-regressions/<target>/, by
// tools/scripts/run-fuzzers.sh) replayed through the same entries as the libFuzzer
// targets (tests/fuzz/fuzz_entries.h), in the normal build: each must be
// accepted or refused with an InputError, never crash or throw anything else
// (and under build-sanitize, never trip a sanitizer). The entries' own seeds
// go through them too, so that the harness is known to work.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "fuzz_entries.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using Entry = bool (*)(const std::uint8_t*, std::size_t);

const std::map<std::string, Entry>& entries() {
  static const std::map<std::string, Entry> m = {{"fuzz_scene", fuzz::fuzzScene},
                                                 {"fuzz_urdf", fuzz::fuzzUrdf},
                                                 {"fuzz_mesh", fuzz::fuzzMesh},
                                                 {"fuzz_cache", fuzz::fuzzCache},
                                                 {"fuzz_plan", fuzz::fuzzPlan}};
  return m;
}

// Whether the entry's loader accepted the file; a failure when it threw.
bool feed(Entry entry, const fs::path& file) {
  SCOPED_TRACE(file.string());
  std::ifstream in(file, std::ios::binary);
  EXPECT_TRUE(in) << file;
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  bool accepted = false;
  EXPECT_NO_THROW(accepted =
                      entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  return accepted;
}

TEST(FuzzRegressions, EveryKeptInputIsAcceptedOrRefusedCleanly) {
  const fs::path root = test::dataDir() / "fuzz-regressions";
  int n = 0;
  if (fs::is_directory(root)) {
    for (const auto& dir : fs::directory_iterator(root)) {
      if (!dir.is_directory()) continue;
      const auto it = entries().find(dir.path().filename().string());
      ASSERT_NE(it, entries().end()) << "no fuzz target called " << dir.path().filename();
      for (const auto& f : fs::directory_iterator(dir.path()))
        if (f.is_regular_file() && f.path().filename() != "README.md") {
          feed(it->second, f.path());
          ++n;
        }
    }
  }
  std::printf("%d kept fuzzer inputs replayed\n", n);
}

TEST(FuzzRegressions, SeedsGoThroughTheEntriesAndAreAccepted) {
  // The harness reaches the loaders' success paths: the generated seeds and
  // fixtures in the layouts the entries recreate are accepted...
  const fs::path dir = test::tempDir("fuzz_seeds");
  fuzz::writeCacheSeed(dir / "cache");
  fuzz::writePlanSeed(dir / "plan");
  EXPECT_TRUE(feed(fuzz::fuzzCache, dir / "cache"));
  EXPECT_TRUE(feed(fuzz::fuzzPlan, dir / "plan"));
  EXPECT_TRUE(feed(fuzz::fuzzScene, test::dataDir() / "rsc" / "direct" / "scene.yaml"));
  EXPECT_TRUE(feed(fuzz::fuzzScene, test::scenesDir() / "planar_cubicle" / "scene.yaml"));
  EXPECT_TRUE(feed(fuzz::fuzzScene, test::dataDir() / "preprocess" / "table_box" / "scene.yaml"));
  EXPECT_TRUE(feed(fuzz::fuzzUrdf, test::dataDir() / "urdf" / "mixed.urdf"));
  EXPECT_TRUE(feed(fuzz::fuzzMesh, test::dataDir() / "meshes" / "tetra.ply"));
  EXPECT_TRUE(feed(fuzz::fuzzMesh, test::dataDir() / "meshes" / "TETRA_ASCII.STL"));
  // ...and broken ones refused.
  EXPECT_FALSE(feed(fuzz::fuzzUrdf, test::dataDir() / "urdf" / "bad" / "joint_cycle.urdf"));
  const fs::path junk = dir / "junk";
  std::ofstream(junk) << "not a cache, a plan or a scene";
  for (Entry e : {fuzz::fuzzCache, fuzz::fuzzPlan, fuzz::fuzzScene}) EXPECT_FALSE(feed(e, junk));
}

}  // namespace
}  // namespace rsc
