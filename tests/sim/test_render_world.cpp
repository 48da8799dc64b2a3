#include <gtest/gtest.h>

#include <memory>

#include "base/rng.hpp"
#include "map/rolling_map.hpp"
#include "platform_linux/sim/render_world.hpp"

namespace kestrel::sim {
namespace {

using Map = map::RollingMap<256, 32, 1024>;

// A rendered world must be safe (what the world blocks with a margin is blocked in the map) and
// close (nearly everything clearly free in the world is free in the map).
TEST(RenderWorld, RenderedMapAgreesWithTheAnalyticWorld) {
    const World world = World::generate(WorldConfig(), 17, {});
    ASSERT_GT(world.placed(), 100);
    auto map = std::make_unique<Map>();
    ASSERT_EQ(map->init(map::MapConfig(), Eigen::Vector3d(0, 0, 1)), Status::kOk);
    const Eigen::AlignedBox3d arena(Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(10, 10, 3));
    EXPECT_GT(render_world(world, arena, *map), 1000);
    Rng rng(3);
    int clearly_free = 0, agreed_free = 0;
    for (int i = 0; i < 20000; ++i) {
        const Eigen::Vector3d p(rng.uniform(-9.5, 9.5), rng.uniform(-9.5, 9.5),
                                rng.uniform(0.5, 2.5));
        if (!world.is_free(p)) {
            // The world inflates boxes as larger boxes (square corners), the map by a sphere, so
            // only points blocked with a margin must be blocked in the map too.
            bool deep = true;
            for (const Eigen::Vector3d& d :
                 {Eigen::Vector3d(0.13, 0.13, 0), Eigen::Vector3d(-0.13, 0.13, 0),
                  Eigen::Vector3d(0.13, -0.13, 0), Eigen::Vector3d(-0.13, -0.13, 0),
                  Eigen::Vector3d(0, 0, 0.13), Eigen::Vector3d(0, 0, -0.13)}) {
                deep = deep && !world.is_free(p + d);
            }
            if (deep) {
                EXPECT_FALSE(map->is_free(p)) << p.transpose();
            }
            continue;
        }
        // Free with a margin of two voxels in the world: the voxelized map should agree.
        const Eigen::AlignedBox3d around(p - Eigen::Vector3d::Constant(0.2),
                                         p + Eigen::Vector3d::Constant(0.2));
        if (!world.is_box_free(around)) continue;
        ++clearly_free;
        agreed_free += map->is_free(p) ? 1 : 0;
    }
    ASSERT_GT(clearly_free, 5000);
    EXPECT_GT(static_cast<double>(agreed_free) / clearly_free, 0.99);
}

}  // namespace
}  // namespace kestrel::sim
