// Rolling the window: equivalence with a map that never moves, scrolled-out voxels cleared,
// the inflated layer equal to a recomputation, and no heap while moving and integrating.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "alloc_guard.hpp"
#include "base/rng.hpp"
#include "board_config.hpp"
#include "map_test_support.hpp"

namespace kestrel::map {
namespace {

using MovingMap = RollingMap<64, 32, 20000>;
using StaticMap = RollingMap<256, 32, 20000>;
using InflationMap = RollingMap<32, 16, 2000>;

MapConfig base_config() {
    MapConfig c;
    c.max_rays_per_frame = 2000;
    c.max_range = 2.5;
    return c;
}

// A fixed world of obstacle points: what a sensor at `position` sees of it within `range`,
// plus a few random far readings (clear-only rays).
std::vector<Eigen::Vector3d> observe(const std::vector<Eigen::Vector3d>& world,
                                     const Eigen::Vector3d& position, double range, Rng& rng) {
    std::vector<Eigen::Vector3d> points;
    for (const auto& w : world)
        if ((w - position).norm() < range + 0.5) points.push_back(w - position);
    for (int i = 0; i < 40; ++i) {
        const Eigen::Vector3d d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3));
        if (d.norm() > 0.1) points.push_back(d.normalized() * (range + 1.0));
    }
    return points;
}

template <typename Map>
void expect_inflation_consistent(const Map& map, int size) {
    const CellIndex o = map.window_origin();
    const double rho = map.config().inflation_radius / map.config().resolution;
    const int reach = static_cast<int>(std::floor(rho + 1e-6));
    int mismatches = 0;
    for (int y = o.y; y < o.y + size; ++y)
        for (int x = o.x; x < o.x + size; ++x)
            for (int z = 0; z < map.levels(); ++z) {
                int count = 0;
                for (int dz = -reach; dz <= reach; ++dz)
                    for (int dy = -reach; dy <= reach; ++dy)
                        for (int dx = -reach; dx <= reach; ++dx) {
                            if (dx * dx + dy * dy + dz * dz > rho * rho + 1e-6) continue;
                            if (map.cell_state(CellIndex{x + dx, y + dy, z + dz}) ==
                                VoxelState::kOccupied)
                                ++count;
                        }
                const CellIndex c{x, y, z};
                if (map.cell_inflation_count(c) != count || map.cell_inflated(c) != (count > 0))
                    ++mismatches;
            }
    EXPECT_EQ(mismatches, 0);
}

// `range` beyond half the moving window (3.2 m) puts hits outside it, beside voxels inside.
void expect_voxels_that_stayed_inside_equal_those_of_a_map_that_never_moved(bool guard,
                                                                            double range) {
    const Eigen::Vector3d start(0.02, 0.03, 1.0);
    MapConfig config = base_config();
    config.guard_hit_neighbours = guard;
    config.max_range = range;
    config.max_rays_per_frame = 20000;  // the capacity: no frame is cut short
    auto moving = test::make_map<MovingMap>(config, start);
    auto fixed = test::make_map<StaticMap>(config, start);
    Rng rng(11);
    std::vector<Eigen::Vector3d> world;
    for (int i = 0; i < 3000; ++i)
        world.emplace_back(rng.uniform(-3, 6), rng.uniform(-5, 3), rng.uniform(0, 2.5));
    // The intersection of every window the moving map had (global cells, inclusive).
    CellIndex lo = moving->window_origin();
    CellIndex hi{lo.x + 63, lo.y + 63, 0};
    for (int frame = 0; frame < 40; ++frame) {
        const Eigen::Vector3d p = start + Eigen::Vector3d(0.075 * frame, -0.05 * frame, 0.0);
        ASSERT_TRUE(moving->recenter(p));
        const CellIndex o = moving->window_origin();
        lo.x = std::max(lo.x, o.x);
        lo.y = std::max(lo.y, o.y);
        hi.x = std::min(hi.x, o.x + 63);
        hi.y = std::min(hi.y, o.y + 63);
        const auto points = observe(world, p, range, rng);
        PointCloudFrame f;
        f.stamp = Timestamp::from_seconds(frame);
        f.points = points.data();
        f.count = points.size();
        f.body = test::pose_at(p);
        const IntegrationReport a = moving->integrate(f);
        const IntegrationReport b = fixed->integrate(f);
        ASSERT_EQ(a.status, Status::kOk);
        ASSERT_EQ(b.status, Status::kOk);
        EXPECT_EQ(a.rays_cast, b.rays_cast);
    }
    ASSERT_GT(hi.x - lo.x, 20);
    ASSERT_GT(hi.y - lo.y, 20);
    const int reach = 3;
    int compared = 0, occupied = 0, differing = 0;
    for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x)
            for (int z = 0; z < moving->levels(); ++z) {
                const CellIndex c{x, y, z};
                ++compared;
                occupied += moving->cell_state(c) == VoxelState::kOccupied;
                if (moving->cell_log_odds(c) != fixed->cell_log_odds(c)) ++differing;
                const bool interior = x - reach >= lo.x && x + reach <= hi.x && y - reach >= lo.y &&
                                      y + reach <= hi.y;
                if (interior && moving->cell_inflation_count(c) != fixed->cell_inflation_count(c))
                    ++differing;
            }
    EXPECT_EQ(differing, 0);
    EXPECT_GT(occupied, 100);
    EXPECT_GT(compared, 20000);
    expect_inflation_consistent(*moving, 64);
}

