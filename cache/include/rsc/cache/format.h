#pragma once
// The cache container layout. All integers little-endian, doubles IEEE-754
// binary64 little-endian, no padding anywhere, so that every byte of the file
// is covered by exactly one checksum.
//
//   offset  size  field
//        0     8  magic "RSCCACHE"
//        8     4  u32 layout version (this file's container layout, kLayoutVersion)
//       12     4  u32 format version (the content's version, chosen by the writer's caller)
//       16     8  u64 file size in bytes
//       24     4  u32 header size: preamble + section table + table checksum
//       28     4  u32 section count
//       32    16  fingerprint (XXH3-128, canonical byte order)
//       48     8  u64 preamble checksum: XXH3-64 of bytes [0, 48)
//       56     …  section table, one entry per section, in payload order:
//                   u32 name length, name bytes, u64 offset, u64 size, u64 XXH3-64 of payload
//  header-8    8  u64 table checksum: XXH3-64 of bytes [0, header size - 8)
//    header    …  payloads, contiguous, in table order, ending exactly at the file size
//
// The first 56 bytes keep this meaning in every future layout version, so a
// reader can always tell "another version" from "corrupt".
#include <cstddef>
#include <cstdint>

namespace rsc::cache_format {

inline constexpr char kMagic[8] = {'R', 'S', 'C', 'C', 'A', 'C', 'H', 'E'};
inline constexpr std::uint32_t kLayoutVersion = 1;
inline constexpr std::size_t kPreambleSize = 56;
inline constexpr std::size_t kMaxSectionNameLength = 255;

}  // namespace rsc::cache_format
