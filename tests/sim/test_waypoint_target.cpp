#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "platform_linux/sim/target_motion.hpp"
#include "platform_linux/sim/target_path.hpp"
#include "platform_linux/sim/waypoint_target.hpp"

namespace kestrel::sim {
namespace {

Waypoint wp(double t, double x, double y, double z) { return {t, Eigen::Vector3d(x, y, z)}; }

const std::vector<Waypoint> kPath = {wp(0, 0, 0, 1), wp(2, 3, 0, 1), wp(5, 3, 4, 1.5),
                                     wp(6, 0, 5, 1), wp(9, -2, 1, 1)};

TEST(WaypointTarget, PassesThroughEveryWaypointWithContinuousPositionAndVelocity) {
    const WaypointTarget target(kPath);
    const double eps = 1e-7;
    for (const Waypoint& w : kPath) {
        EXPECT_LT((target.position(w.t) - w.position).norm(), 1e-12);
        EXPECT_LT((target.position(w.t - eps) - target.position(w.t + eps)).norm(), 1e-6);
        if (w.t > kPath.front().t && w.t < kPath.back().t) {
            EXPECT_LT((target.velocity(w.t - eps) - target.velocity(w.t + eps)).norm(), 1e-5);
        }
    }
    // Velocity is the derivative of position.
    for (double t = 0.1; t < 9.0; t += 0.37) {
        const Eigen::Vector3d numeric =
            (target.position(t + 1e-6) - target.position(t - 1e-6)) / 2e-6;
        EXPECT_LT((numeric - target.velocity(t)).norm(), 1e-5) << t;
        const Eigen::Vector3d numeric_acc =
            (target.velocity(t + 1e-6) - target.velocity(t - 1e-6)) / 2e-6;
        EXPECT_LT((numeric_acc - target.acceleration(t)).norm(), 1e-4) << t;
    }
}

TEST(WaypointTarget, TangentRuleWithZeroTangentsAtTheEnds) {
    const WaypointTarget target(kPath);
    EXPECT_EQ(target.tangent(0), Eigen::Vector3d::Zero());
    EXPECT_EQ(target.tangent(kPath.size() - 1), Eigen::Vector3d::Zero());
    for (std::size_t i = 1; i + 1 < kPath.size(); ++i) {
        const Eigen::Vector3d expected =
            (kPath[i + 1].position - kPath[i - 1].position) / (kPath[i + 1].t - kPath[i - 1].t);
        EXPECT_LT((target.tangent(i) - expected).norm(), 1e-12);
        EXPECT_LT((target.velocity(kPath[i].t) - expected).norm(), 1e-9);
    }
    EXPECT_EQ(target.velocity(0.0), Eigen::Vector3d::Zero());
}

TEST(WaypointTarget, AWaypointEqualToANeighbourIsAStop) {
    // Waits at (2, 0, 1) from t = 2 to t = 4.
    const WaypointTarget target({wp(0, 0, 0, 1), wp(2, 2, 0, 1), wp(4, 2, 0, 1), wp(6, 4, 2, 1)});
    EXPECT_EQ(target.tangent(1), Eigen::Vector3d::Zero());
    EXPECT_EQ(target.tangent(2), Eigen::Vector3d::Zero());
    for (double t = 2.0; t <= 4.0; t += 0.25) {
        EXPECT_LT((target.position(t) - Eigen::Vector3d(2, 0, 1)).norm(), 1e-12) << t;
        EXPECT_LT(target.velocity(t).norm(), 1e-12) << t;
    }
}

TEST(WaypointTarget, WaitsAtTheFirstBeforeAndHoldsTheLastAfter) {
    const WaypointTarget target(kPath);
    EXPECT_EQ(target.position(-5.0), kPath.front().position);
    EXPECT_EQ(target.velocity(-5.0), Eigen::Vector3d::Zero());
    for (double t : {9.0, 9.5, 100.0}) {
        EXPECT_EQ(target.position(t), kPath.back().position);
        EXPECT_EQ(target.velocity(t), Eigen::Vector3d::Zero());
        EXPECT_EQ(target.acceleration(t), Eigen::Vector3d::Zero());
    }
    EXPECT_DOUBLE_EQ(target.start_time(), 0.0);
    EXPECT_DOUBLE_EQ(target.end_time(), 9.0);
}

TEST(WaypointTarget, SingleWaypointStaysPutAndBadInputThrows) {
    const WaypointTarget one({wp(3, 1, 2, 1)});
    EXPECT_EQ(one.position(0.0), Eigen::Vector3d(1, 2, 1));
    EXPECT_EQ(one.position(10.0), Eigen::Vector3d(1, 2, 1));
    EXPECT_THROW(WaypointTarget({}), std::invalid_argument);
    EXPECT_THROW(WaypointTarget({wp(0, 0, 0, 1), wp(0, 1, 0, 1)}), std::invalid_argument);
    EXPECT_THROW(WaypointTarget({wp(0, 0, 0, 1), wp(1, NAN, 0, 1)}), std::invalid_argument);
}

TEST(SampledTargetPath, InterpolatesTargetMotionSamplesContinuously) {
    TargetMotionConfig config;
    const auto samples = TargetMotion::generate(config, 3, 10.0);
    const SampledTargetPath path(samples, config.step_s);
    for (std::size_t i = 0; i < samples.size(); i += 97) {
        EXPECT_LT((path.position(samples[i].t) - samples[i].position).norm(), 1e-9);
        if (i > 0 && i + 1 < samples.size()) {
            EXPECT_LT((path.velocity(samples[i].t) - samples[i].velocity).norm(), 1e-9);
        }
    }
    // Between samples: close to both neighbours, derivative consistent.
    const double t = 4.123;
    const Eigen::Vector3d numeric = (path.position(t + 1e-6) - path.position(t - 1e-6)) / 2e-6;
    EXPECT_LT((numeric - path.velocity(t)).norm(), 1e-5);
    EXPECT_EQ(path.position(50.0), samples.back().position);
    EXPECT_EQ(path.velocity(50.0), Eigen::Vector3d::Zero());
    EXPECT_EQ(path.position(-1.0), samples.front().position);
}

}  // namespace
}  // namespace kestrel::sim
