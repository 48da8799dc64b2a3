// Real-time set-up of the flight process: lock memory (mlockall), SCHED_FIFO at a priority and
// pinning to a CPU — each when permitted, otherwise a clear warning and on without it.
// `no_rt` (the --no-rt switch, used by tests and the simulator) skips all of it: real-time
// priority on a 2-core machine starves the simulator running next to it.
#pragma once

#include <string>
#include <vector>

namespace kestrel::platform {

struct RealtimeOptions {
    bool no_rt = false;
    bool lock_memory = true;
    int fifo_priority = 50;  // 1..99; 0: leave the scheduler alone
    int cpu = -1;            // pin to this CPU; -1: no affinity
};

struct RealtimeReport {
    bool skipped = false;  // no_rt
    bool memory_locked = false;
    bool fifo = false;
    bool pinned = false;
    std::vector<std::string> warnings;  // one line per step that fell back
    std::string summary() const;
};

// Applies to the calling thread (scheduler, affinity) and the whole process (mlockall).
RealtimeReport setup_realtime(const RealtimeOptions& options);

}  // namespace kestrel::platform
