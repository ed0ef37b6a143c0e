// rsc::cache: container format, fingerprints, atomic commit, validation.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "rsc/cache/cache.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

constexpr std::uint32_t kVersion = 4;

Fingerprint fingerprintOf(const std::string& s) {
  return FingerprintBuilder().addString("test", s).finish();
}

Bytes readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeFile(const fs::path& p, const Bytes& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

void writeText(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << s;
}

std::uint64_t bitsOf(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  return u;
}

double doubleOf(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}

bool sameBits(const double* a, const double* b, std::size_t n) {
  return n == 0 || std::memcmp(a, b, n * sizeof(double)) == 0;
}

// Runs `f`, returns the CacheError it threw (nullopt if none). Other
// exceptions propagate and fail the test.
std::optional<CacheError> catchCacheError(const std::function<void()>& f) {
  try {
    f();
  } catch (const CacheError& e) {
    return e;
  }
  return std::nullopt;
}

// Tricky doubles whose bit patterns must survive: signed zero, infinities,
// quiet and signalling NaNs with payloads, subnormals, extremes.
std::vector<double> specialDoubles() {
  return {0.0,
          -0.0,
          std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity(),
          doubleOf(0x7ff8000000000001ULL),  // quiet NaN, payload 1
          doubleOf(0xfff8dead0000beefULL),  // negative quiet NaN with payload
          doubleOf(0x7ff0000000000001ULL),  // signalling NaN
          std::numeric_limits<double>::denorm_min(),
          -std::numeric_limits<double>::denorm_min(),
          std::numeric_limits<double>::max(),
          std::numeric_limits<double>::lowest(),
          std::numeric_limits<double>::epsilon(),
          M_PI};
}

TriangleMesh tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -0.0}};
  m.vertices[3].z() = doubleOf(0x7ff8000000000abcULL);  // NaN coordinate must survive as bits
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

Pose randomPose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng));
  return X;
}

// A small cache with several sections, one of them empty.
CacheWriter smallWriter(const Fingerprint& fp, std::uint32_t version = kVersion) {
  CacheWriter w(fp, version);
  w.beginSection("meta");
  w.putString("planar_cubicle");
  w.putU32(7);
  w.endSection();
  w.beginSection("placements");
  w.putF64Vector({0.5, -0.0, 1.25, 3.0});
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  w.putPose(X);
  w.endSection();
  w.beginSection("hulls");
  w.putMesh(tetrahedron());
  w.endSection();
  w.beginSection("empty");
  w.endSection();
  w.beginSection("grasp_flags");
  w.putU8Vector({1, 0, 1, 1, 0});
  w.endSection();
  return w;
}

// --- round trip ---------------------------------------------------------------

