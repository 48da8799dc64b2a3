// Shared by the prediction suites: the Table I protocol (missions of human-like target motion
// observed at 20 Hz with Gaussian noise; error = mean over 50 samples at 0.05 s of the distance
// between prediction and truth) and the methods under test.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "bench_stats.hpp"
#include "platform_linux/sim/target_motion.hpp"
#include "predict/prediction_method.hpp"

namespace kestrel::bench {

struct Mission {
    std::vector<sim::TargetSample> truth;                  // on the generator's grid
    std::vector<predict::TargetObservation> observations;  // noisy, 20 Hz
    std::size_t samples_per_observation = 5;
};

struct SeedPlan {
    std::uint64_t path_base;
    std::uint64_t noise_base;
};
// The benchmark's seeds, and disjoint ones for tuning variants (never tune on the benchmark).
inline constexpr SeedPlan kBenchmarkSeeds{1000, 5000};
inline constexpr SeedPlan kTuningSeeds{91000, 95000};
inline constexpr double kMissionSeconds = 32.0;

std::vector<Mission> make_missions(int count, double sigma, const sim::TargetMotionConfig& motion,
                                   const SeedPlan& seeds);

struct MethodSpec {
    const char* name;
    // Applied on top of the common configuration (pinning, the variant's tuned weights).
    void (*adjust)(predict::PredictorConfig& config);
    std::unique_ptr<predict::PredictionMethod> (*make)(const char* name);
};

// bezier, bezier_pinned, chen2016, kf_cv, then Kestrel's variants.
const std::vector<MethodSpec>& prediction_methods();
// The Bezier regression under `name`, and the configuration edit that leaves it as it is (the
// benchmark's and the tuner's default method).
std::unique_ptr<predict::PredictionMethod> make_bezier(const char* name);
void as_is(predict::PredictorConfig& config);

struct MethodResult {
    double error_sum = 0.0;
    std::size_t predictions = 0;
    std::vector<double> fit_us;
    std::vector<double> iterations;
    std::uint64_t degraded = 0;
    std::uint64_t failed = 0;
    std::uint64_t rejected = 0;
    double mean_error() const {
        return predictions ? error_sum / static_cast<double>(predictions) : 0.0;
    }
};

MethodResult evaluate(const MethodSpec& spec, const predict::PredictorConfig& common,
                      const std::vector<Mission>& missions);

// Reference, not a predictor: the true position and velocity extrapolated at constant velocity.
// What is left is the target's own manoeuvring over the horizon, which no method can know.
double truth_cv_error(const std::vector<Mission>& missions, std::size_t window);

}  // namespace kestrel::bench
