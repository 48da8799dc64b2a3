#include "platform_linux/sim/depth_raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/constants.hpp"

namespace kestrel::sim {

namespace {

using kestrel::math::kInf;
using kestrel::math::kPi;
constexpr double kTwoPi = 2.0 * kPi;
// Culling slack, far above the rounding of the quantities compared and far below anything a
// pixel resolves: azimuths (rad), horizontal distances (m), "the camera is at the footprint"
// (m), and how near the vertical a column's ray may come before azimuths stop meaning much
// (relative horizontal length).
constexpr double kAngleSlack = 1e-9;
constexpr double kDistanceSlack = 1e-9;
constexpr double kOnFootprint = 1e-6;
constexpr double kNearVertical = 1e-4;

// An angle in [-3 pi, 3 pi] (e.g. a difference of two in [-pi, pi]) into [-pi, pi].
double wrap_near(double a) {
    if (a > kPi) return a - kTwoPi;
    if (a < -kPi) return a + kTwoPi;
    return a;
}

// std::lround for 0 <= x < 2^52, inline: x - trunc(x) is exact, so halves round away from 0
// as lround does.
long round_non_negative(double x) {
    const auto whole = static_cast<long>(x);
    return x - static_cast<double>(whole) >= 0.5 ? whole + 1 : whole;
}

// The ground: the plane z = ground_z, seen from above only, within t_max.
bool ground_hit(const DepthRays& rays, const Eigen::Vector3d& dir, double t_max, double* t) {
    if (!(dir.z() < 0.0 && rays.origin.z() >= rays.ground_z)) return false;
    const double hit = (rays.ground_z - rays.origin.z()) / dir.z();
    if (!(hit <= t_max)) return false;
    *t = hit;
    return true;
}

// The obstacles' share of a ray: hits are searched in [0, t_cast] (t_cast < 0: none).
double obstacle_reach(const DepthRays& rays, const Eigen::Vector3d& dir, double t_max,
                      double ground_t) {
    double t_cast = std::min(t_max, ground_t);
    // Above the highest obstacle top and climbing, a ray meets no obstacle.
    if (dir.z() > 0.0) t_cast = std::min(t_cast, (rays.top_z - rays.origin.z()) / dir.z());
    return t_cast;
}

// Turns the nearest hit (optical depth; inf: none) into the reading and counts its kind.
std::uint16_t reading(const DepthRays& rays, double best, double range_per_depth,
                      std::uint64_t* kind, DepthRayCounts* counts) {
    ++counts->rays;
    if (!(best < kInf)) {
        ++counts->no_return;
        return rays.no_return_mm;
    }
    if (best * range_per_depth < rays.min_range_m) {
        ++counts->too_near;
        return 0;
    }
    ++*kind;
    const double mm = best * 1000.0;  // best >= 0: hits lie at t >= 0
    return static_cast<std::uint16_t>(mm >= 65535.0 ? 65535L : round_non_negative(mm));
}

}  // namespace

void render_depth_per_ray(const DepthRays& rays, const CollisionChecker& collision,
                          DepthRayCounts* counts, std::uint16_t* depth_mm) {
    const map::PinholeIntrinsics& k = rays.intrinsics;
    const int skip = rays.pixel_skip;
    for (int v = 0; v < rays.height; v += skip) {
        std::uint16_t* row = depth_mm + static_cast<std::ptrdiff_t>(v) * rays.width;
        const double b = (v - k.cy) / k.fy;
        for (int u = 0; u < rays.width; u += skip) {
            // Parametrized by optical depth: the point at t has z_camera = t.
            const Eigen::Vector3d ray_camera((u - k.cx) / k.fx, b, 1.0);
            const double range_per_depth = ray_camera.norm();
            const Eigen::Vector3d dir = rays.rotation * ray_camera;
            const double t_max = rays.max_range_m / range_per_depth;
            double best = kInf;
            std::uint64_t* kind = &counts->no_return;
            if (ground_hit(rays, dir, t_max, &best)) kind = &counts->hits_ground;
            const double t_cast = obstacle_reach(rays, dir, t_max, best);
            double t = 0.0;
            if (t_cast >= 0.0 && collision.cast_ray(rays.origin, dir, 0.0, t_cast, &t)) {
                best = t;
                kind = &counts->hits_obstacle;
            }
            if (rays.with_target &&
                ray_cylinder_hit(rays.target_xy, rays.target_radius_m, rays.target_z_min,
                                 rays.target_z_max, rays.origin, dir, 0.0, std::min(best, t_max),
                                 &t)) {
                best = t;
                kind = &counts->hits_target;
            }
            row[u] = reading(rays, best, range_per_depth, kind, counts);
        }
    }
}

DepthRaster::DepthRaster(const World& world) : world_(world), seen_(world.obstacles().size(), 0) {
    near_.reserve(world.obstacles().size());
}

void DepthRaster::gather_candidates(const DepthRays& rays) {
    if (++frame_ == 0) {  // the stamp wrapped: forget every old one
        std::fill(seen_.begin(), seen_.end(), 0);
        frame_ = 1;
    }
    near_.clear();
    const std::vector<Obstacle>& obstacles = world_.obstacles();
    const Eigen::Vector2d eye = rays.origin.head<2>();
    const double reach = rays.max_range_m;  // a hit's horizontal distance is at most its range
    // Bucket indices clamp into the grid, as the buckets' own footprints do: conservative.
    const int x0 = world_.bucket_x(eye.x() - reach), x1 = world_.bucket_x(eye.x() + reach);
    const int y0 = world_.bucket_y(eye.y() - reach), y1 = world_.bucket_y(eye.y() + reach);
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            for (const std::uint32_t* i = world_.bucket_begin(x, y); i != world_.bucket_end(x, y);
                 ++i) {
                if (seen_[*i] == frame_) continue;
                seen_[*i] = frame_;
                const Obstacle& o = obstacles[*i];
                Candidate c;
                const Eigen::Vector2d half = footprint_half_extent(o);
                c.box_min =
                    Eigen::Vector3d(o.center.x() - half.x(), o.center.y() - half.y(), o.z_min);
                c.box_max =
                    Eigen::Vector3d(o.center.x() + half.x(), o.center.y() + half.y(), o.z_max);
                c.center = o.center;
                c.radius = o.radius;
                c.cylinder = o.shape == ObstacleShape::kCylinder;
                const Eigen::Vector2d rel = o.center - eye;
                c.azimuth = std::atan2(rel.y(), rel.x());
                if (c.cylinder) {
                    const double d = rel.norm();
                    c.distance = std::max(d - o.radius, 0.0);
                    c.all_azimuths = d <= o.radius + kOnFootprint;
                    if (!c.all_azimuths) c.half_width = std::asin(std::min(1.0, o.radius / d));
                } else {
                    const Eigen::Vector2d outside = (rel.cwiseAbs() - half).cwiseMax(0.0);
                    c.distance = outside.norm();
                    c.all_azimuths = c.distance <= kOnFootprint;
                    // Seen from outside, a rectangle spans less than pi around its centre's
                    // direction, from one corner to another.
                    for (int corner = 0; corner < 4 && !c.all_azimuths; ++corner) {
                        const double cx = rel.x() + ((corner & 1) != 0 ? half.x() : -half.x());
                        const double cy = rel.y() + ((corner & 2) != 0 ? half.y() : -half.y());
                        c.half_width = std::max(
                            c.half_width, std::fabs(wrap_near(std::atan2(cy, cx) - c.azimuth)));
                    }
                }
                if (c.distance <= reach + kDistanceSlack) near_.push_back(c);
            }
        }
    }
    std::sort(near_.begin(), near_.end(),
              [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
}

DepthRaster::Wedge DepthRaster::column_wedge(const DepthRays& rays, double a) const {
    // The column's rays are a R.col(0) + b R.col(1) + R.col(2), b over the rendered rows: their
    // horizontal parts run along the segment p + b q.
    const map::PinholeIntrinsics& k = rays.intrinsics;
    const int last_row = (rays.height - 1) / rays.pixel_skip * rays.pixel_skip;
    const double b0 = (0 - k.cy) / k.fy, b1 = (last_row - k.cy) / k.fy;
    const Eigen::Vector2d p = (a * rays.rotation.col(0) + rays.rotation.col(2)).head<2>();
    const Eigen::Vector2d q = rays.rotation.col(1).head<2>();
    const Eigen::Vector2d h0 = p + b0 * q, h1 = p + b1 * q;
    const double qq = q.squaredNorm();
    const double s = qq > 0.0 ? std::clamp(-p.dot(q) / qq, b0, b1) : b0;
    Wedge w;
    // A segment through (or by) the origin holds a (near-)vertical ray: every azimuth.
    if (!((p + s * q).norm() > kNearVertical * std::max(h0.norm(), h1.norm()))) {
        w.all = true;
        return w;
    }
    // Not through the origin, the segment spans less than pi: the short arc from h0 to h1.
    const double a0 = std::atan2(h0.y(), h0.x());
    const double span = wrap_near(std::atan2(h1.y(), h1.x()) - a0);
    w.azimuth = wrap_near(a0 + 0.5 * span);
    w.half_width = 0.5 * std::fabs(span);
    return w;
}

bool DepthRaster::overlaps(const Wedge& wedge, bool all, double azimuth, double half_width) {
    if (wedge.all || all) return true;
    // Both azimuths are in [-pi, pi].
    return std::fabs(wrap_near(azimuth - wedge.azimuth)) <=
           half_width + wedge.half_width + kAngleSlack;
}

void DepthRaster::render(const DepthRays& rays, DepthRayCounts* counts, std::uint16_t* depth_mm) {
    gather_candidates(rays);
    const map::PinholeIntrinsics& k = rays.intrinsics;
    const int skip = rays.pixel_skip;
    const auto columns = static_cast<std::size_t>((rays.width + skip - 1) / skip);
    column_start_.resize(columns + 1);
    column_target_.resize(columns);
    column_a_.resize(columns);
    column_items_.clear();
    // The target as a footprint, for the same culling.
    const Eigen::Vector2d target_rel = rays.target_xy - rays.origin.head<2>();
    const double target_d = target_rel.norm();
    const bool target_all = target_d <= rays.target_radius_m + kOnFootprint;
    const double target_distance = std::max(target_d - rays.target_radius_m, 0.0);
    const double target_azimuth = std::atan2(target_rel.y(), target_rel.x());
    const double target_half =
        target_all ? 0.0 : std::asin(std::min(1.0, rays.target_radius_m / target_d));
    for (std::size_t c = 0; c < columns; ++c) {
        const int u = static_cast<int>(c) * skip;
        column_a_[c] = (u - k.cx) / k.fx;
        const Wedge wedge = column_wedge(rays, column_a_[c]);
        column_start_[c] = static_cast<std::uint32_t>(column_items_.size());
        for (std::size_t i = 0; i < near_.size(); ++i) {
            const Candidate& e = near_[i];
            if (overlaps(wedge, e.all_azimuths, e.azimuth, e.half_width)) {
                column_items_.push_back(static_cast<std::uint32_t>(i));
            }
        }
        column_target_[c] =
            rays.with_target && overlaps(wedge, target_all, target_azimuth, target_half) ? 1 : 0;
    }
    column_start_[columns] = static_cast<std::uint32_t>(column_items_.size());
    const PixelRange* range = pixel_ranges(rays, columns);

    for (int v = 0; v < rays.height; v += skip) {
        std::uint16_t* row = depth_mm + static_cast<std::ptrdiff_t>(v) * rays.width;
        const double b = (v - k.cy) / k.fy;
        for (std::size_t c = 0; c < columns; ++c) {
            // The reference's ray, bit for bit.
            const Eigen::Vector3d ray_camera(column_a_[c], b, 1.0);
            const double range_per_depth = range->range_per_depth;
            const double t_max = range->t_max;
            ++range;
            const Eigen::Vector3d dir = rays.rotation * ray_camera;
            double best = kInf;
            std::uint64_t* kind = &counts->no_return;
            if (ground_hit(rays, dir, t_max, &best)) kind = &counts->hits_ground;
            const double t_cast = obstacle_reach(rays, dir, t_max, best);
            const std::uint32_t* item = column_items_.data() + column_start_[c];
            const std::uint32_t* end = column_items_.data() + column_start_[c + 1];
            const double horizontal = std::sqrt(dir.x() * dir.x() + dir.y() * dir.y());
            if (t_cast >= 0.0 && item != end) {
                Eigen::Vector3d inv;
                bool have_inv = false;
                double obstacle = kInf;
                for (; item != end; ++item) {
                    const Candidate& e = near_[*item];
                    // Nearest first: a hit on this or any later candidate lies at least its
                    // horizontal distance away.
                    if (std::min(t_cast, obstacle) * horizontal < e.distance - kDistanceSlack) {
                        break;
                    }
                    if (!have_inv) {
                        inv = Eigen::Vector3d(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
                        have_inv = true;
                    }
                    hit_candidate(e, rays.origin, dir, inv, t_cast, &obstacle);
                }
                if (obstacle < kInf) {
                    best = obstacle;
                    kind = &counts->hits_obstacle;
                }
            }
            double t = 0.0;
            if (column_target_[c] != 0 &&
                std::min(best, t_max) * horizontal >= target_distance - kDistanceSlack &&
                ray_cylinder_hit(rays.target_xy, rays.target_radius_m, rays.target_z_min,
                                 rays.target_z_max, rays.origin, dir, 0.0, std::min(best, t_max),
                                 &t)) {
                best = t;
                kind = &counts->hits_target;
            }
            row[static_cast<int>(c) * skip] = reading(rays, best, range_per_depth, kind, counts);
        }
    }
}

const DepthRaster::PixelRange* DepthRaster::pixel_ranges(const DepthRays& rays,
                                                         std::size_t columns) {
    const map::PinholeIntrinsics& k = rays.intrinsics;
    const bool same = ranges_.size() > 0 && ranges_for_.intrinsics.fx == k.fx &&
                      ranges_for_.intrinsics.fy == k.fy && ranges_for_.intrinsics.cx == k.cx &&
                      ranges_for_.intrinsics.cy == k.cy && ranges_for_.width == rays.width &&
                      ranges_for_.height == rays.height &&
                      ranges_for_.pixel_skip == rays.pixel_skip &&
                      ranges_for_.max_range_m == rays.max_range_m;
    if (same) return ranges_.data();
    ranges_for_ = rays;
    ranges_.clear();
    for (int v = 0; v < rays.height; v += rays.pixel_skip) {
        const double b = (v - k.cy) / k.fy;
        for (std::size_t c = 0; c < columns; ++c) {
            // As the reference computes them per ray.
            PixelRange r;
            r.range_per_depth = Eigen::Vector3d(column_a_[c], b, 1.0).norm();
            r.t_max = rays.max_range_m / r.range_per_depth;
            ranges_.push_back(r);
        }
    }
    return ranges_.data();
}

void DepthRaster::hit_candidate(const Candidate& e, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& dir, const Eigen::Vector3d& inv,
                                double t_max, double* best) {
    // CollisionChecker::cast_ray's arithmetic, so the two renderers agree where they test the
    // same obstacle: the box's slabs (exact for boxes, a bound for cylinders), then the circle.
    double enter = 0.0, leave = std::min(t_max, *best);
    for (int i = 0; i < 3; ++i) {
        double a = (e.box_min[i] - origin[i]) * inv[i];
        double b = (e.box_max[i] - origin[i]) * inv[i];
        if (std::isnan(a) || std::isnan(b)) {  // parallel to the slab, on its boundary
            if (origin[i] < e.box_min[i] || origin[i] > e.box_max[i]) return;
            continue;
        }
        if (a > b) std::swap(a, b);
        enter = std::max(enter, a);
        leave = std::min(leave, b);
        if (enter > leave) return;
    }
    if (!e.cylinder) {
        *best = enter;
        return;
    }
    double t = 0.0;
    if (ray_cylinder_hit(e.center, e.radius, e.box_min.z(), e.box_max.z(), origin, dir, enter,
                         leave, &t)) {
        *best = t;
    }
}

}  // namespace kestrel::sim
