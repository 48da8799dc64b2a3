// Whole-scenario checks, the default scenario, and building the World and the TargetPath.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "platform_linux/sim/scenario.hpp"

namespace kestrel::sim {

namespace {

constexpr double kTargetStartAhead = 1.5;     // m, a random target starts this far +x of the UAV
constexpr double kTargetClearance = 0.5;      // m, forest obstacles keep this far from its path
constexpr double kTargetBodyRadius = 0.3;     // m, a person; used for the pass-through warning
constexpr double kInsideMargin = 1.0;         // m, a random path stays this far inside the walls
constexpr double kArenaTurnBackMargin = 3.5;  // m, TargetMotion turns back this far inside
constexpr double kPathSampleStep = 0.05;      // s, sampling of paths for checks and keep-outs
constexpr int kTargetAttempts = 100;
constexpr double kImpossibleSpeedFactor = 3.0;  // beyond v_max times this: an error

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t salt) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
}

std::string fmt(const Eigen::Vector3d& p) {
    return "[" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + "]";
}

// Horizontal distance from p to the obstacle's footprint (negative inside a cylinder, 0 inside
// a box).
double footprint_distance(const Eigen::Vector2d& p, const Obstacle& o) {
    if (o.shape == ObstacleShape::kCylinder) return (p - o.center).norm() - o.radius;
    const Eigen::Vector2d d = ((p - o.center).cwiseAbs() - o.half_size).cwiseMax(0.0);
    return d.norm();
}

bool within(const Eigen::Vector3d& p, const Obstacle& o, double margin) {
    return p.z() >= o.z_min - margin && p.z() <= o.z_max + margin &&
           footprint_distance(p.head<2>(), o) < margin;
}

double bounding_radius(const Obstacle& o) {
    return o.shape == ObstacleShape::kBox ? o.half_size.norm() : o.radius;
}

template <typename Visit>
void sample_times(double until, Visit&& visit) {
    const int n = std::max(1, static_cast<int>(std::ceil(until / kPathSampleStep)));
    for (int i = 0; i <= n; ++i) visit(until * i / n);
}

}  // namespace

std::string check_scenario(const Scenario& s, std::vector<std::string>& warnings) {
    const WorldSpec& w = s.world;
    if (!((s.uav.start.array() >= w.bounds_min.array()).all() &&
          (s.uav.start.array() <= w.bounds_max.array()).all())) {
        return "field `uav.start`: " + fmt(s.uav.start) + " is outside the world's bounds";
    }
    for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
        if (within(s.uav.start, w.obstacles[i], s.uav.radius)) {
            return "field `uav.start`: " + fmt(s.uav.start) + " is inside obstacle " +
                   "`world.obstacles[" + std::to_string(i) + "]` (with the UAV's radius " +
                   fmt(s.uav.radius) + " m)";
        }
    }
    if (s.target.kind == TargetSpec::Kind::kRandom) {
        const double v = s.target.random.max_speed;
        const std::string what = "target speeds up to " + fmt(v) + " m/s";
        if (v > kImpossibleSpeedFactor * s.uav.v_max) {
            return "field `target.random.max_speed`: " + what + " are beyond any vehicle (over " +
                   fmt(kImpossibleSpeedFactor) + " x uav.v_max " + fmt(s.uav.v_max) + " m/s)";
        }
        if (v > s.uav.v_max) {
            warnings.push_back("field `target.random.max_speed`: " + what + " exceed uav.v_max " +
                               fmt(s.uav.v_max) + " m/s; the UAV cannot keep up");
        }
        return "";
    }
    const WaypointTarget path(s.target.waypoints);
    double top_speed = 0.0, top_t = 0.0;
    std::vector<bool> warned(w.obstacles.size(), false);
    bool left_bounds = false;
    sample_times(path.end_time(), [&](double t) {
        const double speed = path.velocity(t).norm();
        if (speed > top_speed) top_speed = speed, top_t = t;
        const Eigen::Vector3d p = path.position(t);
        left_bounds = left_bounds || !(p.array() >= w.bounds_min.array()).all() ||
                      !(p.array() <= w.bounds_max.array()).all();
        for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
            if (!warned[i] && within(p, w.obstacles[i], kTargetBodyRadius)) {
                warned[i] = true;
                warnings.push_back(
                    "field `target.waypoints`: the target passes through "
                    "`world.obstacles[" +
                    std::to_string(i) + "]` near t = " + fmt(t) + " s");
            }
        }
    });
    const std::string what =
        "the target's path reaches " + fmt(top_speed) + " m/s near t = " + fmt(top_t) + " s";
    if (top_speed > kImpossibleSpeedFactor * s.uav.v_max) {
        return "field `target.waypoints`: " + what + ", beyond any vehicle (over " +
               fmt(kImpossibleSpeedFactor) + " x uav.v_max " + fmt(s.uav.v_max) + " m/s)";
    }
    if (top_speed > s.uav.v_max) {
        warnings.push_back("field `target.waypoints`: " + what + ", above uav.v_max " +
                           fmt(s.uav.v_max) + " m/s; the UAV cannot keep up");
    }
    if (left_bounds) {
        warnings.push_back("field `target.waypoints`: the target's path leaves the world's bounds");
    }
    return "";
}

