#include "bench_stats.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::bench {

double percentile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    return values[std::min(values.size() - 1, rank == 0 ? 0 : rank - 1)];
}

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
