#include "platform_linux/sim/collision.hpp"

#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/constants.hpp"

namespace kestrel::sim {

namespace {

using kestrel::math::kInf;

// A convex shape for libccd: what support() needs, plus the support-call counter of the pair.
struct CcdShape {
    enum class Kind : std::uint8_t { kCapsule, kCylinder, kBox };  // a sphere is a capsule a == b
    Kind kind = Kind::kCapsule;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();  // capsule ends; cylinder/box centre in a
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box half extents; cylinder: z in half.z
    double radius = 0.0;
    unsigned long* support_calls = nullptr;
};

void support(const void* object, const ccd_vec3_t* direction, ccd_vec3_t* out) {
    const CcdShape& s = *static_cast<const CcdShape*>(object);
    const Eigen::Vector3d d(direction->v[0], direction->v[1], direction->v[2]);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    switch (s.kind) {
        case CcdShape::Kind::kCapsule: {
            p = d.dot(s.a) >= d.dot(s.b) ? s.a : s.b;
            const double n = d.norm();
            if (n > 0.0) p += s.radius / n * d;
            if (s.support_calls != nullptr) ++*s.support_calls;
            break;
        }
        case CcdShape::Kind::kCylinder: {
            const double n = std::hypot(d.x(), d.y());
            p = s.a;
            if (n > 0.0) p.head<2>() += s.radius / n * d.head<2>();
            p.z() += d.z() >= 0.0 ? s.half.z() : -s.half.z();
            break;
        }
        case CcdShape::Kind::kBox:
            for (int i = 0; i < 3; ++i) p[i] = s.a[i] + (d[i] >= 0.0 ? s.half[i] : -s.half[i]);
            break;
    }
    out->v[0] = p.x();
    out->v[1] = p.y();
    out->v[2] = p.z();
}

CcdShape obstacle_shape(const Obstacle& o) {
    CcdShape s;
    s.a = Eigen::Vector3d(o.center.x(), o.center.y(), 0.5 * (o.z_min + o.z_max));
    s.half.z() = 0.5 * (o.z_max - o.z_min);
    if (o.shape == ObstacleShape::kCylinder) {
        s.kind = CcdShape::Kind::kCylinder;
        s.radius = o.radius;
    } else {
        s.kind = CcdShape::Kind::kBox;
        s.half.head<2>() = o.half_size;
    }
    return s;
}

Eigen::AlignedBox3d obstacle_box(const Obstacle& o) {
    const Eigen::Vector2d h = footprint_half_extent(o);
    return Eigen::AlignedBox3d(
        Eigen::Vector3d(o.center.x() - h.x(), o.center.y() - h.y(), o.z_min),
        Eigen::Vector3d(o.center.x() + h.x(), o.center.y() + h.y(), o.z_max));
}

ContactResult gjk(CcdShape probe, const Obstacle& o, const CollisionConfig& config) {
    unsigned long calls = 0;
    probe.support_calls = &calls;
    const CcdShape other = obstacle_shape(o);
    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = support;
    ccd.support2 = support;
    ccd.max_iterations = config.max_iterations;
    const bool hit = ccdGJKIntersect(&probe, &other, &ccd) != 0;
    if (hit) return ContactResult::kIntersecting;
    // One support call before the loop, one per iteration: all used means the cap was reached
    // (or separation was proven in the very last one: counted as a contact to stay safe).
    return calls >= config.max_iterations + 1 ? ContactResult::kIterationCap
                                              : ContactResult::kSeparate;
}

// Interval of t where origin + t dir is within [lo, hi] along one axis; false if never.
bool slab(double origin, double dir, double lo, double hi, double* t0, double* t1) {
    if (dir == 0.0) {
        if (origin < lo || origin > hi) return false;
        *t0 = -kInf;
        *t1 = kInf;
        return true;
    }
    double a = (lo - origin) / dir, b = (hi - origin) / dir;
    if (a > b) std::swap(a, b);
    *t0 = a;
    *t1 = b;
    return true;
}

// Turns the interval [enter, leave] where the ray is inside a solid into a hit in [t_min, t_max]
// (a ray starting inside hits at t_min).
bool interval_hit(double enter, double leave, double t_min, double t_max, double* t_hit) {
    if (enter > leave || leave < t_min || enter > t_max) return false;
    *t_hit = std::max(enter, t_min);
    return true;
}

}  // namespace

const char* to_string(ContactResult result) {
    switch (result) {
        case ContactResult::kSeparate:
            return "separate";
        case ContactResult::kIntersecting:
            return "intersecting";
        case ContactResult::kIterationCap:
            return "iteration_cap";
    }
    return "unknown";
}

ContactResult sphere_obstacle_contact(const Obstacle& o, const Eigen::Vector3d& center,
                                      double radius, const CollisionConfig& config) {
    return capsule_obstacle_contact(o, center, center, radius, config);
}

ContactResult capsule_obstacle_contact(const Obstacle& o, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, double radius,
                                       const CollisionConfig& config) {
    CcdShape probe;
    probe.a = a;
    probe.b = b;
    probe.radius = radius;
    return gjk(probe, o, config);
}

double point_obstacle_distance(const Obstacle& o, const Eigen::Vector3d& p) {
    const double dz = std::max(o.z_min - p.z(), p.z() - o.z_max);
    double dxy = 0.0;  // signed distance in the footprint plane
    if (o.shape == ObstacleShape::kCylinder) {
        dxy = (p.head<2>() - o.center).norm() - o.radius;
    } else {
        const Eigen::Vector2d q = (p.head<2>() - o.center).cwiseAbs() - o.half_size;
        const Eigen::Vector2d outside = q.cwiseMax(0.0);
        dxy = outside.squaredNorm() > 0.0 ? outside.norm() : std::max(q.x(), q.y());
    }
    if (dxy <= 0.0 && dz <= 0.0) return std::max(dxy, dz);  // inside: the shallower face
    return std::hypot(std::max(dxy, 0.0), std::max(dz, 0.0));
}

double point_arena_distance(const WorldConfig& config, const Eigen::Vector3d& p) {
    return std::min((p - config.bounds_min).minCoeff(), (config.bounds_max - p).minCoeff());
}

bool ray_cylinder_hit(const Eigen::Vector2d& center, double radius, double z_min, double z_max,
                      const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                      double t_max, double* t_hit) {
    double z0 = 0.0, z1 = 0.0;
    if (!slab(origin.z(), dir.z(), z_min, z_max, &z0, &z1)) return false;
    const Eigen::Vector2d m = origin.head<2>() - center;
    const Eigen::Vector2d d = dir.head<2>();
    const double a = d.squaredNorm();
    const double c = m.squaredNorm() - radius * radius;
    double r0 = -kInf, r1 = kInf;
    if (a > 0.0) {
        const double half_b = m.dot(d);
        const double disc = half_b * half_b - a * c;
        if (disc < 0.0) return false;
        const double root = std::sqrt(disc);
        r0 = (-half_b - root) / a;
        r1 = (-half_b + root) / a;
    } else if (c > 0.0) {
        return false;  // vertical ray outside the circle
    }
    return interval_hit(std::max(z0, r0), std::min(z1, r1), t_min, t_max, t_hit);
}

bool ray_obstacle_hit(const Obstacle& o, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                      double t_min, double t_max, double* t_hit) {
    if (o.shape == ObstacleShape::kCylinder) {
        return ray_cylinder_hit(o.center, o.radius, o.z_min, o.z_max, origin, dir, t_min, t_max,
                                t_hit);
    }
    const Eigen::AlignedBox3d box = obstacle_box(o);
    double enter = -kInf, leave = kInf;
    for (int i = 0; i < 3; ++i) {
        double t0 = 0.0, t1 = 0.0;
        if (!slab(origin[i], dir[i], box.min()[i], box.max()[i], &t0, &t1)) return false;
        enter = std::max(enter, t0);
        leave = std::min(leave, t1);
    }
    return interval_hit(enter, leave, t_min, t_max, t_hit);
}

CollisionChecker::CollisionChecker(const World& world, CollisionConfig config)
    : world_(world), config_(config), marks_(world.obstacles().size(), 0) {
    const WorldConfig& c = world.config();
    config_.cell_size = std::max(config_.cell_size, 0.05);
    const Eigen::Vector3d size = c.bounds_max - c.bounds_min;
    cells_x_ = std::max(1, static_cast<int>(std::ceil(size.x() / config_.cell_size)));
    cells_y_ = std::max(1, static_cast<int>(std::ceil(size.y() / config_.cell_size)));
    std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(cells_x_ * cells_y_));
    for (std::size_t k = 0; k < world.obstacles().size(); ++k) {
        const Obstacle& o = world.obstacles()[k];
        Entry e;
        e.box = obstacle_box(o);
        e.center = o.center;
        e.radius = o.radius;
        e.cylinder = o.shape == ObstacleShape::kCylinder;
        entries_.push_back(e);
        const auto index = static_cast<std::uint32_t>(k);
        if (e.box.min().x() < c.bounds_min.x() || e.box.min().y() < c.bounds_min.y() ||
            e.box.max().x() > c.bounds_max.x() || e.box.max().y() > c.bounds_max.y()) {
            outside_.push_back(index);
        }
        const double m = config_.cell_margin;
        for (int y = cell_y(e.box.min().y() - m); y <= cell_y(e.box.max().y() + m); ++y) {
            for (int x = cell_x(e.box.min().x() - m); x <= cell_x(e.box.max().x() + m); ++x) {
                lists[static_cast<std::size_t>(y * cells_x_ + x)].push_back(index);
            }
        }
    }
    cell_start_.assign(lists.size() + 1, 0);
    for (std::size_t b = 0; b < lists.size(); ++b) {
        cell_start_[b] = static_cast<std::uint32_t>(cell_items_.size());
        cell_items_.insert(cell_items_.end(), lists[b].begin(), lists[b].end());
    }
    cell_start_[lists.size()] = static_cast<std::uint32_t>(cell_items_.size());
}

