#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.hpp"

namespace kestrel::fuzz {

void fuzz_invariant_failed(const char* target, const char* what) {
    std::fprintf(stderr, "fuzz_%s: invariant violated: %s\n", target, what);
    std::fflush(stderr);
    __builtin_trap();
}

}  // namespace kestrel::fuzz