TEST(MapRolling, VoxelsThatStayedInsideEqualThoseOfAMapThatNeverMoved) {
    expect_voxels_that_stayed_inside_equal_those_of_a_map_that_never_moved(false, 2.5);
}

// Guarding uses every hit endpoint, in the window or not, so it keeps the equivalence: hits
// reach past the moving window's edge here, and guard voxels inside it.
TEST(MapRolling, WithHitNeighboursGuardedVoxelsThatStayedInsideEqualThoseOfAMapThatNeverMoved) {
    expect_voxels_that_stayed_inside_equal_those_of_a_map_that_never_moved(true, 3.5);
}

TEST(MapRolling, VoxelsThatScrollOutAreCleared) {
    MapConfig c = base_config();
    c.free_bubble_radius = 0.0;
    auto map = test::make_map<MovingMap>(c, Eigen::Vector3d(0, 0, 1));
    const Eigen::Vector3d obstacle(-2.95, 0.05, 1.05);
    ASSERT_TRUE(map->mark_occupied(obstacle));
    EXPECT_TRUE(map->is_inflated_occupied(obstacle + Eigen::Vector3d(0.2, 0, 0)));
    ASSERT_TRUE(map->recenter(Eigen::Vector3d(1.0, 0, 1)));  // obstacle leaves the window
    EXPECT_EQ(map->voxel_state(obstacle), VoxelState::kOutside);
    EXPECT_FALSE(map->is_free(obstacle));
    ASSERT_TRUE(map->recenter(Eigen::Vector3d(0, 0, 1)));  // and comes back: unknown now
    EXPECT_EQ(map->voxel_state(obstacle), VoxelState::kUnknown);
    EXPECT_FALSE(map->is_inflated_occupied(obstacle + Eigen::Vector3d(0.2, 0, 0)));
    expect_inflation_consistent(*map, 64);
    // A jump of more than a window clears everything.
    ASSERT_TRUE(map->mark_occupied(Eigen::Vector3d(0.05, 0.05, 1.05)));
    ASSERT_TRUE(map->recenter(Eigen::Vector3d(100, 0, 1)));
    ASSERT_TRUE(map->recenter(Eigen::Vector3d(0, 0, 1)));
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(0.05, 0.05, 1.05)), VoxelState::kUnknown);
    EXPECT_FALSE(map->recenter(Eigen::Vector3d(NAN, 0, 1)));
}

TEST(MapRolling, InflationEqualsARecomputationAfterRandomUpdates) {
    for (const double radius : {0.0, 0.15, 0.3}) {
        MapConfig c = base_config();
        c.z_max = c.z_min + 1.6;  // 16 cells
        c.max_range = 1.5;
        c.inflation_radius = radius;
        c.free_bubble_radius = 0.5;
        auto map = test::make_map<InflationMap>(c, Eigen::Vector3d(0, 0, 0.6));
        Rng rng(static_cast<std::uint64_t>(radius * 100) + 5);
        Eigen::Vector3d center(0, 0, 0.6);
        for (int step = 0; step < 12; ++step) {
            const Eigen::AlignedBox3d box = map->bounds();
            for (int i = 0; i < 60; ++i) {
                (void)map->mark_occupied(Eigen::Vector3d(rng.uniform(box.min().x(), box.max().x()),
                                                         rng.uniform(box.min().y(), box.max().y()),
                                                         rng.uniform(-0.2, 1.4)));
            }
            const Eigen::Vector3d a(rng.uniform(box.min().x(), box.max().x()),
                                    rng.uniform(box.min().y(), box.max().y()), rng.uniform(0, 1));
            map->mark_free(Eigen::AlignedBox3d(a, a + Eigen::Vector3d::Constant(0.4)));
            std::vector<Eigen::Vector3d> points;
            for (int i = 0; i < 200; ++i)
                points.emplace_back(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-0.5, 0.5));
            PointCloudFrame f;
            f.stamp = Timestamp::from_seconds(step);
            f.points = points.data();
            f.count = points.size();
            f.body = test::pose_at(center);
            (void)map->integrate(f);
            expect_inflation_consistent(*map, 32);
            center += Eigen::Vector3d(rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8), 0.0);
            if (step == 7) center += Eigen::Vector3d(2.5, 0, 0);  // a jump near a window width
            ASSERT_TRUE(map->recenter(center));
            expect_inflation_consistent(*map, 32);
        }
    }
}