TEST(CacheRoundTrip, EveryTypedPutGetIsBitExact) {
  const std::uint32_t seed = 20240607;
  std::mt19937 rng(seed);
  SCOPED_TRACE("seed " + std::to_string(seed));
  const Fingerprint fp = fingerprintOf("round trip");
  const fs::path dir = test::tempDir("cache_roundtrip");
  const fs::path path = dir / "scene.rsccache";

  const std::vector<double> specials = specialDoubles();
  // A large vector of random bit patterns (many NaNs with random payloads).
  std::vector<double> big(1 << 20);
  std::uniform_int_distribution<std::uint64_t> bits;
  for (double& d : big) d = doubleOf(bits(rng));
  std::vector<std::int32_t> ints = {0, -1, std::numeric_limits<std::int32_t>::min(),
                                    std::numeric_limits<std::int32_t>::max(), 42};
  std::vector<std::uint64_t> u64s = {0, 1, std::numeric_limits<std::uint64_t>::max(), 1ULL << 63};
  const std::string with_nul("a\0b\xff", 4);
  Eigen::VectorXd vx(5);
  vx << specials[0], specials[1], specials[4], specials[6], specials[7];
  Eigen::MatrixXd mx(3, 7);
  for (Eigen::Index i = 0; i < mx.size(); ++i) mx.data()[i] = doubleOf(bits(rng));
  const Eigen::MatrixXd empty_rows(0, 4);
  std::vector<Pose> poses;
  for (int i = 0; i < 50; ++i) poses.push_back(randomPose(rng));
  std::vector<Eigen::Vector3d> points(1000);
  for (auto& p : points) p = Eigen::Vector3d(doubleOf(bits(rng)), doubleOf(bits(rng)), -0.0);
  TriangleMesh big_mesh;
  for (int i = 0; i < 3000; ++i) big_mesh.vertices.emplace_back(doubleOf(bits(rng)), i, -i);
  for (int i = 0; i + 2 < 3000; ++i) big_mesh.triangles.push_back({i, i + 1, i + 2});

  CacheWriter w(fp, kVersion);
  w.beginSection("scalars");
  w.putU8(0xab);
  w.putBool(true);
  w.putBool(false);
  w.putU32(0xdeadbeefU);
  w.putU64(0x0123456789abcdefULL);
  w.putI32(-123456789);
  w.putI64(std::numeric_limits<std::int64_t>::min());
  for (double d : specials) w.putF64(d);
  w.putString("");
  w.putString(with_nul);
  w.endSection();
  w.beginSection("vectors");
  w.putF64Vector(specials);
  w.putF64Vector(big);
  w.putF64Vector({});
  w.putI32Vector(ints);
  w.putU64Vector(u64s);
  w.putU8Vector({0, 255, 7});
  w.endSection();
  w.beginSection("eigen");
  w.putVector3(Eigen::Vector3d(specials[1], specials[5], specials[7]));
  w.putVectorX(vx);
  w.putVectorX(Eigen::VectorXd());
  w.putMatrixX(mx);
  w.putMatrixX(empty_rows);
  w.putVector3List(points);
  for (const Pose& X : poses) w.putPose(X);
  w.endSection();
  w.beginSection("meshes");
  w.putMesh(tetrahedron());
  w.putMesh(big_mesh);
  w.putMesh(TriangleMesh());
  w.endSection();
  w.beginSection("raw");
  const char raw[] = "raw bytes";
  w.putBytes(raw, sizeof raw);
  w.endSection();
  w.commit(path);
  EXPECT_EQ(fs::file_size(path), w.totalSize());

  const CacheReader r = CacheReader::open(path, kVersion, fp);
  ASSERT_EQ(r.sections().size(), 5u);
  EXPECT_EQ(r.header().format_version, kVersion);
  EXPECT_EQ(r.header().fingerprint, fp);

  SectionReader s = r.section("scalars");
  EXPECT_EQ(s.getU8(), 0xab);
  EXPECT_TRUE(s.getBool());
  EXPECT_FALSE(s.getBool());
  EXPECT_EQ(s.getU32(), 0xdeadbeefU);
  EXPECT_EQ(s.getU64(), 0x0123456789abcdefULL);
  EXPECT_EQ(s.getI32(), -123456789);
  EXPECT_EQ(s.getI64(), std::numeric_limits<std::int64_t>::min());
  for (double d : specials) EXPECT_EQ(bitsOf(s.getF64()), bitsOf(d));
  EXPECT_EQ(s.getString(), "");
  EXPECT_EQ(s.getString(), with_nul);
  EXPECT_TRUE(s.atEnd());
  s.expectEnd();

  SectionReader v = r.section("vectors");
  std::vector<double> got = v.getF64Vector();
  ASSERT_EQ(got.size(), specials.size());
  EXPECT_TRUE(sameBits(got.data(), specials.data(), got.size()));
  got = v.getF64Vector();
  ASSERT_EQ(got.size(), big.size());
  EXPECT_TRUE(sameBits(got.data(), big.data(), got.size()));
  EXPECT_TRUE(v.getF64Vector().empty());
  EXPECT_EQ(v.getI32Vector(), ints);
  EXPECT_EQ(v.getU64Vector(), u64s);
  EXPECT_EQ(v.getU8Vector(), (std::vector<std::uint8_t>{0, 255, 7}));
  v.expectEnd();

  SectionReader e = r.section("eigen");
  const Eigen::Vector3d v3 = e.getVector3();
  EXPECT_EQ(bitsOf(v3.x()), bitsOf(specials[1]));
  EXPECT_EQ(bitsOf(v3.y()), bitsOf(specials[5]));
  EXPECT_EQ(bitsOf(v3.z()), bitsOf(specials[7]));
  const Eigen::VectorXd vx2 = e.getVectorX();
  ASSERT_EQ(vx2.size(), vx.size());
  EXPECT_TRUE(sameBits(vx2.data(), vx.data(), 5));
  EXPECT_EQ(e.getVectorX().size(), 0);
  const Eigen::MatrixXd mx2 = e.getMatrixX();
  ASSERT_EQ(mx2.rows(), 3);
  ASSERT_EQ(mx2.cols(), 7);
  EXPECT_TRUE(sameBits(mx2.data(), mx.data(), 21));
  const Eigen::MatrixXd er = e.getMatrixX();
  EXPECT_EQ(er.rows(), 0);
  EXPECT_EQ(er.cols(), 4);
  const auto points2 = e.getVector3List();
  ASSERT_EQ(points2.size(), points.size());
  EXPECT_TRUE(sameBits(points2[0].data(), points[0].data(), 3 * points.size()));
  for (const Pose& X : poses) {
    const Pose Y = e.getPose();
    EXPECT_TRUE(sameBits(Y.matrix().data(), X.matrix().data(), 16));
  }
  e.expectEnd();

  SectionReader m = r.section("meshes");
  for (const TriangleMesh& want : {tetrahedron(), big_mesh, TriangleMesh()}) {
    const TriangleMesh mesh = m.getMesh();
    ASSERT_EQ(mesh.vertices.size(), want.vertices.size());
    ASSERT_EQ(mesh.triangles, want.triangles);
    if (!want.vertices.empty()) {
      EXPECT_TRUE(
          sameBits(mesh.vertices[0].data(), want.vertices[0].data(), 3 * want.vertices.size()));
    }
  }
  m.expectEnd();

  SectionReader rw = r.section("raw");
  char back[sizeof raw];
  rw.getBytes(back, sizeof back);
  EXPECT_EQ(std::memcmp(back, raw, sizeof raw), 0);
  rw.expectEnd();
  fs::remove_all(dir);
}

TEST(CacheRoundTrip, RewritingIdenticalCacheGivesIdenticalBytes) {
  const fs::path dir = test::tempDir("cache_identical");
  const Fingerprint fp = fingerprintOf("identical");
  smallWriter(fp).commit(dir / "a.rsccache");
  smallWriter(fp).commit(dir / "b.rsccache");
  const Bytes a = readFile(dir / "a.rsccache");
  EXPECT_EQ(a, readFile(dir / "b.rsccache"));
  EXPECT_EQ(a, smallWriter(fp).serialize());
  // Committing over an existing cache replaces it with the same bytes.
  smallWriter(fp).commit(dir / "a.rsccache");
  EXPECT_EQ(a, readFile(dir / "a.rsccache"));
  // And a different content gives different bytes (the comparison can fail).
  CacheWriter other = smallWriter(fp);
  other.beginSection("extra");
  other.endSection();
  EXPECT_NE(a, other.serialize());
}

