#include "rsc/cache/fingerprint.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "byte_io.h"
#include "rsc/common/error.h"
#include "rsc/common/file_io.h"

namespace rsc {
namespace {

// Changing how records are encoded must change every fingerprint.
constexpr char kDomain[] = "rsc-fingerprint-v1";

Fingerprint fromHash(XXH128_hash_t h) {
  XXH128_canonical_t canonical;
  XXH128_canonicalFromHash(&canonical, h);
  Fingerprint f;
  std::memcpy(f.bytes.data(), canonical.digest, f.bytes.size());
  return f;
}

struct StateDeleter {
  void operator()(XXH3_state_t* s) const { XXH3_freeState(s); }
};
using StatePtr = std::unique_ptr<XXH3_state_t, StateDeleter>;

StatePtr newState() {
  StatePtr state(XXH3_createState());
  if (!state || XXH3_128bits_reset(state.get()) != XXH_OK) throw std::bad_alloc();
  return state;
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string Fingerprint::hex() const {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  s.reserve(32);
  for (std::uint8_t b : bytes) {
    s += kDigits[b >> 4];
    s += kDigits[b & 15];
  }
  return s;
}

std::optional<Fingerprint> Fingerprint::fromHex(const std::string& hex) {
  if (hex.size() != 32) return std::nullopt;
  auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  Fingerprint f;
  for (std::size_t i = 0; i < 16; ++i) {
    int hi = nibble(hex[2 * i]), lo = nibble(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    f.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return f;
}

Fingerprint hashFileContent(const std::filesystem::path& path, std::uint64_t* size) {
  Fd file;
  std::string problem;
  int err = 0;
  file.fd = openRegularFile(path, &problem, &err);
  if (file.fd < 0) {
    throw InputError(path.string(), std::string("cannot read file: ") +
                                        (err != 0 ? std::strerror(err) : problem.c_str()));
  }
  StatePtr state = newState();
  // Uninitialised and small: a zeroed 1 MiB vector cost rsc-plan a memset
  // and 256 fresh pages per hashed file.
  constexpr std::size_t kChunk = std::size_t{64} << 10;
  const std::unique_ptr<std::uint8_t[]> buffer(new std::uint8_t[kChunk]);
  std::uint64_t total = 0;
  for (;;) {
    ssize_t n = ::read(file.fd, buffer.get(), kChunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path.string(), std::string("cannot read file: ") + std::strerror(errno));
    }
    if (n == 0) break;
    XXH3_128bits_update(state.get(), buffer.get(), static_cast<std::size_t>(n));
    total += static_cast<std::uint64_t>(n);
  }
  if (size) *size = total;
  return fromHash(XXH3_128bits_digest(state.get()));
}

void FingerprintBuilder::addRecord(Kind kind, const std::string& key, std::string value) {
  auto [it, inserted] = records_.try_emplace({static_cast<std::uint8_t>(kind), key}, value);
  if (!inserted && it->second != value) {
    throw std::logic_error("FingerprintBuilder: two different values for '" + key + "'");
  }
}

namespace {

// A file record's value: its size and content hash.
std::string fileRecordValue(std::uint64_t size, const Fingerprint& content) {
  std::vector<std::uint8_t> value;
  cache_detail::appendPod(value, size);
  cache_detail::appendBytes(value, content.bytes.data(), content.bytes.size());
  return std::string(value.begin(), value.end());
}

}  // namespace

FingerprintBuilder& FingerprintBuilder::addFile(const std::string& name,
                                                const std::filesystem::path& path) {
  std::uint64_t size = 0;
  const Fingerprint content = hashFileContent(path, &size);
  addRecord(Kind::kFile, name, fileRecordValue(size, content));
  return *this;
}

FingerprintBuilder& FingerprintBuilder::addFileRelative(const std::filesystem::path& path,
                                                        const std::filesystem::path& base_dir) {
  return addFile(fileRecordName(path, base_dir), path);
}

FingerprintBuilder& FingerprintBuilder::addFileContent(const std::string& name,
                                                       const std::string& content) {
  const Fingerprint hash = fromHash(XXH3_128bits(content.data(), content.size()));
  addRecord(Kind::kFile, name, fileRecordValue(content.size(), hash));
  return *this;
}

std::string fileRecordName(const std::filesystem::path& path,
                           const std::filesystem::path& base_dir) {
  std::filesystem::path rel =
      path.lexically_normal().lexically_relative(base_dir.lexically_normal());
  if (rel.empty()) rel = path.lexically_normal();
  return rel.generic_string();
}

FingerprintBuilder& FingerprintBuilder::addString(const std::string& key,
                                                  const std::string& value) {
  addRecord(Kind::kString, key, value);
  return *this;
}

FingerprintBuilder& FingerprintBuilder::addDouble(const std::string& key, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  std::vector<std::uint8_t> v;
  cache_detail::appendPod(v, bits);
  addRecord(Kind::kDouble, key, std::string(v.begin(), v.end()));
  return *this;
}

FingerprintBuilder& FingerprintBuilder::addInt(const std::string& key, std::int64_t value) {
  std::vector<std::uint8_t> v;
  cache_detail::appendPod(v, value);
  addRecord(Kind::kInt, key, std::string(v.begin(), v.end()));
  return *this;
}

Fingerprint FingerprintBuilder::finish() const {
  // Length-prefixed fields make the encoding prefix-free: no two different
  // record sets produce the same byte stream.
  std::vector<std::uint8_t> stream;
  cache_detail::appendBytes(stream, kDomain, sizeof kDomain);
  cache_detail::appendPod(stream, static_cast<std::uint64_t>(records_.size()));
  for (const auto& [kind_key, value] : records_) {
    cache_detail::appendPod(stream, kind_key.first);
    cache_detail::appendPod(stream, static_cast<std::uint64_t>(kind_key.second.size()));
    cache_detail::appendBytes(stream, kind_key.second.data(), kind_key.second.size());
    cache_detail::appendPod(stream, static_cast<std::uint64_t>(value.size()));
    cache_detail::appendBytes(stream, value.data(), value.size());
  }
  return fromHash(XXH3_128bits(stream.data(), stream.size()));
}

}  // namespace rsc
