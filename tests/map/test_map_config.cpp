// Map parameters: schema defaults, validation against the instantiation, log-odds quantization.
#include <gtest/gtest.h>

#include <cmath>

#include "map/map_config.hpp"
#include "map_test_support.hpp"
#include "params/params.hpp"

namespace kestrel::map {
namespace {

TEST(MapConfig, DefaultsEqualTheSchema) {
    const MapConfig from_schema = MapConfig::from_params(Params{});
    const MapConfig defaults;
    EXPECT_EQ(from_schema.resolution, defaults.resolution);
    EXPECT_EQ(from_schema.z_min, defaults.z_min);
    EXPECT_EQ(from_schema.z_max, defaults.z_max);
    EXPECT_EQ(from_schema.ground_z, defaults.ground_z);
    EXPECT_EQ(from_schema.ceiling_enabled, defaults.ceiling_enabled);
    EXPECT_EQ(from_schema.ceiling_z, defaults.ceiling_z);
    EXPECT_EQ(from_schema.prob_hit, defaults.prob_hit);
    EXPECT_EQ(from_schema.prob_miss, defaults.prob_miss);
    EXPECT_EQ(from_schema.clamp_min, defaults.clamp_min);
    EXPECT_EQ(from_schema.clamp_max, defaults.clamp_max);
    EXPECT_EQ(from_schema.prob_occupied, defaults.prob_occupied);
    EXPECT_EQ(from_schema.min_range, defaults.min_range);
    EXPECT_EQ(from_schema.max_range, defaults.max_range);
    EXPECT_EQ(from_schema.pixel_skip, defaults.pixel_skip);
    EXPECT_EQ(from_schema.max_rays_per_frame, defaults.max_rays_per_frame);
    EXPECT_EQ(from_schema.inflation_radius, defaults.inflation_radius);
    EXPECT_EQ(from_schema.target_mask_margin, defaults.target_mask_margin);
    EXPECT_EQ(from_schema.free_bubble_radius, defaults.free_bubble_radius);
    EXPECT_EQ(from_schema.unknown_policy, defaults.unknown_policy);
    EXPECT_EQ(from_schema.unknown_near_radius, defaults.unknown_near_radius);
    EXPECT_EQ(from_schema.clear_footprint, defaults.clear_footprint);
}

TEST(MapConfig, DefaultsFitEveryBoardsMap) {
    const MapConfig c;
    EXPECT_EQ(c.validate(32, 80000), Status::kOk);  // sitl / jetson
    EXPECT_EQ(c.validate(32, 20000), Status::kOk);  // rpi4
    MapConfig limited = c;
    limited.max_rays_per_frame = 30000;
    EXPECT_EQ(limited.validate(32, 80000), Status::kOk);
    EXPECT_EQ(limited.validate(32, 20000), Status::kInvalidArgument);  // beyond the capacity
    test::SmallMap map;
    ASSERT_EQ(map.init(c, Eigen::Vector3d::Zero()), Status::kOk);
    EXPECT_EQ(map.ray_budget(), test::SmallMap::kMaxRays);
}

TEST(MapConfig, RejectsAHeightBandThatDoesNotFit) {
    MapConfig c;
    c.max_rays_per_frame = 100;
    EXPECT_EQ(c.validate(31, 100), Status::kInvalidArgument);  // 3.2 m needs 32 cells
    c.z_max = 2.9;
    EXPECT_EQ(c.validate(31, 100), Status::kOk);
    c.z_max = c.z_min;
    EXPECT_EQ(c.validate(64, 100), Status::kInvalidArgument);
    test::TinyMap map;  // 8 cells: 0.8 m
    EXPECT_EQ(map.init(MapConfig{}, Eigen::Vector3d::Zero()), Status::kInvalidArgument);
    EXPECT_FALSE(map.initialized());
    EXPECT_FALSE(map.is_free(Eigen::Vector3d::Zero()));
}

TEST(MapConfig, RejectsValuesOutOfDomain) {
    const auto bad = [](auto edit) {
        MapConfig c;
        c.max_rays_per_frame = 100;
        edit(c);
        return c.validate(32, 100) == Status::kInvalidArgument;
    };
    EXPECT_TRUE(bad([](MapConfig& c) { c.resolution = 0.0; }));
    EXPECT_TRUE(bad([](MapConfig& c) { c.resolution = NAN; }));
    EXPECT_TRUE(bad([](MapConfig& c) { c.prob_hit = 0.4; }));
    EXPECT_TRUE(bad([](MapConfig& c) { c.prob_miss = 0.6; }));
    EXPECT_TRUE(bad([](MapConfig& c) { c.prob_occupied = 0.95; }));  // above the clamp
    EXPECT_TRUE(bad([](MapConfig& c) { c.max_range = 0.1; }));       // below min range
    EXPECT_TRUE(bad([](MapConfig& c) { c.max_range = 7.0; }));       // beyond the merge grid
    EXPECT_TRUE(bad([](MapConfig& c) { c.pixel_skip = 0; }));
    EXPECT_TRUE(bad([](MapConfig& c) { c.inflation_radius = 1.5; }));
    EXPECT_TRUE(bad([](MapConfig& c) { c.unknown_policy = static_cast<UnknownPolicy>(7); }));
    EXPECT_TRUE(bad([](MapConfig& c) { c.max_rays_per_frame = 101; }));
    EXPECT_FALSE(bad([](MapConfig&) {}));
}

TEST(LogOddsTable, QuantizesTheAnchorsValues) {
    const LogOddsTable t = LogOddsTable::from_config(MapConfig{});
    const auto logit = [](double p) { return std::log(p / (1.0 - p)); };
    EXPECT_NEAR(t.hit * t.step, logit(0.65), t.step);
    EXPECT_NEAR(t.miss * t.step, logit(0.35), t.step);
    EXPECT_NEAR(t.clamp_min * t.step, logit(0.12), t.step);
    EXPECT_NEAR(t.clamp_max * t.step, logit(0.90), t.step);
    EXPECT_NEAR(t.occupied * t.step, logit(0.80), t.step);
    // From unknown (prior 0.5): two hits are not enough for 0.80, three are (as unquantized).
    std::int8_t v = LogOddsTable::kUnknown;
    v = t.update(v, t.hit);
    v = t.update(v, t.hit);
    EXPECT_FALSE(t.is_occupied(v));
    v = t.update(v, t.hit);
    EXPECT_TRUE(t.is_occupied(v));
    for (int i = 0; i < 10; ++i) v = t.update(v, t.hit);
    EXPECT_EQ(v, t.clamp_max);
    EXPECT_NEAR(t.probability(v), 0.90, 0.002);
    for (int i = 0; i < 20; ++i) v = t.update(v, t.miss);
    EXPECT_EQ(v, t.clamp_min);
    EXPECT_NEAR(t.probability(v), 0.12, 0.002);
    EXPECT_FALSE(t.is_occupied(LogOddsTable::kUnknown));
}

TEST(MapNames, ToStringCoversEveryValue) {
    EXPECT_STREQ(to_string(UnknownPolicy::kOccupiedNearVehicle), "occupied_near_vehicle");
    EXPECT_STREQ(to_string(VoxelState::kOutside), "outside");
    for (int i = 0; i < static_cast<int>(MapReject::kCount); ++i)
        EXPECT_STRNE(to_string(static_cast<MapReject>(i)), "?");
}

}  // namespace
}  // namespace kestrel::map
