#pragma once
// Helpers shared by the fuzz entries (not part of their interface).
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "rsc/common/error.h"

namespace rsc::fuzz {

// Writes the input to `file` (truncating); aborts when the harness cannot.
void writeBytes(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size);
// A symbolic link `at` -> folder `target` (parents created), once.
void link(const std::filesystem::path& target, const std::filesystem::path& at);
// The rsc source tree (compile-time RSC_FUZZ_SOURCE_DIR).
std::filesystem::path sourceDir();

// Runs `load`: true when it returns, false when it refuses the input with an
// InputError (CacheError is one); anything else goes through to the fuzzer.
template <class Load>
bool accepted(Load&& load) {
  try {
    load();
    return true;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace rsc::fuzz
