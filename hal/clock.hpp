// Hardware abstraction: a monotonic clock. The scheduler and timeouts read time only through
// this interface, so tests and the simulator can drive time themselves.
#pragma once

#include "base/time.hpp"

namespace kestrel::hal {

class Clock {
  public:
    virtual ~Clock() = default;
    virtual Timestamp now() const = 0;
};

// A clock that moves only when told to: simulation, replay and tests.
class ManualClock final : public Clock {
  public:
    explicit ManualClock(Timestamp start = Timestamp()) : now_(start) {}
    Timestamp now() const override { return now_; }
    void advance(Duration d) { now_ = now_ + d; }
    void set(Timestamp t) { now_ = t; }

  private:
    Timestamp now_;
};

}  // namespace kestrel::hal
