// Hardware abstraction: a monotonic clock. The scheduler and timeouts read time only through
// this interface, so tests and the simulator can drive time themselves.
#pragma once

#include <atomic>
#include <cstdint>

#include "base/time.hpp"

namespace kestrel::hal {

class Clock {
  public:
    virtual ~Clock() = default;
    virtual Timestamp now() const = 0;
};

// A clock that moves only when told to: simulation, replay and tests. Set by one thread, read
// by any (a test may tick the two scheduler lanes from two threads).
class ManualClock final : public Clock {
  public:
    explicit ManualClock(Timestamp start = Timestamp()) : now_us_(start.us()) {}
    Timestamp now() const override {
        return Timestamp::from_us(now_us_.load(std::memory_order_acquire));
    }
    void advance(Duration d) { set(now() + d); }
    void set(Timestamp t) { now_us_.store(t.us(), std::memory_order_release); }

  private:
    std::atomic<std::int64_t> now_us_;
};

}  // namespace kestrel::hal
