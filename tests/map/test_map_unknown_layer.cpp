// The near-unknown layer against the rule it caches, recomputed by brute force from the map's
// public state after every kind of change: frames (with and without the person's masked box),
// vehicle moves, a widened near radius, rolls and direct writes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "base/rng.hpp"
#include "map/target_mask.hpp"
#include "map_test_support.hpp"

namespace kestrel::map {
namespace {

using test::SmallMap;

constexpr double kInflation = 0.3;
constexpr int kInflationCells = 3;

MapConfig layer_config() {
    MapConfig c;
    c.max_rays_per_frame = 20000;
    c.unknown_policy = UnknownPolicy::kOccupiedNearVehicle;
    c.unknown_inflation_radius = kInflation;
    c.target_mask_margin = 0.1;
    c.free_bubble_radius = 0.8;
    c.clear_footprint = false;
    return c;
}

struct MaskedCells {
    bool valid = false;
    CellIndex lo, hi;
    bool contains(const CellIndex& c) const {
        return valid && c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y && c.z >= lo.z &&
               c.z <= hi.z;
    }
};

double squared(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d d = a - b;
    return (d.x() * d.x() + d.y() * d.y()) + d.z() * d.z();
}

// The rule: an unknown voxel within the near radius of the vehicle blocks every cell within the
// inflation radius; inside the masked box it blocks only itself, within the configured radius.
bool brute_unknown_blocks(const SmallMap& map, const MaskedCells& masked, const CellIndex& c) {
    const double near = map.unknown_near_radius();
    const double configured = map.config().unknown_near_radius;
    const Eigen::Vector3d& vehicle = map.vehicle_position();
    for (int dx = -kInflationCells; dx <= kInflationCells; ++dx)
        for (int dy = -kInflationCells; dy <= kInflationCells; ++dy)
            for (int dz = -kInflationCells; dz <= kInflationCells; ++dz) {
                if (dx * dx + dy * dy + dz * dz > kInflationCells * kInflationCells) continue;
                const CellIndex u{c.x + dx, c.y + dy, c.z + dz};
                if (map.cell_state(u) != VoxelState::kUnknown) continue;
                const double d = squared(map.grid().center_of(u), vehicle);
                if (masked.contains(u)) {
                    if (dx == 0 && dy == 0 && dz == 0 && d <= configured * configured) return true;
                } else if (d <= near * near) {
                    return true;
                }
            }
    return false;
}

// Compares every cell above the ground plane's inflation within 1.6 m (by axis) of the vehicle.
::testing::AssertionResult layer_matches(const SmallMap& map, const MaskedCells& masked) {
    const CellIndex v = map.grid().cell_of(map.vehicle_position());
    int blocked = 0;
    for (int x = v.x - 16; x <= v.x + 16; ++x)
        for (int y = v.y - 16; y <= v.y + 16; ++y)
            for (int z = 6; z < map.levels(); ++z) {
                const CellIndex c{x, y, z};
                if (!map.in_window(c) || map.cell_inflated(c)) continue;
                const Eigen::Vector3d p = map.grid().center_of(c);
                const bool expected = !brute_unknown_blocks(map, masked, c);
                if (map.is_free(p) != expected)
                    return ::testing::AssertionFailure() << "cell " << x << " " << y << " " << z
                                                         << " free " << !expected << " expected";
                const Eigen::AlignedBox3d box(p.array() - 0.02, p.array() + 0.02);
                if (map.is_box_free(box) != expected)
                    return ::testing::AssertionFailure() << "box at " << x << " " << y << " " << z;
                blocked += expected ? 0 : 1;
            }
    return ::testing::AssertionSuccess() << blocked << " blocked";
}

TEST(MapUnknownLayer, EqualsBruteForceThroughFramesMovesRollsAndWrites) {
    Rng rng(20261224);
    auto map = test::make_map<SmallMap>(layer_config(), Eigen::Vector3d(0.05, 0.05, 1.2));
    MaskedCells masked;
    double stamp = 0.0;
    int blocked_steps = 0;
    for (int step = 0; step < 30; ++step) {
        const Eigen::Vector3d centre = map->bounds().center();
        const Eigen::Vector3d vehicle(centre.x() + rng.uniform(-1.0, 1.0),
                                      centre.y() + rng.uniform(-1.0, 1.0), rng.uniform(0.8, 2.0));
        switch (step % 5) {
            case 0: {  // a frame of random points, the person masked in every other one
                std::vector<Eigen::Vector3d> points;
                for (int i = 0; i < 300; ++i)
                    points.emplace_back(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0),
                                        rng.uniform(-1.0, 1.5));
                PointCloudFrame f;
                f.stamp = Timestamp::from_seconds(stamp += 0.1);
                f.points = points.data();
                f.count = points.size();
                f.body = test::pose_at(vehicle);
                f.target.enabled = step % 10 == 0;
                f.target.center = vehicle + Eigen::Vector3d(rng.uniform(0.8, 2.0), 0.0, 0.0);
                f.target.radius = 0.25;
                ASSERT_EQ(map->integrate(f).status, Status::kOk);
                masked.valid = f.target.enabled;
                const Eigen::AlignedBox3d box =
                    target_box(f.target, map->config().target_mask_margin);
                masked.lo = map->grid().cell_of(box.min());
                masked.hi = map->grid().cell_of(box.max());
                break;
            }
            case 1:
                ASSERT_TRUE(map->set_vehicle_position(vehicle));
                break;
            case 2:
                map->set_unknown_near_radius(rng.uniform(0.5, 3.0));
                break;
            case 3:  // a roll of up to 8 cells each way, or a jump of a whole window
                if (step == 18) {
                    ASSERT_TRUE(map->recenter(centre + Eigen::Vector3d(9.0, 0.0, 0.0)));
                    masked.valid = false;  // nothing survives a jump, the masked box neither
                } else {
                    ASSERT_TRUE(
                        map->recenter(centre + Eigen::Vector3d(rng.uniform(-0.8, 0.8),
                                                               rng.uniform(-0.8, 0.8), 0.0)));
                }
                ASSERT_TRUE(map->set_vehicle_position(map->bounds().center() +
                                                      Eigen::Vector3d(0.0, 0.0, -0.3)));
                break;
            default:
                map->mark_free_sphere(vehicle, rng.uniform(0.2, 0.8));
                break;
        }
        const std::uint64_t rebuilds = map->unknown_layer_stats().rebuilds;
        const ::testing::AssertionResult result = layer_matches(*map, masked);
        ASSERT_TRUE(result) << "step " << step;
        // Thousands of queries, at most one rebuild; none while nothing changes.
        EXPECT_LE(map->unknown_layer_stats().rebuilds, rebuilds + 1);
        const std::uint64_t after = map->unknown_layer_stats().rebuilds;
        const Eigen::Vector3d& at = map->vehicle_position();
        (void)map->is_free(at);
        (void)map->is_box_free(Eigen::AlignedBox3d(at.array() - 0.3, at.array() + 0.3));
        (void)map->is_segment_free(at, at + Eigen::Vector3d(1.0, 0.5, 0.0));
        EXPECT_EQ(map->unknown_layer_stats().rebuilds, after);

        blocked_steps += std::string(result.message()).rfind("0 blocked", 0) == 0 ? 0 : 1;
    }
    EXPECT_GT(blocked_steps, 20);  // the comparison covered blocked cells, not only free ones
}

}  // namespace
}  // namespace kestrel::map
