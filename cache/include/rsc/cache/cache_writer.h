#pragma once
// Builds a cache in memory, section by section, and commits it atomically:
// the bytes go to "<path>.tmp.<host>.<pid>.<n>", are fsync'ed, and the temp
// file is renamed over <path> (then the directory is fsync'ed), so a crash at
// any moment leaves either the previous cache or the new one, never a mix.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rsc/cache/fingerprint.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"

namespace rsc {

// Removes the temp files "<path>.tmp.<host>.<pid>.<n>" of processes that are
// gone on this host (a writer killed mid-write leaves one, up to a cache's
// size). Other hosts' files are left alone; best effort, never throws.
// CacheWriter::commit and every reader of a cache (loadArtifacts) call it, so
// a run that finds the cache current cleans up too.
void removeStaleCacheTemps(const std::filesystem::path& path);

class CacheWriter {
 public:
  CacheWriter(const Fingerprint& fingerprint, std::uint32_t format_version);

  // Sections are named (1..255 bytes, unique) and written in call order. Every
  // put belongs to the open section; calling a put with no open section, or
  // beginSection while one is open, is a programming error (std::logic_error).
  void beginSection(const std::string& name);
  void endSection();

  void putU8(std::uint8_t v);
  void putBool(bool v);  // one byte, 0 or 1
  void putU32(std::uint32_t v);
  void putU64(std::uint64_t v);
  void putI32(std::int32_t v);
  void putI64(std::int64_t v);
  void putF64(double v);                 // bit pattern as is (NaN payloads, -0.0)
  void putString(const std::string& s);  // u64 length + bytes

  // Vectors: u64 element count + packed elements.
  void putU8Vector(const std::vector<std::uint8_t>& v);
  void putI32Vector(const std::vector<std::int32_t>& v);
  void putU64Vector(const std::vector<std::uint64_t>& v);
  void putF64Vector(const std::vector<double>& v);

  // Eigen: fixed sizes as their doubles; dynamic ones with their dimensions
  // first (u64 rows, u64 cols, column-major data).
  void putVector3(const Eigen::Vector3d& v);
  void putVectorX(const Eigen::VectorXd& v);
  void putMatrixX(const Eigen::MatrixXd& m);
  void putVector3List(const std::vector<Eigen::Vector3d>& points);  // u64 count + 3 doubles each
  // The 12 doubles of the rotation (column-major) then the translation; the
  // bottom row [0 0 0 1] is implied.
  void putPose(const Pose& X);
  // u64 vertex count, 3 doubles per vertex, u64 triangle count, 3 i32 per triangle.
  void putMesh(const TriangleMesh& mesh);

  // Raw bytes with no length prefix (for callers that frame their own data).
  void putBytes(const void* data, std::size_t size);

  // The complete file as bytes (what commit writes). No open section allowed.
  std::vector<std::uint8_t> serialize() const;

  // Writes the file atomically (see top of file), creating missing parent
  // directories. Also removes leftover temp files of <path> from dead
  // processes on this host (a writer killed mid-write leaves one; readers never
  // look at them). Throws CacheError(kIo) naming the path on failure, after
  // removing its own temp file; <path> is then untouched.
  void commit(const std::filesystem::path& path) const;

  // Test-only: commit writes in chunks of `chunk_bytes` and calls `hook` after
  // each chunk with the bytes written so far and the total (a test can stop or
  // kill the process there to simulate a crash mid-write).
  using ChunkHook = std::function<void(std::uint64_t written, std::uint64_t total)>;
  void setChunkHookForTesting(ChunkHook hook, std::size_t chunk_bytes);

  std::size_t sectionCount() const { return sections_.size(); }
  std::uint64_t totalSize() const;  // file size that commit will write

 private:
  struct Section {
    std::string name;
    std::vector<std::uint8_t> payload;
  };
  std::vector<std::uint8_t>& open(const char* what);
  std::vector<std::uint8_t> header() const;

  Fingerprint fingerprint_;
  std::uint32_t format_version_;
  std::vector<Section> sections_;
  bool section_open_ = false;
  ChunkHook chunk_hook_;
  std::size_t chunk_bytes_ = std::size_t{8} << 20;
};

}  // namespace rsc