// With and without guarding hit neighbours (the boards guard), and with the endpoint mask.
TEST(MapRolling, NoHeapWhileMovingIntegratingAndQuerying) {
    constexpr int kWidth = 64, kHeight = 48;
    const std::vector<Eigen::AlignedBox3d> world = {
        Eigen::AlignedBox3d(Eigen::Vector3d(3, -5, -1), Eigen::Vector3d(3.2, 5, 4)),
        Eigen::AlignedBox3d(Eigen::Vector3d(1.5, 0.5, -1), Eigen::Vector3d(1.7, 0.7, 4))};
    std::vector<std::vector<std::uint16_t>> images;
    for (int i = 0; i < 10; ++i) {
        const BodyPose body = test::pose_at(Eigen::Vector3d(0.1 * i, 0.03 * i, 1.0), 0.05 * i);
        images.push_back(test::render_depth(world, test::camera_to_world(body),
                                            test::small_intrinsics(), kWidth, kHeight));
    }
    for (int variant = 0; variant < 3; ++variant) {
        const bool guard_hits = variant > 0;
        MapConfig config = base_config();
        config.guard_hit_neighbours = guard_hits;
        config.target_mask_endpoints = variant == 2;
        // The boards' map: hit neighbours guarded and near unknown voxels inflated by the body
        // radius (the box and segment queries below then take the inflated, person's-box path).
        config.unknown_inflation_radius = guard_hits ? 0.2 : 0.0;
        auto map = test::make_map<MovingMap>(config, Eigen::Vector3d(0, 0, 1));
        int free_boxes = 0;
        std::uint32_t masked = 0;  // masked readings clear up to the mask: that path runs too
        std::uint32_t masked_points = 0;
        const std::array<Eigen::Vector3d, 3> cloud_points = {Eigen::Vector3d(2.0, 0.0, 0.0),
                                                             Eigen::Vector3d(2.5, 1.0, 0.2),
                                                             Eigen::Vector3d(1.0, -0.8, -0.3)};
        {
            kestrel::test::NoHeapScope guard("rolling map steady state");
            for (int i = 0; i < 10; ++i) {
                const BodyPose body =
                    test::pose_at(Eigen::Vector3d(0.1 * i, 0.03 * i, 1.0), 0.05 * i);
                (void)map->recenter(body.position);
                DepthFrame f = test::make_frame(images[static_cast<std::size_t>(i)], kWidth,
                                                kHeight, body, 1.0 + i);
                f.target.enabled = true;
                f.target.center = Eigen::Vector3d(2.5, -1.0, 1.0);
                masked += map->integrate(f).readings_masked;
                // A point cloud with the person on its first point: a masked point clears its
                // ray up to the person's box.
                PointCloudFrame cloud;
                cloud.stamp = Timestamp::from_seconds(1.5 + i);
                cloud.points = cloud_points.data();
                cloud.count = cloud_points.size();
                cloud.body = body;
                cloud.target.enabled = true;
                cloud.target.center = body.position + body.orientation * cloud_points[0];
                masked_points += map->integrate(cloud).readings_masked;
                for (int k = 0; k < 50; ++k) {
                    const Eigen::Vector3d c(0.1 * k - 2.0, 0.3, 1.0);
                    free_boxes += map->is_box_free(
                        Eigen::AlignedBox3d(c, c + Eigen::Vector3d::Constant(0.5)));
                    (void)map->is_segment_free(body.position, c);
                    (void)map->nearest_occupied_distance(c, 0.5);
                }
            }
        }
        EXPECT_GT(free_boxes, 0) << variant;
        EXPECT_GT(masked, 0u) << variant;
        EXPECT_EQ(masked_points, 10u) << variant;
    }
}

TEST(MapRolling, TheBoardsInstantiationWorks) {
    using BoardMap = RollingMap<board::kMapCellsXY, board::kMapCellsZ, board::kMapRaysPerFrame>;
    MapConfig c;
    c.max_rays_per_frame = board::kMapRaysPerFrame;
    auto map = test::make_map<BoardMap>(c, Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(map->levels(), 32);
    EXPECT_NEAR(map->bounds().sizes().x(), 0.1 * board::kMapCellsXY, 1e-9);
    EXPECT_NEAR(map->bounds().min().z(), -0.2, 1e-12);
    EXPECT_NEAR(map->bounds().max().z(), 3.0, 1e-9);
    EXPECT_GE(BoardMap::footprint_bytes(), BoardMap::kVoxels * 4);
}

}  // namespace
}  // namespace kestrel::map
