#pragma once
// Input fingerprint of a cache (DESIGN.md, offline stage item 6): one 128-bit
// hash over the scene file (less what preprocessing never reads, see
// computeFingerprint), every mesh and URDF byte and every preprocessing
// parameter. A cache whose fingerprint differs from the one computed from the
// current inputs is stale.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>

namespace rsc {

struct Fingerprint {
  std::array<std::uint8_t, 16> bytes{};  // XXH3-128, canonical (big-endian) byte order

  std::string hex() const;  // 32 lowercase hex digits
  static std::optional<Fingerprint> fromHex(const std::string& hex);

  friend bool operator==(const Fingerprint& a, const Fingerprint& b) { return a.bytes == b.bytes; }
  friend bool operator!=(const Fingerprint& a, const Fingerprint& b) { return !(a == b); }
};

// Collects named inputs and hashes them. Each input is a record (kind, key,
// value); the fingerprint is a hash over the records sorted by (kind, key), so
// the order of the add calls does not matter but every key, value and file
// name does. Adding the same record twice is harmless; adding two different
// values under one key is a programming error (std::logic_error).
class FingerprintBuilder {
 public:
  // Hashes the content of `path` under the stable name `name` (typically the
  // path relative to the scene directory), so that both an edit of a byte and
  // a rename of the file change the fingerprint, while moving the whole scene
  // directory does not. Throws InputError(path, ...) if the file can't be read.
  FingerprintBuilder& addFile(const std::string& name, const std::filesystem::path& path);
  // Same, with name = fileRecordName(path, base_dir).
  FingerprintBuilder& addFileRelative(const std::filesystem::path& path,
                                      const std::filesystem::path& base_dir);
  // The record addFile would make, for `content` in place of the file's bytes:
  // for a file of which only part matters (scene.yaml without the keys
  // preprocessing never reads).
  FingerprintBuilder& addFileContent(const std::string& name, const std::string& content);

  FingerprintBuilder& addString(const std::string& key, const std::string& value);
  // Bitwise: -0.0 differs from 0.0 and NaN payloads are distinguished, so any
  // parameter change that could change the output changes the fingerprint.
  FingerprintBuilder& addDouble(const std::string& key, double value);
  FingerprintBuilder& addInt(const std::string& key, std::int64_t value);

  Fingerprint finish() const;

 private:
  enum class Kind : std::uint8_t { kFile = 1, kString = 2, kDouble = 3, kInt = 4 };
  void addRecord(Kind kind, const std::string& key, std::string value);

  // (kind, key) -> encoded value (for a file: its size and content hash).
  std::map<std::pair<std::uint8_t, std::string>, std::string> records_;
};

// The record name of a file: `path` relative to `base_dir` (generic '/'
// separators), or `path` itself when it has no relative form.
std::string fileRecordName(const std::filesystem::path& path,
                           const std::filesystem::path& base_dir);

// XXH3-128 of a file's bytes, streamed (for callers that want a content hash
// alone). Throws InputError(path, ...) if the file can't be read.
Fingerprint hashFileContent(const std::filesystem::path& path, std::uint64_t* size = nullptr);

}  // namespace rsc
