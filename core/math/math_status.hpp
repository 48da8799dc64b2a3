#pragma once

#include <cstdint>

namespace kestrel::math {

// Result of every checked routine in core/math. Outputs are left untouched unless kOk.
enum class MathStatus : std::uint8_t {
    kOk = 0,
    kInvalidDegree,    // degree < 0 or > kMaxBezierDegree (or control-point count out of range)
    kInvalidDuration,  // Bezier span T not finite or T <= 0
    kInvalidInterval,  // integration interval with end < begin
    kInvalidDerivativeOrder,  // negative derivative order
    kInvalidDimension,        // control-point matrix has the wrong number of columns
    kNonFiniteInput,          // NaN/Inf in a time, parameter or control point
    kNullOutput,              // output pointer is null
};

constexpr const char* to_string(MathStatus status) {
    switch (status) {
        case MathStatus::kOk:
            return "ok";
        case MathStatus::kInvalidDegree:
            return "invalid degree";
        case MathStatus::kInvalidDuration:
            return "invalid duration";
        case MathStatus::kInvalidInterval:
            return "invalid interval";
        case MathStatus::kInvalidDerivativeOrder:
            return "invalid derivative order";
        case MathStatus::kInvalidDimension:
            return "invalid dimension";
        case MathStatus::kNonFiniteInput:
            return "non-finite input";
        case MathStatus::kNullOutput:
            return "null output";
    }
    return "unknown";
}

}  // namespace kestrel::math
