// One libFuzzer target: RSC_FUZZ_ENTRY names the entry (fuzz_entries.h).
// With RSC_FUZZ_WRITE_SEED=FILE in the environment, a target that has a seed
// writer (RSC_FUZZ_SEED) writes its seed there and exits.
#include <cstdlib>

#include "fuzz_entries.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
#ifdef RSC_FUZZ_SEED
  if (const char* seed = std::getenv("RSC_FUZZ_WRITE_SEED")) {
    rsc::fuzz::RSC_FUZZ_SEED(seed);
    std::exit(0);
  }
#endif
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)rsc::fuzz::RSC_FUZZ_ENTRY(data, size);
  return 0;
}