int CollisionChecker::cell_x(double x) const {
    const double i = std::floor((x - world_.config().bounds_min.x()) / config_.cell_size);
    return static_cast<int>(std::clamp(i, 0.0, static_cast<double>(cells_x_ - 1)));
}

int CollisionChecker::cell_y(double y) const {
    const double i = std::floor((y - world_.config().bounds_min.y()) / config_.cell_size);
    return static_cast<int>(std::clamp(i, 0.0, static_cast<double>(cells_y_ - 1)));
}

void CollisionChecker::new_query() const {
    if (++query_ == 0) {  // wrapped: forget all marks
        std::fill(marks_.begin(), marks_.end(), 0u);
        query_ = 1;
    }
}

bool CollisionChecker::test_once(std::uint32_t index) const {
    if (marks_[index] == query_) return false;
    marks_[index] = query_;
    return true;
}

template <typename Visit>
bool CollisionChecker::walk_cells(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                  double t0, double t1, Visit&& visit) const {
    const WorldConfig& c = world_.config();
    for (int i = 0; i < 2; ++i) {  // clip to the arena's x-y
        double a = 0.0, b = 0.0;
        if (!slab(origin[i], dir[i], c.bounds_min[i], c.bounds_max[i], &a, &b)) return true;
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
    }
    if (!(t0 <= t1)) return true;
    const double size = config_.cell_size;
    int ix = cell_x(origin.x() + t0 * dir.x()), iy = cell_y(origin.y() + t0 * dir.y());
    const int step_x = dir.x() > 0.0 ? 1 : -1, step_y = dir.y() > 0.0 ? 1 : -1;
    const auto next_boundary = [&](int i, int cell, int step) {
        if (dir[i] == 0.0) return kInf;
        const double edge = c.bounds_min[i] + (step > 0 ? cell + 1 : cell) * size;
        return (edge - origin[i]) / dir[i];
    };
    double next_x = next_boundary(0, ix, step_x), next_y = next_boundary(1, iy, step_y);
    const double delta_x = dir.x() == 0.0 ? kInf : size / std::fabs(dir.x());
    const double delta_y = dir.y() == 0.0 ? kInf : size / std::fabs(dir.y());
    while (true) {
        const double exit = std::min({next_x, next_y, t1});
        if (!visit(cell_begin(ix, iy), cell_end(ix, iy), exit)) return false;
        if (exit >= t1) return true;
        if (next_x < next_y) {
            ix += step_x;
            next_x += delta_x;
        } else {
            iy += step_y;
            next_y += delta_y;
        }
        if (ix < 0 || iy < 0 || ix >= cells_x_ || iy >= cells_y_) return true;
    }
}

