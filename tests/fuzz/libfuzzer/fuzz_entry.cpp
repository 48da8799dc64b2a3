// libFuzzer's entry point for one target; KESTREL_FUZZ_TARGET names its function (set per
// executable by tests/fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return kestrel::fuzz::KESTREL_FUZZ_TARGET(data, size);
}
