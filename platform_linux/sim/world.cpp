#include "platform_linux/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "base/rng.hpp"

namespace kestrel::sim {

namespace {

// Distance from p to the rectangle |x - c| <= h (0 inside).
double point_rect_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& c,
                           const Eigen::Vector2d& h) {
    const double dx = std::max(std::fabs(p.x() - c.x()) - h.x(), 0.0);
    const double dy = std::max(std::fabs(p.y() - c.y()) - h.y(), 0.0);
    return std::hypot(dx, dy);
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a + t * ab - p).norm();
}

double point_obstacle_distance(const Eigen::Vector2d& p, const Obstacle& o) {
    if (o.shape == ObstacleShape::kCylinder) return (p - o.center).norm() - o.radius;
    return point_rect_distance(p, o.center, o.half_size);
}

// Radius of the circle around the centre that holds the footprint.
double bounding_radius(const Obstacle& o) {
    return o.shape == ObstacleShape::kBox ? o.half_size.norm() : o.radius;
}

}  // namespace

Eigen::Vector2d footprint_half_extent(const Obstacle& o) {
    return o.shape == ObstacleShape::kBox ? o.half_size : Eigen::Vector2d::Constant(o.radius);
}

double obstacle_gap(const Obstacle& a, const Obstacle& b) {
    if (a.shape == ObstacleShape::kCylinder && b.shape == ObstacleShape::kCylinder) {
        return (a.center - b.center).norm() - a.radius - b.radius;
    }
    if (a.shape == ObstacleShape::kBox && b.shape == ObstacleShape::kBox) {
        const Eigen::Vector2d d = (a.center - b.center).cwiseAbs() - (a.half_size + b.half_size);
        const double dx = std::max(d.x(), 0.0), dy = std::max(d.y(), 0.0);
        if (dx == 0.0 && dy == 0.0) return std::max(d.x(), d.y());
        return std::hypot(dx, dy);
    }
    const Obstacle& circle = a.shape == ObstacleShape::kCylinder ? a : b;
    const Obstacle& rect = a.shape == ObstacleShape::kCylinder ? b : a;
    return point_rect_distance(circle.center, rect.center, rect.half_size) - circle.radius;
}

World World::generate(const WorldConfig& config, std::uint64_t seed,
                      const std::vector<KeepOut>& keep_out) {
    Rng rng(seed);
    std::vector<Obstacle> placed;
    int tries = 0;
    const Eigen::Vector3d& lo = config.bounds_min;
    const Eigen::Vector3d& hi = config.bounds_max;
    while (static_cast<int>(placed.size()) < config.obstacle_count && tries < config.max_tries) {
        ++tries;
        Obstacle o;
        o.shape =
            rng.uniform01() < config.box_fraction ? ObstacleShape::kBox : ObstacleShape::kCylinder;
        const double r = rng.uniform(config.radius_min, config.radius_max);
        if (o.shape == ObstacleShape::kBox) {
            o.half_size = Eigen::Vector2d::Constant(r);
        } else {
            o.radius = r;
        }
        // Standing on the ground.
        o.z_min = lo.z();
        o.z_max = lo.z() + rng.uniform(config.height_min, config.height_max);
        o.center = Eigen::Vector2d(rng.uniform(lo.x() + r, hi.x() - r),
                                   rng.uniform(lo.y() + r, hi.y() - r));
        // Keep-outs and the start clearance use the bounding circle (r sqrt 2 for boxes).
        const double bound = bounding_radius(o);
        bool ok = (o.center - config.start).norm() - bound >= config.start_clear_radius;
        for (std::size_t i = 0; ok && i < keep_out.size(); ++i) {
            ok = point_segment_distance(o.center, keep_out[i].a, keep_out[i].b) - bound >=
                 keep_out[i].clearance;
        }
        for (std::size_t i = 0; ok && i < placed.size(); ++i) {
            ok = obstacle_gap(o, placed[i]) >= config.min_gap;
        }
        if (ok) placed.push_back(o);
    }
    World world(config, std::move(placed));
    world.tries_used_ = tries;
    return world;
}

World::World(const WorldConfig& config, std::vector<Obstacle> obstacles)
    : config_(config), obstacles_(std::move(obstacles)) {
    build_buckets();
}

int World::bucket_x(double x) const {
    const double i = std::floor((x - config_.bounds_min.x()) / config_.bucket_size);
    return static_cast<int>(std::clamp(i, 0.0, static_cast<double>(buckets_x_ - 1)));
}

int World::bucket_y(double y) const {
    const double i = std::floor((y - config_.bounds_min.y()) / config_.bucket_size);
    return static_cast<int>(std::clamp(i, 0.0, static_cast<double>(buckets_y_ - 1)));
}

