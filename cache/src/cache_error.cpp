#include "rsc/cache/cache_error.h"

namespace rsc {

const char* cacheErrorKindName(CacheErrorKind kind) {
  switch (kind) {
    case CacheErrorKind::kNotFound:
      return "not-found";
    case CacheErrorKind::kIo:
      return "io";
    case CacheErrorKind::kBadMagic:
      return "bad-magic";
    case CacheErrorKind::kVersionMismatch:
      return "version-mismatch";
    case CacheErrorKind::kStaleFingerprint:
      return "stale-fingerprint";
    case CacheErrorKind::kTruncated:
      return "truncated";
    case CacheErrorKind::kCorruptHeader:
      return "corrupt-header";
    case CacheErrorKind::kCorruptSection:
      return "corrupt-section";
    case CacheErrorKind::kMalformed:
      return "malformed";
    case CacheErrorKind::kMissingSection:
      return "missing-section";
  }
  return "unknown";
}

}  // namespace rsc