TEST(CacheRoundTrip, LayoutMatchesFormatHeader) {
  // An independent decode of the documented layout (format.h) with xxHash directly.
  const Fingerprint fp = fingerprintOf("layout");
  const Bytes b = smallWriter(fp).serialize();
  ASSERT_GE(b.size(), cache_format::kPreambleSize);
  EXPECT_EQ(std::memcmp(b.data(), "RSCCACHE", 8), 0);
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, &b[at], 4);
    return v;
  };
  auto u64 = [&](std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, &b[at], 8);
    return v;
  };
  EXPECT_EQ(u32(8), cache_format::kLayoutVersion);
  EXPECT_EQ(u32(12), kVersion);
  EXPECT_EQ(u64(16), b.size());
  const std::uint32_t header_size = u32(24);
  EXPECT_EQ(u32(28), 5u);
  EXPECT_EQ(std::memcmp(&b[32], fp.bytes.data(), 16), 0);
  EXPECT_EQ(u64(48), XXH3_64bits(b.data(), 48));
  EXPECT_EQ(u64(header_size - 8), XXH3_64bits(b.data(), header_size - 8));
  // First entry: "meta" right after the header.
  EXPECT_EQ(u32(56), 4u);
  EXPECT_EQ(std::memcmp(&b[60], "meta", 4), 0);
  EXPECT_EQ(u64(64), header_size);
  const std::uint64_t meta_size = u64(72);
  EXPECT_EQ(u64(80), XXH3_64bits(&b[header_size], meta_size));
}

TEST(CacheRoundTrip, PeekHeaderReadsOnlyThePreamble) {
  const fs::path dir = test::tempDir("cache_peek");
  const Fingerprint fp = fingerprintOf("peek");
  smallWriter(fp, 9).commit(dir / "c");
  const CacheHeader h = CacheReader::peekHeader(dir / "c");
  EXPECT_EQ(h.layout_version, cache_format::kLayoutVersion);
  EXPECT_EQ(h.format_version, 9u);
  EXPECT_EQ(h.fingerprint, fp);
  EXPECT_EQ(h.section_count, 5u);
  EXPECT_EQ(h.file_size, fs::file_size(dir / "c"));
  // Payload corruption and other versions are not peek's business...
  Bytes b = readFile(dir / "c");
  b.back() ^= 0x40;
  writeFile(dir / "c", b);
  EXPECT_EQ(CacheReader::peekHeader(dir / "c").fingerprint, fp);
  // ...but a bad header is.
  b[20] ^= 1;
  writeFile(dir / "c", b);
  EXPECT_THROW_MSG(CacheReader::peekHeader(dir / "c"), CacheError, "header checksum mismatch");
  EXPECT_THROW_MSG(CacheReader::peekHeader(dir / "none"), CacheError, "no cache file");
}

// --- rejection: each problem with its own kind and message ---------------------

TEST(CacheReject, VersionMismatch) {
  const fs::path dir = test::tempDir("cache_version");
  const Fingerprint fp = fingerprintOf("v");
  smallWriter(fp, 3).commit(dir / "c");
  EXPECT_THROW_MSG(
      CacheReader::open(dir / "c", 4, fp), CacheError,
      "cache format version 3, this build reads version 4: rebuild with rsc-preprocess");
  const auto err = catchCacheError([&] { CacheReader::open(dir / "c", 4, fp); });
  ASSERT_TRUE(err);
  EXPECT_EQ(err->kind(), CacheErrorKind::kVersionMismatch);
  EXPECT_EQ(err->file(), (dir / "c").string());
  EXPECT_TRUE(err->fixedByRebuild());
  // Even with a stale fingerprint, the version is what is reported first.
  EXPECT_THROW_MSG(CacheReader::open(dir / "c", 4, fingerprintOf("other")), CacheError,
                   "cache format version 3");
}

TEST(CacheReject, LayoutVersionMismatch) {
  // A future layout with a valid preamble checksum: "another version", not "corrupt".
  Bytes b = smallWriter(fingerprintOf("l")).serialize();
  const std::uint32_t future = cache_format::kLayoutVersion + 1;
  std::memcpy(&b[8], &future, 4);
  const std::uint64_t sum = XXH3_64bits(b.data(), 48);
  std::memcpy(&b[48], &sum, 8);
  EXPECT_THROW_MSG(
      CacheReader::fromBytes(b, "mem", kVersion, fingerprintOf("l")), CacheError,
      "cache layout version 2, this build reads layout version 1: rebuild with rsc-preprocess");
}

TEST(CacheReject, StaleFingerprint) {
  const fs::path dir = test::tempDir("cache_stale");
  const Fingerprint built = fingerprintOf("inputs before the edit");
  const Fingerprint now = fingerprintOf("inputs after the edit");
  ASSERT_NE(built, now);
  smallWriter(built).commit(dir / "c");
  EXPECT_THROW_MSG(CacheReader::open(dir / "c", kVersion, now), CacheError,
                   "stale cache: inputs changed since it was built (fingerprint " + built.hex() +
                       ", expected " + now.hex() + "): rebuild with rsc-preprocess --force");
  const auto err = catchCacheError([&] { CacheReader::open(dir / "c", kVersion, now); });
  ASSERT_TRUE(err);
  EXPECT_EQ(err->kind(), CacheErrorKind::kStaleFingerprint);
  EXPECT_NO_THROW(CacheReader::open(dir / "c", kVersion, built));
}