template <typename Visit>
bool CollisionChecker::for_cells_in(const Eigen::AlignedBox3d& reach, Visit&& visit) const {
    const int x0 = cell_x(reach.min().x()), x1 = cell_x(reach.max().x());
    const int y0 = cell_y(reach.min().y()), y1 = cell_y(reach.max().y());
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            for (const std::uint32_t* k = cell_begin(x, y); k != cell_end(x, y); ++k) {
                if (!visit(*k)) return false;
            }
        }
    }
    return true;
}

bool CollisionChecker::sphere_leaves_arena(const Eigen::Vector3d& center, double radius) const {
    return !(arena_clearance(center) >= radius);  // NaN counts as leaving
}

bool CollisionChecker::sphere_hits_obstacle(const Eigen::Vector3d& center, double radius) const {
    new_query();
    const std::vector<Obstacle>& obstacles = world_.obstacles();
    const Eigen::AlignedBox3d reach(center.array() - radius, center.array() + radius);
    const auto separate = [&](std::uint32_t k) {
        if (!test_once(k) || !reach.intersects(entries_[k].box)) return true;
        ++counters_.gjk_calls;
        const ContactResult r = sphere_obstacle_contact(obstacles[k], center, radius, config_);
        if (r == ContactResult::kIterationCap) ++counters_.iteration_caps;
        return !is_contact(r);
    };
    for (const std::uint32_t k : outside_) {
        if (!separate(k)) return true;
    }
    return !for_cells_in(reach, separate);
}

