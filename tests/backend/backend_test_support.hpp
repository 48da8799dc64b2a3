// Test fixtures of the back-end: a world that is free exactly inside a union of boxes (minus
// optional obstacles), and seeded corridors shaped like a front-end's (boxes grown around the
// segments of a random polyline), plus L-shaped and zig-zag ones.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "base/rng.hpp"
#include "base/static_vector.hpp"
#include "map/occupancy_query.hpp"
#include "traj/kinematic_state.hpp"

namespace kestrel::backend::test {

inline constexpr std::size_t kMaxBoxes = 64;
using Corridor = StaticVector<Eigen::AlignedBox3d, kMaxBoxes>;

// Free inside the union of `free` boxes and outside every `blocked` box.
class BoxWorld final : public map::OccupancyQuery {
  public:
    void add_free(const Eigen::AlignedBox3d& b) { (void)free_.push_back(b); }
    void add_blocked(const Eigen::AlignedBox3d& b) { (void)blocked_.push_back(b); }
    void set_free(const IVector<Eigen::AlignedBox3d>& boxes) {
        free_.clear();
        for (const auto& b : boxes) add_free(b);
    }
    double resolution() const override { return 0.1; }
    Eigen::AlignedBox3d bounds() const override {
        Eigen::AlignedBox3d all;
        for (const auto& b : free_) all.extend(b);
        return all;
    }
    bool is_free(const Eigen::Vector3d& p) const override {
        for (const auto& b : blocked_) {
            if (b.contains(p)) return false;
        }
        for (const auto& b : free_) {
            if (b.contains(p)) return true;
        }
        return false;
    }
    bool is_box_free(const Eigen::AlignedBox3d& box) const override {
        return is_free(box.min()) && is_free(box.max());  // enough for these tests
    }

  private:
    StaticVector<Eigen::AlignedBox3d, kMaxBoxes> free_;
    StaticVector<Eigen::AlignedBox3d, 8> blocked_;
};

struct CorridorCase {
    Corridor corridor;
    traj::KinematicState start;
    traj::KinematicState end;
};

// Independent check of an optimizer's answer at 5x the validator's sampling density: inside the
// corridor, within the limits, and at the boundary states.
template <typename Trajectory, typename Config>
void expect_valid_answer(const Trajectory& out, const CorridorCase& c, const Config& config,
                         bool check_end_acceleration) {
    ASSERT_FALSE(out.empty());
    const double total = out.duration();
    for (double t = 0.0; t <= total; t += 0.002) {
        const traj::KinematicState s = out.state(t);
        bool inside = false;
        for (const auto& b : c.corridor) inside = inside || b.exteriorDistance(s.p) < 1e-5;
        ASSERT_TRUE(inside) << t;
        ASSERT_LE(s.v.norm(), config.max_speed + 0.01) << t;
        ASSERT_LE(s.a.norm(), config.max_accel + 0.01) << t;
    }
    EXPECT_LT((out.position(0.0) - c.start.p).norm(), 1e-6);
    EXPECT_LT((out.velocity(0.0) - c.start.v).norm(), 1e-6);
    EXPECT_LT((out.position(total) - c.end.p).norm(), 1e-6);
    EXPECT_LT((out.velocity(total) - c.end.v).norm(), 1e-6);
    if (check_end_acceleration) {
        EXPECT_LT((out.acceleration(total) - c.end.a).norm(), 1e-6);
    }
}

inline Eigen::AlignedBox3d box_around(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& grow) {
    Eigen::AlignedBox3d box(a.cwiseMin(b), a.cwiseMax(b));
    box.min() -= grow;
    box.max() += grow;
    return box;
}

// A random polyline of `segments` segments (0.5-2.5 m, turns up to ~70 deg, mostly horizontal),
// one box per segment grown by 0.25-1 m per side and capped near 3 m; start moving along the
// first segment at 1-3 m/s, end moving along the last at 0-2 m/s.
inline CorridorCase random_corridor(Rng& rng, std::size_t segments) {
    CorridorCase c;
    Eigen::Vector3d point(0.0, 0.0, 1.5);
    double heading = rng.uniform(-3.14159, 3.14159);
    Eigen::Vector3d first_dir = Eigen::Vector3d::UnitX();
    Eigen::Vector3d last_dir = Eigen::Vector3d::UnitX();
    for (std::size_t i = 0; i < segments; ++i) {
        heading += rng.uniform(-1.2, 1.2);
        const double climb = rng.uniform(-0.3, 0.3);
        const Eigen::Vector3d dir =
            Eigen::Vector3d(std::cos(heading), std::sin(heading), climb).normalized();
        const Eigen::Vector3d next = point + rng.uniform(0.5, 2.5) * dir;
        Eigen::Vector3d grow(rng.uniform(0.25, 1.0), rng.uniform(0.25, 1.0),
                             rng.uniform(0.25, 0.6));
        for (int d = 0; d < 3; ++d) {  // sides of at most ~3 m
            const double extent = std::abs(next(d) - point(d));
            grow(d) = std::min(grow(d), std::max(0.25, 0.5 * (3.0 - extent)));
        }
        const Eigen::AlignedBox3d box = box_around(point, next, grow);
        (void)c.corridor.push_back(box);
        if (i == 0) first_dir = dir;
        last_dir = dir;
        if (i == 0) c.start.p = point;
        point = next;
    }
    c.end.p = point;
    c.start.v = rng.uniform(1.0, 3.0) * first_dir;
    c.end.v = rng.uniform(0.0, 2.0) * last_dir;
    return c;
}

// Boxes along x then along y (an L), each `width` wide; start and end at rest.
inline CorridorCase l_corridor(double leg = 4.0, double width = 1.0) {
    CorridorCase c;
    const double h = 0.5 * width;
    (void)c.corridor.push_back(Eigen::AlignedBox3d(Eigen::Vector3d(-h, -h, 1.0 - h),
                                                   Eigen::Vector3d(leg + h, h, 1.0 + h)));
    (void)c.corridor.push_back(Eigen::AlignedBox3d(Eigen::Vector3d(leg - h, -h, 1.0 - h),
                                                   Eigen::Vector3d(leg + h, leg + h, 1.0 + h)));
    c.start.p = Eigen::Vector3d(0.0, 0.0, 1.0);
    c.end.p = Eigen::Vector3d(leg, leg, 1.0);
    return c;
}

// `turns` + 1 boxes alternating along x and y (a staircase), start and end at rest.
inline CorridorCase zigzag_corridor(std::size_t turns, double leg = 2.0, double width = 0.8) {
    CorridorCase c;
    const double h = 0.5 * width;
    Eigen::Vector3d p(0.0, 0.0, 1.0);
    c.start.p = p;
    for (std::size_t i = 0; i <= turns; ++i) {
        const Eigen::Vector3d next =
            p + (i % 2 == 0 ? Eigen::Vector3d(leg, 0.0, 0.0) : Eigen::Vector3d(0.0, leg, 0.0));
        (void)c.corridor.push_back(box_around(p, next, Eigen::Vector3d::Constant(h)));
        p = next;
    }
    c.end.p = p;
    return c;
}

}  // namespace kestrel::backend::test
