#include "qp/qp_types.hpp"

namespace kestrel::qp {

const char* to_string(QpStatus status) {
    switch (status) {
        case QpStatus::Optimal:
            return "Optimal";
        case QpStatus::IterationLimit:
            return "IterationLimit";
        case QpStatus::Infeasible:
            return "Infeasible";
        case QpStatus::BadInput:
            return "BadInput";
    }
    return "Unknown";
}

}  // namespace kestrel::qp
