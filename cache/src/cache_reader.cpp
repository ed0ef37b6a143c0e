#include "rsc/cache/cache_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <unordered_set>

#include "byte_io.h"
#include "rsc/cache/format.h"
#include "rsc/common/file_io.h"

namespace rsc {
namespace {

using cache_detail::loadPod;

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d must be packed");
static_assert(sizeof(std::array<int, 3>) == 3 * sizeof(std::int32_t), "int must be 32 bits");

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void fail(CacheErrorKind kind, const std::string& source, const std::string& reason) {
  throw CacheError(kind, source, reason);
}

// Opens for reading, never blocking (a FIFO is refused, not waited on); a
// missing file is its own kind so callers can say "build it".
int openForRead(const std::filesystem::path& path) {
  std::string problem;
  int err = 0;
  const int fd = openRegularFile(path, &problem, &err);
  if (fd < 0) {
    if (err == ENOENT)
      fail(CacheErrorKind::kNotFound, path.string(),
           "no cache file (build it with rsc-preprocess)");
    fail(CacheErrorKind::kIo, path.string(), "cannot read cache: cache file " + problem);
  }
  return fd;
}

// Reads up to `limit` bytes (fewer at end of file).
std::vector<std::uint8_t> readUpTo(int fd, const std::string& source, std::size_t limit) {
  std::vector<std::uint8_t> bytes(limit);
  std::size_t got = 0;
  while (got < limit) {
    ssize_t n = ::read(fd, bytes.data() + got, limit - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(CacheErrorKind::kIo, source, std::string("cannot read cache: ") + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  bytes.resize(got);
  return bytes;
}

std::uint64_t fileSize(int fd, const std::string& source) {
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    fail(CacheErrorKind::kIo, source, std::string("cannot read cache: ") + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode))
    fail(CacheErrorKind::kIo, source, "cannot read cache: not a regular file");
  return static_cast<std::uint64_t>(st.st_size);
}

std::string truncatedPreamble(std::size_t size) {
  return "truncated cache: file is " + std::to_string(size) + " bytes, shorter than the " +
         std::to_string(cache_format::kPreambleSize) + "-byte header";
}

// Magic, preamble length and checksum: the checks that make the first 56
// bytes trustworthy, shared by open() and peekHeader().
CacheHeader parsePreamble(const std::uint8_t* b, std::size_t n, const std::string& source) {
  using namespace cache_format;
  if (n < sizeof kMagic) {
    // A prefix of the magic is a cut-off cache, anything else is not a cache.
    // (An empty buffer may have a null data pointer, which memcmp must not see.)
    if (n == 0 || std::memcmp(b, kMagic, n) == 0) {
      fail(CacheErrorKind::kTruncated, source, truncatedPreamble(n));
    }
    fail(CacheErrorKind::kBadMagic, source, "not an rsc cache (bad magic)");
  }
  if (std::memcmp(b, kMagic, sizeof kMagic) != 0) {
    fail(CacheErrorKind::kBadMagic, source, "not an rsc cache (bad magic)");
  }
  if (n < kPreambleSize) fail(CacheErrorKind::kTruncated, source, truncatedPreamble(n));
  if (cache_detail::hash64(b, 48) != loadPod<std::uint64_t>(b + 48)) {
    fail(CacheErrorKind::kCorruptHeader, source, "corrupt cache: header checksum mismatch");
  }
  CacheHeader h;
  h.layout_version = loadPod<std::uint32_t>(b + 8);
  h.format_version = loadPod<std::uint32_t>(b + 12);
  h.file_size = loadPod<std::uint64_t>(b + 16);
  h.header_size = loadPod<std::uint32_t>(b + 24);
  h.section_count = loadPod<std::uint32_t>(b + 28);
  std::memcpy(h.fingerprint.bytes.data(), b + 32, 16);
  return h;
}

}  // namespace

// --- SectionReader -----------------------------------------------------------

void SectionReader::fail(const std::string& reason) const {
  throw CacheError(CacheErrorKind::kMalformed, file_,
                   "malformed cache: section '" + name_ + "': " + reason);
}

const std::uint8_t* SectionReader::take(std::size_t n, const char* what) {
  if (n > remaining()) {
    fail(std::string("reading ") + what + " at byte " + std::to_string(pos_) + " needs " +
         std::to_string(n) + " bytes, " + std::to_string(remaining()) + " left");
  }
  const std::uint8_t* p = data_ + pos_;
  pos_ += n;
  return p;
}

// A count prefix is trusted only as far as the remaining bytes can hold that
// many elements: no allocation is ever larger than the section.
std::size_t SectionReader::takeCount(std::size_t element_size, const char* what) {
  const std::size_t at = pos_;
  const std::uint64_t count = loadPod<std::uint64_t>(take(8, what));
  if (count > remaining() / element_size) {
    fail(std::string(what) + " at byte " + std::to_string(at) + " claims " + std::to_string(count) +
         " elements of " + std::to_string(element_size) + " bytes, " + std::to_string(remaining()) +
         " bytes left");
  }
  return static_cast<std::size_t>(count);
}

void SectionReader::expectEnd() const {
  if (!atEnd()) fail(std::to_string(remaining()) + " unread bytes at the end");
}

std::uint8_t SectionReader::getU8() { return *take(1, "u8"); }

bool SectionReader::getBool() {
  const std::size_t at = pos_;
  const std::uint8_t v = *take(1, "bool");
  if (v > 1) fail("bool at byte " + std::to_string(at) + " is " + std::to_string(v));
  return v == 1;
}

std::uint32_t SectionReader::getU32() { return loadPod<std::uint32_t>(take(4, "u32")); }
std::uint64_t SectionReader::getU64() { return loadPod<std::uint64_t>(take(8, "u64")); }
std::int32_t SectionReader::getI32() { return loadPod<std::int32_t>(take(4, "i32")); }
std::int64_t SectionReader::getI64() { return loadPod<std::int64_t>(take(8, "i64")); }
double SectionReader::getF64() { return loadPod<double>(take(8, "f64")); }

std::string SectionReader::getString() {
  const std::size_t n = takeCount(1, "string");
  const auto* p = take(n, "string");
  return std::string(reinterpret_cast<const char*>(p), n);
}

std::vector<std::uint8_t> SectionReader::getU8Vector() {
  const std::size_t n = takeCount(1, "u8 vector");
  const auto* p = take(n, "u8 vector");
  return std::vector<std::uint8_t>(p, p + n);
}

std::vector<std::int32_t> SectionReader::getI32Vector() {
  const std::size_t n = takeCount(4, "i32 vector");
  std::vector<std::int32_t> v(n);
  if (n) std::memcpy(v.data(), take(4 * n, "i32 vector"), 4 * n);
  return v;
}

std::vector<std::uint64_t> SectionReader::getU64Vector() {
  const std::size_t n = takeCount(8, "u64 vector");
  std::vector<std::uint64_t> v(n);
  if (n) std::memcpy(v.data(), take(8 * n, "u64 vector"), 8 * n);
  return v;
}

std::vector<double> SectionReader::getF64Vector() {
  const std::size_t n = takeCount(8, "f64 vector");
  std::vector<double> v(n);
  if (n) std::memcpy(v.data(), take(8 * n, "f64 vector"), 8 * n);
  return v;
}

Eigen::Vector3d SectionReader::getVector3() {
  Eigen::Vector3d v;
  std::memcpy(v.data(), take(24, "vector3"), 24);
  return v;
}

Eigen::VectorXd SectionReader::getVectorX() {
  const std::size_t n = takeCount(8, "vectorX");
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  if (n) std::memcpy(v.data(), take(8 * n, "vectorX"), 8 * n);
  return v;
}

Eigen::MatrixXd SectionReader::getMatrixX() {
  const std::size_t at = pos_;
  const std::uint64_t rows = loadPod<std::uint64_t>(take(8, "matrixX rows"));
  const std::uint64_t cols = loadPod<std::uint64_t>(take(8, "matrixX cols"));
  const std::uint64_t max_elements = remaining() / 8;
  if (rows > max_elements || cols > max_elements || (rows != 0 && cols > max_elements / rows)) {
    fail("matrixX at byte " + std::to_string(at) + " claims " + std::to_string(rows) + "x" +
         std::to_string(cols) + " elements, " + std::to_string(remaining()) + " bytes left");
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  const std::size_t bytes = static_cast<std::size_t>(rows * cols * 8);
  if (bytes) std::memcpy(m.data(), take(bytes, "matrixX"), bytes);
  return m;
}

std::vector<Eigen::Vector3d> SectionReader::getVector3List() {
  const std::size_t n = takeCount(24, "vector3 list");
  std::vector<Eigen::Vector3d> v(n);
  if (n) std::memcpy(static_cast<void*>(v.data()), take(24 * n, "vector3 list"), 24 * n);
  return v;
}

Pose SectionReader::getPose() {
  double d[12];
  std::memcpy(d, take(sizeof d, "pose"), sizeof d);
  Pose X = Pose::Identity();
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) X.matrix()(r, c) = d[3 * c + r];
  }
  for (int r = 0; r < 3; ++r) X.matrix()(r, 3) = d[9 + r];
  return X;
}

TriangleMesh SectionReader::getMesh() {
  TriangleMesh mesh;
  mesh.vertices = getVector3List();
  if (mesh.vertices.size() > static_cast<std::size_t>(INT_MAX)) fail("mesh has too many vertices");
  const std::size_t at = pos_;
  const std::size_t n = takeCount(12, "mesh triangles");
  mesh.triangles.resize(n);
  if (n)
    std::memcpy(static_cast<void*>(mesh.triangles.data()), take(12 * n, "mesh triangles"), 12 * n);
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < n; ++f) {
    for (int idx : mesh.triangles[f]) {
      if (idx < 0 || idx >= num_vertices) {
        fail("mesh at byte " + std::to_string(at) + ": triangle " + std::to_string(f) +
             " has vertex index " + std::to_string(idx) + " (mesh has " +
             std::to_string(num_vertices) + " vertices)");
      }
    }
  }
  return mesh;
}

void SectionReader::getBytes(void* out, std::size_t size) {
  if (size) std::memcpy(out, take(size, "bytes"), size);
}

// --- CacheReader -------------------------------------------------------------

CacheReader CacheReader::open(const std::filesystem::path& path,
                              std::uint32_t expected_format_version,
                              const Fingerprint& expected_fingerprint) {
  Fd file;
  file.fd = openForRead(path);
  const std::uint64_t size = fileSize(file.fd, path.string());
  if (size > static_cast<std::uint64_t>(SIZE_MAX)) {
    fail(CacheErrorKind::kIo, path.string(), "cannot read cache: file too large");
  }
  // One read of the whole file: validation touches every byte anyway (the
  // checksums), and a private copy cannot change under the reader.
  std::vector<std::uint8_t> bytes =
      readUpTo(file.fd, path.string(), static_cast<std::size_t>(size));
  return fromBytes(std::move(bytes), path.string(), expected_format_version, expected_fingerprint);
}

CacheReader CacheReader::fromBytes(std::vector<std::uint8_t> bytes, const std::string& source,
                                   std::uint32_t expected_format_version,
                                   const Fingerprint& expected_fingerprint) {
  CacheReader reader;
  reader.source_ = source;
  reader.bytes_ = std::make_unique<std::vector<std::uint8_t>>(std::move(bytes));
  reader.validate(expected_format_version, expected_fingerprint);
  return reader;
}

CacheHeader CacheReader::peekHeader(const std::filesystem::path& path) {
  Fd file;
  file.fd = openForRead(path);
  fileSize(file.fd, path.string());  // rejects directories and devices
  const std::vector<std::uint8_t> bytes =
      readUpTo(file.fd, path.string(), cache_format::kPreambleSize);
  return parsePreamble(bytes.data(), bytes.size(), path.string());
}

void CacheReader::validate(std::uint32_t expected_format_version,
                           const Fingerprint& expected_fingerprint) {
  const std::uint8_t* b = bytes_->data();
  const std::uint64_t n = bytes_->size();
  const std::string& src = source_;

  header_ = parsePreamble(b, static_cast<std::size_t>(n), src);
  const CacheHeader& h = header_;

  if (h.layout_version != cache_format::kLayoutVersion) {
    fail(CacheErrorKind::kVersionMismatch, src,
         "cache layout version " + std::to_string(h.layout_version) +
             ", this build reads layout version " + std::to_string(cache_format::kLayoutVersion) +
             ": rebuild with rsc-preprocess");
  }
  if (h.format_version != expected_format_version) {
    fail(CacheErrorKind::kVersionMismatch, src,
         "cache format version " + std::to_string(h.format_version) +
             ", this build reads version " + std::to_string(expected_format_version) +
             ": rebuild with rsc-preprocess");
  }
  if (h.fingerprint != expected_fingerprint) {
    fail(CacheErrorKind::kStaleFingerprint, src,
         "stale cache: inputs changed since it was built (fingerprint " + h.fingerprint.hex() +
             ", expected " + expected_fingerprint.hex() + "): rebuild with rsc-preprocess --force");
  }
  if (n < h.file_size) {
    fail(CacheErrorKind::kTruncated, src,
         "truncated cache: file is " + std::to_string(n) + " bytes, header says " +
             std::to_string(h.file_size));
  }
  if (n > h.file_size) {
    fail(CacheErrorKind::kMalformed, src,
         "malformed cache: file is " + std::to_string(n) + " bytes, header says " +
             std::to_string(h.file_size) + " (extra bytes at the end)");
  }
  if (h.header_size < cache_format::kPreambleSize + 8 || h.header_size > h.file_size) {
    fail(CacheErrorKind::kMalformed, src,
         "malformed cache: header size " + std::to_string(h.header_size) + " out of range");
  }
  const std::size_t table_end = h.header_size - 8;
  if (cache_detail::hash64(b, table_end) != loadPod<std::uint64_t>(b + table_end)) {
    fail(CacheErrorKind::kCorruptHeader, src, "corrupt cache: section table checksum mismatch");
  }

  // The table passed its checksum, so a problem here is a writer bug or a
  // crafted file; still, nothing below may read out of bounds.
  auto malformed = [&](const std::string& why) {
    fail(CacheErrorKind::kMalformed, src, "malformed cache: section table: " + why);
  };
  constexpr std::size_t kMinEntry = 4 + 1 + 24;
  if (h.section_count > (table_end - cache_format::kPreambleSize) / kMinEntry) {
    malformed(std::to_string(h.section_count) + " sections do not fit in the table");
  }
  sections_.clear();
  sections_.reserve(h.section_count);
  std::unordered_set<std::string> names;
  std::size_t pos = cache_format::kPreambleSize;
  std::uint64_t expected_offset = h.header_size;
  for (std::uint32_t i = 0; i < h.section_count; ++i) {
    if (table_end - pos < 4) malformed("entry " + std::to_string(i) + " is cut off");
    const std::uint32_t name_len = loadPod<std::uint32_t>(b + pos);
    pos += 4;
    if (name_len == 0 || name_len > cache_format::kMaxSectionNameLength ||
        table_end - pos < name_len + 24u) {
      malformed("entry " + std::to_string(i) + " has a bad name length " +
                std::to_string(name_len));
    }
    CacheSectionInfo info;
    info.name.assign(reinterpret_cast<const char*>(b + pos), name_len);
    pos += name_len;
    info.offset = loadPod<std::uint64_t>(b + pos);
    info.size = loadPod<std::uint64_t>(b + pos + 8);
    info.checksum = loadPod<std::uint64_t>(b + pos + 16);
    pos += 24;
    // Payloads tile the file after the header exactly, so every byte of the
    // file is under some checksum.
    if (info.offset != expected_offset || info.size > h.file_size - info.offset) {
      malformed("section '" + info.name + "' at offset " + std::to_string(info.offset) + " size " +
                std::to_string(info.size) + " does not follow the previous one inside the file");
    }
    if (!names.insert(info.name).second) malformed("duplicate section '" + info.name + "'");
    expected_offset = info.offset + info.size;
    sections_.push_back(std::move(info));
  }
  if (pos != table_end)
    malformed(std::to_string(table_end - pos) + " stray bytes after the last entry");
  if (expected_offset != h.file_size) {
    malformed("sections end at byte " + std::to_string(expected_offset) + ", file size is " +
              std::to_string(h.file_size));
  }

  for (const CacheSectionInfo& s : sections_) {
    if (cache_detail::hash64(b + s.offset, static_cast<std::size_t>(s.size)) != s.checksum) {
      fail(CacheErrorKind::kCorruptSection, src,
           "section '" + s.name + "' checksum mismatch (corrupt cache)");
    }
  }
}

bool CacheReader::hasSection(const std::string& name) const {
  for (const CacheSectionInfo& s : sections_) {
    if (s.name == name) return true;
  }
  return false;
}

SectionReader CacheReader::section(const std::string& name) const {
  for (const CacheSectionInfo& s : sections_) {
    if (s.name == name) {
      return SectionReader(bytes_->data() + s.offset, static_cast<std::size_t>(s.size), s.name,
                           source_);
    }
  }
  fail(CacheErrorKind::kMissingSection, source_, "cache has no section '" + name + "'");
}

}  // namespace rsc
