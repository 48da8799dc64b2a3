// Queries against brute force, the unknown-space policy, the take-off bubble and the planes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "base/rng.hpp"
#include "map_test_support.hpp"

namespace kestrel::map {
namespace {

using test::SmallMap;

MapConfig query_config(UnknownPolicy policy) {
    MapConfig c;
    c.max_rays_per_frame = 20000;
    c.unknown_policy = policy;
    c.free_bubble_radius = 0.0;
    c.clear_footprint = false;
    return c;
}

// Occupied points, a known-free slab and unknown elsewhere.
void fill_random_world(SmallMap& map, Rng& rng) {
    map.mark_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(-3.2, -1.0, -0.2), Eigen::Vector3d(3.1, 1.0, 2.0)));
    for (int i = 0; i < 120; ++i)
        (void)map.mark_occupied(
            Eigen::Vector3d(rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2), rng.uniform(-0.2, 3)));
}

bool brute_box_free(const SmallMap& map, const Eigen::AlignedBox3d& box) {
    if (box.isEmpty()) return false;
    const CellIndex lo = map.grid().cell_of(box.min());
    const CellIndex hi = map.grid().cell_of(box.max());
    for (int x = lo.x; x <= hi.x; ++x)
        for (int y = lo.y; y <= hi.y; ++y)
            for (int z = lo.z; z <= hi.z; ++z)
                if (!map.is_free(map.grid().center_of(CellIndex{x, y, z}))) return false;
    return true;
}

TEST(MapQueries, BoxFreeEqualsBruteForceOnRandomBoxes) {
    // The last case inflates near unknown voxels (map_unknown_inflation_radius).
    for (int policy_case = 0; policy_case < 4; ++policy_case) {
        const UnknownPolicy policy = policy_case == 0   ? UnknownPolicy::kFree
                                     : policy_case == 1 ? UnknownPolicy::kOccupied
                                                        : UnknownPolicy::kOccupiedNearVehicle;
        MapConfig config = query_config(policy);
        if (policy_case == 3) config.unknown_inflation_radius = 0.3;
        auto map = test::make_map<SmallMap>(config, Eigen::Vector3d(0, 0, 1));
        Rng rng(static_cast<std::uint64_t>(policy_case) + 20);
        fill_random_world(*map, rng);
        ASSERT_TRUE(map->set_vehicle_position(Eigen::Vector3d(0.3, 0.9, 1.2)));
        int free_count = 0;
        for (int i = 0; i < 3000; ++i) {
            const Eigen::Vector3d a(rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5),
                                    rng.uniform(-0.4, 3.2));
            const double size = i % 2 == 0 ? 0.5 : rng.uniform(0.0, 1.5);
            const Eigen::Vector3d extent(rng.uniform(0.0, size), rng.uniform(0.0, size),
                                         rng.uniform(0.0, size));
            const Eigen::AlignedBox3d box(a, a + extent);
            const bool fast = map->is_box_free(box);
            EXPECT_EQ(fast, brute_box_free(*map, box)) << to_string(policy) << " box " << i;
            free_count += fast;
        }
        EXPECT_GT(free_count, 50) << to_string(policy);
    }
}

TEST(MapQueries, DegenerateBoxesAreNotFree) {
    auto map =
        test::make_map<SmallMap>(query_config(UnknownPolicy::kFree), Eigen::Vector3d(0, 0, 1));
    EXPECT_TRUE(map->is_box_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.5, 0.5, 1.5))));
    EXPECT_FALSE(map->is_box_free(Eigen::AlignedBox3d()));  // empty
    EXPECT_FALSE(map->is_box_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, NAN), Eigen::Vector3d(0.5, 0.5, 1.5))));
    EXPECT_FALSE(map->is_box_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(3.0, 0, 1), Eigen::Vector3d(3.5, 0.5, 1.5))));
    EXPECT_FALSE(map->is_free(Eigen::Vector3d(0, 0, 3.1)));  // above the band
    EXPECT_FALSE(map->is_free(Eigen::Vector3d(INFINITY, 0, 1)));
}

