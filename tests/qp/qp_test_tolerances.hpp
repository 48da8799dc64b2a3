// Acceptance tolerances shared by the dense QP tests.
#pragma once

namespace kestrel::qp::test {

inline constexpr double kKktTolerance = 1e-9;         // every relative KKT residual
inline constexpr double kSameAnswerTolerance = 1e-9;  // warm vs cold start, |dx|inf / (1 + |x|inf)

}  // namespace kestrel::qp::test
