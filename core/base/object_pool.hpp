// A pool of N objects allocated once; acquire/release are O(1) through a free list of indices.
// Used where a search grows a graph: the pool is the node budget.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "base/check.hpp"

namespace kestrel {

template <typename T, std::size_t N>
class ObjectPool {
    static_assert(N > 0 && N <= UINT32_MAX, "ObjectPool capacity out of range");

  public:
    using Index = std::uint32_t;
    static constexpr Index kInvalid = UINT32_MAX;

    ObjectPool() { reset(); }

    static constexpr std::size_t capacity() { return N; }
    std::size_t in_use() const { return in_use_; }
    std::size_t available() const { return N - in_use_; }
    // Highest number of objects in use at once since the last reset (for footprint reports).
    std::size_t high_water() const { return high_water_; }

    // Returns kInvalid when the pool is exhausted. The object is reset to T{}.
    Index acquire() {
        if (free_count_ == 0) return kInvalid;
        const Index index = free_list_[--free_count_];
        in_use_flags_[index] = true;
        objects_[index] = T{};
        ++in_use_;
        if (in_use_ > high_water_) high_water_ = in_use_;
        return index;
    }
    // Releasing an index that is not in use is a programming error.
    void release(Index index) {
        KESTREL_CHECK(index < N && in_use_flags_[index]);
        in_use_flags_[index] = false;
        free_list_[free_count_++] = index;
        --in_use_;
    }
    bool is_in_use(Index index) const { return index < N && in_use_flags_[index]; }
    T& operator[](Index index) {
        KESTREL_CHECK(is_in_use(index));
        return objects_[index];
    }
    const T& operator[](Index index) const {
        KESTREL_CHECK(is_in_use(index));
        return objects_[index];
    }
    // Releases everything. Indices are handed out in ascending order afterwards, which keeps
    // searches deterministic from cycle to cycle.
    void reset() {
        for (std::size_t i = 0; i < N; ++i) {
            free_list_[i] = static_cast<Index>(N - 1 - i);
            in_use_flags_[i] = false;
        }
        free_count_ = N;
        in_use_ = 0;
        high_water_ = 0;
    }

  private:
    std::array<T, N> objects_{};
    std::array<Index, N> free_list_{};
    std::array<bool, N> in_use_flags_{};
    std::size_t free_count_ = 0;
    std::size_t in_use_ = 0;
    std::size_t high_water_ = 0;
};

}  // namespace kestrel
