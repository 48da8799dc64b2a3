// hal::Clock on CLOCK_MONOTONIC, and the loop's sleep: absolute deadlines, so a late wake-up
// does not push every later tick back (the loop sleeps until its next tick; it never spins).
#pragma once

#include "base/time.hpp"
#include "hal/clock.hpp"

namespace kestrel::platform {

class PosixClock final : public hal::Clock {
  public:
    Timestamp now() const override;
    // Sleeps until `deadline` on the same clock (returns at once if it has passed).
    void sleep_until(Timestamp deadline) const;
};

}  // namespace kestrel::platform