TEST(MapQueries, SegmentFreeAgreesWithDenseSampling) {
    auto map =
        test::make_map<SmallMap>(query_config(UnknownPolicy::kOccupied), Eigen::Vector3d(0, 0, 1));
    Rng rng(8);
    fill_random_world(*map, rng);
    int free_count = 0;
    for (int i = 0; i < 500; ++i) {
        const Eigen::Vector3d a(rng.uniform(-3, 3), rng.uniform(-1, 1), rng.uniform(0.4, 1.9));
        const Eigen::Vector3d b =
            a + Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3));
        bool sampled = true;
        for (int k = 0; k <= 400; ++k) sampled = sampled && map->is_free(a + (b - a) * (k / 400.0));
        const bool fast = map->is_segment_free(a, b);
        if (fast) {
            EXPECT_TRUE(sampled) << i;
        }
        if (!sampled) {
            EXPECT_FALSE(fast) << i;
        }
        free_count += fast;
    }
    EXPECT_GT(free_count, 20);
    EXPECT_FALSE(map->is_segment_free(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(5, 0, 1)));
}

TEST(MapQueries, NearestOccupiedDistanceEqualsBruteForce) {
    auto map =
        test::make_map<SmallMap>(query_config(UnknownPolicy::kFree), Eigen::Vector3d(0, 0, 1));
    Rng rng(9);
    std::vector<Eigen::Vector3d> centres;
    for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d p(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0, 2.5));
        ASSERT_TRUE(map->mark_occupied(p));
        centres.push_back(map->grid().center_of(map->grid().cell_of(p)));
    }
    for (int i = 0; i < 300; ++i) {
        const Eigen::Vector3d q(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0, 2.5));
        double best = INFINITY;
        for (const auto& c : centres)
            if ((c - q).norm() <= 0.6) best = std::min(best, (c - q).norm());
        const double d = map->nearest_occupied_distance(q, 0.6);
        if (std::isinf(best)) {
            EXPECT_TRUE(std::isinf(d));
        } else {
            EXPECT_NEAR(d, best, 1e-9);
        }
    }
}

TEST(MapQueries, PlanesAndTheBandBound) {
    MapConfig c = query_config(UnknownPolicy::kFree);
    c.ceiling_enabled = true;
    c.ceiling_z = 2.5;
    auto map = test::make_map<SmallMap>(c, Eigen::Vector3d(0, 0, 1));
    EXPECT_FALSE(map->is_free(Eigen::Vector3d(0, 0, 0.25)));  // within the radius of the ground
    EXPECT_TRUE(map->is_free(Eigen::Vector3d(0, 0, 0.35)));
    EXPECT_TRUE(map->is_free(Eigen::Vector3d(0, 0, 2.15)));
    EXPECT_FALSE(map->is_free(Eigen::Vector3d(0, 0, 2.25)));  // within the radius of the ceiling
    EXPECT_FALSE(map->is_box_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0.5, 0.5, 1.0))));
    EXPECT_TRUE(map->is_box_free(
        Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0.31), Eigen::Vector3d(0.5, 0.5, 1.0))));
}

TEST(MapQueries, MarkFreeRemovesObstaclesAndTheirInflation) {
    auto map =
        test::make_map<SmallMap>(query_config(UnknownPolicy::kFree), Eigen::Vector3d(0, 0, 1));
    const Eigen::Vector3d p(1.05, 1.05, 1.05);
    ASSERT_TRUE(map->mark_occupied(p));
    EXPECT_FALSE(map->is_free(p + Eigen::Vector3d(0.3, 0, 0)));
    EXPECT_TRUE(map->is_free(p + Eigen::Vector3d(0.4, 0, 0)));
    map->mark_free(Eigen::AlignedBox3d(p, p));
    EXPECT_EQ(map->voxel_state(p), VoxelState::kFree);
    EXPECT_TRUE(map->is_free(p + Eigen::Vector3d(0.3, 0, 0)));
    EXPECT_FALSE(map->mark_occupied(Eigen::Vector3d(9, 9, 1)));
}

// --- unknown space -----------------------------------------------------------------------

