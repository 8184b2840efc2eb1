// libFuzzer entry point of the config reader (fuzz_targets.h); run with scripts/fuzz.sh.

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mixme::fuzz::config_target(data, size);
  return 0;
}