bool CollisionChecker::line_of_sight_blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                             double radius) const {
    new_query();
    const std::vector<Obstacle>& obstacles = world_.obstacles();
    Eigen::AlignedBox3d reach(a.cwiseMin(b), a.cwiseMax(b));
    reach.min().array() -= radius;
    reach.max().array() += radius;
    const auto separate = [&](std::uint32_t k) {
        if (!test_once(k) || !reach.intersects(entries_[k].box)) return true;
        ++counters_.gjk_calls;
        const ContactResult r = capsule_obstacle_contact(obstacles[k], a, b, radius, config_);
        if (r == ContactResult::kIterationCap) ++counters_.iteration_caps;
        return !is_contact(r);
    };
    for (const std::uint32_t k : outside_) {
        if (!separate(k)) return true;
    }
    // The margin does not cover so wide a capsule: test every cell it spans.
    if (radius > config_.cell_margin) return !for_cells_in(reach, separate);
    // Cells list footprints grown by the margin, so the cells the axis crosses hold every
    // obstacle a capsule this thin can touch.
    return !walk_cells(a, b - a, 0.0, 1.0,
                       [&](const std::uint32_t* k, const std::uint32_t* end, double) {
                           for (; k != end; ++k) {
                               if (!separate(*k)) return false;
                           }
                           return true;
                       });
}

double CollisionChecker::obstacle_clearance(const Eigen::Vector3d& p) const {
    const std::vector<Obstacle>& obstacles = world_.obstacles();
    double best = 1.0e9;
    for (const std::uint32_t k : outside_) {
        best = std::min(best, point_obstacle_distance(obstacles[k], p));
    }
    const WorldConfig& c = world_.config();
    if (!(p.x() >= c.bounds_min.x() && p.x() <= c.bounds_max.x() && p.y() >= c.bounds_min.y() &&
          p.y() <= c.bounds_max.y())) {
        for (const Obstacle& o : obstacles) best = std::min(best, point_obstacle_distance(o, p));
        return best;
    }
    // Rings of cells around p's cell: an obstacle not met in rings 0..k-1 lies wholly outside
    // them, at least k - 1 cells away.
    const int cx = cell_x(p.x()), cy = cell_y(p.y());
    const int rings = std::max(cells_x_, cells_y_);
    for (int k = 0; k <= rings && best > (k - 1) * config_.cell_size; ++k) {
        for (int y = cy - k; y <= cy + k; ++y) {
            if (y < 0 || y >= cells_y_) continue;
            const bool edge_row = y == cy - k || y == cy + k;
            for (int x = cx - k; x <= cx + k; x += edge_row ? 1 : 2 * k) {
                if (x >= 0 && x < cells_x_) {
                    for (const std::uint32_t* i = cell_begin(x, y); i != cell_end(x, y); ++i) {
                        best = std::min(best, point_obstacle_distance(obstacles[*i], p));
                    }
                }
                if (k == 0) break;
            }
        }
    }
    return best;
}

double CollisionChecker::clearance(const Eigen::Vector3d& p) const {
    return std::min(obstacle_clearance(p), arena_clearance(p));
}

bool CollisionChecker::cast_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                double t_min, double t_max, double* t_hit) const {
    new_query();
    const Eigen::Vector3d inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());  // +-inf on 0
    double best = kInf;
    const auto test = [&](std::uint32_t k) {
        if (!test_once(k)) return;
        const Entry& e = entries_[k];
        // Slabs of the obstacle's box; exact for boxes, a bound for cylinders.
        double enter = t_min, leave = std::min(t_max, best);
        for (int i = 0; i < 3; ++i) {
            double a = (e.box.min()[i] - origin[i]) * inv[i];
            double b = (e.box.max()[i] - origin[i]) * inv[i];
            if (std::isnan(a) || std::isnan(b)) {  // parallel to the slab, on its boundary
                if (origin[i] < e.box.min()[i] || origin[i] > e.box.max()[i]) return;
                continue;
            }
            if (a > b) std::swap(a, b);
            enter = std::max(enter, a);
            leave = std::min(leave, b);
            if (enter > leave) return;
        }
        if (!e.cylinder) {
            best = enter;
            return;
        }
        double t = 0.0;
        if (ray_cylinder_hit(e.center, e.radius, e.box.min().z(), e.box.max().z(), origin, dir,
                             enter, leave, &t)) {
            best = t;
        }
    };
    for (const std::uint32_t k : outside_) test(k);
    walk_cells(origin, dir, t_min, t_max,
               [&](const std::uint32_t* k, const std::uint32_t* end, double t_exit) {
                   for (; k != end; ++k) test(*k);
                   return best > t_exit;  // nothing nearer can be in a later cell
               });
    if (best == kInf) return false;
    *t_hit = best;
    return true;
}

}  // namespace kestrel::sim
