// The cells within the vehicle radius of a cell: the footprint that one occupied voxel adds to
// the inflated layer (and that the vehicle's own body clears at each frame).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "map/map_config.hpp"

namespace kestrel::map {

struct KernelOffset {
    std::int8_t dx = 0;
    std::int8_t dy = 0;
    std::int8_t dz = 0;
};

// The same footprint by columns: every (dx, dy) it covers, with dz in [-half_height, half_height].
struct KernelColumn {
    std::int8_t dx = 0;
    std::int8_t dy = 0;
    std::int8_t half_height = 0;
};

// An inflation of at most 10 cells covers at most 21 x 21 columns.
inline constexpr std::size_t kMaxKernelColumns = 21 * 21;

class InflationKernel {
  public:
    // Offsets whose centre-to-centre distance is at most `radius_cells` (a small tolerance keeps
    // exact decimal radii such as 0.3 / 0.1 inclusive). Fails when more than kMaxKernelOffsets.
    bool build(double radius_cells);
    std::size_t size() const { return count_; }
    int reach() const { return reach_; }  // largest |offset| along any axis
    const KernelOffset& operator[](std::size_t i) const { return offsets_[i]; }
    const KernelOffset* begin() const { return offsets_.data(); }
    const KernelOffset* end() const { return offsets_.data() + count_; }
    const KernelColumn* columns_begin() const { return columns_.data(); }
    const KernelColumn* columns_end() const { return columns_.data() + column_count_; }
    // The largest reach build accepts (a kernel that fits kMaxKernelColumns reaches no farther).
    static constexpr int kMaxReach = 11;

  private:
    std::array<KernelOffset, kMaxKernelOffsets> offsets_{};
    std::array<KernelColumn, kMaxKernelColumns> columns_{};
    std::size_t count_ = 0;
    std::size_t column_count_ = 0;
    int reach_ = 0;
};

}  // namespace kestrel::map