TEST(MapUnknownPolicy, EachPolicyOnAFreshMap) {
    const Eigen::Vector3d vehicle(0.05, 0.05, 1.05);
    const Eigen::Vector3d near = vehicle + Eigen::Vector3d(0.5, 0, 0);
    const Eigen::Vector3d far = vehicle + Eigen::Vector3d(1.5, 0, 0);
    auto free_map = test::make_map<SmallMap>(query_config(UnknownPolicy::kFree), vehicle);
    auto occupied_map = test::make_map<SmallMap>(query_config(UnknownPolicy::kOccupied), vehicle);
    auto kestrel_map =
        test::make_map<SmallMap>(query_config(UnknownPolicy::kOccupiedNearVehicle), vehicle);
    EXPECT_EQ(kestrel_map->voxel_state(near), VoxelState::kUnknown);
    EXPECT_TRUE(free_map->is_free(near));
    EXPECT_TRUE(free_map->is_free(far));
    EXPECT_FALSE(occupied_map->is_free(near));
    EXPECT_FALSE(occupied_map->is_free(far));
    EXPECT_FALSE(kestrel_map->is_free(near));
    EXPECT_TRUE(kestrel_map->is_free(far));
    // The near region follows the vehicle.
    ASSERT_TRUE(kestrel_map->set_vehicle_position(far));
    EXPECT_TRUE(kestrel_map->is_free(vehicle + Eigen::Vector3d(0, -0.5, 0)));
    EXPECT_FALSE(kestrel_map->is_free(far));
}

// The tracker widens the near radius to the vehicle's stopping distance: unknown space it could
// not stop short of is not free, point and box queries alike; it never narrows below the map's.
TEST(MapUnknownPolicy, AWidenedNearRadiusBlocksFartherUnknownSpace) {
    const Eigen::Vector3d vehicle(0.05, 0.05, 1.05);
    const Eigen::Vector3d farther = vehicle + Eigen::Vector3d(1.5, 0, 0);
    const Eigen::AlignedBox3d box(farther - Eigen::Vector3d::Constant(0.1),
                                  farther + Eigen::Vector3d::Constant(0.1));
    auto map = test::make_map<SmallMap>(query_config(UnknownPolicy::kOccupiedNearVehicle), vehicle);
    const double configured = map->unknown_near_radius();
    ASSERT_LT(configured + 0.3, 1.5);
    EXPECT_TRUE(map->is_free(farther));
    EXPECT_TRUE(map->is_box_free(box));
    map->set_unknown_near_radius(2.0);
    EXPECT_DOUBLE_EQ(map->unknown_near_radius(), 2.0);
    EXPECT_FALSE(map->is_free(farther));
    EXPECT_FALSE(map->is_box_free(box));
    EXPECT_TRUE(map->is_free(vehicle + Eigen::Vector3d(2.5, 0, 0)));
    map->set_unknown_near_radius(0.1);
    EXPECT_DOUBLE_EQ(map->unknown_near_radius(), configured);
    EXPECT_TRUE(map->is_free(farther));
    EXPECT_FALSE(map->is_free(vehicle + Eigen::Vector3d(0.5, 0, 0)));
}

TEST(MapUnknownPolicy, TakeOffBubbleIsKnownFree) {
    MapConfig c = query_config(UnknownPolicy::kOccupied);  // the strictest policy
    c.free_bubble_radius = 1.0;
    const Eigen::Vector3d takeoff(0.05, 0.05, 1.05);
    auto map = test::make_map<SmallMap>(c, takeoff);
    EXPECT_EQ(map->voxel_state(takeoff), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(takeoff + Eigen::Vector3d(0, 0.9, 0)), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(takeoff + Eigen::Vector3d(0, 1.1, 0)), VoxelState::kUnknown);
    // Every direction can be planned in from the start, sideways included.
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 0.5, 0),
                                     Eigen::Vector3d(0, -0.5, 0), Eigen::Vector3d(-0.5, 0, 0)}) {
        const Eigen::Vector3d c0 = takeoff + d;
        EXPECT_TRUE(map->is_box_free(Eigen::AlignedBox3d(c0 - Eigen::Vector3d::Constant(0.15),
                                                         c0 + Eigen::Vector3d::Constant(0.15))));
    }
    // The bubble does not overwrite what was observed.
    ASSERT_TRUE(map->mark_occupied(takeoff + Eigen::Vector3d(0.5, 0, 0)));
    map->mark_free_sphere(takeoff, 1.0);
    EXPECT_EQ(map->voxel_state(takeoff + Eigen::Vector3d(0.5, 0, 0)), VoxelState::kOccupied);
}

