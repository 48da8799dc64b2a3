#include "base/status.hpp"

namespace kestrel {

const char* to_string(Status status) {
    switch (status) {
        case Status::kOk:
            return "ok";
        case Status::kInvalidArgument:
            return "invalid_argument";
        case Status::kNotFinite:
            return "not_finite";
        case Status::kOutOfOrder:
            return "out_of_order";
        case Status::kCapacityExceeded:
            return "capacity_exceeded";
        case Status::kNotFound:
            return "not_found";
        case Status::kEmpty:
            return "empty";
        case Status::kParseError:
            return "parse_error";
        case Status::kUnknownName:
            return "unknown_name";
        case Status::kBudgetExhausted:
            return "budget_exhausted";
        case Status::kInfeasible:
            return "infeasible";
        case Status::kNotReady:
            return "not_ready";
    }
    return "unknown_status";
}

}  // namespace kestrel
