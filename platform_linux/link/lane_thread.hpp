// A scheduler lane in a thread of its own: calls `tick` on the lane's tick grid (absolute
// deadlines on the POSIX clock, no catch-up bursts after a long tick) until stopped. With the
// process at SCHED_FIFO the thread runs `priority_below` levels under the thread that started
// it, so the control lane always pre-empts the planning lane.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <thread>

#include "base/time.hpp"
#include "platform_linux/link/posix_clock.hpp"

namespace kestrel::platform {

class LaneThread {
  public:
    LaneThread() = default;
    LaneThread(const LaneThread&) = delete;
    LaneThread& operator=(const LaneThread&) = delete;
    ~LaneThread() { stop(); }

    // Starts the thread (the one allocation, before the loop). `warning` says what was not
    // applied (the priority), empty when all was.
    void start(const PosixClock& clock, Duration period, std::function<void()> tick,
               int priority_below, std::string& warning);
    // Asks the thread to end after its current tick and waits for it.
    void stop();
    bool running() const { return thread_.joinable(); }

  private:
    std::thread thread_;
    std::atomic<bool> stop_{false};
};

}  // namespace kestrel::platform
