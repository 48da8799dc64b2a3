// Integration of depth images and point clouds: hits, misses, ranges, merging, budget,
// bad input and target masking.
#include <gtest/gtest.h>

#include <map>
#include <tuple>
#include <vector>

#include "base/rng.hpp"
#include "map/target_mask.hpp"
#include "map_test_support.hpp"

namespace kestrel::map {
namespace {

using test::SmallMap;

constexpr int kWidth = 64;
constexpr int kHeight = 48;
const Eigen::Vector3d kStart(0.05, 0.05, 1.05);

MapConfig test_config() {
    MapConfig c;
    c.max_rays_per_frame = 20000;
    c.pixel_skip = 1;
    c.free_bubble_radius = 0.0;
    c.clear_footprint = false;
    return c;
}

std::vector<std::int8_t> snapshot(const SmallMap& map) {
    std::vector<std::int8_t> cells;
    const CellIndex o = map.window_origin();
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int z = 0; z < map.levels(); ++z)
                cells.push_back(map.cell_log_odds(CellIndex{o.x + x, o.y + y, z}));
    return cells;
}

Eigen::AlignedBox3d wall_at(double x) {
    return Eigen::AlignedBox3d(Eigen::Vector3d(x, -20, -5), Eigen::Vector3d(x + 0.2, 20, 10));
}

// A person (half width 0.25 m, 1.8 m tall) standing at `centre`, and the mask that follows them.
Eigen::AlignedBox3d person_box_at(const Eigen::Vector3d& centre) {
    const Eigen::Vector3d half(0.25, 0.25, 0.9);
    return Eigen::AlignedBox3d(centre - half, centre + half);
}
TargetMask person_mask_at(const Eigen::Vector3d& centre) {
    TargetMask target;
    target.enabled = true;
    target.center = centre;
    target.radius = 0.25;
    target.height = 1.8;
    return target;
}

TEST(MapIntegrate, WallVoxelsAreHitOncePerFrameAndBecomeOccupied) {
    auto map = test::make_map<SmallMap>(test_config(), kStart);
    const BodyPose body = test::pose_at(kStart);
    const auto depth = test::render_depth({wall_at(2.03)}, test::camera_to_world(body),
                                          test::small_intrinsics(), kWidth, kHeight);
    const LogOddsTable& t = map->log_odds_table();
    const Eigen::Vector3d wall(2.08, 0.05, 1.05), free_space(1.0, 0.05, 1.05);
    IntegrationReport r = map->integrate(test::make_frame(depth, kWidth, kHeight, body, 1.0));
    EXPECT_EQ(r.status, Status::kOk);
    EXPECT_EQ(r.readings, static_cast<std::uint32_t>(kWidth * kHeight));
    EXPECT_EQ(r.readings_hit, r.readings);
    EXPECT_LT(r.rays_cast, r.readings);  // readings ending in one voxel were merged
    EXPECT_GT(r.voxels_hit, 0u);
    EXPECT_GT(r.voxels_missed, r.voxels_hit);
    // Many rays end in and pass through these voxels, yet each changed by exactly one update.
    EXPECT_EQ(map->cell_log_odds(map->grid().cell_of(wall)), t.hit);
    EXPECT_EQ(map->cell_log_odds(map->grid().cell_of(free_space)), t.miss);
    EXPECT_EQ(map->voxel_state(wall), VoxelState::kFree);  // one hit: not yet occupied
    for (int i = 2; i <= 3; ++i)
        r = map->integrate(test::make_frame(depth, kWidth, kHeight, body, i));
    EXPECT_EQ(map->voxel_state(wall), VoxelState::kOccupied);
    EXPECT_EQ(map->voxel_state(free_space), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(2.5, 0.05, 1.05)), VoxelState::kUnknown);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(-1.0, 0.05, 1.05)), VoxelState::kUnknown);
    EXPECT_FALSE(map->is_free(Eigen::Vector3d(1.85, 0.05, 1.05)));  // within the radius
    EXPECT_TRUE(map->is_inflated_occupied(Eigen::Vector3d(1.85, 0.05, 1.05)));
}

