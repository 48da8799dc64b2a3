#include "platform_linux/sim/fault_parse.hpp"

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "platform_linux/common/json_fields.hpp"

namespace kestrel::sim {

namespace {

namespace json_fields = platform::json_fields;
using json_fields::fail;
using json_fields::got;
using json_fields::require;
using nlohmann::json;

// The fields each type takes besides `type` and `start_s` (every type but odometry_jump also
// takes `duration_s`).
struct TypeFields {
    FaultType type;
    std::array<const char*, 3> fields;  // nullptr-terminated
};
constexpr std::array<TypeFields, static_cast<std::size_t>(FaultType::kCount)> kTypes{{
    {FaultType::kDetectionDropout, {"duration_s", "probability", nullptr}},
    {FaultType::kDetectionOutliers, {"duration_s", "rate", "distance_m"}},
    {FaultType::kTargetHidden, {"duration_s", nullptr, nullptr}},
    {FaultType::kDepthMissing, {"duration_s", nullptr, nullptr}},
    {FaultType::kDepthNan, {"duration_s", "share", nullptr}},
    {FaultType::kHeartbeatLoss, {"duration_s", nullptr, nullptr}},
    {FaultType::kOdometryJump, {"offset", nullptr, nullptr}},
    {FaultType::kPlannerFailure, {"duration_s", nullptr, nullptr}},
    {FaultType::kUartCorruption, {"duration_s", "byte_error_rate", "byte_loss_rate"}},
}};

std::string type_list() {
    std::string list;
    for (const TypeFields& t : kTypes)
        list += std::string(list.empty() ? "" : ", ") + to_string(t.type);
    return list;
}

double number(const json& j, const std::string& path, const char* expected) {
    if (!j.is_number() || !std::isfinite(j.get<double>()))
        fail(path, std::string("expected ") + expected + got(j));
    return j.get<double>();
}

double unit_interval(const json& obj, const char* key, const std::string& path) {
    constexpr const char* kExpected = "a number in [0, 1]";
    const std::string field = path + "." + key;
    const double v = number(require(obj, key, path, kExpected), field, kExpected);
    if (v < 0.0 || v > 1.0) fail(field, std::string("expected ") + kExpected);
    return v;
}

FaultSpec parse_fault(const json& j, const std::string& path) {
    if (!j.is_object()) fail(path, "expected an object" + got(j));
    const json& type = require(j, "type", path, "a fault type: " + type_list());
    const TypeFields* spec = nullptr;
    if (type.is_string()) {
        for (const TypeFields& t : kTypes) {
            if (type.get<std::string>() == to_string(t.type)) spec = &t;
        }
    }
    if (spec == nullptr) fail(path + ".type", "expected one of " + type_list());
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = it.key() == "type" || it.key() == "start_s";
        for (const char* f : spec->fields) known = known || (f != nullptr && it.key() == f);
        if (known) continue;
        std::string list = "type, start_s";
        for (const char* f : spec->fields) {
            if (f != nullptr) list += std::string(", ") + f;
        }
        fail(path + "." + it.key(), std::string("unknown field for ") + to_string(spec->type) +
                                        " (known here: " + list + ")");
    }
    FaultSpec f;
    f.type = spec->type;
    f.start_s =
        number(require(j, "start_s", path, "a number >= 0"), path + ".start_s", "a number >= 0");
    if (f.start_s < 0.0) fail(path + ".start_s", "expected a number >= 0");
    if (f.type != FaultType::kOdometryJump) {
        f.duration_s = number(require(j, "duration_s", path, "a number > 0"), path + ".duration_s",
                              "a number > 0");
        if (!(f.duration_s > 0.0)) fail(path + ".duration_s", "expected a number > 0");
    }
    switch (f.type) {
        case FaultType::kDetectionDropout:
            f.probability = unit_interval(j, "probability", path);
            break;
        case FaultType::kDetectionOutliers: {
            f.rate = unit_interval(j, "rate", path);
            f.distance_m = number(require(j, "distance_m", path, "a number > 0"),
                                  path + ".distance_m", "a number > 0");
            if (!(f.distance_m > 0.0)) fail(path + ".distance_m", "expected a number > 0");
            break;
        }
        case FaultType::kDepthNan:
            f.share = unit_interval(j, "share", path);
            break;
        case FaultType::kOdometryJump: {
            constexpr const char* kVec3 = "an array of 3 numbers [x, y, z]";
            const json& o = require(j, "offset", path, kVec3);
            if (!o.is_array() || o.size() != 3)
                fail(path + ".offset", std::string("expected ") + kVec3);
            for (std::size_t i = 0; i < 3; ++i)
                f.offset[static_cast<Eigen::Index>(i)] = number(o[i], path + ".offset", kVec3);
            break;
        }
        case FaultType::kUartCorruption:
            f.byte_error_rate = unit_interval(j, "byte_error_rate", path);
            f.byte_loss_rate = unit_interval(j, "byte_loss_rate", path);
            break;
        default:
            break;
    }
    return f;
}

}  // namespace

const char* to_string(FaultType type) {
    switch (type) {
        case FaultType::kDetectionDropout:
            return "detection_dropout";
        case FaultType::kDetectionOutliers:
            return "detection_outliers";
        case FaultType::kTargetHidden:
            return "target_hidden";
        case FaultType::kDepthMissing:
            return "depth_missing";
        case FaultType::kDepthNan:
            return "depth_nan";
        case FaultType::kHeartbeatLoss:
            return "heartbeat_loss";
        case FaultType::kOdometryJump:
            return "odometry_jump";
        case FaultType::kPlannerFailure:
            return "planner_failure";
        case FaultType::kUartCorruption:
            return "uart_corruption";
        case FaultType::kCount:
            break;
    }
    return "unknown";
}

std::vector<std::string> sim_ignored_fault_warnings(const std::vector<FaultSpec>& faults) {
    std::vector<std::string> warnings;
    for (std::size_t i = 0; i < faults.size(); ++i) {
        if (faults[i].type == FaultType::kUartCorruption) {
            warnings.push_back("faults[" + std::to_string(i) +
                               "] (uart_corruption): ignored by the simulator (no UART; applied "
                               "by kestrel_hil_host)");
        }
    }
    return warnings;
}

std::string parse_faults(const json& faults, std::vector<FaultSpec>& out) {
    out.clear();
    try {
        if (!faults.is_array()) fail("faults", "expected an array of fault objects" + got(faults));
        for (std::size_t i = 0; i < faults.size(); ++i)
            out.push_back(parse_fault(faults[i], "faults[" + std::to_string(i) + "]"));
    } catch (const json_fields::FieldError& e) {
        out.clear();
        return e.what();
    }
    return "";
}

}  // namespace kestrel::sim
