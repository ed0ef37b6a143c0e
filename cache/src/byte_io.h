#pragma once
// Private to rsc::cache: little-endian encoding and xxHash wrappers.
#include <xxhash.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

// The format is little-endian and the encoder copies host bytes directly
// (bulk vectors are one memcpy); a big-endian port would add byte swaps here.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "rsc::cache assumes a little-endian host");
static_assert(sizeof(double) == 8, "IEEE-754 binary64 expected");

namespace rsc::cache_detail {

inline void appendBytes(std::vector<std::uint8_t>& out, const void* data, std::size_t size) {
  if (size == 0) return;
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), p, p + size);
}

template <typename T>
void appendPod(std::vector<std::uint8_t>& out, T v) {
  appendBytes(out, &v, sizeof(T));
}

template <typename T>
T loadPod(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

template <typename T>
void storePod(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

inline std::uint64_t hash64(const void* data, std::size_t size) {
  return static_cast<std::uint64_t>(XXH3_64bits(data, size));
}

}  // namespace rsc::cache_detail
