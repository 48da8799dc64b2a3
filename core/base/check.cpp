#include "base/check.hpp"

// The core has no I/O of its own; the platform installs a handler that reports before stopping.
namespace kestrel {

namespace {
CheckFailureHandler g_handler = nullptr;
}

void set_check_failure_handler(CheckFailureHandler handler) { g_handler = handler; }

void check_failed(const char* expression, const char* file, int line) {
    if (g_handler != nullptr) g_handler(expression, file, line);
    __builtin_trap();
}

}  // namespace kestrel
