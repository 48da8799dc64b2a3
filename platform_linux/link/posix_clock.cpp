#include "platform_linux/link/posix_clock.hpp"

#include <time.h>

#include <cerrno>

namespace kestrel::platform {

Timestamp PosixClock::now() const {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    return Timestamp::from_us(static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000);
}

void PosixClock::sleep_until(Timestamp deadline) const {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline.us() / 1000000);
    ts.tv_nsec = static_cast<long>((deadline.us() % 1000000) * 1000);
    if (ts.tv_nsec < 0) {
        ts.tv_sec -= 1;
        ts.tv_nsec += 1000000000L;
    }
    // clock_nanosleep returns the error number itself; EINTR: sleep on to the same deadline.
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

}  // namespace kestrel::platform
