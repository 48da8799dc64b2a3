#include "bench_stats.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::bench {

bool parse_quick_flag(const SuiteArgs& args, const char* suite, bool& quick) {
    quick = false;
    for (const std::string& flag : args.extra) {
        if (flag != "--quick") {
            *args.text << suite << ": unknown flag " << flag << " (flags: --quick)\n";
            return false;
        }
        quick = true;
    }
    return true;
}

}  // namespace kestrel::bench
