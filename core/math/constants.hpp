// Numeric constants used across the core, the platform and the tests, defined once (the build
// compiles several files as one translation unit, so file-scope copies would collide).
#pragma once

#include <limits>

namespace kestrel::math {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace kestrel::math
