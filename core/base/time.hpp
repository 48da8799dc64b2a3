// Monotonic time in integer microseconds. Integer time keeps ordering exact and arithmetic
// reproducible; seconds as double appear only at the edges of numerical code.
#pragma once

#include <cstdint>

namespace kestrel {

class Duration {
  public:
    constexpr Duration() = default;
    static constexpr Duration from_us(std::int64_t us) { return Duration(us); }
    static constexpr Duration from_ms(std::int64_t ms) { return Duration(ms * 1000); }
    // Rounds to the nearest microsecond.
    static constexpr Duration from_seconds(double s) {
        return Duration(static_cast<std::int64_t>(s * 1e6 + (s >= 0.0 ? 0.5 : -0.5)));
    }
    constexpr std::int64_t us() const { return us_; }
    constexpr double seconds() const { return static_cast<double>(us_) * 1e-6; }

    constexpr Duration operator+(Duration o) const { return Duration(us_ + o.us_); }
    constexpr Duration operator-(Duration o) const { return Duration(us_ - o.us_); }
    constexpr Duration operator-() const { return Duration(-us_); }
    constexpr Duration operator*(std::int64_t k) const { return Duration(us_ * k); }
    constexpr bool operator==(Duration o) const { return us_ == o.us_; }
    constexpr bool operator!=(Duration o) const { return us_ != o.us_; }
    constexpr bool operator<(Duration o) const { return us_ < o.us_; }
    constexpr bool operator<=(Duration o) const { return us_ <= o.us_; }
    constexpr bool operator>(Duration o) const { return us_ > o.us_; }
    constexpr bool operator>=(Duration o) const { return us_ >= o.us_; }

  private:
    constexpr explicit Duration(std::int64_t us) : us_(us) {}
    std::int64_t us_ = 0;
};

// A point on the monotonic clock (microseconds since an arbitrary epoch, usually boot).
class Timestamp {
  public:
    constexpr Timestamp() = default;
    static constexpr Timestamp from_us(std::int64_t us) { return Timestamp(us); }
    static constexpr Timestamp from_seconds(double s) {
        return Timestamp(Duration::from_seconds(s).us());
    }
    constexpr std::int64_t us() const { return us_; }
    constexpr double seconds() const { return static_cast<double>(us_) * 1e-6; }

    constexpr Timestamp operator+(Duration d) const { return Timestamp(us_ + d.us()); }
    constexpr Timestamp operator-(Duration d) const { return Timestamp(us_ - d.us()); }
    constexpr Duration operator-(Timestamp o) const { return Duration::from_us(us_ - o.us_); }
    constexpr bool operator==(Timestamp o) const { return us_ == o.us_; }
    constexpr bool operator!=(Timestamp o) const { return us_ != o.us_; }
    constexpr bool operator<(Timestamp o) const { return us_ < o.us_; }
    constexpr bool operator<=(Timestamp o) const { return us_ <= o.us_; }
    constexpr bool operator>(Timestamp o) const { return us_ > o.us_; }
    constexpr bool operator>=(Timestamp o) const { return us_ >= o.us_; }

  private:
    constexpr explicit Timestamp(std::int64_t us) : us_(us) {}
    std::int64_t us_ = 0;
};

}  // namespace kestrel
