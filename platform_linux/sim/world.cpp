#include "platform_linux/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "base/rng.hpp"

namespace kestrel::sim {

namespace {

// Distance from p to the square |x - c| <= h (0 inside).
double point_square_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& c, double h) {
    const double dx = std::max(std::fabs(p.x() - c.x()) - h, 0.0);
    const double dy = std::max(std::fabs(p.y() - c.y()) - h, 0.0);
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
    return point_square_distance(p, o.center, o.radius);
}

}  // namespace

double obstacle_gap(const Obstacle& a, const Obstacle& b) {
    if (a.shape == ObstacleShape::kCylinder && b.shape == ObstacleShape::kCylinder) {
        return (a.center - b.center).norm() - a.radius - b.radius;
    }
    if (a.shape == ObstacleShape::kBox && b.shape == ObstacleShape::kBox) {
        const Eigen::Vector2d d = (a.center - b.center).cwiseAbs().array() - (a.radius + b.radius);
        const double dx = std::max(d.x(), 0.0), dy = std::max(d.y(), 0.0);
        if (dx == 0.0 && dy == 0.0) return std::max(d.x(), d.y());
        return std::hypot(dx, dy);
    }
    const Obstacle& circle = a.shape == ObstacleShape::kCylinder ? a : b;
    const Obstacle& square = a.shape == ObstacleShape::kCylinder ? b : a;
    return point_square_distance(circle.center, square.center, square.radius) - circle.radius;
}

World World::generate(const WorldConfig& config, std::uint64_t seed,
                      const std::vector<KeepOut>& keep_out) {
    Rng rng(seed);
    std::vector<Obstacle> placed;
    int tries = 0;
    const double hx = 0.5 * config.size_x, hy = 0.5 * config.size_y;
    while (static_cast<int>(placed.size()) < config.obstacle_count && tries < config.max_tries) {
        ++tries;
        Obstacle o;
        o.shape =
            rng.uniform01() < config.box_fraction ? ObstacleShape::kBox : ObstacleShape::kCylinder;
        o.radius = rng.uniform(config.radius_min, config.radius_max);
        o.height = rng.uniform(config.height_min, config.height_max);
        o.center = Eigen::Vector2d(rng.uniform(-hx + o.radius, hx - o.radius),
                                   rng.uniform(-hy + o.radius, hy - o.radius));
        // Keep-outs and the start clearance use the bounding circle (r sqrt 2 for boxes).
        const double bound = o.shape == ObstacleShape::kBox ? o.radius * std::sqrt(2.0) : o.radius;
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
    const int i = static_cast<int>(std::floor((x + 0.5 * config_.size_x) / config_.bucket_size));
    return std::clamp(i, 0, buckets_x_ - 1);
}

int World::bucket_y(double y) const {
    const int i = static_cast<int>(std::floor((y + 0.5 * config_.size_y) / config_.bucket_size));
    return std::clamp(i, 0, buckets_y_ - 1);
}

void World::build_buckets() {
    buckets_x_ = std::max(1, static_cast<int>(std::ceil(config_.size_x / config_.bucket_size)));
    buckets_y_ = std::max(1, static_cast<int>(std::ceil(config_.size_y / config_.bucket_size)));
    const std::size_t count = static_cast<std::size_t>(buckets_x_) * buckets_y_;
    std::vector<std::vector<std::uint32_t>> lists(count);
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
        const Obstacle& o = obstacles_[k];
        const double reach = o.radius + config_.inflation;
        for (int y = bucket_y(o.center.y() - reach); y <= bucket_y(o.center.y() + reach); ++y) {
            for (int x = bucket_x(o.center.x() - reach); x <= bucket_x(o.center.x() + reach); ++x) {
                lists[static_cast<std::size_t>(y) * buckets_x_ + x].push_back(
                    static_cast<std::uint32_t>(k));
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
    return Eigen::AlignedBox3d(
        Eigen::Vector3d(-0.5 * config_.size_x, -0.5 * config_.size_y, 0.0),
        Eigen::Vector3d(0.5 * config_.size_x, 0.5 * config_.size_y, config_.ceiling));
}

bool World::is_free(const Eigen::Vector3d& p) const {
    return is_box_free(Eigen::AlignedBox3d(p, p));
}

bool World::is_box_free(const Eigen::AlignedBox3d& box) const {
    const double inflation = config_.inflation;
    const Eigen::Vector3d& lo = box.min();
    const Eigen::Vector3d& hi = box.max();
    const double hx = 0.5 * config_.size_x, hy = 0.5 * config_.size_y;
    if (!(lo.z() >= inflation && hi.z() <= config_.ceiling - inflation && lo.x() >= -hx &&
          hi.x() <= hx && lo.y() >= -hy && hi.y() <= hy && (lo.array() <= hi.array()).all())) {
        return false;  // also rejects NaN
    }
    const int x0 = bucket_x(lo.x()), x1 = bucket_x(hi.x());
    const int y0 = bucket_y(lo.y()), y1 = bucket_y(hi.y());
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            const std::size_t b = static_cast<std::size_t>(y) * buckets_x_ + x;
            for (std::uint32_t k = bucket_start_[b]; k < bucket_start_[b + 1]; ++k) {
                const Obstacle& o = obstacles_[bucket_items_[k]];
                // Exact clearance: the obstacle grown by a sphere of the vehicle's radius
                // (rounded edges and corners), as the map's spherical inflation does.
                const double gz = std::max(lo.z() - o.height, 0.0);
                if (gz > inflation) continue;
                // Per-axis distance from the obstacle's centre to the box footprint.
                const double dx = std::max({lo.x() - o.center.x(), o.center.x() - hi.x(), 0.0});
                const double dy = std::max({lo.y() - o.center.y(), o.center.y() - hi.y(), 0.0});
                double horizontal_sq = 0.0;
                if (o.shape == ObstacleShape::kCylinder) {
                    const double gap = std::max(std::sqrt(dx * dx + dy * dy) - o.radius, 0.0);
                    horizontal_sq = gap * gap;
                } else {
                    const double gx = std::max(dx - o.radius, 0.0);
                    const double gy = std::max(dy - o.radius, 0.0);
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
