// Collision and clearance queries of the simulator against a World.
//
// Contact tests (the vehicle body as a sphere, the line of sight as a thin capsule or a segment)
// run libccd's GJK on support functions of the exact shapes: vertical cylinders and axis-aligned
// boxes. libccd's default iteration cap is unbounded, so a degenerate configuration could spin
// forever; we set a finite cap and treat reaching it as "intersecting": a simulator that errs
// must err towards reporting a collision or an occlusion, never towards hiding one. (libccd
// itself reports a capped run as "no intersection", so the cap is detected by counting support
// calls: GJK makes one before its loop and one per iteration.)
//
// libccd has no distance query, so clearances are analytic signed distances (cylinders, boxes,
// the arena's walls, floor and ceiling). Every query visits only the obstacles of the world's
// 2-D bucket grid near the query (a grid walk for segments and rays), plus the few obstacles
// that reach outside the arena, which the grid does not index exactly.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "platform_linux/sim/world.hpp"

namespace kestrel::sim {

struct CollisionConfig {
    unsigned long max_iterations = 100;  // GJK iterations per pair; reaching it = intersecting
    // The checker's own 2-D index over obstacle footprints (finer than the world's buckets and
    // without their inflation margin, so a ray meets few candidates).
    double cell_size = 0.5;
    double cell_margin = 0.05;  // footprints are grown by this; thicker capsules scan cells
};

enum class ContactResult : std::uint8_t { kSeparate, kIntersecting, kIterationCap };
const char* to_string(ContactResult result);
inline bool is_contact(ContactResult r) { return r != ContactResult::kSeparate; }

// Single-shape tests (libccd GJK).
ContactResult sphere_obstacle_contact(const Obstacle& o, const Eigen::Vector3d& center,
                                      double radius, const CollisionConfig& config);
// A capsule around segment a-b; radius 0 is the bare segment.
ContactResult capsule_obstacle_contact(const Obstacle& o, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, double radius,
                                       const CollisionConfig& config);

// Signed 3-D distance from p to the obstacle's surface (negative inside: minus the depth).
double point_obstacle_distance(const Obstacle& o, const Eigen::Vector3d& p);
// Signed distance from p to the arena's walls, floor and ceiling: positive inside (distance to
// the nearest face), negative outside (minus the largest excursion).
double point_arena_distance(const WorldConfig& config, const Eigen::Vector3d& p);

// Analytic ray cast: the smallest t in [t_min, t_max] with origin + t dir on the obstacle
// (including its caps), if any. dir need not be unit length.
bool ray_obstacle_hit(const Obstacle& o, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                      double t_min, double t_max, double* t_hit);
// The same for a vertical cylinder (radius, z range), e.g. a person.
bool ray_cylinder_hit(const Eigen::Vector2d& center, double radius, double z_min, double z_max,
                      const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                      double t_max, double* t_hit);

struct CollisionCounters {
    std::uint64_t gjk_calls = 0;
    std::uint64_t iteration_caps = 0;  // pairs counted as intersecting because of the cap
};

// Queries against one world (which must outlive it). Not thread-safe: it keeps a scratch mark
// per obstacle so an obstacle listed in several grid cells is tested once per query.
//
// Index: cells of config.cell_size over the arena's x-y, each listing the obstacles whose
// footprint grown by cell_margin touches it; obstacles reaching outside the arena are kept in a
// separate list that every query tests.
class CollisionChecker {
  public:
    explicit CollisionChecker(const World& world, CollisionConfig config = {});

    // The body sphere against the obstacles, against the arena, and either (a collision).
    bool sphere_hits_obstacle(const Eigen::Vector3d& center, double radius) const;
    bool sphere_leaves_arena(const Eigen::Vector3d& center, double radius) const;
    bool sphere_collides(const Eigen::Vector3d& center, double radius) const {
        return sphere_leaves_arena(center, radius) || sphere_hits_obstacle(center, radius);
    }
    // Whether an obstacle blocks the line of sight a-b (a capsule of `radius`; 0 = segment).
    bool line_of_sight_blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               double radius = 0.0) const;

    // Signed distance to the nearest obstacle surface (large, 1e9, if there is none).
    double obstacle_clearance(const Eigen::Vector3d& p) const;
    double arena_clearance(const Eigen::Vector3d& p) const {
        return point_arena_distance(world_.config(), p);
    }
    double clearance(const Eigen::Vector3d& p) const;  // the smaller of the two

    // Nearest hit of a ray with an obstacle in [t_min, t_max] (ground and arena not included).
    bool cast_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                  double t_max, double* t_hit) const;

    const World& world() const { return world_; }
    const CollisionCounters& counters() const { return counters_; }

  private:
    struct Entry {  // per obstacle, what the hot loops need
        Eigen::AlignedBox3d box;
        Eigen::Vector2d center;
        double radius = 0.0;
        bool cylinder = false;
    };

    // Walks the cells that origin + t dir, t in [t0, t1], crosses in order, calling
    // visit(begin, end, t_exit) with each cell's obstacle list and the t where the walk leaves
    // the cell; visit returns false to stop. The part of the path outside the arena's x-y is
    // skipped (the obstacles reaching there are in outside_). Returns false if stopped.
    template <typename Visit>
    bool walk_cells(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t0, double t1,
                    Visit&& visit) const;
    template <typename Visit>
    bool for_cells_in(const Eigen::AlignedBox3d& reach, Visit&& visit) const;
    int cell_x(double x) const;
    int cell_y(double y) const;
    const std::uint32_t* cell_begin(int ix, int iy) const {
        return cell_items_.data() + cell_start_[static_cast<std::size_t>(iy * cells_x_ + ix)];
    }
    const std::uint32_t* cell_end(int ix, int iy) const {
        return cell_items_.data() + cell_start_[static_cast<std::size_t>(iy * cells_x_ + ix) + 1];
    }
    bool test_once(std::uint32_t index) const;  // marks the obstacle; false if already marked
    void new_query() const;

    const World& world_;
    CollisionConfig config_;
    std::vector<Entry> entries_;
    std::vector<std::uint32_t> outside_;  // obstacles reaching outside the arena's x-y
    int cells_x_ = 0;
    int cells_y_ = 0;
    std::vector<std::uint32_t> cell_start_;  // CSR, as World's buckets
    std::vector<std::uint32_t> cell_items_;
    mutable std::vector<std::uint32_t> marks_;
    mutable std::uint32_t query_ = 0;
    mutable CollisionCounters counters_;
};

}  // namespace kestrel::sim