TEST(MapIntegrate, ReadingsBeyondMaxRangeClearOnlyUpToMaxRange) {
    MapConfig c = test_config();
    c.max_range = 2.0;
    auto map = test::make_map<SmallMap>(c, kStart);
    const BodyPose body = test::pose_at(kStart);
    const auto depth = test::render_depth({wall_at(2.83)}, test::camera_to_world(body),
                                          test::small_intrinsics(), kWidth, kHeight);
    const IntegrationReport r = map->integrate(test::make_frame(depth, kWidth, kHeight, body, 1.0));
    EXPECT_EQ(r.readings_clear, r.readings);
    EXPECT_EQ(r.voxels_hit, 0u);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(1.95, 0.05, 1.05)), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(2.25, 0.05, 1.05)), VoxelState::kUnknown);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(2.88, 0.05, 1.05)), VoxelState::kUnknown);
}

TEST(MapIntegrate, ZeroOrTooNearReadingsChangeNothing) {
    auto map = test::make_map<SmallMap>(test_config(), kStart);
    const auto before = snapshot(*map);
    std::vector<std::uint16_t> zeros(kWidth * kHeight, 0);
    IntegrationReport r =
        map->integrate(test::make_frame(zeros, kWidth, kHeight, test::pose_at(kStart), 1.0));
    EXPECT_EQ(r.status, Status::kOk);
    EXPECT_EQ(r.readings_invalid, r.readings);
    EXPECT_EQ(r.rays_cast, 0u);
    std::vector<std::uint16_t> near(kWidth * kHeight, 100);  // 0.1 m: nearer than 0.2 m
    r = map->integrate(test::make_frame(near, kWidth, kHeight, test::pose_at(kStart), 2.0));
    EXPECT_EQ(r.readings_too_near, r.readings);
    EXPECT_EQ(snapshot(*map), before);
    EXPECT_EQ(map->rejects().get(MapReject::kReadingInvalid), r.readings);
    EXPECT_EQ(map->rejects().get(MapReject::kReadingTooNear), r.readings);
}

TEST(MapIntegrate, BadFramesAreRejectedCountedAndLeaveTheMapAlone) {
    auto map = test::make_map<SmallMap>(test_config(), kStart);
    const BodyPose body = test::pose_at(kStart);
    const auto depth = test::render_depth({wall_at(2.03)}, test::camera_to_world(body),
                                          test::small_intrinsics(), kWidth, kHeight);
    ASSERT_EQ(map->integrate(test::make_frame(depth, kWidth, kHeight, body, 5.0)).status,
              Status::kOk);
    const auto before = snapshot(*map);
    const auto expect_rejected = [&](DepthFrame f, Status status, MapReject reason) {
        const std::uint64_t count = map->rejects().get(reason);
        EXPECT_EQ(map->integrate(f).status, status);
        EXPECT_EQ(map->rejects().get(reason), count + 1);
    };
    const DepthFrame good = test::make_frame(depth, kWidth, kHeight, body, 6.0);
    DepthFrame f = good;
    f.body.position.x() = NAN;
    expect_rejected(f, Status::kNotFinite, MapReject::kFrameNotFinite);
    f = good;
    f.body.orientation.coeffs() << 0, 0, 0, 0;
    expect_rejected(f, Status::kNotFinite, MapReject::kFrameNotFinite);
    f = good;
    f.body.orientation.w() = INFINITY;
    expect_rejected(f, Status::kNotFinite, MapReject::kFrameNotFinite);
    f = good;
    f.camera_to_body.matrix()(0, 3) = NAN;
    expect_rejected(f, Status::kNotFinite, MapReject::kFrameNotFinite);
    f = good;
    f.target.enabled = true;
    f.target.center.y() = NAN;
    expect_rejected(f, Status::kNotFinite, MapReject::kFrameNotFinite);
    f = good;
    f.depth_mm = nullptr;
    expect_rejected(f, Status::kInvalidArgument, MapReject::kFrameMalformed);
    f = good;
    f.intrinsics.fx = 0.0;
    expect_rejected(f, Status::kInvalidArgument, MapReject::kFrameMalformed);
    f = good;
    f.intrinsics.cy = NAN;
    expect_rejected(f, Status::kInvalidArgument, MapReject::kFrameMalformed);
    f = good;
    f.row_stride = kWidth - 1;
    expect_rejected(f, Status::kInvalidArgument, MapReject::kFrameMalformed);
    f = good;
    f.stamp = Timestamp::from_seconds(4.0);  // older than the last frame
    expect_rejected(f, Status::kOutOfOrder, MapReject::kFrameOutOfOrder);
    f.stamp = Timestamp::from_seconds(5.0);  // same as the last frame
    expect_rejected(f, Status::kOutOfOrder, MapReject::kFrameOutOfOrder);
    EXPECT_EQ(snapshot(*map), before);
    EXPECT_EQ(map->last_frame_stamp(), Timestamp::from_seconds(5.0));
    EXPECT_EQ(map->integrate(good).status, Status::kOk);
    EXPECT_NE(snapshot(*map), before);
}

