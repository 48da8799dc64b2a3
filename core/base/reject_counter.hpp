// Counts rejected inputs by reason. Every input surface owns one, so a log or a test can say
// exactly what was thrown away and why.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace kestrel {

// Reason is an enum class whose last enumerator is kCount.
template <typename Reason>
class RejectCounter {
  public:
    static constexpr std::size_t kReasons = static_cast<std::size_t>(Reason::kCount);

    void count(Reason reason) {
        const auto index = static_cast<std::size_t>(reason);
        if (index < kReasons) {
            ++counts_[index];
            ++total_;
        }
    }
    std::uint64_t get(Reason reason) const {
        const auto index = static_cast<std::size_t>(reason);
        return index < kReasons ? counts_[index] : 0;
    }
    std::uint64_t total() const { return total_; }
    void reset() {
        counts_.fill(0);
        total_ = 0;
    }

  private:
    std::array<std::uint64_t, kReasons> counts_{};
    std::uint64_t total_ = 0;
};

}  // namespace kestrel
