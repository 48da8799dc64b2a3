// The host's monotonic clock as a hal::Clock, for measuring (never for deciding): stage times in
// simulation reports and benchmarks.
#pragma once

#include <chrono>

#include "hal/clock.hpp"

namespace kestrel::platform {

class SteadyClock final : public hal::Clock {
  public:
    Timestamp now() const override {
        const auto since_epoch = std::chrono::steady_clock::now().time_since_epoch();
        return Timestamp::from_us(
            std::chrono::duration_cast<std::chrono::microseconds>(since_epoch).count());
    }
};

}  // namespace kestrel::platform