TEST(MapIntegrate, RowStrideSkipsPadding) {
    auto padded_map = test::make_map<SmallMap>(test_config(), kStart);
    auto plain_map = test::make_map<SmallMap>(test_config(), kStart);
    const BodyPose body = test::pose_at(kStart);
    const auto depth = test::render_depth({wall_at(2.03)}, test::camera_to_world(body),
                                          test::small_intrinsics(), kWidth, kHeight);
    std::vector<std::uint16_t> padded(static_cast<std::size_t>((kWidth + 5) * kHeight), 777);
    for (int v = 0; v < kHeight; ++v)
        for (int u = 0; u < kWidth; ++u)
            padded[static_cast<std::size_t>(v * (kWidth + 5) + u)] =
                depth[static_cast<std::size_t>(v * kWidth + u)];
    DepthFrame f = test::make_frame(padded, kWidth, kHeight, body, 1.0);
    f.row_stride = kWidth + 5;
    (void)padded_map->integrate(f);
    (void)plain_map->integrate(test::make_frame(depth, kWidth, kHeight, body, 1.0));
    EXPECT_EQ(snapshot(*padded_map), snapshot(*plain_map));
}

PointCloudFrame cloud(const std::vector<Eigen::Vector3d>& points, double t,
                      const Eigen::Vector3d& position = kStart) {
    PointCloudFrame f;
    f.stamp = Timestamp::from_seconds(t);
    f.points = points.data();
    f.count = points.size();
    f.body = test::pose_at(position);
    return f;
}

TEST(MapIntegrate, HitWinsOverMissAndRaysEndingInOneVoxelMerge) {
    auto map = test::make_map<SmallMap>(test_config(), kStart);
    const LogOddsTable& t = map->log_odds_table();
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 100; ++i) points.emplace_back(2.0 + 0.0005 * i, 0.0, 0.0);  // one voxel
    points.emplace_back(3.0, 0.0, 0.0);  // beyond it on the same line
    const IntegrationReport r = map->integrate(cloud(points, 1.0));
    EXPECT_EQ(r.rays_cast, 2u);
    EXPECT_EQ(r.voxels_hit, 2u);
    const Eigen::Vector3d near_hit = kStart + Eigen::Vector3d(2.02, 0, 0);
    EXPECT_EQ(map->cell_log_odds(map->grid().cell_of(near_hit)), t.hit);
    EXPECT_EQ(map->cell_log_odds(map->grid().cell_of(kStart + Eigen::Vector3d(1.0, 0, 0))), t.miss);
}