TEST(CacheReject, EveryTruncationLength) {
  const Fingerprint fp = fingerprintOf("truncate");
  const Bytes full = smallWriter(fp).serialize();
  ASSERT_GT(full.size(), 200u);
  for (std::size_t len = 0; len < full.size(); ++len) {
    const auto err = catchCacheError([&] {
      CacheReader::fromBytes(Bytes(full.begin(), full.begin() + len), "mem", kVersion, fp);
    });
    ASSERT_TRUE(err) << "truncation to " << len << " bytes not detected";
    ASSERT_EQ(err->kind(), CacheErrorKind::kTruncated) << "length " << len << ": " << err->what();
    const std::string want = len < cache_format::kPreambleSize
                                 ? "truncated cache: file is " + std::to_string(len) +
                                       " bytes, shorter than the 56-byte header"
                                 : "truncated cache: file is " + std::to_string(len) +
                                       " bytes, header says " + std::to_string(full.size());
    ASSERT_EQ(err->reason(), want) << "length " << len;
  }
  // Through real files, for a sample of lengths.
  const fs::path dir = test::tempDir("cache_truncate");
  for (std::size_t len : {std::size_t{0}, std::size_t{5}, std::size_t{55}, std::size_t{56},
                          full.size() / 2, full.size() - 1}) {
    writeFile(dir / "c", Bytes(full.begin(), full.begin() + len));
    EXPECT_THROW_MSG(CacheReader::open(dir / "c", kVersion, fp), CacheError,
                     "truncated cache: file is " + std::to_string(len) + " bytes");
  }
}

// The message a flip at `pos` must produce, from the documented layout.
std::string expectedFlipMessage(std::size_t pos, const CacheReader& clean) {
  if (pos < 8) return "not an rsc cache (bad magic)";
  if (pos < cache_format::kPreambleSize) return "corrupt cache: header checksum mismatch";
  if (pos < clean.header().header_size) return "corrupt cache: section table checksum mismatch";
  for (const CacheSectionInfo& s : clean.sections()) {
    if (pos >= s.offset && pos < s.offset + s.size) {
      return "section '" + s.name + "' checksum mismatch (corrupt cache)";
    }
  }
  return "<byte outside every region>";
}

TEST(CacheReject, EveryBitFlipOfSmallFileIsDetectedWithItsRegion) {
  const Fingerprint fp = fingerprintOf("flip");
  const Bytes clean_bytes = smallWriter(fp).serialize();
  const CacheReader clean = CacheReader::fromBytes(clean_bytes, "mem", kVersion, fp);
  std::set<std::string> messages;
  for (std::size_t pos = 0; pos < clean_bytes.size(); ++pos) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = clean_bytes;
      b[pos] ^= static_cast<std::uint8_t>(1u << bit);
      const auto err = catchCacheError([&] { CacheReader::fromBytes(b, "mem", kVersion, fp); });
      ASSERT_TRUE(err) << "flip of bit " << bit << " at byte " << pos << " not detected";
      ASSERT_EQ(err->reason(), expectedFlipMessage(pos, clean)) << "byte " << pos << " bit " << bit;
      messages.insert(err->reason());
    }
  }
  // Magic, preamble, table, and the four non-empty sections.
  EXPECT_EQ(messages.size(), 3u + 4u);
  EXPECT_TRUE(messages.count("section 'placements' checksum mismatch (corrupt cache)"));
}

TEST(CacheReject, SeededSampleOfByteFlipsInLargeFile) {
  const std::uint32_t seed = 977;
  std::mt19937 rng(seed);
  const Fingerprint fp = fingerprintOf("flip large");
  CacheWriter w = smallWriter(fp);
  std::vector<double> big(1 << 18);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = 0.001 * static_cast<double>(i);
  w.beginSection("placements_big");
  w.putF64Vector(big);
  w.endSection();
  const fs::path dir = test::tempDir("cache_flip_large");
  const fs::path path = dir / "c";
  w.commit(path);
  const Bytes clean_bytes = readFile(path);
  const CacheReader clean = CacheReader::open(path, kVersion, fp);
  std::uniform_int_distribution<std::size_t> pos_dist(0, clean_bytes.size() - 1);
  std::uniform_int_distribution<int> xor_dist(1, 255);
  for (int i = 0; i < 200; ++i) {
    // The first 60 flips cover the whole preamble and the start of the table,
    // the rest are random; every tenth goes through a real file.
    const std::size_t pos = i < 60 ? static_cast<std::size_t>(i) : pos_dist(rng);
    const auto mask = static_cast<std::uint8_t>(xor_dist(rng));
    Bytes b = clean_bytes;
    b[pos] ^= mask;
    std::optional<CacheError> err;
    if (i % 10 == 0) {
      writeFile(dir / "flipped", b);
      err = catchCacheError([&] { CacheReader::open(dir / "flipped", kVersion, fp); });
    } else {
      err = catchCacheError([&] { CacheReader::fromBytes(std::move(b), "mem", kVersion, fp); });
    }
    ASSERT_TRUE(err) << "seed " << seed << ": xor " << int(mask) << " at byte " << pos
                     << " not detected";
    EXPECT_EQ(err->reason(), expectedFlipMessage(pos, clean))
        << "seed " << seed << ", byte " << pos;
    const CacheErrorKind want_kind = pos < 8 ? CacheErrorKind::kBadMagic
                                     : pos < clean.header().header_size
                                         ? CacheErrorKind::kCorruptHeader
                                         : CacheErrorKind::kCorruptSection;
    EXPECT_EQ(err->kind(), want_kind) << "seed " << seed << ", byte " << pos;
  }
  fs::remove_all(dir);
}

TEST(CacheReject, OtherFilesAndExtraBytes) {
  const fs::path dir = test::tempDir("cache_other");
  const Fingerprint fp = fingerprintOf("other");
  EXPECT_THROW_MSG(CacheReader::open(dir / "missing", kVersion, fp), CacheError,
                   "no cache file (build it with rsc-preprocess)");
  EXPECT_EQ(catchCacheError([&] { CacheReader::open(dir / "missing", kVersion, fp); })->kind(),
            CacheErrorKind::kNotFound);
  EXPECT_THROW_MSG(CacheReader::open(dir, kVersion, fp), CacheError, "not a regular file");
  writeText(dir / "scene.yaml", "name: not a cache at all\n");
  EXPECT_THROW_MSG(CacheReader::open(dir / "scene.yaml", kVersion, fp), CacheError,
                   "not an rsc cache (bad magic)");
  writeText(dir / "short", "RSC");
  EXPECT_THROW_MSG(CacheReader::open(dir / "short", kVersion, fp), CacheError, "truncated cache");
  writeText(dir / "shortbad", "XY");
  EXPECT_THROW_MSG(CacheReader::open(dir / "shortbad", kVersion, fp), CacheError, "bad magic");

  Bytes b = smallWriter(fp).serialize();
  const std::size_t n = b.size();
  b.push_back(0);
  EXPECT_THROW_MSG(CacheReader::fromBytes(b, "mem", kVersion, fp), CacheError,
                   "malformed cache: file is " + std::to_string(n + 1) + " bytes, header says " +
                       std::to_string(n) + " (extra bytes at the end)");
}

