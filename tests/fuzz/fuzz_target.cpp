// One fuzz target: LIDA_FUZZ_LOADER (kAgent, kExperiment or kSweep) names its loader.

#include <cstddef>
#include <cstdint>

#include "loaders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lida::fuzz::load(lida::fuzz::Loader::LIDA_FUZZ_LOADER, data, size);
  return 0;
}
