#include "optim/lbfgs_types.hpp"

namespace kestrel::optim {

const char* to_string(LbfgsStatus status) {
    switch (status) {
        case LbfgsStatus::kConverged:
            return "converged";
        case LbfgsStatus::kBudgetExhausted:
            return "budget exhausted";
        case LbfgsStatus::kLineSearchFailed:
            return "line search failed";
        case LbfgsStatus::kNotFiniteStart:
            return "not finite at start";
        case LbfgsStatus::kInvalidArgument:
            return "invalid argument";
    }
    return "unknown";
}

}  // namespace kestrel::optim