// Rewrites the table checksum after a deliberate edit, so that only the
// table-consistency checks can catch it.
void resealTable(Bytes& b) {
  std::uint32_t header_size;
  std::memcpy(&header_size, &b[24], 4);
  const std::uint64_t sum = XXH3_64bits(b.data(), header_size - 8);
  std::memcpy(&b[header_size - 8], &sum, 8);
}

TEST(CacheReject, InconsistentTableWithValidChecksums) {
  const Fingerprint fp = fingerprintOf("table");
  const Bytes clean = smallWriter(fp).serialize();
  // Entry 0 ("meta"): name length at 56, name 60..63, offset 64, size 72.
  {
    Bytes b = clean;
    std::uint64_t size;
    std::memcpy(&size, &b[72], 8);
    size += 1;  // now overlaps the next section
    std::memcpy(&b[72], &size, 8);
    resealTable(b);
    EXPECT_THROW_MSG(CacheReader::fromBytes(b, "mem", kVersion, fp), CacheError,
                     "malformed cache: section table: section 'placements' at offset");
  }
  {
    Bytes b = clean;
    const std::uint64_t huge = std::numeric_limits<std::uint64_t>::max() - 3;
    std::memcpy(&b[72], &huge, 8);  // offset + size would wrap around
    resealTable(b);
    EXPECT_THROW_MSG(CacheReader::fromBytes(b, "mem", kVersion, fp), CacheError,
                     "malformed cache: section table: section 'meta'");
  }
  {
    Bytes b = clean;
    const std::uint32_t name_len = 100000;
    std::memcpy(&b[56], &name_len, 4);
    resealTable(b);
    EXPECT_THROW_MSG(CacheReader::fromBytes(b, "mem", kVersion, fp), CacheError,
                     "bad name length 100000");
  }
  {
    // Section count in the preamble claims far more entries than the table holds.
    Bytes b = clean;
    const std::uint32_t count = 0x7fffffff;
    std::memcpy(&b[28], &count, 4);
    const std::uint64_t sum = XXH3_64bits(b.data(), 48);
    std::memcpy(&b[48], &sum, 8);
    resealTable(b);
    EXPECT_THROW_MSG(CacheReader::fromBytes(b, "mem", kVersion, fp), CacheError,
                     "sections do not fit in the table");
  }
  {
    Bytes b = clean;
    // Renamed section (resealed, so valid): asking for the old name is a missing section.
    b[61] = 'm';  // "meta" -> "mmta"
    resealTable(b);
    const CacheReader r = CacheReader::fromBytes(b, "mem", kVersion, fp);
    EXPECT_TRUE(r.hasSection("mmta"));
    EXPECT_FALSE(r.hasSection("meta"));
    EXPECT_THROW_MSG(r.section("meta"), CacheError, "cache has no section 'meta'");
    const auto err = catchCacheError([&] { r.section("meta"); });
    ASSERT_TRUE(err);
    EXPECT_EQ(err->kind(), CacheErrorKind::kMissingSection);
    EXPECT_FALSE(err->fixedByRebuild());
  }
}

TEST(CacheReject, MalformedSectionContentsNeverOverread) {
  const Fingerprint fp = fingerprintOf("malformed");
  CacheWriter w(fp, kVersion);
  w.beginSection("placements");
  w.putU64(1ULL << 60);  // a length prefix claiming 2^60 elements
  w.putU32(5);
  w.endSection();
  w.beginSection("hulls");
  TriangleMesh bad = tetrahedron();
  bad.triangles[2][1] = 4;  // one past the last vertex
  w.putMesh(bad);
  w.endSection();
  w.beginSection("flags");
  w.putU8(2);
  w.endSection();
  w.beginSection("matrix");
  w.putU64(1ULL << 33);
  w.putU64(1ULL << 33);  // rows * cols overflows 64 bits
  w.endSection();
  const CacheReader r = CacheReader::fromBytes(w.serialize(), "scene.rsccache", kVersion, fp);

  for (auto get : std::vector<std::function<void(SectionReader&)>>{
           [](SectionReader& s) { s.getF64Vector(); }, [](SectionReader& s) { s.getString(); },
           [](SectionReader& s) { s.getU8Vector(); }, [](SectionReader& s) { s.getVector3List(); },
           [](SectionReader& s) { s.getI32Vector(); }, [](SectionReader& s) { s.getVectorX(); },
           [](SectionReader& s) { s.getMesh(); }}) {
    SectionReader s = r.section("placements");
    EXPECT_THROW_MSG(get(s), CacheError, "malformed cache: section 'placements'");
  }
  SectionReader s = r.section("placements");
  EXPECT_THROW_MSG(s.getF64Vector(), CacheError,
                   "claims 1152921504606846976 elements of 8 bytes, 4 bytes left");
  SectionReader s2 = r.section("placements");
  s2.getU64();
  EXPECT_EQ(s2.getU32(), 5u);
  EXPECT_THROW_MSG(s2.getU8(), CacheError, "reading u8 at byte 12 needs 1 bytes, 0 left");
  SectionReader s3 = r.section("placements");
  s3.getU64();
  EXPECT_THROW_MSG(s3.expectEnd(), CacheError, "4 unread bytes at the end");
  EXPECT_THROW_MSG(s3.getPose(), CacheError, "reading pose");

  SectionReader h = r.section("hulls");
  EXPECT_THROW_MSG(h.getMesh(), CacheError, "triangle 2 has vertex index 4 (mesh has 4 vertices)");
  SectionReader f = r.section("flags");
  EXPECT_THROW_MSG(f.getBool(), CacheError, "bool at byte 0 is 2");
  SectionReader m = r.section("matrix");
  EXPECT_THROW_MSG(m.getMatrixX(), CacheError, "claims 8589934592x8589934592 elements");

  const auto err = catchCacheError([&] { r.section("flags").getU64(); });
  ASSERT_TRUE(err);
  EXPECT_EQ(err->kind(), CacheErrorKind::kMalformed);
  EXPECT_EQ(err->file(), "scene.rsccache");
}