TEST(MapIntegrate, BadPointsAreCountedAndFarPointsOnlyClear) {
    auto map = test::make_map<SmallMap>(test_config(), kStart);
    const std::vector<Eigen::Vector3d> points = {{NAN, 0, 0}, {0, INFINITY, 0},  {0, 0, 0},
                                                 {0.1, 0, 0}, {1e300, 1e300, 0}, {9.0, 0, 0}};
    const IntegrationReport r = map->integrate(cloud(points, 1.0));
    EXPECT_EQ(r.status, Status::kOk);
    EXPECT_EQ(r.readings_invalid, 4u);  // NaN, Inf, zero, overflowing norm
    EXPECT_EQ(r.readings_too_near, 1u);
    EXPECT_EQ(r.readings_clear, 1u);
    EXPECT_EQ(r.voxels_hit, 0u);
    EXPECT_EQ(map->voxel_state(kStart + Eigen::Vector3d(4.4, 0, 0)), VoxelState::kOutside);
    EXPECT_EQ(map->voxel_state(kStart + Eigen::Vector3d(3.0, 0, 0)), VoxelState::kFree);
}

TEST(MapIntegrate, RayBudgetIsAReportedOutcome) {
    MapConfig c = test_config();
    c.max_rays_per_frame = 10;
    auto map = test::make_map<SmallMap>(c, kStart);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 50; ++i) points.emplace_back(2.0, -2.0 + 0.1 * i, 0.0);
    const IntegrationReport r = map->integrate(cloud(points, 1.0));
    EXPECT_EQ(r.status, Status::kBudgetExhausted);
    EXPECT_EQ(r.rays_cast, 10u);
    EXPECT_EQ(r.rays_over_budget, 40u);
    EXPECT_EQ(map->rejects().get(MapReject::kRayOverBudget), 40u);
}

TEST(MapIntegrate, AGuardedVoxelBesideAHitIsNotErodedByARayPassingThroughIt) {
    // Sensor at kStart looking along +x: one reading hits the voxel 2 m ahead; another, aimed
    // just past it, ends 1 m further on, passing through the hit voxel's neighbour below. That
    // neighbour straddles the same surface when the surface is seen edge-on.
    const Eigen::Vector3d hit = kStart + Eigen::Vector3d(2.0, 0.0, 0.0);
    const Eigen::Vector3d passing = kStart + Eigen::Vector3d(3.0, 0.0, -0.16);
    const Eigen::Vector3d beside = kStart + Eigen::Vector3d(2.0, 0.0, -0.1);
    for (const bool guard : {false, true}) {
        MapConfig c = test_config();
        c.guard_hit_neighbours = guard;
        auto map = test::make_map<SmallMap>(c, kStart);
        const LogOddsTable& t = map->log_odds_table();
        const CellIndex b = map->grid().cell_of(beside);
        ASSERT_EQ(b.z + 1, map->grid().cell_of(hit).z);
        bool crossed = false;  // the passing ray does run through the neighbour
        traverse_segment(map->grid(), kStart, map->grid().center_of(map->grid().cell_of(passing)),
                         [&](const CellIndex& cell) {
                             crossed = crossed || cell == b;
                             return true;
                         });
        ASSERT_TRUE(crossed);
        (void)map->integrate(cloud({hit - kStart, passing - kStart}, 1.0));
        EXPECT_EQ(map->cell_log_odds(map->grid().cell_of(hit)), t.hit);
        EXPECT_EQ(map->cell_log_odds(b), guard ? LogOddsTable::kUnknown : t.miss) << guard;
        // Farther along the passing ray, away from the hit, misses apply as before.
        EXPECT_EQ(map->cell_log_odds(map->grid().cell_of(kStart + Eigen::Vector3d(1.0, 0, -0.07))),
                  t.miss);
    }
}

