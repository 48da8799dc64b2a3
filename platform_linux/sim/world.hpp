// Seeded random obstacle worlds for tests, benchmarks and (later) the simulator: the paper's
// benchmark world is 20 x 20 x 3 m with 140 cylinders and boxes (radius 0.2-0.5 m, height
// 1.5-3 m) standing on the ground. A minimum gap between obstacles keeps it traversable.
//
// The world is also an analytic map::OccupancyQuery: obstacles are inflated by the vehicle
// radius R exactly (the Minkowski sum with a sphere: rounded edges and corners, like the
// map's spherical inflation), the ground and the ceiling bound z to [R, ceiling - R], and
// nothing outside the arena is free. is_box_free is exact for these shapes; both queries look
// only at the obstacles of a coarse 2-D bucket grid.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "map/occupancy_query.hpp"

namespace kestrel::sim {

enum class ObstacleShape : std::uint8_t { kCylinder, kBox };

struct Obstacle {
    ObstacleShape shape = ObstacleShape::kCylinder;
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    double radius = 0.3;  // cylinder radius, or half the side of a square box
    double height = 2.0;  // from the ground (z = 0) up
};

// A segment no obstacle may come nearer than `clearance` to (e.g. a target's path).
struct KeepOut {
    Eigen::Vector2d a = Eigen::Vector2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    double clearance = 0.5;
};

struct WorldConfig {
    double size_x = 20.0;  // arena [-size_x/2, size_x/2] x [-size_y/2, size_y/2]
    double size_y = 20.0;
    double ceiling = 3.0;  // z in [0, ceiling]
    int obstacle_count = 140;
    double radius_min = 0.2;
    double radius_max = 0.5;
    double height_min = 1.5;
    double height_max = 3.0;
    double min_gap = 0.8;       // free distance between any two obstacles, m
    double box_fraction = 0.5;  // share of boxes among obstacles
    int max_tries = 200000;     // placement attempts before giving up (~140 fit at 0.8 m)
    Eigen::Vector2d start = Eigen::Vector2d::Zero();
    double start_clear_radius = 1.5;  // no obstacle nearer the start than this
    double resolution = 0.1;          // reported as the map resolution
    double inflation = 0.3;           // vehicle radius
    double bucket_size = 1.0;         // query grid cell, m
};

class World final : public map::OccupancyQuery {
  public:
    // Places up to config.obstacle_count obstacles in at most config.max_tries attempts.
    static World generate(const WorldConfig& config, std::uint64_t seed,
                          const std::vector<KeepOut>& keep_out = {});
    // A hand-made world (tests).
    World(const WorldConfig& config, std::vector<Obstacle> obstacles);

    const WorldConfig& config() const { return config_; }
    const std::vector<Obstacle>& obstacles() const { return obstacles_; }
    int placed() const { return static_cast<int>(obstacles_.size()); }
    int tries_used() const { return tries_used_; }

    double resolution() const override { return config_.resolution; }
    Eigen::AlignedBox3d bounds() const override;
    bool is_free(const Eigen::Vector3d& p) const override;
    bool is_box_free(const Eigen::AlignedBox3d& box) const override;

    // Horizontal distance from p to the nearest (uninflated) obstacle surface; large if none.
    double distance_2d(const Eigen::Vector2d& p) const;

  private:
    void build_buckets();
    int bucket_x(double x) const;
    int bucket_y(double y) const;

    WorldConfig config_;
    std::vector<Obstacle> obstacles_;
    int tries_used_ = 0;
    int buckets_x_ = 0;
    int buckets_y_ = 0;
    std::vector<std::uint32_t> bucket_start_;  // CSR: bucket b holds entries [start[b], start[b+1])
    std::vector<std::uint32_t> bucket_items_;
};

// 2-D distance between two obstacles' footprints (negative when they overlap).
double obstacle_gap(const Obstacle& a, const Obstacle& b);

}  // namespace kestrel::sim