TEST(CacheReject, KindsHaveDistinctNames) {
  std::set<std::string> names;
  for (CacheErrorKind k :
       {CacheErrorKind::kNotFound, CacheErrorKind::kIo, CacheErrorKind::kBadMagic,
        CacheErrorKind::kVersionMismatch, CacheErrorKind::kStaleFingerprint,
        CacheErrorKind::kTruncated, CacheErrorKind::kCorruptHeader, CacheErrorKind::kCorruptSection,
        CacheErrorKind::kMalformed, CacheErrorKind::kMissingSection}) {
    names.insert(cacheErrorKindName(k));
  }
  EXPECT_EQ(names.size(), 10u);
  EXPECT_EQ(std::string(cacheErrorKindName(CacheErrorKind::kStaleFingerprint)),
            "stale-fingerprint");
}

// --- writer -------------------------------------------------------------------

TEST(CacheWriter, MisuseIsALogicError) {
  CacheWriter w(fingerprintOf("misuse"), kVersion);
  EXPECT_THROW(w.putU32(1), std::logic_error);
  EXPECT_THROW(w.endSection(), std::logic_error);
  EXPECT_THROW(w.beginSection(""), std::logic_error);
  EXPECT_THROW(w.beginSection(std::string(256, 'x')), std::logic_error);
  w.beginSection("a");
  EXPECT_THROW(w.beginSection("b"), std::logic_error);
  EXPECT_THROW(w.serialize(), std::logic_error);
  w.endSection();
  EXPECT_THROW(w.beginSection("a"), std::logic_error);
  EXPECT_NO_THROW(w.serialize());
}

TEST(CacheWriter, FailedCommitLeavesNothingBehind) {
  const fs::path dir = test::tempDir("cache_commit_fail");
  const Fingerprint fp = fingerprintOf("fail");
  // The target is a non-empty directory: the rename must fail.
  fs::create_directories(dir / "target" / "inside");
  const auto err = catchCacheError([&] { smallWriter(fp).commit(dir / "target"); });
  ASSERT_TRUE(err);
  EXPECT_EQ(err->kind(), CacheErrorKind::kIo);
  EXPECT_NE(std::string(err->what()).find("cannot write cache: rename failed"), std::string::npos)
      << err->what();
  // Parent "directory" is a regular file: cannot even create the temp file.
  writeText(dir / "plain", "x");
  EXPECT_THROW_MSG(smallWriter(fp).commit(dir / "plain" / "c"), CacheError, "cannot write cache");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
  EXPECT_EQ(entries, 2);  // target/ and plain
  // A missing parent directory is created.
  smallWriter(fp).commit(dir / "new" / "sub" / "c");
  EXPECT_NO_THROW(CacheReader::open(dir / "new" / "sub" / "c", kVersion, fp));
}

std::vector<fs::path> tempLeftovers(const fs::path& path) {
  std::vector<fs::path> out;
  const std::string prefix = path.filename().string() + ".tmp.";
  for (const auto& e : fs::directory_iterator(path.parent_path())) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path());
  }
  return out;
}

// Checks that `path` is the small cache built with `fp`, all sections intact.
void expectSmallCache(const fs::path& path, const Fingerprint& fp) {
  const CacheReader r = CacheReader::open(path, kVersion, fp);
  SectionReader meta = r.section("meta");
  EXPECT_EQ(meta.getString(), "planar_cubicle");
  EXPECT_EQ(meta.getU32(), 7u);
  SectionReader flags = r.section("grasp_flags");
  EXPECT_EQ(flags.getU8Vector(), (std::vector<std::uint8_t>{1, 0, 1, 1, 0}));
}

CacheWriter largeWriter(const Fingerprint& fp, std::size_t megabytes) {
  CacheWriter w(fp, kVersion);
  w.beginSection("placements");
  std::vector<double> v(megabytes * (1u << 17));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i);
  w.putF64Vector(v);
  w.endSection();
  return w;
}

