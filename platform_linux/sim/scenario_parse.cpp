// The scenario file parser. Field errors are thrown as FieldError inside this file and come out
// as ScenarioLoad::error; nothing throws past parse_scenario / load_scenario_file.
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "platform_linux/common/json_fields.hpp"
#include "platform_linux/sim/fault_parse.hpp"
#include "platform_linux/sim/scenario.hpp"

namespace kestrel::sim {

namespace {

namespace json_fields = platform::json_fields;
using json_fields::check_known_fields;
using json_fields::fail;
using json_fields::FieldError;
using json_fields::got;
using json_fields::join;
using json_fields::object_at;
using json_fields::require;
using nlohmann::json;

const json* find(const json& obj, const char* key) {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}

double number(const json& j, const std::string& path) {
    if (!j.is_number()) fail(path, "expected a number" + got(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "expected a finite number");
    return v;
}

double positive(const json& j, const std::string& path) {
    const double v = number(j, path);
    if (!(v > 0.0)) fail(path, "expected a number > 0");
    return v;
}

double non_negative(const json& j, const std::string& path) {
    const double v = number(j, path);
    if (v < 0.0) fail(path, "expected a number >= 0");
    return v;
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const json& j, const std::string& path, const char* expected) {
    if (!j.is_array() || j.size() != N) fail(path, std::string("expected ") + expected);
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
        const json& x = j[static_cast<std::size_t>(i)];
        if (!x.is_number() || !std::isfinite(x.get<double>())) {
            fail(path, std::string("expected ") + expected);
        }
        v[i] = x.get<double>();
    }
    return v;
}

// Missions and waypoint times stay within an hour (far beyond any battery): the whole-scenario
// checks and the simulator sample the mission, so its length bounds their work.
constexpr double kMaxScenarioTimeS = 3600.0;

constexpr const char* kVec2 = "an array of 2 numbers [x, y]";
constexpr const char* kVec3 = "an array of 3 numbers [x, y, z]";
constexpr const char* kRange = "an array of 2 numbers [lo, hi] with 0 < lo <= hi";

void range(const json& j, const std::string& path, double& lo, double& hi) {
    const Eigen::Vector2d r = vec<2>(j, path, kRange);
    if (!(r.x() > 0.0) || r.x() > r.y()) fail(path, std::string("expected ") + kRange);
    lo = r.x();
    hi = r.y();
}

Obstacle parse_obstacle(const json& j, const std::string& path) {
    object_at(j, path);
    const json& type = require(j, "type", path, "\"cylinder\" or \"box\"");
    if (!type.is_string() || (type != "cylinder" && type != "box")) {
        fail(join(path, "type"), "expected \"cylinder\" or \"box\"");
    }
    Obstacle o;
    if (type == "cylinder") {
        check_known_fields(j, path, {"type", "center", "radius", "z_min", "z_max"});
        o.shape = ObstacleShape::kCylinder;
        o.center = vec<2>(require(j, "center", path, kVec2), join(path, "center"), kVec2);
        o.radius = positive(require(j, "radius", path, "a number > 0"), join(path, "radius"));
        o.half_size = Eigen::Vector2d::Constant(o.radius);
        if (const json* z = find(j, "z_min")) o.z_min = number(*z, join(path, "z_min"));
        o.z_max = number(require(j, "z_max", path, "a number"), join(path, "z_max"));
        if (!(o.z_max > o.z_min)) fail(join(path, "z_max"), "expected a number > z_min");
        return o;
    }
    check_known_fields(j, path, {"type", "min", "max"});
    const Eigen::Vector3d lo = vec<3>(require(j, "min", path, kVec3), join(path, "min"), kVec3);
    const Eigen::Vector3d hi = vec<3>(require(j, "max", path, kVec3), join(path, "max"), kVec3);
    if (!(hi.array() > lo.array()).all()) {
        fail(join(path, "max"), "expected every coordinate above the box's `min`");
    }
    o.shape = ObstacleShape::kBox;
    o.center = 0.5 * (lo + hi).head<2>();
    o.half_size = 0.5 * (hi - lo).head<2>();
    o.radius = o.half_size.minCoeff();
    o.z_min = lo.z();
    o.z_max = hi.z();
    return o;
}

RandomForestSpec parse_forest(const json& j, const std::string& path) {
    object_at(j, path);
    check_known_fields(j, path, {"count", "radius", "height", "min_gap"});
    RandomForestSpec f;
    if (const json* c = find(j, "count")) {
        if (!c->is_number_integer() || c->get<long long>() < 0 || c->get<long long>() > 100000) {
            fail(join(path, "count"), "expected an integer in [0, 100000]" + got(*c));
        }
        f.count = c->get<int>();
    }
    if (const json* r = find(j, "radius"))
        range(*r, join(path, "radius"), f.radius_min, f.radius_max);
    if (const json* h = find(j, "height"))
        range(*h, join(path, "height"), f.height_min, f.height_max);
    if (const json* g = find(j, "min_gap")) f.min_gap = non_negative(*g, join(path, "min_gap"));
    return f;
}

WorldSpec parse_world(const json& j) {
    const std::string path = "world";
    object_at(j, path);
    check_known_fields(j, path, {"bounds_min", "bounds_max", "obstacles", "random_forest"});
    WorldSpec w;
    w.bounds_min = vec<3>(require(j, "bounds_min", path, kVec3), "world.bounds_min", kVec3);
    w.bounds_max = vec<3>(require(j, "bounds_max", path, kVec3), "world.bounds_max", kVec3);
    if (!(w.bounds_max.array() > w.bounds_min.array()).all()) {
        fail("world.bounds_max", "expected every coordinate above `world.bounds_min`");
    }
    if (const json* obstacles = find(j, "obstacles")) {
        if (!obstacles->is_array()) fail("world.obstacles", "expected an array" + got(*obstacles));
        for (std::size_t i = 0; i < obstacles->size(); ++i) {
            w.obstacles.push_back(
                parse_obstacle((*obstacles)[i], "world.obstacles[" + std::to_string(i) + "]"));
        }
    }
    if (const json* forest = find(j, "random_forest")) {
        w.random_forest = parse_forest(*forest, "world.random_forest");
    }
    return w;
}

TargetSpec parse_target(const json& j) {
    const std::string path = "target";
    object_at(j, path);
    check_known_fields(j, path, {"waypoints", "random"});
    const json* waypoints = find(j, "waypoints");
    const json* random = find(j, "random");
    if ((waypoints == nullptr) == (random == nullptr)) {
        fail(path, "expected exactly one of `waypoints` or `random`");
    }
    TargetSpec t;
    if (random != nullptr) {
        const std::string rp = "target.random";
        object_at(*random, rp);
        check_known_fields(*random, rp, {"mean_speed", "max_speed", "max_acc", "height"});
        t.kind = TargetSpec::Kind::kRandom;
        RandomTargetSpec& r = t.random;
        if (const json* x = find(*random, "mean_speed"))
            r.mean_speed = positive(*x, rp + ".mean_speed");
        if (const json* x = find(*random, "max_speed"))
            r.max_speed = positive(*x, rp + ".max_speed");
        if (const json* x = find(*random, "max_acc")) r.max_acc = positive(*x, rp + ".max_acc");
        if (const json* x = find(*random, "height")) r.height = positive(*x, rp + ".height");
        if (r.max_speed < r.mean_speed) fail(rp + ".max_speed", "expected a number >= mean_speed");
        return t;
    }
    const std::string wp = "target.waypoints";
    constexpr const char* kWaypoint = "an array of 4 numbers [t, x, y, z]";
    if (!waypoints->is_array() || waypoints->empty()) {
        fail(wp, "expected a non-empty array of waypoints [t, x, y, z]" + got(*waypoints));
    }
    t.kind = TargetSpec::Kind::kWaypoints;
    for (std::size_t i = 0; i < waypoints->size(); ++i) {
        const std::string p = wp + "[" + std::to_string(i) + "]";
        const Eigen::Vector4d v = vec<4>((*waypoints)[i], p, kWaypoint);
        if (std::abs(v[0]) > kMaxScenarioTimeS) fail(p, "expected a time within +-3600 s");
        if (i > 0 && !(v[0] > t.waypoints.back().t)) {
            std::ostringstream what;
            what << "time " << v[0] << " is not after the previous waypoint's "
                 << t.waypoints.back().t << " (times must strictly increase)";
            fail(p, what.str());
        }
        t.waypoints.push_back({v[0], v.tail<3>()});
    }
    return t;
}

UavSpec parse_uav(const json& j) {
    const std::string path = "uav";
    object_at(j, path);
    check_known_fields(j, path, {"start", "v_max", "a_max", "radius"});
    UavSpec u;
    u.start = vec<3>(require(j, "start", path, kVec3), "uav.start", kVec3);
    if (const json* x = find(j, "v_max")) u.v_max = positive(*x, "uav.v_max");
    if (const json* x = find(j, "a_max")) u.a_max = positive(*x, "uav.a_max");
    if (const json* x = find(j, "radius")) u.radius = positive(*x, "uav.radius");
    return u;
}

SensingSpec parse_sensing(const json& j) {
    const std::string path = "sensing";
    object_at(j, path);
    check_known_fields(j, path, {"detection_noise_m", "dropout", "ground_truth_prediction"});
    SensingSpec s;
    if (const json* x = find(j, "detection_noise_m")) {
        s.detection_noise_m = non_negative(*x, "sensing.detection_noise_m");
    }
    if (const json* x = find(j, "dropout")) {
        s.dropout = number(*x, "sensing.dropout");
        if (s.dropout < 0.0 || s.dropout > 1.0)
            fail("sensing.dropout", "expected a number in [0, 1]");
    }
    if (const json* x = find(j, "ground_truth_prediction")) {
        if (!x->is_boolean())
            fail("sensing.ground_truth_prediction", "expected true or false" + got(*x));
        s.ground_truth_prediction = x->get<bool>();
    }
    return s;
}

Scenario parse_root(const json& root) {
    if (!root.is_object()) throw FieldError("expected a JSON object at the top level" + got(root));
    check_known_fields(
        root, "", {"name", "seed", "duration_s", "world", "target", "uav", "sensing", "faults"});
    Scenario s;
    const json& name = require(root, "name", "", "a non-empty string");
    if (!name.is_string() || name.get<std::string>().empty()) {
        fail("name", "expected a non-empty string" + got(name));
    }
    s.name = name.get<std::string>();
    if (const json* seed = find(root, "seed")) {
        if (!seed->is_number_unsigned()) fail("seed", "expected an integer >= 0" + got(*seed));
        s.seed = seed->get<std::uint64_t>();
    }
    s.duration_s = positive(require(root, "duration_s", "", "a number > 0"), "duration_s");
    if (s.duration_s > kMaxScenarioTimeS) fail("duration_s", "expected at most 3600 s");
    s.world = parse_world(require(root, "world", "", "an object"));
    s.target = parse_target(require(root, "target", "", "an object"));
    s.uav = parse_uav(require(root, "uav", "", "an object"));
    if (const json* sensing = find(root, "sensing")) s.sensing = parse_sensing(*sensing);
    if (const json* faults = find(root, "faults")) {
        const std::string error = parse_faults(*faults, s.faults);
        if (!error.empty()) throw FieldError(error);
    }
    return s;
}

}  // namespace

ScenarioLoad parse_scenario(const std::string& json_text, const std::string& source) {
    ScenarioLoad load;
    json root;
    try {
        root = json::parse(json_text);
    } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
        load.error = source + ": invalid JSON: " + e.what();
        return load;
    }
    try {
        Scenario scenario = parse_root(root);
        std::vector<std::string> warnings;
        const std::string error = check_scenario(scenario, warnings);
        for (const std::string& w : warnings) load.warnings.push_back(source + ": " + w);
        if (!error.empty()) {
            load.error = source + ": " + error;
            return load;
        }
        load.scenario = std::move(scenario);
    } catch (const FieldError& e) {
        load.error = source + ": " + e.what();
    } catch (const json::exception& e) {  // not expected: every access is type-checked first
        load.error = source + ": " + e.what();
    }
    return load;
}

ScenarioLoad load_scenario_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        ScenarioLoad load;
        load.error = path + ": cannot open the file";
        return load;
    }
    std::ostringstream text;
    text << in.rdbuf();
    return parse_scenario(text.str(), path);
}

}  // namespace kestrel::sim