// A forward-looking camera flying down an open corridor: beside the vehicle it can still plan
// a dodge under Kestrel's policy, which the all-occupied policy forbids far to the side.
TEST(MapUnknownPolicy, ForwardCameraStillAllowsSidewaysPlanning) {
    constexpr int kWidth = 64, kHeight = 48;
    const std::vector<Eigen::AlignedBox3d> world = {
        Eigen::AlignedBox3d(Eigen::Vector3d(5.0, -10, -1), Eigen::Vector3d(5.2, 10, 4))};
    for (const UnknownPolicy policy :
         {UnknownPolicy::kOccupied, UnknownPolicy::kOccupiedNearVehicle}) {
        MapConfig c = query_config(policy);
        c.free_bubble_radius = 1.0;
        c.clear_footprint = true;
        c.pixel_skip = 1;
        auto map = test::make_map<SmallMap>(c, Eigen::Vector3d(0.05, 0.05, 1.05));
        Eigen::Vector3d p(0.05, 0.05, 1.05);
        for (int i = 0; i < 16; ++i) {
            p = Eigen::Vector3d(0.05 + 0.1 * i, 0.05, 1.05);
            (void)map->recenter(p);
            const BodyPose body = test::pose_at(p);
            const auto depth = test::render_depth(world, test::camera_to_world(body),
                                                  test::small_intrinsics(), kWidth, kHeight);
            ASSERT_EQ(
                map->integrate(test::make_frame(depth, kWidth, kHeight, body, 1.0 + i)).status,
                Status::kOk);
        }
        const auto box_at = [&](const Eigen::Vector3d& centre) {
            return Eigen::AlignedBox3d(centre - Eigen::Vector3d::Constant(0.2),
                                       centre + Eigen::Vector3d::Constant(0.2));
        };
        // Beside the vehicle: seen while it was ahead, so free under both policies.
        EXPECT_TRUE(map->is_box_free(box_at(p + Eigen::Vector3d(0.0, 0.7, 0.0))))
            << to_string(policy);
        // Far to the side, never in view: only Kestrel's policy lets the planner go there.
        const bool far_side = map->is_box_free(box_at(p + Eigen::Vector3d(-1.0, 2.5, 0.0)));
        EXPECT_EQ(map->voxel_state(p + Eigen::Vector3d(-1.0, 2.5, 0.0)), VoxelState::kUnknown);
        EXPECT_EQ(far_side, policy == UnknownPolicy::kOccupiedNearVehicle) << to_string(policy);
        // The vehicle's own position is always free (bubble, then its footprint).
        EXPECT_TRUE(map->is_free(p)) << to_string(policy);
    }
}

TEST(MapUnknownPolicy, TheVehicleFootprintBecomesFree) {
    MapConfig c = query_config(UnknownPolicy::kOccupiedNearVehicle);
    c.clear_footprint = true;
    auto map = test::make_map<SmallMap>(c, Eigen::Vector3d(0, 0, 1));
    const Eigen::Vector3d p(1.55, -1.05, 1.55);
    EXPECT_EQ(map->voxel_state(p), VoxelState::kUnknown);
    PointCloudFrame f;  // no points at all: only the pose
    f.stamp = Timestamp::from_seconds(1.0);
    f.body = test::pose_at(p);
    EXPECT_EQ(map->integrate(f).status, Status::kOk);
    EXPECT_EQ(map->voxel_state(p), VoxelState::kFree);
    // The body's radius (0.2 m), not the inflation radius: an unseen surface may lie beyond it.
    EXPECT_EQ(map->voxel_state(p + Eigen::Vector3d(0.2, 0, 0)), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(p + Eigen::Vector3d(0, -0.2, 0)), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(p + Eigen::Vector3d(0.3, 0, 0)), VoxelState::kUnknown);
    EXPECT_EQ(map->vehicle_position(), p);
}