// Reference integrator: one frame = distinct hit voxels get one hit; voxels on the rays to each
// distinct endpoint voxel get one miss unless hit this frame (or, guarded, next to a voxel hit
// this frame).
void expect_random_clouds_match_a_reference_integrator(bool guard) {
    MapConfig c = test_config();
    c.max_range = 2.5;
    c.guard_hit_neighbours = guard;
    auto map = test::make_map<SmallMap>(c, kStart);
    const LogOddsTable& t = map->log_odds_table();
    const GridGeometry& g = map->grid();
    using Key = std::tuple<int, int, int>;
    std::map<Key, std::int8_t> reference;
    Rng rng(3);
    for (int frame = 0; frame < 6; ++frame) {
        const Eigen::Vector3d position =
            kStart + Eigen::Vector3d(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.0);
        std::vector<Eigen::Vector3d> points;
        for (int i = 0; i < 300; ++i)
            points.emplace_back(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1.2, 1.8));
        (void)map->integrate(cloud(points, 1.0 + frame, position));
        std::map<Key, bool> hits;
        std::map<Key, bool> misses;
        std::map<Key, bool> ends_hit, ends_clear;
        for (const auto& p : points) {
            const double range = p.norm();
            if (range < c.min_range) continue;
            const bool hit = range <= c.max_range;
            const Eigen::Vector3d end = position + (hit ? p : p * (c.max_range / range));
            const CellIndex e = g.cell_of(end);
            (hit ? ends_hit : ends_clear)[{e.x, e.y, e.z}] = true;
            if (hit) hits[{e.x, e.y, e.z}] = true;
        }
        for (int kind = 0; kind < 2; ++kind) {
            for (const auto& [key, unused] : kind == 0 ? ends_hit : ends_clear) {
                const CellIndex e{std::get<0>(key), std::get<1>(key), std::get<2>(key)};
                traverse_segment(g, position, g.center_of(e), [&](const CellIndex& cell) {
                    if (!(kind == 0 && cell == e)) misses[{cell.x, cell.y, cell.z}] = true;
                    return true;
                });
            }
        }
        for (const auto& [key, unused] : hits) {
            auto it = reference.try_emplace(key, LogOddsTable::kUnknown).first;
            it->second = t.update(it->second, t.hit);
        }
        std::map<Key, bool> guarded;
        for (const auto& [key, unused] : hits)
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        guarded[{std::get<0>(key) + dx, std::get<1>(key) + dy,
                                 std::get<2>(key) + dz}] = true;
        for (const auto& [key, unused] : misses) {
            if (hits.count(key) || (guard && guarded.count(key))) continue;
            auto it = reference.try_emplace(key, LogOddsTable::kUnknown).first;
            it->second = t.update(it->second, t.miss);
        }
    }
    int compared = 0;
    for (const auto& [key, value] : reference) {
        const CellIndex cell{std::get<0>(key), std::get<1>(key), std::get<2>(key)};
        if (!map->in_window(cell)) continue;
        EXPECT_EQ(map->cell_log_odds(cell), value);
        ++compared;
    }
    EXPECT_GT(compared, 1000);
    // And nothing else changed.
    std::size_t known = 0;
    for (std::int8_t v : snapshot(*map)) known += v != LogOddsTable::kUnknown;
    EXPECT_EQ(known, static_cast<std::size_t>(compared));
}

TEST(MapIntegrate, RandomCloudsMatchAReferenceIntegrator) {
    expect_random_clouds_match_a_reference_integrator(false);
}

TEST(MapIntegrate, RandomCloudsMatchAReferenceIntegratorWithHitNeighboursGuarded) {
    expect_random_clouds_match_a_reference_integrator(true);
}

TEST(TargetMask, ProjectsTheBoxAndGatesByDepth) {
    TargetMask target;
    target.enabled = true;
    target.center = Eigen::Vector3d(2.0, 0.0, 1.0);
    target.radius = 0.3;
    target.height = 1.8;
    const auto camera = test::camera_to_world(test::pose_at(Eigen::Vector3d(0, 0, 1)));
    const PinholeIntrinsics k = test::small_intrinsics();
    const ImageMask mask = project_target_mask(target, 0.1, camera, k, kWidth, kHeight);
    ASSERT_TRUE(mask.active);
    EXPECT_NEAR(mask.depth_min, 1.6, 1e-9);
    EXPECT_NEAR(mask.depth_max, 2.4, 1e-9);
    EXPECT_TRUE(mask.contains(k.cx, k.cy, 2.0));
    EXPECT_FALSE(mask.contains(k.cx, k.cy, 1.0));     // an obstacle in front of the target
    EXPECT_FALSE(mask.contains(k.cx, k.cy, 3.0));     // background behind it
    EXPECT_FALSE(mask.contains(0.0, k.cy, 2.0));      // beside it
    target.center = Eigen::Vector3d(-2.0, 0.0, 1.0);  // behind the camera
    EXPECT_FALSE(project_target_mask(target, 0.1, camera, k, kWidth, kHeight).active);
    target.center = Eigen::Vector3d(0.1, 0.0, 1.0);  // around the camera
    const ImageMask around = project_target_mask(target, 0.1, camera, k, kWidth, kHeight);
    EXPECT_TRUE(around.contains(0.0, 0.0, 0.3));
}