namespace {
constexpr double kMaxBucketsPerAxis = 4096.0;
}  // namespace

void World::build_buckets() {
    const Eigen::Vector3d size = config_.bounds_max - config_.bounds_min;
    // At most kMaxBucketsPerAxis per axis (absurd bounds, a fuzzed scenario, must not overflow
    // the cast or the memory): points beyond the last bucket clamp into it, so queries stay
    // correct, only slower there.
    const auto buckets_along = [&](double extent) {
        const double n = std::ceil(extent / config_.bucket_size);
        if (!(n >= 1.0)) return 1;  // also NaN
        return static_cast<int>(std::min(n, kMaxBucketsPerAxis));
    };
    buckets_x_ = buckets_along(size.x());
    buckets_y_ = buckets_along(size.y());
    const std::size_t count = static_cast<std::size_t>(buckets_x_) * buckets_y_;
    std::vector<std::vector<std::uint32_t>> lists(count);
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
        const Obstacle& o = obstacles_[k];
        const Eigen::Vector2d reach =
            footprint_half_extent(o) + Eigen::Vector2d::Constant(config_.inflation);
        for (int y = bucket_y(o.center.y() - reach.y()); y <= bucket_y(o.center.y() + reach.y());
             ++y) {
            for (int x = bucket_x(o.center.x() - reach.x());
                 x <= bucket_x(o.center.x() + reach.x()); ++x) {
                lists[bucket_index(x, y)].push_back(static_cast<std::uint32_t>(k));
            }
        }
    }
    bucket_start_.assign(count + 1, 0);
    bucket_items_.clear();
    for (std::size_t b = 0; b < count; ++b) {
        bucket_start_[b] = static_cast<std::uint32_t>(bucket_items_.size());
        bucket_items_.insert(bucket_items_.end(), lists[b].begin(), lists[b].end());
    }
    bucket_start_[count] = static_cast<std::uint32_t>(bucket_items_.size());
}

Eigen::AlignedBox3d World::bounds() const {
    return Eigen::AlignedBox3d(config_.bounds_min, config_.bounds_max);
}

bool World::is_free(const Eigen::Vector3d& p) const {
    return is_box_free(Eigen::AlignedBox3d(p, p));
}

bool World::is_box_free(const Eigen::AlignedBox3d& box) const {
    const double inflation = config_.inflation;
    const Eigen::Vector3d& lo = box.min();
    const Eigen::Vector3d& hi = box.max();
    const Eigen::Vector3d& arena_lo = config_.bounds_min;
    const Eigen::Vector3d& arena_hi = config_.bounds_max;
    if (!(lo.z() >= arena_lo.z() + inflation && hi.z() <= arena_hi.z() - inflation &&
          lo.x() >= arena_lo.x() && hi.x() <= arena_hi.x() && lo.y() >= arena_lo.y() &&
          hi.y() <= arena_hi.y() && (lo.array() <= hi.array()).all())) {
        return false;  // also rejects NaN
    }
    const int x0 = bucket_x(lo.x()), x1 = bucket_x(hi.x());
    const int y0 = bucket_y(lo.y()), y1 = bucket_y(hi.y());
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            for (const std::uint32_t* k = bucket_begin(x, y); k != bucket_end(x, y); ++k) {
                const Obstacle& o = obstacles_[*k];
                // Exact clearance: the obstacle grown by a sphere of the vehicle's radius
                // (rounded edges and corners), as the map's spherical inflation does.
                const double gz = std::max({lo.z() - o.z_max, o.z_min - hi.z(), 0.0});
                if (gz > inflation) continue;
                // Per-axis distance from the obstacle's centre to the box footprint.
                const double dx = std::max({lo.x() - o.center.x(), o.center.x() - hi.x(), 0.0});
                const double dy = std::max({lo.y() - o.center.y(), o.center.y() - hi.y(), 0.0});
                double horizontal_sq = 0.0;
                if (o.shape == ObstacleShape::kCylinder) {
                    const double gap = std::max(std::sqrt(dx * dx + dy * dy) - o.radius, 0.0);
                    horizontal_sq = gap * gap;
                } else {
                    const double gx = std::max(dx - o.half_size.x(), 0.0);
                    const double gy = std::max(dy - o.half_size.y(), 0.0);
                    horizontal_sq = gx * gx + gy * gy;
                }
                if (horizontal_sq + gz * gz <= inflation * inflation) return false;
            }
        }
    }
    return true;
}

double World::distance_2d(const Eigen::Vector2d& p) const {
    double best = 1.0e9;
    for (const Obstacle& o : obstacles_) best = std::min(best, point_obstacle_distance(p, o));
    return best;
}

}  // namespace kestrel::sim
