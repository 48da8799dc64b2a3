#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "alloc_guard.hpp"
#include "base/rng.hpp"
#include "predict/bezier_regression.hpp"
#include "predict/kalman_cv.hpp"
#include "predict/polynomial_regression.hpp"
#include "predict/target_predictor.hpp"
#include "predict_test_support.hpp"

namespace kestrel::predict {
namespace {

using test::at;

Eigen::Vector3d walk(double t) { return {1.3 * t, 2.0 * std::sin(0.4 * t), 1.0}; }

class TargetPredictorTest : public ::testing::Test {
  protected:
    void SetUp() override { ASSERT_EQ(predictor_.configure(PredictorConfig()), Status::kOk); }
    void feed(int count, double t0 = 0.0) {
        for (int i = 0; i < count; ++i) {
            const double t = t0 + 0.05 * i;
            ASSERT_TRUE(predictor_.observe(at(t, walk(t))).accepted) << t;
        }
    }
    BezierRegression method_;
    TargetPredictor<60> predictor_{method_};
};

TEST_F(TargetPredictorTest, NeedsThreeObservationsBeforePredicting) {
    EXPECT_FALSE(predictor_.prediction().has_value());
    feed(2);
    EXPECT_FALSE(predictor_.prediction().has_value());
    EXPECT_EQ(predictor_.stats().fits, 0u);
    const ObserveResult r = predictor_.observe(at(0.1, walk(0.1)));
    EXPECT_TRUE(r.fitted);
    EXPECT_EQ(predictor_.prediction().quality(), PredictionQuality::kGood);
}

TEST_F(TargetPredictorTest, WindowKeepsTheNewestObservations) {
    feed(100);
    EXPECT_EQ(predictor_.window().size(), 30u);
    EXPECT_EQ(predictor_.window().back().stamp, Timestamp::from_seconds(0.05 * 99));
    EXPECT_EQ(predictor_.stats().fits, 98u);
}

TEST_F(TargetPredictorTest, RejectsNonFinitePositionsAndKeepsThePredictionAsStale) {
    feed(40);
    const Eigen::Vector3d before = predictor_.prediction().position(Timestamp::from_seconds(2.5));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(predictor_.observe(at(2.0, {nan, 0, 0})).reason, ObservationReject::kNotFinite);
    EXPECT_EQ(predictor_.observe(at(2.05, {0, inf, 0})).reason, ObservationReject::kNotFinite);
    EXPECT_EQ(predictor_.rejects().get(ObservationReject::kNotFinite), 2u);
    EXPECT_EQ(predictor_.prediction().quality(), PredictionQuality::kStale);
    EXPECT_EQ(predictor_.prediction().position(Timestamp::from_seconds(2.5)), before);
    EXPECT_EQ(predictor_.window().size(), 30u);
    // The next good observation refits and the prediction is good again.
    EXPECT_TRUE(predictor_.observe(at(2.1, walk(2.1))).accepted);
    EXPECT_EQ(predictor_.prediction().quality(), PredictionQuality::kGood);
}

TEST_F(TargetPredictorTest, RejectsDuplicateAndOutOfOrderTimestamps) {
    feed(10);
    const double newest = 0.45;
    EXPECT_EQ(predictor_.observe(at(newest, walk(newest))).reason,
              ObservationReject::kDuplicateTime);
    EXPECT_EQ(predictor_.observe(at(0.2, walk(0.2))).reason, ObservationReject::kOutOfOrder);
    EXPECT_EQ(predictor_.rejects().total(), 2u);
    EXPECT_EQ(predictor_.window().back().stamp, Timestamp::from_seconds(newest));
}

TEST_F(TargetPredictorTest, GatesImpossibleJumpsThenRestartsWhenTheyPersist) {
    feed(40);
    const Eigen::Vector3d far(500.0, -300.0, 1.0);
    const int reset_count = PredictorConfig().outlier_reset_count;
    for (int i = 0; i < reset_count - 1; ++i) {
        const double t = 2.0 + 0.05 * i;
        const ObserveResult r = predictor_.observe(at(t, far));
        EXPECT_FALSE(r.accepted);
        EXPECT_EQ(r.reason, ObservationReject::kOutlier);
    }
    EXPECT_EQ(predictor_.prediction().quality(), PredictionQuality::kStale);
    EXPECT_EQ(predictor_.rejects().get(ObservationReject::kOutlier),
              static_cast<std::uint64_t>(reset_count - 1));
    // One more at the same place: the target really is there; start again from it.
    const ObserveResult r = predictor_.observe(at(2.0 + 0.05 * reset_count, far));
    EXPECT_TRUE(r.accepted);
    EXPECT_EQ(predictor_.stats().outlier_restarts, 1u);
    EXPECT_EQ(predictor_.window().size(), 1u);
    EXPECT_FALSE(predictor_.prediction().has_value());
}

TEST_F(TargetPredictorTest, SingleOutlierAmongGoodDataIsDroppedWithoutRestart) {
    feed(40);
    EXPECT_FALSE(predictor_.observe(at(2.0, walk(2.0) + Eigen::Vector3d(50, 0, 0))).accepted);
    EXPECT_TRUE(predictor_.observe(at(2.05, walk(2.05))).accepted);
    EXPECT_EQ(predictor_.stats().outlier_restarts, 0u);
    EXPECT_EQ(predictor_.prediction().quality(), PredictionQuality::kGood);
}

TEST_F(TargetPredictorTest, LongGapRestartsTheWindow) {
    feed(40);
    EXPECT_TRUE(predictor_.observe(at(10.0, walk(10.0))).accepted);
    EXPECT_EQ(predictor_.stats().gap_restarts, 1u);
    EXPECT_EQ(predictor_.window().size(), 1u);
    EXPECT_FALSE(predictor_.prediction().has_value());
}

TEST(TargetPredictor, RejectsConfigurationsThatDoNotFit) {
    BezierRegression method;
    TargetPredictor<20> predictor(method);
    PredictorConfig config;
    config.window = 30;  // more than the capacity of 20
    EXPECT_EQ(predictor.configure(config), Status::kInvalidArgument);
    config.window = 20;
    config.degree = 8;
    EXPECT_EQ(predictor.configure(config), Status::kInvalidArgument);
    config.degree = 5;
    config.horizon_s = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(predictor.configure(config), Status::kInvalidArgument);
    config.horizon_s = 2.5;
    EXPECT_EQ(predictor.configure(config), Status::kOk);
}

TEST(TargetPredictor, ConfigComesFromTheParameterSchema) {
    Params params;
    params.predict_window = 25;
    params.predict_pin_latest = true;
    const PredictorConfig config = PredictorConfig::from_params(params);
    EXPECT_EQ(config.window, 25u);
    EXPECT_TRUE(config.pin_latest);
    EXPECT_EQ(config.validate(60), Status::kOk);
}

// A noisy stream through every method: thousands of fits, not one heap allocation.
TEST(TargetPredictor, SteadyStateNeverAllocates) {
    BezierRegression bezier;
    PolynomialRegression chen;
    ConstantVelocityKalman kf;
    PredictionMethod* methods[] = {&bezier, &chen, &kf};
    for (PredictionMethod* method : methods) {
        auto predictor = std::make_unique<TargetPredictor<60>>(*method);
        ASSERT_EQ(predictor->configure(PredictorConfig()), Status::kOk);
        Rng rng(3);
        kestrel::test::NoHeapScope guard(method->name());
        for (int i = 0; i < 3000; ++i) {
            const double t = 0.05 * i;
            Eigen::Vector3d p =
                walk(t) + Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.3;
            if (i % 97 == 0) p.x() = std::numeric_limits<double>::quiet_NaN();
            (void)predictor->observe(at(t, p));
        }
        EXPECT_GT(predictor->stats().fits, 2900u) << method->name();
    }
}

// Same inputs, same outputs, bit for bit.
TEST(TargetPredictor, IsDeterministic) {
    Eigen::Vector3d last[2];
    for (int run = 0; run < 2; ++run) {
        BezierRegression method;
        TargetPredictor<60> predictor(method);
        ASSERT_EQ(predictor.configure(PredictorConfig()), Status::kOk);
        Rng rng(17);
        for (int i = 0; i < 500; ++i) {
            const double t = 0.05 * i;
            (void)predictor.observe(
                at(t, walk(t) + Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.6));
        }
        last[run] = predictor.prediction().position(Timestamp::from_seconds(26.0));
    }
    EXPECT_EQ(last[0].x(), last[1].x());
    EXPECT_EQ(last[0].y(), last[1].y());
    EXPECT_EQ(last[0].z(), last[1].z());
}

}  // namespace
}  // namespace kestrel::predict
