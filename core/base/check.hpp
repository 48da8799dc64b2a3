// Checks for programming errors (broken invariants), never for bad input: bad input is rejected
// with a Status. A failed check stops the program, in every build type, because continuing with
// a broken invariant on a flying vehicle is worse than a clean restart of the companion computer.
#pragma once

namespace kestrel {

using CheckFailureHandler = void (*)(const char* expression, const char* file, int line);

// The platform's handler reports the failure (log, stderr); the core then traps.
void set_check_failure_handler(CheckFailureHandler handler);

[[noreturn]] void check_failed(const char* expression, const char* file, int line);

}  // namespace kestrel

#define KESTREL_CHECK(expr) \
    ((expr) ? static_cast<void>(0) : ::kestrel::check_failed(#expr, __FILE__, __LINE__))
