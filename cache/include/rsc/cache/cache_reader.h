#pragma once
// Loads and validates a cache, then hands out typed, bounds-checked readers of
// its sections. Validation order (each with its own CacheError kind/message):
// magic, preamble length, preamble checksum, layout and format version,
// fingerprint, file size (truncation), section-table checksum, table
// consistency, every section's payload checksum.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rsc/cache/cache_error.h"
#include "rsc/cache/fingerprint.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"

namespace rsc {

struct CacheSectionInfo {
  std::string name;
  std::uint64_t offset = 0;  // from the start of the file
  std::uint64_t size = 0;
  std::uint64_t checksum = 0;  // XXH3-64 of the payload
};

// What the first 56 bytes say (see format.h).
struct CacheHeader {
  std::uint32_t layout_version = 0;
  std::uint32_t format_version = 0;
  std::uint64_t file_size = 0;  // as recorded in the header
  std::uint32_t header_size = 0;
  std::uint32_t section_count = 0;
  Fingerprint fingerprint;
};

// Reads one section front to back. Every get checks that the bytes are there
// and that a length prefix fits in what remains before allocating, so a
// malformed length can neither overread nor cause a huge allocation; failures
// throw CacheError(kMalformed) naming the section and offset. A SectionReader
// points into its CacheReader's buffer: the CacheReader must outlive it.
class SectionReader {
 public:
  const std::string& name() const { return name_; }
  std::size_t size() const { return size_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  bool atEnd() const { return pos_ == size_; }
  // Throws kMalformed if bytes are left (a reader/writer mismatch).
  void expectEnd() const;

  std::uint8_t getU8();
  bool getBool();  // rejects bytes other than 0 and 1
  std::uint32_t getU32();
  std::uint64_t getU64();
  std::int32_t getI32();
  std::int64_t getI64();
  double getF64();
  std::string getString();

  std::vector<std::uint8_t> getU8Vector();
  std::vector<std::int32_t> getI32Vector();
  std::vector<std::uint64_t> getU64Vector();
  std::vector<double> getF64Vector();

  Eigen::Vector3d getVector3();
  Eigen::VectorXd getVectorX();
  Eigen::MatrixXd getMatrixX();
  std::vector<Eigen::Vector3d> getVector3List();
  Pose getPose();
  // Also rejects triangle indices outside the vertex range.
  TriangleMesh getMesh();

  void getBytes(void* out, std::size_t size);

  // Throws CacheError(kMalformed) naming this section, for checks by callers
  // (e.g. an enum value out of range).
  [[noreturn]] void fail(const std::string& reason) const;

 private:
  friend class CacheReader;
  SectionReader(const std::uint8_t* data, std::size_t size, std::string name, std::string file)
      : data_(data), size_(size), name_(std::move(name)), file_(std::move(file)) {}
  const std::uint8_t* take(std::size_t n, const char* what);
  std::size_t takeCount(std::size_t element_size, const char* what);

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string name_;
  std::string file_;
};

class CacheReader {
 public:
  // Reads the whole file and validates it completely (see top of file);
  // throws CacheError with the file's path on any problem.
  static CacheReader open(const std::filesystem::path& path, std::uint32_t expected_format_version,
                          const Fingerprint& expected_fingerprint);
  // Same for bytes already in memory; `source` names them in messages.
  static CacheReader fromBytes(std::vector<std::uint8_t> bytes, const std::string& source,
                               std::uint32_t expected_format_version,
                               const Fingerprint& expected_fingerprint);

  // Reads only the first 56 bytes: checks magic, length and the preamble
  // checksum, and returns what they say without comparing versions or the
  // fingerprint and without touching the payloads (to decide cheaply whether
  // a rebuild is needed, or to print what a cache is).
  static CacheHeader peekHeader(const std::filesystem::path& path);

  const CacheHeader& header() const { return header_; }
  const std::vector<CacheSectionInfo>& sections() const { return sections_; }
  bool hasSection(const std::string& name) const;
  // Throws CacheError(kMissingSection) when absent.
  SectionReader section(const std::string& name) const;
  const std::string& source() const { return source_; }

 private:
  CacheReader() = default;
  void validate(std::uint32_t expected_format_version, const Fingerprint& expected_fingerprint);

  std::string source_;
  // Behind a pointer so that SectionReaders stay valid when the CacheReader moves.
  std::unique_ptr<std::vector<std::uint8_t>> bytes_;
  CacheHeader header_;
  std::vector<CacheSectionInfo> sections_;
};

}  // namespace rsc