TEST(MapIntegrate, TheTrackedTargetDoesNotBecomeAWall) {
    const BodyPose body = test::pose_at(kStart);
    const Eigen::Vector3d person(1.55, 0.05, 0.95);
    const Eigen::AlignedBox3d person_box = person_box_at(person);
    const Eigen::AlignedBox3d pole(Eigen::Vector3d(0.83, 0.35, -1), Eigen::Vector3d(0.93, 0.45, 3));
    const auto depth =
        test::render_depth({wall_at(3.03), person_box, pole}, test::camera_to_world(body),
                           test::small_intrinsics(), kWidth, kHeight);
    for (const bool masked : {false, true}) {
        auto map = test::make_map<SmallMap>(test_config(), kStart);
        IntegrationReport r;
        for (int i = 1; i <= 4; ++i) {
            DepthFrame f = test::make_frame(depth, kWidth, kHeight, body, i);
            f.target = person_mask_at(person);
            f.target.enabled = masked;
            r = map->integrate(f);
        }
        const Eigen::Vector3d person_front(1.32, 0.05, 1.05);
        // Between the camera and the mask's near side (person 1.55 m away, box half width
        // 0.25 + margin 0.3): the rays that met the person cleared it.
        const Eigen::Vector3d before_person(0.75, 0.05, 1.05);
        EXPECT_EQ(map->voxel_state(before_person), VoxelState::kFree) << masked;
        if (masked) {
            EXPECT_GT(r.readings_masked, 0u);
            EXPECT_NE(map->voxel_state(person_front), VoxelState::kOccupied);
        } else {
            EXPECT_EQ(r.readings_masked, 0u);
            EXPECT_EQ(map->voxel_state(person_front), VoxelState::kOccupied);
        }
        // The pole in front of the person and the wall beside it are mapped either way.
        EXPECT_EQ(map->voxel_state(Eigen::Vector3d(0.85, 0.37, 1.05)), VoxelState::kOccupied);
        EXPECT_EQ(map->voxel_state(Eigen::Vector3d(3.05, 1.05, 1.05)), VoxelState::kOccupied);
    }
}

// A masked reading clears no farther than an unmasked one would: with the person's box beyond
// max_range, up to max_range.
TEST(MapIntegrate, AMaskedReadingClearsNoFartherThanMaxRange) {
    MapConfig c = test_config();
    c.max_range = 2.0;
    const BodyPose body = test::pose_at(kStart);
    const Eigen::Vector3d person = kStart + Eigen::Vector3d(3.0, 0.0, 0.0);
    const Eigen::AlignedBox3d person_box = person_box_at(person);
    const auto depth = test::render_depth({person_box}, test::camera_to_world(body),
                                          test::small_intrinsics(), kWidth, kHeight);
    auto map = test::make_map<SmallMap>(c, kStart);
    DepthFrame f = test::make_frame(depth, kWidth, kHeight, body, 1.0);
    f.target = person_mask_at(person);
    const IntegrationReport r = map->integrate(f);
    EXPECT_GT(r.readings_masked, 0u);
    // The box's near side is 2.45 m ahead; the clear rays stop at 2.0 m.
    EXPECT_EQ(map->voxel_state(kStart + Eigen::Vector3d(1.5, 0.0, 0.0)), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(kStart + Eigen::Vector3d(2.25, 0.0, 0.0)), VoxelState::kUnknown);
}

