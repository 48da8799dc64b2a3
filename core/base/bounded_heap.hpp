// A binary min-heap (by Less) of fixed capacity, e.g. the open list of a search.
#pragma once

#include <array>
#include <cstddef>
#include <utility>

#include "base/check.hpp"

namespace kestrel {

template <typename T>
struct DefaultLess {
    bool operator()(const T& a, const T& b) const { return a < b; }
};

template <typename T, std::size_t N, typename Less = DefaultLess<T>>
class BoundedHeap {
    static_assert(N > 0, "BoundedHeap needs a capacity");

  public:
    explicit BoundedHeap(Less less = Less()) : less_(less) {}

    std::size_t size() const { return size_; }
    static constexpr std::size_t capacity() { return N; }
    bool empty() const { return size_ == 0; }
    bool full() const { return size_ == N; }
    void clear() { size_ = 0; }

    // Returns false when full; the caller decides what a full open list means.
    [[nodiscard]] bool push(const T& value) {
        if (full()) return false;
        std::size_t i = size_++;
        items_[i] = value;
        while (i > 0) {
            const std::size_t parent = (i - 1) / 2;
            if (!less_(items_[i], items_[parent])) break;
            std::swap(items_[i], items_[parent]);
            i = parent;
        }
        return true;
    }
    const T& top() const {
        KESTREL_CHECK(size_ > 0);
        return items_[0];
    }
    T pop() {
        KESTREL_CHECK(size_ > 0);
        T result = items_[0];
        items_[0] = items_[--size_];
        std::size_t i = 0;
        for (;;) {
            const std::size_t left = 2 * i + 1;
            const std::size_t right = left + 1;
            std::size_t smallest = i;
            if (left < size_ && less_(items_[left], items_[smallest])) smallest = left;
            if (right < size_ && less_(items_[right], items_[smallest])) smallest = right;
            if (smallest == i) break;
            std::swap(items_[i], items_[smallest]);
            i = smallest;
        }
        return result;
    }

  private:
    std::array<T, N> items_{};
    std::size_t size_ = 0;
    Less less_;
};

}  // namespace kestrel