TEST(CacheWriter, KillMidWriteLeavesPreviousCacheIntact) {
  const fs::path dir = test::tempDir("cache_kill");
  const fs::path path = dir / "scene.rsccache";
  const Fingerprint old_fp = fingerprintOf("old inputs");
  const Fingerprint new_fp = fingerprintOf("new inputs");
  smallWriter(old_fp).commit(path);
  const Bytes original = readFile(path);

  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  // 32 MB written in 1 MB chunks; after the third chunk the child reports and
  // stops, so the kill lands mid-write deterministically.
  CacheWriter w = largeWriter(new_fp, 32);
  const int report_fd = pipe_fds[1];
  w.setChunkHookForTesting(
      [report_fd](std::uint64_t written, std::uint64_t total) {
        if (written >= (3u << 20) && written < total) {
          const char c = 'w';
          (void)!::write(report_fd, &c, 1);
          for (;;) ::pause();
        }
      },
      std::size_t{1} << 20);

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // No threads, no return into the test framework: commit or die.
    ::close(pipe_fds[0]);
    try {
      w.commit(path);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  pollfd pfd{pipe_fds[0], POLLIN, 0};
  const int ready = ::poll(&pfd, 1, 60000);
  char c = 0;
  const bool started = ready == 1 && ::read(pipe_fds[0], &c, 1) == 1;
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ::close(pipe_fds[0]);
  ASSERT_TRUE(started) << "the child never reached the middle of its write";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  // The old cache is untouched and fully valid.
  EXPECT_EQ(readFile(path), original);
  expectSmallCache(path, old_fp);
  // The child's partial temp file is there, and is not a cache anyone would load.
  const auto leftovers = tempLeftovers(path);
  ASSERT_EQ(leftovers.size(), 1u);
  const auto& partial = leftovers.front();
  EXPECT_GE(fs::file_size(partial), 3u << 20);
  EXPECT_LT(fs::file_size(partial), w.totalSize());
  EXPECT_THROW_MSG(CacheReader::open(partial, kVersion, new_fp), CacheError, "truncated cache");

  // The next commit removes the dead writer's leftover and replaces the cache.
  smallWriter(new_fp).commit(path);
  EXPECT_TRUE(tempLeftovers(path).empty());
  expectSmallCache(path, new_fp);
  fs::remove_all(dir);
}

TEST(CacheWriter, KillAtRandomMomentsGivesOldOrNewCache) {
  const std::uint32_t seed = 4242;
  std::mt19937 rng(seed);
  const fs::path dir = test::tempDir("cache_kill_random");
  const fs::path path = dir / "scene.rsccache";
  const Fingerprint old_fp = fingerprintOf("old");
  const Fingerprint new_fp = fingerprintOf("new");
  CacheWriter w = largeWriter(new_fp, 4);
  // 64 chunks with a 1 ms pause after each: the write takes tens of ms.
  w.setChunkHookForTesting([](std::uint64_t, std::uint64_t) { ::usleep(1000); },
                           std::size_t{64} << 10);
  // Kill delays spread over 1.5 times an undisturbed commit (plus fork), so
  // kills land before the write, during it, and after the rename.
  const auto t0 = std::chrono::steady_clock::now();
  w.commit(dir / "timing");
  const auto commit_us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  fs::remove(dir / "timing");
  std::uniform_int_distribution<int> delay_us(0, static_cast<int>(commit_us * 3 / 2) + 5000);
  int saw_old = 0, saw_new = 0;
  constexpr int kTrials = 12;
  for (int trial = 0; trial < kTrials; ++trial) {
    smallWriter(old_fp).commit(path);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        w.commit(path);
      } catch (...) {
        ::_exit(3);
      }
      ::_exit(0);
    }
    // The first trial kills at once, the last lets the write finish.
    const int delay = trial == 0 ? 0 : trial == kTrials - 1 ? 2000000 : delay_us(rng);
    ::usleep(static_cast<useconds_t>(delay));
    ::kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    const CacheHeader h = CacheReader::peekHeader(path);
    ASSERT_TRUE(h.fingerprint == old_fp || h.fingerprint == new_fp)
        << "seed " << seed << " trial " << trial;
    if (h.fingerprint == old_fp) {
      ++saw_old;
      expectSmallCache(path, old_fp);
    } else {
      ++saw_new;
      const CacheReader r = CacheReader::open(path, kVersion, new_fp);
      EXPECT_EQ(r.section("placements").getF64Vector().size(), 4u << 17);
    }
  }
  std::printf("killed writers: %d left the old cache, %d the new one\n", saw_old, saw_new);
  EXPECT_GE(saw_old, 1) << "seed " << seed;
  EXPECT_GE(saw_new, 1) << "seed " << seed;
  fs::remove_all(dir);
}

TEST(CacheReader, LargeCacheOpensAndReads) {
  // Load speed is measured in tests/benchmarks (timings do not belong in unit tests).
  const fs::path dir = test::tempDir("cache_large");
  const Fingerprint fp = fingerprintOf("speed");
  largeWriter(fp, 8).commit(dir / "c");
  const CacheReader r = CacheReader::open(dir / "c", kVersion, fp);
  EXPECT_EQ(r.section("placements").getF64Vector().size(), 8u << 17);
  fs::remove_all(dir);
}

// --- fingerprint --------------------------------------------------------------

struct SceneFiles {
  fs::path dir;
  Fingerprint fingerprint(double weld = 1e-9, bool reverse = false) const {
    FingerprintBuilder b;
    auto files = {dir / "scene.yaml", dir / "meshes" / "bench.obj", dir / "robot" / "arm.urdf"};
    auto params = [&] {
      b.addDouble("weld_tolerance", weld);
      b.addInt("placements_per_object", 200);
      b.addString("up_axis", "z");
    };
    if (reverse) params();
    std::vector<fs::path> list(files);
    if (reverse) std::reverse(list.begin(), list.end());
    for (const auto& f : list) b.addFileRelative(f, dir);
    if (!reverse) params();
    return b.finish();
  }
};

SceneFiles makeScene(const std::string& name) {
  SceneFiles s{test::tempDir(name)};
  writeText(s.dir / "scene.yaml", "name: test\nstatic:\n  - {mesh: meshes/bench.obj}\n");
  writeText(s.dir / "meshes" / "bench.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  writeText(s.dir / "robot" / "arm.urdf", "<robot name=\"arm\"/>\n");
  return s;
}

