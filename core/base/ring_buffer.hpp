// A FIFO of fixed capacity with storage inside the object. Index 0 is the oldest element.
#pragma once

#include <array>
#include <cstddef>

#include "base/check.hpp"

namespace kestrel {

template <typename T, std::size_t N>
class RingBuffer {
    static_assert(N > 0, "RingBuffer needs a capacity");

  public:
    std::size_t size() const { return size_; }
    static constexpr std::size_t capacity() { return N; }
    bool empty() const { return size_ == 0; }
    bool full() const { return size_ == N; }

    // Returns false when full (nothing is overwritten).
    [[nodiscard]] bool push(const T& value) {
        if (full()) return false;
        items_[(head_ + size_) % N] = value;
        ++size_;
        return true;
    }
    // Drops the oldest element when full; returns true when something was dropped.
    bool push_overwrite(const T& value) {
        const bool dropped = full();
        if (dropped) pop_front();
        items_[(head_ + size_) % N] = value;
        ++size_;
        return dropped;
    }
    void pop_front() {
        KESTREL_CHECK(size_ > 0);
        head_ = (head_ + 1) % N;
        --size_;
    }
    void pop_back() {
        KESTREL_CHECK(size_ > 0);
        --size_;
    }
    const T& front() const { return (*this)[0]; }
    const T& back() const { return (*this)[size_ - 1]; }
    const T& operator[](std::size_t i) const {
        KESTREL_CHECK(i < size_);
        return items_[(head_ + i) % N];
    }
    T& operator[](std::size_t i) {
        KESTREL_CHECK(i < size_);
        return items_[(head_ + i) % N];
    }
    void clear() {
        head_ = 0;
        size_ = 0;
    }

  private:
    std::array<T, N> items_{};
    std::size_t head_ = 0;
    std::size_t size_ = 0;
};

}  // namespace kestrel