TEST(TargetMask, SegmentBoxEntryIsWhereTheSegmentFirstMeetsTheBox) {
    const Eigen::AlignedBox3d box(Eigen::Vector3d(1, -1, 0), Eigen::Vector3d(2, 1, 2));
    const Eigen::Vector3d o(0, 0, 1);
    EXPECT_DOUBLE_EQ(segment_box_entry(box, o, Eigen::Vector3d(4, 0, 0)), 0.25);
    EXPECT_DOUBLE_EQ(segment_box_entry(box, o, Eigen::Vector3d(2, 0.5, 0.5)), 0.5);
    EXPECT_LT(segment_box_entry(box, o, Eigen::Vector3d(0.5, 0, 0)), 0.0);  // ends before it
    EXPECT_LT(segment_box_entry(box, o, Eigen::Vector3d(4, 8, 0)), 0.0);    // passes beside
    EXPECT_LT(segment_box_entry(box, o, Eigen::Vector3d(0, 3, 0)), 0.0);    // parallel, outside
    EXPECT_DOUBLE_EQ(segment_box_entry(box, Eigen::Vector3d(1.5, 0, 1), Eigen::Vector3d(1, 0, 0)),
                     0.0);  // starts inside
}

// Pitched (the vehicle accelerates or brakes), the plane of the box's nearest corner lies well
// short of its near side: the clear rays must still reach the near side, or a band of unknown
// voxels stays in front of the person the vehicle follows.
TEST(MapIntegrate, MaskedRaysClearUpToTheBoxWithTheCameraTilted) {
    BodyPose body = test::pose_at(kStart);
    body.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(-0.21, Eigen::Vector3d::UnitY()));
    const Eigen::Vector3d person(1.55, 0.05, 0.95);
    const Eigen::AlignedBox3d person_box = person_box_at(person);
    const auto depth = test::render_depth({person_box}, test::camera_to_world(body),
                                          test::small_intrinsics(), kWidth, kHeight);
    auto map = test::make_map<SmallMap>(test_config(), kStart);
    DepthFrame f = test::make_frame(depth, kWidth, kHeight, body, 1.0);
    f.target = person_mask_at(person);
    const IntegrationReport r = map->integrate(f);
    EXPECT_GT(r.readings_masked, 0u);
    // The box (margin 0.3) starts at x = 1.0; its nearest corner's depth plane meets the
    // horizontal ray at x = 0.72.
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(0.85, 0.05, 1.05)), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(0.95, 0.05, 1.05)), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(1.15, 0.05, 1.05)), VoxelState::kUnknown);
}

// The projected rectangle is larger than the box: a reading inside the rectangle and the
// box's depth span whose ray passes beside the box is not the person, and is mapped.
TEST(MapIntegrate, AReadingBesideTheTargetBoxIsMapped) {
    // The camera looks down on the person's box from above its top, so the far top corners
    // set the rectangle's upper edge and the near ones its width.
    const BodyPose body = test::pose_at(Eigen::Vector3d(0.05, 0.05, 2.4));
    const Eigen::Vector3d person(1.55, 0.05, 0.95);
    const Eigen::AlignedBox3d person_box = person_box_at(person);
    const Eigen::AlignedBox3d pole(Eigen::Vector3d(1.45, 0.68, -1), Eigen::Vector3d(1.55, 0.78, 3));
    const auto depth = test::render_depth({person_box, pole}, test::camera_to_world(body),
                                          test::small_intrinsics(), kWidth, kHeight);
    const TargetMask target = person_mask_at(person);
    // Towards the pole 25 degrees left and 10 degrees down: inside the rectangle and the depth
    // span, yet the ray passes the box's top-left edge at y 0.65 > 0.6.
    const ImageMask mask =
        project_target_mask(target, test_config().target_mask_margin, test::camera_to_world(body),
                            test::small_intrinsics(), kWidth, kHeight);
    const double u = 31.5 - 40.0 * std::tan(25.0 * M_PI / 180.0);
    const double v = 23.5 + 40.0 * std::tan(10.0 * M_PI / 180.0) / std::cos(25.0 * M_PI / 180.0);
    ASSERT_TRUE(mask.contains(u, v, 1.4));
    auto map = test::make_map<SmallMap>(test_config(), body.position);
    for (int i = 1; i <= 4; ++i) {
        DepthFrame f = test::make_frame(depth, kWidth, kHeight, body, i);
        f.target = target;
        EXPECT_GT(map->integrate(f).readings_masked, 0u);
    }
    EXPECT_EQ(map->voxel_state(Eigen::Vector3d(1.47, 0.72, 2.15)), VoxelState::kOccupied);
    EXPECT_NE(map->voxel_state(Eigen::Vector3d(1.32, 0.05, 1.85)), VoxelState::kOccupied);
}

