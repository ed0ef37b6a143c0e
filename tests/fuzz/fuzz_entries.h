#pragma once
// What each libFuzzer target feeds to rsc (tests/fuzz/, issue #18): one entry
// per loader. An entry takes arbitrary bytes, hands them to the loader as a
// user's file would be, and returns whether the loader accepted them (false:
// refused with rsc's InputError, CacheError included); anything else
// (another exception, a crash, a sanitizer report, a hang) is a bug. The same
// entries replay tests/data/fuzz-regressions/<target>/ in the normal test
// suite (test_fuzz_regressions.cpp).
#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace rsc::fuzz {

// scene.yaml text, loaded from a scene folder beside which the shipped
// scenes' relative paths resolve (../../../../scenes/..., robot/, meshes/,
// ../robot, ../meshes: see prepareSceneRoot).
bool fuzzScene(const std::uint8_t* data, std::size_t size);
// A URDF file (meshes/ beside it, package:// from scenes/common).
bool fuzzUrdf(const std::uint8_t* data, std::size_t size);
// A mesh file: .ply when it starts with "ply", .stl when with "solid" or when
// its size is that of a binary STL with its triangle count, else .obj.
bool fuzzMesh(const std::uint8_t* data, std::size_t size);
// A cache file. Byte 0 even: the bytes are the whole file (container
// validation). Odd: bytes 1-4 (little endian) give the length of the
// "regions" payload, then that payload, then the "objects" payload; they are
// written with valid checksums, the default parameters and the fingerprint of
// tests/data/preprocess/table_box, so that loadArtifacts parses them.
bool fuzzCache(const std::uint8_t* data, std::size_t size);
// A plan file (JSON), as rsc-validate and rsc-view read it.
bool fuzzPlan(const std::uint8_t* data, std::size_t size);

// Seeds for the inputs tests/data has no file of: fuzzCache's section mode
// (the regions, objects and links of a small valid cache) and a plan.
void writeCacheSeed(const std::filesystem::path& file);
void writePlanSeed(const std::filesystem::path& file);

// Per-process scratch folder (created): $RSC_FUZZ_WORK or a temp folder.
std::filesystem::path workDir();

}  // namespace rsc::fuzz
