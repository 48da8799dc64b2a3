#include "map/inflation_kernel.hpp"

#include <cmath>

namespace kestrel::map {

bool InflationKernel::build(double radius_cells) {
    count_ = 0;
    column_count_ = 0;
    reach_ = 0;
    if (!std::isfinite(radius_cells) || radius_cells < 0.0 || radius_cells > 100.0) return false;
    const double limit = radius_cells * radius_cells + 1e-6;
    const int reach = static_cast<int>(std::floor(radius_cells + 1e-6));
    if (reach > kMaxReach) return false;
    for (int dz = -reach; dz <= reach; ++dz) {
        for (int dy = -reach; dy <= reach; ++dy) {
            for (int dx = -reach; dx <= reach; ++dx) {
                if (static_cast<double>(dx * dx + dy * dy + dz * dz) > limit) continue;
                if (count_ == offsets_.size()) {
                    count_ = 0;
                    return false;
                }
                offsets_[count_++] =
                    KernelOffset{static_cast<std::int8_t>(dx), static_cast<std::int8_t>(dy),
                                 static_cast<std::int8_t>(dz)};
            }
        }
    }
    for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
            if (static_cast<double>(dx * dx + dy * dy) > limit) continue;
            if (column_count_ == columns_.size()) {
                count_ = 0;
                column_count_ = 0;
                return false;
            }
            int half_height = 0;
            while (static_cast<double>(dx * dx + dy * dy + (half_height + 1) * (half_height + 1)) <=
                   limit)
                ++half_height;
            columns_[column_count_++] =
                KernelColumn{static_cast<std::int8_t>(dx), static_cast<std::int8_t>(dy),
                             static_cast<std::int8_t>(half_height)};
        }
    }
    reach_ = reach;
    return true;
}

}  // namespace kestrel::map
