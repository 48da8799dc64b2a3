// Shared helpers of the search and corridor tests: simple target futures, seeded worlds and a
// dense re-check of kinodynamic paths.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "corridor/path_curve.hpp"
#include "platform_linux/sim/world.hpp"
#include "search/search_config.hpp"
#include "search/search_types.hpp"

namespace kestrel::test {

// p(tau) = p0 + v tau.
class ConstantVelocityTarget final : public search::TargetFuture {
  public:
    ConstantVelocityTarget(const Eigen::Vector3d& p0, const Eigen::Vector3d& v) : p0_(p0), v_(v) {}
    Eigen::Vector3d position_at(double tau) const override { return p0_ + v_ * tau; }
    Eigen::Vector3d velocity_at(double) const override { return v_; }

  private:
    Eigen::Vector3d p0_, v_;
};

// An empty 20 x 20 x 3 m arena (plus the given obstacles).
inline sim::World empty_world(std::vector<sim::Obstacle> obstacles = {}) {
    return sim::World(sim::WorldConfig{}, std::move(obstacles));
}

// The paper's benchmark world, with the start area clear (fewer placement tries than the
// default keep tests fast: about 125 obstacles instead of 138).
inline sim::World benchmark_world(std::uint64_t seed, const Eigen::Vector2d& start) {
    sim::WorldConfig config;
    config.start = start;
    config.max_tries = 20000;
    return sim::World::generate(config, seed);
}

// A wall of boxes across y at x = `x` from y0 to y1 (gapless, full height).
inline std::vector<sim::Obstacle> wall(double x, double y0, double y1) {
    std::vector<sim::Obstacle> out;
    for (double y = y0; y <= y1 + 1e-9; y += 0.4) {
        sim::Obstacle o;
        o.shape = sim::ObstacleShape::kBox;
        o.center = Eigen::Vector2d(x, y);
        o.half_size = Eigen::Vector2d(0.25, 0.25);
        o.z_max = 3.0;
        out.push_back(o);
    }
    return out;
}

struct PathCheck {
    bool free = true;
    bool within_speed = true;
    bool within_accel = true;
    bool continuous = true;  // segment ends meet the next segment's start
    bool ok() const { return free && within_speed && within_accel && continuous; }
};

// Samples every `dt` seconds; the speed bound allows the start's own speed if it is higher.
inline PathCheck check_path(const map::OccupancyQuery& map, const search::KinodynamicPath& path,
                            const search::SearchConfig& config, double dt = 0.002) {
    PathCheck c;
    const double duration = path.duration();
    const int n = std::max(1, static_cast<int>(std::ceil(duration / dt)));
    const double v0 = path.segments.empty() ? 0.0 : path.segments[0].v0.norm();
    for (int i = 0; i <= n; ++i) {
        const double t = duration * i / n;
        c.free = c.free && map.is_free(path.position(t));
        c.within_speed =
            c.within_speed && path.velocity(t).norm() <= std::max(config.max_speed, v0) + 1e-9;
        c.within_accel = c.within_accel && path.acceleration(t).norm() <= config.max_accel + 1e-9;
    }
    for (std::size_t k = 0; k + 1 < path.segments.size(); ++k) {
        const search::Segment& s = path.segments[k];
        const search::Segment& next = path.segments[k + 1];
        c.continuous = c.continuous && (s.position(s.duration) - next.p0).norm() < 1e-9 &&
                       (s.velocity(s.duration) - next.v0).norm() < 1e-9;
    }
    return c;
}

// A straight path at constant speed, for corridor and path-repair tests.
class Line final : public corridor::PathCurve {
  public:
    Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double speed)
        : a_(a), b_(b), speed_(speed) {}
    double duration() const override { return (b_ - a_).norm() / speed_; }
    Eigen::Vector3d position(double t) const override { return a_ + (b_ - a_) * (t / duration()); }
    double speed_bound() const override { return speed_; }

  private:
    Eigen::Vector3d a_, b_;
    double speed_;
};

}  // namespace kestrel::test