TEST(Fingerprint, StableForSameInputsInAnyOrder) {
  const SceneFiles s = makeScene("fp_stable");
  const Fingerprint a = s.fingerprint();
  EXPECT_EQ(a, s.fingerprint());
  EXPECT_EQ(a, s.fingerprint(1e-9, /*reverse=*/true));
  // Moving the whole scene directory keeps relative names and contents.
  const fs::path moved = test::tempDir("fp_stable_moved");
  fs::remove_all(moved);
  fs::copy(s.dir, moved, fs::copy_options::recursive);
  EXPECT_EQ(a, SceneFiles{moved}.fingerprint());
  // Adding the same record twice (two objects sharing a mesh) changes nothing.
  FingerprintBuilder b1, b2;
  b1.addFile("m", s.dir / "meshes" / "bench.obj");
  b2.addFile("m", s.dir / "meshes" / "bench.obj").addFile("m", s.dir / "meshes" / "bench.obj");
  EXPECT_EQ(b1.finish(), b2.finish());
  EXPECT_EQ(Fingerprint::fromHex(a.hex()), a);
  EXPECT_EQ(a.hex().size(), 32u);
  EXPECT_FALSE(Fingerprint::fromHex("xyz"));
  EXPECT_FALSE(Fingerprint::fromHex(std::string(32, 'g')));
}

TEST(Fingerprint, ChangesWithAnyFileByte) {
  const SceneFiles s = makeScene("fp_byte");
  const Fingerprint a = s.fingerprint();
  const fs::path mesh = s.dir / "meshes" / "bench.obj";
  const Bytes original = readFile(mesh);
  for (std::size_t pos = 0; pos < original.size(); ++pos) {
    Bytes b = original;
    b[pos] ^= 0x01;
    writeFile(mesh, b);
    ASSERT_NE(s.fingerprint(), a) << "byte " << pos;
  }
  Bytes longer = original;
  longer.push_back('\n');
  writeFile(mesh, longer);
  EXPECT_NE(s.fingerprint(), a);
  writeFile(mesh, original);
  EXPECT_EQ(s.fingerprint(), a);
  // Swapping the contents of two files changes it: names are bound to contents.
  const Bytes yaml = readFile(s.dir / "scene.yaml");
  const Bytes urdf = readFile(s.dir / "robot" / "arm.urdf");
  writeFile(s.dir / "scene.yaml", urdf);
  writeFile(s.dir / "robot" / "arm.urdf", yaml);
  EXPECT_NE(s.fingerprint(), a);
}

TEST(Fingerprint, ChangesWithFileName) {
  const SceneFiles s = makeScene("fp_name");
  FingerprintBuilder a, b;
  a.addFileRelative(s.dir / "meshes" / "bench.obj", s.dir);
  fs::copy_file(s.dir / "meshes" / "bench.obj", s.dir / "meshes" / "bench2.obj");
  b.addFileRelative(s.dir / "meshes" / "bench2.obj", s.dir);
  EXPECT_NE(a.finish(), b.finish());
  FingerprintBuilder c, d;
  c.addFile("meshes/bench.obj", s.dir / "meshes" / "bench.obj");
  d.addFile("meshes/bench.obj", s.dir / "meshes" / "bench2.obj");  // same content, same name
  EXPECT_EQ(c.finish(), d.finish());
}

TEST(Fingerprint, ChangesWithParameters) {
  const SceneFiles s = makeScene("fp_param");
  const Fingerprint a = s.fingerprint(1e-9);
  EXPECT_NE(s.fingerprint(2e-9), a);
  EXPECT_NE(s.fingerprint(std::nextafter(1e-9, 1.0)), a);
  EXPECT_NE(fingerprintOf("a"), fingerprintOf("b"));
  // Bitwise doubles: -0.0 and 0.0 are different parameters.
  EXPECT_NE(FingerprintBuilder().addDouble("x", 0.0).finish(),
            FingerprintBuilder().addDouble("x", -0.0).finish());
  // Kinds and keys are part of the record.
  EXPECT_NE(FingerprintBuilder().addInt("x", 1).finish(),
            FingerprintBuilder().addInt("y", 1).finish());
  EXPECT_NE(FingerprintBuilder().addString("x", "1").finish(),
            FingerprintBuilder().addInt("x", 1).finish());
  // No ambiguity between key and value boundaries.
  EXPECT_NE(FingerprintBuilder().addString("ab", "c").finish(),
            FingerprintBuilder().addString("a", "bc").finish());
  // One more parameter changes it.
  FingerprintBuilder more;
  more.addString("test", "a").addInt("extra", 0);
  EXPECT_NE(more.finish(), fingerprintOf("a"));
  // Two values under one key are a caller bug.
  FingerprintBuilder conflict;
  conflict.addInt("k", 1);
  EXPECT_THROW(conflict.addInt("k", 2), std::logic_error);
}

TEST(Fingerprint, UnreadableFileIsAnInputError) {
  const fs::path dir = test::tempDir("fp_missing");
  FingerprintBuilder b;
  EXPECT_THROW_MSG(b.addFileRelative(dir / "meshes" / "gone.obj", dir), InputError,
                   "gone.obj: cannot read file: No such file or directory");
  EXPECT_THROW_MSG(b.addFile("dir", dir), InputError, "cannot read file");
}

TEST(Fingerprint, ContentHashIsXxh3Of128Bits) {
  const fs::path dir = test::tempDir("fp_content");
  Bytes data(3 << 20);  // more than one read buffer
  std::mt19937 rng(5);
  for (auto& x : data) x = static_cast<std::uint8_t>(rng());
  writeFile(dir / "f", data);
  std::uint64_t size = 0;
  const Fingerprint h = hashFileContent(dir / "f", &size);
  EXPECT_EQ(size, data.size());
  XXH128_canonical_t want;
  XXH128_canonicalFromHash(&want, XXH3_128bits(data.data(), data.size()));
  EXPECT_EQ(std::memcmp(h.bytes.data(), want.digest, 16), 0);
}

}  // namespace
}  // namespace rsc
