// Outcome and work counters of one back-end call.
#pragma once

#include <cstdint>

namespace kestrel::backend {

enum class BackendStatus : std::uint8_t {
    kValidated = 0,     // the trajectory passed every validation check and may be flown
    kValidationFailed,  // optimized, but a check failed (see ValidationFailure): do not fly it
    kBadInput,          // rejected before any work (see BadInput)
    kSolveFailed,       // the minimum-jerk system or the optimizer broke down numerically
};

enum class ValidationFailure : std::uint8_t {
    kNone = 0,
    kCorridor,      // a sample outside the corridor union
    kCollision,     // a sample in non-free space of the inflated map
    kVelocity,      // |v| > v_max + tolerance
    kAcceleration,  // |a| > a_max + tolerance
    kBoundary,      // start or end state not matched
    kNotFinite,     // a sample is NaN/Inf
    kSampleBudget,  // too long to sample within the budget
};

enum class BadInput : std::uint8_t {
    kNone = 0,
    kInvalidConfig,
    kNotFinite,  // a boundary state or a cube has NaN/Inf
    kEmptyCorridor,
    kTooManyCubes,          // more cubes than trajectory pieces fit
    kInvalidCube,           // empty or flat cube
    kDisjointCubes,         // consecutive cubes without a positive-volume overlap
    kStartOutsideCorridor,  // start position not in the first cube
    kEndOutsideCorridor,    // end position not in the last cube
};

const char* to_string(BackendStatus status);
const char* to_string(ValidationFailure failure);
const char* to_string(BadInput reason);

struct BackendResult {
    BackendStatus status = BackendStatus::kBadInput;
    ValidationFailure failure = ValidationFailure::kNone;
    BadInput bad_input = BadInput::kNone;
    bool budget_exhausted = false;  // some round stopped on its iteration/evaluation budget
    // Work counters (summed over rounds).
    int iterations = 0;
    int evaluations = 0;
    int optimizer_runs = 0;
    int split_rounds = 0;       // rounds that split at least one piece and re-optimized
    int recovery_attempts = 0;  // fresh attempts with stiffer penalties after a limit failure
    int trimmed_cubes = 0;      // corridor cubes the start / end had already passed
    int pieces = 0;
    int samples_checked = 0;  // validation samples
    // The optimized candidate (also reported when it failed validation).
    double cost = 0.0;
    double duration_s = 0.0;
    double max_speed = 0.0;
    double max_accel = 0.0;

    bool ok() const { return status == BackendStatus::kValidated; }
};

}  // namespace kestrel::backend