TEST(MapUnknownPolicy, InflatedNearUnknownBlocksWithinItsRadiusOnly) {
    const Eigen::Vector3d vehicle(0.05, 0.05, 1.05);
    const Eigen::Vector3d unknown = vehicle + Eigen::Vector3d(0.5, 0.0, 0.0);
    for (const double inflation : {0.0, 0.3}) {
        MapConfig c = query_config(UnknownPolicy::kOccupiedNearVehicle);
        c.unknown_inflation_radius = inflation;
        // Every voxel around is known free except one.
        auto map = test::make_map<SmallMap>(c, vehicle);
        const CellIndex u = map->grid().cell_of(unknown);
        for (int x = -30; x <= 30; ++x)
            for (int y = -30; y <= 30; ++y)
                for (int z = 0; z < map->levels(); ++z) {
                    const CellIndex cell{u.x + x, u.y + y, z};
                    if (x == 0 && y == 0 && z == u.z) continue;
                    const Eigen::Vector3d centre = map->grid().center_of(cell);
                    map->mark_free(Eigen::AlignedBox3d(centre, centre));
                }
        ASSERT_TRUE(map->set_vehicle_position(vehicle));
        ASSERT_EQ(map->voxel_state(unknown), VoxelState::kUnknown);
        EXPECT_FALSE(map->is_free(unknown));
        const Eigen::Vector3d within = unknown + Eigen::Vector3d(-0.2, 0.1, 0.0);  // 0.22 m
        const Eigen::Vector3d beyond = unknown + Eigen::Vector3d(-0.3, 0.2, 0.1);  // 0.37 m
        EXPECT_EQ(map->is_free(within), inflation == 0.0) << inflation;
        EXPECT_TRUE(map->is_free(beyond)) << inflation;
        const Eigen::AlignedBox3d box_within(unknown + Eigen::Vector3d(-0.3, 0.05, -0.05),
                                             unknown + Eigen::Vector3d(-0.2, 0.15, 0.05));
        EXPECT_EQ(map->is_box_free(box_within), inflation == 0.0) << inflation;
        EXPECT_EQ(map->is_segment_free(vehicle, within), inflation == 0.0) << inflation;
        // Far from the vehicle the same voxel blocks nothing, not even itself.
        ASSERT_TRUE(map->set_vehicle_position(vehicle - Eigen::Vector3d(2.0, 0.0, 0.0)));
        EXPECT_TRUE(map->is_free(unknown)) << inflation;
        EXPECT_TRUE(map->is_free(within)) << inflation;
    }
}

// Marks every voxel within `cells` of the vehicle's column known free, except those holding the
// `unknown` points.
void mark_free_except(SmallMap& map, const Eigen::Vector3d& vehicle, int cells,
                      std::initializer_list<Eigen::Vector3d> unknown) {
    const CellIndex v = map.grid().cell_of(vehicle);
    for (int x = -cells; x <= cells; ++x)
        for (int y = -cells; y <= cells; ++y)
            for (int z = 0; z < map.levels(); ++z) {
                const CellIndex cell{v.x + x, v.y + y, z};
                bool keep = false;
                for (const Eigen::Vector3d& p : unknown) {
                    const CellIndex u = map.grid().cell_of(p);
                    keep = keep || (cell.x == u.x && cell.y == u.y && cell.z == u.z);
                }
                if (keep) continue;
                const Eigen::Vector3d centre = map.grid().center_of(cell);
                map.mark_free(Eigen::AlignedBox3d(centre, centre));
            }
}

// Kestrel's policy, near unknown voxels inflated by the body radius, a 0.1 m mask margin.
MapConfig masked_box_config() {
    MapConfig c = query_config(UnknownPolicy::kOccupiedNearVehicle);
    c.unknown_inflation_radius = 0.2;
    c.target_mask_margin = 0.1;
    return c;
}

// A frame with no points: the vehicle's pose and, when `masked`, the person's box (0.25 m
// radius, 1.8 m tall).
::testing::AssertionResult integrate_mask(SmallMap& map, const Eigen::Vector3d& vehicle,
                                          const Eigen::Vector3d& person, bool masked,
                                          double stamp_s) {
    PointCloudFrame f;
    f.stamp = Timestamp::from_seconds(stamp_s);
    f.body = test::pose_at(vehicle);
    f.target.enabled = masked;
    f.target.center = person;
    f.target.radius = 0.25;
    f.target.height = 1.8;
    if (map.integrate(f).status == Status::kOk) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "frame rejected";
}

