// The newest value one thread hands to another, without locks and without ever blocking either:
// a triple buffer. The writer fills a slot of its own and swaps it in; the reader swaps out the
// newest complete value when there is one. A value the reader never took is overwritten by the
// next one (only the newest matters: a published plan, not a stream of them). Storage is inside
// the object.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace kestrel {

template <typename T>
class LatestValue {
  public:
    // Writer thread only: the slot to fill, then publish() it.
    T& back() { return slots_[back_]; }
    void publish() {
        const std::uint8_t previous =
            middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
        back_ = static_cast<std::uint8_t>(previous & kIndex);
        ++published_;
    }

    // Reader thread only: takes the newest published value if one arrived since the last call
    // (true), then front() is it; front() keeps the last value taken otherwise.
    bool take() {
        if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
        const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
        front_ = static_cast<std::uint8_t>(previous & kIndex);
        ++taken_;
        return true;
    }
    const T& front() const { return slots_[front_]; }

    std::uint64_t published() const { return published_; }  // writer's count
    std::uint64_t taken() const { return taken_; }          // reader's count

  private:
    static constexpr std::uint8_t kIndex = 0x3;
    static constexpr std::uint8_t kFresh = 0x4;

    std::array<T, 3> slots_{};
    std::uint8_t back_ = 0;                // writer's slot
    std::uint8_t front_ = 1;               // reader's slot
    std::atomic<std::uint8_t> middle_{2};  // the slot in between, with the fresh flag
    std::uint64_t published_ = 0;
    std::uint64_t taken_ = 0;
};

}  // namespace kestrel
