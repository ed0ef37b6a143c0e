#pragma once
// Why a cache could not be used. A CacheError is an InputError (programs exit 2
// with its message) that also says what kind of problem it is, so that
// rsc-plan can offer to rebuild a stale or corrupt cache instead of failing.
#include <string>

#include "rsc/common/error.h"

namespace rsc {

enum class CacheErrorKind {
  kNotFound,          // no file at the path
  kIo,                // open/read/write/rename failed
  kBadMagic,          // not an rsc cache at all
  kVersionMismatch,   // written by a build with another layout or format version
  kStaleFingerprint,  // inputs changed since the cache was built
  kTruncated,         // file shorter than its header says
  kCorruptHeader,     // header or section-table checksum mismatch
  kCorruptSection,    // a section's payload checksum mismatch
  kMalformed,         // checksums fine but contents inconsistent (bad lengths, overreads)
  kMissingSection,    // a section the reader asked for is absent
};

// "not-found", "io", "bad-magic", "version-mismatch", "stale-fingerprint",
// "truncated", "corrupt-header", "corrupt-section", "malformed", "missing-section".
const char* cacheErrorKindName(CacheErrorKind kind);

class CacheError : public InputError {
 public:
  CacheError(CacheErrorKind kind, std::string file, std::string reason, std::string element = {})
      : InputError(std::move(file), std::move(reason), -1, std::move(element)), kind_(kind) {}

  CacheErrorKind kind() const { return kind_; }
  // True when running rsc-preprocess again would fix it (everything except a
  // missing section, which is a reader/writer mismatch inside one build).
  bool fixedByRebuild() const { return kind_ != CacheErrorKind::kMissingSection; }

 private:
  CacheErrorKind kind_;
};

}  // namespace rsc
