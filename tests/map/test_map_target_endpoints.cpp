// map_target_mask_endpoints: only readings that end on the person are masked, each clears its
// ray up to just short of the person, and only unknown voxels within the person's own radius
// are exempt from inflation and the widened near radius.
#include <gtest/gtest.h>

#include <vector>

#include "map/target_mask.hpp"
#include "map_test_support.hpp"

namespace kestrel::map {
namespace {

using test::SmallMap;

const Eigen::Vector3d kVehicle(0.05, 0.05, 1.05);

MapConfig endpoint_config(bool endpoints) {
    MapConfig c;
    c.max_rays_per_frame = 20000;
    c.free_bubble_radius = 0.0;
    c.clear_footprint = false;
    c.unknown_policy = UnknownPolicy::kOccupiedNearVehicle;
    c.unknown_inflation_radius = 0.25;
    c.target_mask_margin = 0.3;
    c.target_mask_endpoints = endpoints;
    return c;
}

// Three frames of the same points (three hits make a voxel occupied), the person masked at
// `person` with the tracker's radius and height (0.4 m, 1.8 m).
void integrate_three_frames(SmallMap& map, const std::vector<Eigen::Vector3d>& points,
                            const Eigen::Vector3d& person) {
    for (int i = 1; i <= 3; ++i) {
        PointCloudFrame f;
        f.stamp = Timestamp::from_seconds(i);
        f.points = points.data();
        f.count = points.size();
        f.body = test::pose_at(kVehicle);
        f.target.enabled = true;
        f.target.center = person;
        ASSERT_EQ(map.integrate(f).status, Status::kOk);
    }
}

TEST(MapTargetEndpoints, OnlyReadingsEndingOnThePersonAreMasked) {
    const Eigen::Vector3d person = kVehicle + Eigen::Vector3d(1.5, 0.0, 0.0);
    // On the person; in the box's corner but 0.78 m from the person's axis (beyond 0.4 + 0.3);
    // background 3 m out (a point cloud's box rule masks only points inside the box).
    const std::vector<Eigen::Vector3d> points = {
        {1.5, 0.0, 0.0}, {2.05, 0.55, 0.0}, {3.0, 0.3, 0.0}};
    for (const bool endpoints : {false, true}) {
        auto map = test::make_map<SmallMap>(endpoint_config(endpoints), kVehicle);
        integrate_three_frames(*map, points, person);
        EXPECT_EQ(map->voxel_state(person), VoxelState::kUnknown) << endpoints;
        const VoxelState corner = map->voxel_state(kVehicle + points[1]);
        EXPECT_EQ(map->voxel_state(kVehicle + points[2]), VoxelState::kOccupied) << endpoints;
        // The box rule clears the person's ray only up to the box (0.8 m); the endpoint rule up
        // to a voxel diagonal short of the person.
        const VoxelState in_front = map->voxel_state(kVehicle + Eigen::Vector3d(1.25, 0.0, 0.0));
        if (endpoints) {
            EXPECT_EQ(corner, VoxelState::kOccupied);
            EXPECT_EQ(in_front, VoxelState::kFree);
        } else {
            EXPECT_NE(corner, VoxelState::kOccupied);
            EXPECT_EQ(in_front, VoxelState::kUnknown);
        }
        EXPECT_EQ(map->rejects().get(MapReject::kReadingMasked), endpoints ? 3u : 6u);
    }
}

// The depth camera's case of the trunk beside a person (its face 0.85 m from their axis,
// inside the box): the box rule masks every ray that enters the box, the endpoint rule maps the
// trunk and the space in front of the person, and still masks the person.
TEST(MapTargetEndpoints, ADepthCameraMapsTheTrunkBesideThePerson) {
    constexpr int kWidth = 64;
    constexpr int kHeight = 48;
    const BodyPose body = test::pose_at(kVehicle);
    const Eigen::Vector3d person(1.55, 0.05, 0.95);
    const Eigen::AlignedBox3d person_body(person - Eigen::Vector3d(0.25, 0.25, 0.9),
                                          person + Eigen::Vector3d(0.25, 0.25, 0.9));
    const Eigen::AlignedBox3d trunk(Eigen::Vector3d(1.0, 0.65, -1), Eigen::Vector3d(1.2, 0.85, 3));
    const auto depth = test::render_depth({person_body, trunk}, test::camera_to_world(body),
                                          test::small_intrinsics(), kWidth, kHeight);
    for (const bool endpoints : {false, true}) {
        MapConfig c = endpoint_config(endpoints);
        c.pixel_skip = 1;
        auto map = test::make_map<SmallMap>(c, kVehicle);
        IntegrationReport r;
        for (int i = 1; i <= 4; ++i) {
            DepthFrame f = test::make_frame(depth, kWidth, kHeight, body, i);
            f.target.enabled = true;
            f.target.center = person;  // radius and height: the tracker's (0.4 m, 1.8 m)
            r = map->integrate(f);
        }
        EXPECT_GT(r.readings_masked, 0u) << endpoints;
        EXPECT_NE(map->voxel_state(Eigen::Vector3d(1.32, 0.05, 1.05)), VoxelState::kOccupied);
        const VoxelState trunk_face = map->voxel_state(Eigen::Vector3d(1.02, 0.72, 1.05));
        const VoxelState before_person = map->voxel_state(Eigen::Vector3d(1.05, 0.05, 1.05));
        if (endpoints) {
            EXPECT_EQ(trunk_face, VoxelState::kOccupied);
            EXPECT_EQ(before_person, VoxelState::kFree);
        } else {
            EXPECT_NE(trunk_face, VoxelState::kOccupied);
            EXPECT_EQ(before_person, VoxelState::kUnknown);
        }
    }
}

// An unknown voxel in the box but off the person's own radius may hide a trunk beside them: with
// the endpoint rule it blocks as unseen space does (inflated, widened radius); one on the person
// stays exempt.
TEST(MapTargetEndpoints, OnlyThePersonsOwnRadiusIsExempt) {
    const Eigen::Vector3d person = kVehicle + Eigen::Vector3d(1.5, 0.0, 0.0);
    for (const bool endpoints : {false, true}) {
        auto map = test::make_map<SmallMap>(endpoint_config(endpoints), kVehicle);
        const Eigen::Vector3d on_person = person + Eigen::Vector3d(0.0, 0.2, 0.0);
        const Eigen::Vector3d beside = person + Eigen::Vector3d(-0.2, 0.6, 0.0);
        // Everything known free around but these two voxels.
        const CellIndex v = map->grid().cell_of(kVehicle);
        for (int x = -5; x <= 25; ++x)
            for (int y = -15; y <= 15; ++y)
                for (int z = 0; z < map->levels(); ++z) {
                    const CellIndex c{v.x + x, v.y + y, z};
                    const Eigen::Vector3d centre = map->grid().center_of(c);
                    if (map->grid().cell_of(on_person) == c || map->grid().cell_of(beside) == c)
                        continue;
                    map->mark_free(Eigen::AlignedBox3d(centre, centre));
                }
        integrate_three_frames(*map, {}, person);
        map->set_unknown_near_radius(2.5);
        ASSERT_EQ(map->voxel_state(beside), VoxelState::kUnknown);
        EXPECT_TRUE(map->is_free(on_person + Eigen::Vector3d(0.0, 0.1, 0.0))) << endpoints;
        EXPECT_TRUE(map->is_free(on_person)) << endpoints;  // beyond the configured 1.0 m
        EXPECT_EQ(map->is_free(beside), !endpoints);
        EXPECT_EQ(map->is_free(beside + Eigen::Vector3d(-0.1, 0.1, 0.0)), !endpoints);
    }
}

}  // namespace
}  // namespace kestrel::map
