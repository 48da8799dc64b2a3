#include "search/grid_types.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::search {

const char* to_string(GridStatus status) {
    switch (status) {
        case GridStatus::kReached:
            return "reached";
        case GridStatus::kBudgetExhausted:
            return "budget_exhausted";
        case GridStatus::kPoolExhausted:
            return "pool_exhausted";
        case GridStatus::kNoPath:
            return "no_path";
        case GridStatus::kStartOccupied:
            return "start_occupied";
        case GridStatus::kGoalOccupied:
            return "goal_occupied";
        case GridStatus::kInvalidInput:
            return "invalid_input";
    }
    return "unknown";
}

namespace grid {

namespace {
int magnitude(int v) { return v < 0 ? -v : v; }
const double kSqrt2 = std::sqrt(2.0);
const double kSqrt3 = std::sqrt(3.0);
}  // namespace

double octile_distance(int dx, int dy, int dz) {
    int a = magnitude(dx), b = magnitude(dy), c = magnitude(dz);
    if (a < b) std::swap(a, b);
    if (b < c) std::swap(b, c);
    if (a < b) std::swap(a, b);
    // a >= b >= c: c diagonal-3 moves, b - c diagonal-2 moves, a - b straight moves.
    return kSqrt3 * c + kSqrt2 * (b - c) + (a - b);
}

double step_length(int dx, int dy, int dz) {
    const int n = magnitude(dx) + magnitude(dy) + magnitude(dz);
    return n == 1 ? 1.0 : (n == 2 ? kSqrt2 : kSqrt3);
}

std::uint64_t cell_key(int x, int y, int z) {
    const auto pack = [](int v) { return static_cast<std::uint64_t>(v) & 0x1FFFFFu; };
    return pack(x) | (pack(y) << 21) | (pack(z) << 42);
}

}  // namespace grid
}  // namespace kestrel::search
