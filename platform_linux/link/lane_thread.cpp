#include "platform_linux/link/lane_thread.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <utility>

namespace kestrel::platform {

void LaneThread::start(const PosixClock& clock, Duration period, std::function<void()> tick,
                       int priority_below, std::string& warning) {
    warning.clear();
    stop();
    stop_.store(false);
    int policy = 0;
    sched_param param{};
    const bool fifo = ::pthread_getschedparam(::pthread_self(), &policy, &param) == 0 &&
                      (policy == SCHED_FIFO || policy == SCHED_RR);
    thread_ = std::thread([this, &clock, period, tick = std::move(tick)]() {
        Timestamp next = clock.now();
        while (!stop_.load(std::memory_order_relaxed)) {
            clock.sleep_until(next);
            next = next + period;
            if (clock.now() > next + period * 10) next = clock.now();  // no burst after a stall
            tick();
        }
    });
    if (fifo) {
        const int lo = ::sched_get_priority_min(policy);
        sched_param lower{};
        lower.sched_priority =
            param.sched_priority - priority_below < lo ? lo : param.sched_priority - priority_below;
        const int rc = ::pthread_setschedparam(thread_.native_handle(), policy, &lower);
        if (rc != 0)
            warning = std::string("planning lane priority not lowered (") + std::strerror(rc) + ")";
    }
}

void LaneThread::stop() {
    if (!thread_.joinable()) return;
    stop_.store(true);
    thread_.join();
}

}  // namespace kestrel::platform