// Unknown voxels inside the masked person's box are unknown because they were masked, not
// because nothing looked there: they still block themselves, but not the space around them, so
// the body-radius inflation of near unknown space does not push the vehicle off its stand-off.
TEST(MapUnknownPolicy, UnknownInsideTheTargetBoxIsNotInflated) {
    const Eigen::Vector3d vehicle(0.05, 0.05, 1.05);
    const Eigen::Vector3d person(0.85, 0.05, 1.05);  // box half width 0.25 + 0.1 m margin
    auto map = test::make_map<SmallMap>(masked_box_config(), vehicle);
    // Known free everywhere except one voxel inside the person's box and one beside the vehicle
    // as far from it (0.5 m), off the box.
    const Eigen::Vector3d in_box = person + Eigen::Vector3d(-0.3, 0.0, 0.0);
    const Eigen::Vector3d off_box = vehicle + Eigen::Vector3d(0.0, 0.5, 0.0);
    mark_free_except(*map, vehicle, 20, {in_box, off_box});
    const Eigen::Vector3d beside_in = in_box + Eigen::Vector3d(-0.1, 0.1, 0.0);    // 0.14 m
    const Eigen::Vector3d beside_off = off_box + Eigen::Vector3d(0.1, -0.1, 0.0);  // 0.14 m
    const auto box_at = [](const Eigen::Vector3d& p) {
        return Eigen::AlignedBox3d(p.array() - 0.02, p.array() + 0.02);
    };
    for (const bool masked : {false, true}) {
        ASSERT_TRUE(integrate_mask(*map, vehicle, person, masked, masked ? 2.0 : 1.0));
        ASSERT_EQ(map->voxel_state(in_box), VoxelState::kUnknown);
        // Each unknown voxel blocks itself either way.
        EXPECT_FALSE(map->is_free(in_box)) << masked;
        EXPECT_FALSE(map->is_box_free(box_at(in_box))) << masked;
        EXPECT_FALSE(map->is_free(off_box)) << masked;
        // Its surroundings: inflated off the box always, inside it only without a mask.
        EXPECT_FALSE(map->is_free(beside_off)) << masked;
        EXPECT_FALSE(map->is_box_free(box_at(beside_off))) << masked;
        EXPECT_EQ(map->is_free(beside_in), masked);
        EXPECT_EQ(map->is_box_free(box_at(beside_in)), masked);
        EXPECT_EQ(map->is_segment_free(vehicle, beside_in), masked);
    }
}

// Widening the near radius (the stopping distance) is for unseen space: unknown voxels of the
// masked person's box stay near within the configured radius only, or a fast vehicle could not
// close in on the person it follows.
TEST(MapUnknownPolicy, AWidenedNearRadiusLeavesThePersonsMaskedBoxAlone) {
    const Eigen::Vector3d vehicle(0.05, 0.05, 1.05);
    const Eigen::Vector3d person(2.05, 0.05, 1.05);
    auto map = test::make_map<SmallMap>(masked_box_config(), vehicle);
    // Known free everywhere but one voxel inside the person's box and one off it, both 1.7 m
    // from the vehicle: beyond the configured radius, within the widened one.
    const Eigen::Vector3d in_box = person + Eigen::Vector3d(-0.3, 0.0, 0.0);
    const Eigen::Vector3d off_box = vehicle + Eigen::Vector3d(0.0, 1.7, 0.0);
    mark_free_except(*map, vehicle, 25, {in_box, off_box});
    ASSERT_TRUE(integrate_mask(*map, vehicle, person, true, 1.0));
    ASSERT_EQ(map->voxel_state(in_box), VoxelState::kUnknown);
    ASSERT_EQ(map->voxel_state(off_box), VoxelState::kUnknown);
    EXPECT_TRUE(map->is_free(in_box));
    EXPECT_TRUE(map->is_free(off_box));
    map->set_unknown_near_radius(2.5);
    EXPECT_TRUE(map->is_free(in_box));
    EXPECT_FALSE(map->is_free(off_box));
    EXPECT_FALSE(map->is_free(off_box + Eigen::Vector3d(0.1, -0.1, 0.0)));  // inflated
    // Nearer than the configured radius a masked voxel blocks itself, as always.
    ASSERT_TRUE(map->set_vehicle_position(in_box - Eigen::Vector3d(0.8, 0.0, 0.0)));
    EXPECT_FALSE(map->is_free(in_box));
}

}  // namespace
}  // namespace kestrel::map
