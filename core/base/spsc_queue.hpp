// A fixed-size single-producer single-consumer lock-free queue: one thread pushes (a camera
// thread, the control lane), another pops (the core loop, the planning lane). Storage is inside the
// object, push and pop never allocate or block. A push into a full queue is refused and counted
// (the consumer sees the oldest data, the newest is lost: the producer must not touch slots the
// consumer may be reading).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace kestrel {

template <typename T, std::size_t N>
class SpscQueue {
    static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");

  public:
    // Producer thread only.
    bool push(const T& value) {
        const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
        if (tail - head_.load(std::memory_order_acquire) >= N) {
            dropped_.fetch_add(1, std::memory_order_relaxed);
            return false;
        }
        slots_[tail & (N - 1)] = value;
        tail_.store(tail + 1, std::memory_order_release);
        return true;
    }

    // Consumer thread only.
    bool pop(T& out) {
        const std::uint64_t head = head_.load(std::memory_order_relaxed);
        if (head == tail_.load(std::memory_order_acquire)) return false;
        out = slots_[head & (N - 1)];
        head_.store(head + 1, std::memory_order_release);
        return true;
    }

    // Consumer thread only: the oldest value without removing it, or null when empty.
    const T* peek() const {
        const std::uint64_t head = head_.load(std::memory_order_relaxed);
        if (head == tail_.load(std::memory_order_acquire)) return nullptr;
        return &slots_[head & (N - 1)];
    }

    // Approximate when called while the other side runs.
    std::size_t size() const {
        return static_cast<std::size_t>(tail_.load(std::memory_order_acquire) -
                                        head_.load(std::memory_order_acquire));
    }
    static constexpr std::size_t capacity() { return N; }
    std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

  private:
    // Monotonic 64-bit counters (never wrap in practice); the slot is the counter modulo N.
    alignas(64) std::atomic<std::uint64_t> head_{0};
    alignas(64) std::atomic<std::uint64_t> tail_{0};
    alignas(64) std::atomic<std::uint64_t> dropped_{0};
    std::array<T, N> slots_{};
};

}  // namespace kestrel