// A trunk the person runs past, a little in front of them, its face 0.6 m to the side of their
// centre: the tracker's mask (radius 0.4 m) with the boards' 0.3 m margin hides it (a vehicle
// following then learns of it late); 0.15 m maps it, and still masks the person (0.25 m). The
// boards keep 0.3 m: over the Table II campaign the smaller margin moved one contact from Kestrel's
// own prediction to the true future (docs/benchmarks.md).
TEST(MapIntegrate, ATrunkBesideThePersonIsMappedWithAFifteenCentimetreMaskMargin) {
    const BodyPose body = test::pose_at(kStart);
    const Eigen::Vector3d person(1.55, 0.05, 0.95);
    const Eigen::AlignedBox3d trunk(Eigen::Vector3d(1.0, 0.65, -1), Eigen::Vector3d(1.2, 0.85, 3));
    const auto depth =
        test::render_depth({person_box_at(person), trunk}, test::camera_to_world(body),
                           test::small_intrinsics(), kWidth, kHeight);
    for (const double margin : {0.3, 0.15}) {
        MapConfig c = test_config();
        c.target_mask_margin = margin;
        auto map = test::make_map<SmallMap>(c, kStart);
        TargetMask target;
        target.enabled = true;
        target.center = person;  // radius and height: the tracker's (0.4 m, 1.8 m)
        IntegrationReport r;
        for (int i = 1; i <= 4; ++i) {
            DepthFrame f = test::make_frame(depth, kWidth, kHeight, body, i);
            f.target = target;
            r = map->integrate(f);
        }
        EXPECT_GT(r.readings_masked, 0u) << margin;
        EXPECT_NE(map->voxel_state(Eigen::Vector3d(1.32, 0.05, 1.05)), VoxelState::kOccupied)
            << margin;
        const VoxelState trunk_face = map->voxel_state(Eigen::Vector3d(1.02, 0.72, 1.05));
        if (margin > 0.2) {
            EXPECT_NE(trunk_face, VoxelState::kOccupied);
        } else {
            EXPECT_EQ(trunk_face, VoxelState::kOccupied);
        }
    }
}

TEST(MapIntegrate, PointCloudTargetMaskUsesTheWorldBox) {
    auto map = test::make_map<SmallMap>(test_config(), kStart);
    std::vector<Eigen::Vector3d> points = {{1.5, 0.0, 0.0}, {1.5, 1.5, 0.0}};
    PointCloudFrame f = cloud(points, 1.0);
    f.target.enabled = true;
    f.target.center = kStart + Eigen::Vector3d(1.5, 0.0, 0.0);
    const IntegrationReport r = map->integrate(f);
    EXPECT_EQ(r.readings_masked, 1u);
    EXPECT_EQ(r.voxels_hit, 1u);
    // The masked point clears its ray up to the box (half width 0.4 + margin 0.3).
    EXPECT_EQ(map->voxel_state(kStart + Eigen::Vector3d(0.75, 0.0, 0.0)), VoxelState::kFree);
    EXPECT_EQ(map->voxel_state(kStart + Eigen::Vector3d(1.05, 0.0, 0.0)), VoxelState::kUnknown);
}

}  // namespace
}  // namespace kestrel::map
