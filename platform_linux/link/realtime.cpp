#include "platform_linux/link/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace kestrel::platform {

std::string RealtimeReport::summary() const {
    if (skipped) return "real-time set-up skipped (--no-rt)";
    std::string s = std::string("memory ") + (memory_locked ? "locked" : "NOT locked") +
                    ", scheduler " + (fifo ? "SCHED_FIFO" : "default") + ", " +
                    (pinned ? "pinned" : "not pinned");
    for (const std::string& w : warnings) s += "\n  warning: " + w;
    return s;
}

RealtimeReport setup_realtime(const RealtimeOptions& options) {
    RealtimeReport report;
    if (options.no_rt) {
        report.skipped = true;
        return report;
    }
    if (options.lock_memory) {
        if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
            report.memory_locked = true;
        } else {
            report.warnings.push_back(std::string("mlockall failed (") + std::strerror(errno) +
                                      "): page faults may stall the loop; needs CAP_IPC_LOCK or "
                                      "a larger `ulimit -l`");
        }
    }
    if (options.fifo_priority > 0) {
        const int lo = ::sched_get_priority_min(SCHED_FIFO);
        const int hi = ::sched_get_priority_max(SCHED_FIFO);
        sched_param param{};
        param.sched_priority = options.fifo_priority < lo   ? lo
                               : options.fifo_priority > hi ? hi
                                                            : options.fifo_priority;
        const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
        if (rc == 0) {
            report.fifo = true;
        } else {
            report.warnings.push_back(std::string("SCHED_FIFO priority ") +
                                      std::to_string(param.sched_priority) + " refused (" +
                                      std::strerror(rc) +
                                      "): running at normal priority; needs CAP_SYS_NICE or "
                                      "an rtprio limit");
        }
    }
    if (options.cpu >= 0) {
        const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
        if (options.cpu >= cpus || options.cpu >= CPU_SETSIZE) {
            report.warnings.push_back("CPU " + std::to_string(options.cpu) + " does not exist (" +
                                      std::to_string(cpus) + " online): not pinned");
        } else {
            cpu_set_t set;
            CPU_ZERO(&set);
            CPU_SET(static_cast<unsigned>(options.cpu), &set);
            const int rc = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
            if (rc == 0) {
                report.pinned = true;
            } else {
                report.warnings.push_back("pinning to CPU " + std::to_string(options.cpu) +
                                          " failed (" + std::strerror(rc) + "): not pinned");
            }
        }
    }
    return report;
}

}  // namespace kestrel::platform
