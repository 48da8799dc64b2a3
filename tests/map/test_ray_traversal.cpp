// 3-D DDA against a brute-force reference: the cells a segment passes through.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "base/rng.hpp"
#include "map/voxel_grid.hpp"

namespace kestrel::map {
namespace {

using Key = std::tuple<int, int, int>;

std::vector<CellIndex> dda(const GridGeometry& g, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
    std::vector<CellIndex> cells;
    traverse_segment(g, a, b, [&](const CellIndex& c) {
        cells.push_back(c);
        return true;
    });
    return cells;
}

// Length (in segment parameter) of the part of a -> b inside cell c, or negative if it misses;
// computed in lattice coordinates by slab clipping.
double overlap(const Eigen::Vector3d& ua, const Eigen::Vector3d& ub, const CellIndex& c) {
    double t0 = 0.0, t1 = 1.0;
    const int lo[3] = {c.x, c.y, c.z};
    for (int i = 0; i < 3; ++i) {
        const double d = ub[i] - ua[i];
        if (d == 0.0) {  // in a plane of constant coordinate: cells are half-open
            if (ua[i] < lo[i] || ua[i] >= lo[i] + 1) return -1.0;
            continue;
        }
        double a = (lo[i] - ua[i]) / d, b = (lo[i] + 1 - ua[i]) / d;
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
    }
    return t1 - t0;
}

void expect_matches_reference(const GridGeometry& g, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
    const std::vector<CellIndex> cells = dda(g, a, b);
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), g.cell_of(a));
    EXPECT_EQ(cells.back(), g.cell_of(b));
    std::set<Key> visited;
    for (std::size_t i = 0; i < cells.size(); ++i) {
        EXPECT_TRUE(visited.insert({cells[i].x, cells[i].y, cells[i].z}).second) << "repeat";
        if (i > 0) {
            const int step = std::abs(cells[i].x - cells[i - 1].x) +
                             std::abs(cells[i].y - cells[i - 1].y) +
                             std::abs(cells[i].z - cells[i - 1].z);
            EXPECT_EQ(step, 1) << "not a face neighbour";
        }
    }
    const Eigen::Vector3d ua = g.to_lattice(a), ub = g.to_lattice(b);
    const double length = (ub - ua).norm();
    const double eps = 1e-9 / std::max(length, 1e-9);
    const CellIndex ca = g.cell_of(a), cb = g.cell_of(b);
    for (int x = std::min(ca.x, cb.x) - 1; x <= std::max(ca.x, cb.x) + 1; ++x)
        for (int y = std::min(ca.y, cb.y) - 1; y <= std::max(ca.y, cb.y) + 1; ++y)
            for (int z = std::min(ca.z, cb.z) - 1; z <= std::max(ca.z, cb.z) + 1; ++z) {
                const double o = overlap(ua, ub, CellIndex{x, y, z});
                const bool in_dda = visited.count({x, y, z}) > 0;
                if (o > eps) {
                    EXPECT_TRUE(in_dda) << "missed cell " << x << "," << y << "," << z;
                }
                if (o < -eps) {
                    EXPECT_FALSE(in_dda) << "extra cell " << x << "," << y << "," << z;
                }
            }
}

TEST(RayTraversal, RandomRaysMatchBruteForce) {
    const GridGeometry g(0.1, -0.2);
    Rng rng(42);
    for (int i = 0; i < 400; ++i) {
        const Eigen::Vector3d a(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-0.5, 3.5));
        const Eigen::Vector3d b =
            a + Eigen::Vector3d(rng.uniform(-4.5, 4.5), rng.uniform(-4.5, 4.5), rng.uniform(-2, 2));
        expect_matches_reference(g, a, b);
    }
}

TEST(RayTraversal, OddResolutionAndFarFromOrigin) {
    const GridGeometry g(0.07, 1.3);
    Rng rng(7);
    for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d a(rng.uniform(9990, 10010), rng.uniform(-5010, -4990),
                                rng.uniform(0, 4));
        const Eigen::Vector3d b =
            a + Eigen::Vector3d(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
        expect_matches_reference(g, a, b);
    }
}

TEST(RayTraversal, AxisAlignedAndOnVoxelFaces) {
    const GridGeometry g(0.5, 0.0);
    // Along x inside one row of cells.
    auto cells = dda(g, Eigen::Vector3d(0.25, 0.25, 0.25), Eigen::Vector3d(2.25, 0.25, 0.25));
    ASSERT_EQ(cells.size(), 5u);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(cells[static_cast<std::size_t>(i)], (CellIndex{i, 0, 0}));
    // Backwards along z.
    cells = dda(g, Eigen::Vector3d(0.25, 0.25, 1.75), Eigen::Vector3d(0.25, 0.25, 0.25));
    ASSERT_EQ(cells.size(), 4u);
    EXPECT_EQ(cells.back(), (CellIndex{0, 0, 0}));
    // Exactly on a face (y = 0.5): the floor rule puts it in the upper cell, and stays there.
    cells = dda(g, Eigen::Vector3d(0.25, 0.5, 0.25), Eigen::Vector3d(1.75, 0.5, 0.25));
    ASSERT_EQ(cells.size(), 4u);
    for (const auto& c : cells) EXPECT_EQ(c.y, 1);
    // Through a corner exactly: the path still steps one face at a time.
    expect_matches_reference(g, Eigen::Vector3d(0.25, 0.25, 0.25),
                             Eigen::Vector3d(1.25, 1.25, 1.25));
    expect_matches_reference(g, Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(1.0, 1.0, 0.0));
    // Ending exactly on a boundary, and negative coordinates.
    expect_matches_reference(g, Eigen::Vector3d(-0.3, -0.7, 0.1), Eigen::Vector3d(-1.5, 0.5, 1.0));
    // Zero length.
    cells = dda(g, Eigen::Vector3d(0.3, 0.3, 0.3), Eigen::Vector3d(0.3, 0.3, 0.3));
    ASSERT_EQ(cells.size(), 1u);
}

TEST(RayTraversal, StopsWhenTheVisitorSaysSo) {
    const GridGeometry g(0.1, 0.0);
    int seen = 0;
    const std::uint32_t visited =
        traverse_segment(g, Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector3d(2.05, 0.05, 0.05),
                         [&](const CellIndex&) { return ++seen < 3; });
    EXPECT_EQ(seen, 3);
    EXPECT_EQ(visited, 3u);
}

}  // namespace
}  // namespace kestrel::map
