#include "backend/backend_status.hpp"

namespace kestrel::backend {

const char* to_string(BackendStatus status) {
    switch (status) {
        case BackendStatus::kValidated:
            return "validated";
        case BackendStatus::kValidationFailed:
            return "validation failed";
        case BackendStatus::kBadInput:
            return "bad input";
        case BackendStatus::kSolveFailed:
            return "solve failed";
    }
    return "unknown";
}

const char* to_string(ValidationFailure failure) {
    switch (failure) {
        case ValidationFailure::kNone:
            return "none";
        case ValidationFailure::kCorridor:
            return "outside corridor";
        case ValidationFailure::kCollision:
            return "collision";
        case ValidationFailure::kVelocity:
            return "velocity";
        case ValidationFailure::kAcceleration:
            return "acceleration";
        case ValidationFailure::kBoundary:
            return "boundary state";
        case ValidationFailure::kNotFinite:
            return "not finite";
        case ValidationFailure::kSampleBudget:
            return "sample budget";
    }
    return "unknown";
}

const char* to_string(BadInput reason) {
    switch (reason) {
        case BadInput::kNone:
            return "none";
        case BadInput::kInvalidConfig:
            return "invalid config";
        case BadInput::kNotFinite:
            return "not finite";
        case BadInput::kEmptyCorridor:
            return "empty corridor";
        case BadInput::kTooManyCubes:
            return "too many cubes";
        case BadInput::kInvalidCube:
            return "invalid cube";
        case BadInput::kDisjointCubes:
            return "disjoint cubes";
        case BadInput::kStartOutsideCorridor:
            return "start outside corridor";
        case BadInput::kEndOutsideCorridor:
            return "end outside corridor";
    }
    return "unknown";
}

}  // namespace kestrel::backend