Scenario default_scenario() {
    Scenario s;
    s.name = "default-forest-medium";
    s.seed = 1;
    s.duration_s = 40.0;
    s.world.bounds_min = Eigen::Vector3d(-10.0, -10.0, 0.0);
    s.world.bounds_max = Eigen::Vector3d(10.0, 10.0, 3.0);
    s.world.random_forest = RandomForestSpec{};  // 140 obstacles, 0.2-0.5 m, 1.5-3 m, gap 0.8
    s.target.kind = TargetSpec::Kind::kRandom;
    s.target.random = RandomTargetSpec{};  // mean / max 1.5 / 2.9 m/s, 3 m/s^2, 1.2 m high
    s.uav.start = Eigen::Vector3d(-kTargetStartAhead, 0.0, 1.5);
    return s;
}

std::unique_ptr<TargetPath> build_target_path(const Scenario& s) {
    if (s.target.kind == TargetSpec::Kind::kWaypoints) {
        return std::make_unique<WaypointTarget>(s.target.waypoints);
    }
    const RandomTargetSpec& r = s.target.random;
    const Eigen::Vector2d lo = s.world.bounds_min.head<2>();
    const Eigen::Vector2d hi = s.world.bounds_max.head<2>();
    // TargetMotion turns back inside a square around its origin: put that at the arena's centre.
    const Eigen::Vector2d centre = 0.5 * (lo + hi);
    TargetMotionConfig config;
    config.mean_speed = r.mean_speed;
    config.max_speed = r.max_speed;
    config.max_accel = r.max_acc;
    config.height = r.height;
    config.arena_half_size = std::max(0.5 * (hi - lo).minCoeff() - kArenaTurnBackMargin, 0.5);
    const Eigen::Vector2d start = s.uav.start.head<2>() + Eigen::Vector2d(kTargetStartAhead, 0.0);
    const auto steps = static_cast<std::size_t>(std::ceil((s.duration_s + 1.0) / config.step_s));
    for (int attempt = 0; attempt < kTargetAttempts; ++attempt) {
        const Eigen::Vector3d start_local(start.x() - centre.x(), start.y() - centre.y(), 0.0);
        TargetMotion motion(config, mix_seed(s.seed, 2 + static_cast<std::uint64_t>(attempt)),
                            start_local);
        std::vector<TargetSample> samples;
        samples.reserve(steps + 1);
        samples.push_back(motion.state());
        for (std::size_t i = 0; i < steps; ++i) samples.push_back(motion.step());
        // Rotate about the start so that the target sets off along +x (UAV behind it).
        double heading = 0.0;
        for (const TargetSample& sample : samples) {
            const Eigen::Vector3d d = sample.position - samples.front().position;
            if (d.head<2>().norm() >= 0.05) {
                heading = std::atan2(d.y(), d.x());
                break;
            }
        }
        const Eigen::Rotation2Dd turn(-heading);
        bool inside = true;
        for (TargetSample& sample : samples) {
            const Eigen::Vector2d rel = sample.position.head<2>() - start_local.head<2>();
            sample.position.head<2>() = start + turn * rel;
            sample.velocity.head<2>() = turn * Eigen::Vector2d(sample.velocity.head<2>());
            const Eigen::Vector2d p = sample.position.head<2>();
            inside = inside && (p.array() >= lo.array() + kInsideMargin).all() &&
                     (p.array() <= hi.array() - kInsideMargin).all();
        }
        if (inside) return std::make_unique<SampledTargetPath>(std::move(samples), config.step_s);
    }
    throw std::runtime_error("scenario `" + s.name + "`: no random target path of " +
                             std::to_string(kTargetAttempts) +
                             " tries stays inside the world's bounds; enlarge the bounds");
}

World build_world(const Scenario& s, const TargetPath& target) {
    WorldConfig config;
    config.bounds_min = s.world.bounds_min;
    config.bounds_max = s.world.bounds_max;
    config.inflation = s.uav.radius;
    config.start = s.uav.start.head<2>();
    std::vector<Obstacle> obstacles = s.world.obstacles;
    if (!s.world.random_forest) return World(config, std::move(obstacles));

    const RandomForestSpec& f = *s.world.random_forest;
    config.obstacle_count = f.count;
    config.radius_min = f.radius_min;
    config.radius_max = f.radius_max;
    config.height_min = f.height_min;
    config.height_max = f.height_max;
    config.min_gap = f.min_gap;
    // Keep the forest off the target's path (segments every ~0.25 m), off the way from the UAV
    // to the target's start, and away from the explicit obstacles.
    std::vector<KeepOut> keep_out;
    Eigen::Vector2d last = target.position(0.0).head<2>();
    keep_out.push_back({config.start, last, kTargetClearance});
    sample_times(s.duration_s, [&](double t) {
        const Eigen::Vector2d p = target.position(t).head<2>();
        if ((p - last).norm() >= 0.25 || t >= s.duration_s) {
            keep_out.push_back({last, p, kTargetClearance});
            last = p;
        }
    });
    for (const Obstacle& o : obstacles) {
        keep_out.push_back({o.center, o.center, bounding_radius(o) + f.min_gap});
    }
    World forest = World::generate(config, mix_seed(s.seed, 1), keep_out);
    if (obstacles.empty()) return forest;
    obstacles.insert(obstacles.end(), forest.obstacles().begin(), forest.obstacles().end());
    return World(config, std::move(obstacles));
}

ScenarioSetup build_scenario(const Scenario& s) {
    std::unique_ptr<TargetPath> target = build_target_path(s);
    World world = build_world(s, *target);
    return ScenarioSetup{std::move(target), std::move(world)};
}

}  // namespace kestrel::sim
