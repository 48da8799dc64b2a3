#include "predict_eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "board_config.hpp"
#include "predict/bezier_regression.hpp"
#include "predict/kalman_cv.hpp"
#include "predict/polynomial_regression.hpp"
#include "predict/target_predictor.hpp"

namespace kestrel::bench {

std::unique_ptr<predict::PredictionMethod> make_bezier(const char* name) {
    return std::make_unique<predict::BezierRegression>(name);
}
void as_is(predict::PredictorConfig&) {}

namespace {

constexpr double kObservationPeriod = 0.05;  // 20 Hz
constexpr std::size_t kFutureSamples = 50;   // L_f
constexpr double kFutureStep = 0.05;         // t_s

std::unique_ptr<predict::PredictionMethod> make_chen(const char*) {
    return std::make_unique<predict::PolynomialRegression>();
}
std::unique_ptr<predict::PredictionMethod> make_kf(const char*) {
    return std::make_unique<predict::ConstantVelocityKalman>();
}
void pinned(predict::PredictorConfig& c) { c.pin_latest = true; }
// Chosen by `kestrel_bench predict_tune` on seeds disjoint from the benchmark's: a faster decay
// of the observation weights (k_t 1.2 -> 0.3) is the only change that helped consistently.
void recent(predict::PredictorConfig& c) { c.time_weight = 0.3; }

}  // namespace

std::vector<Mission> make_missions(int count, double sigma, const sim::TargetMotionConfig& motion,
                                   const SeedPlan& seeds) {
    std::vector<Mission> missions(static_cast<std::size_t>(count));
    for (std::size_t k = 0; k < missions.size(); ++k) {
        Mission& mission = missions[k];
        mission.truth = sim::TargetMotion::generate(motion, seeds.path_base + k, kMissionSeconds);
        mission.samples_per_observation =
            static_cast<std::size_t>(std::lround(kObservationPeriod / motion.step_s));
        Rng noise(seeds.noise_base + k * 7919 +
                  static_cast<std::uint64_t>(std::lround(sigma * 1000.0)));
        for (std::size_t i = 0; i < mission.truth.size(); i += mission.samples_per_observation) {
            predict::TargetObservation o;
            o.stamp = Timestamp::from_seconds(mission.truth[i].t);
            const Eigen::Vector3d e(noise.normal(), noise.normal(), noise.normal());
            o.position = mission.truth[i].position + e * sigma;
            mission.observations.push_back(o);
        }
    }
    return missions;
}

const std::vector<MethodSpec>& prediction_methods() {
    static const std::vector<MethodSpec> methods = {
        {"bezier", as_is, make_bezier},         {"bezier_pinned", pinned, make_bezier},
        {"chen2016", as_is, make_chen},         {"kf_cv", as_is, make_kf},
        {"bezier_recent", recent, make_bezier},
    };
    return methods;
}

MethodResult evaluate(const MethodSpec& spec, const predict::PredictorConfig& common,
                      const std::vector<Mission>& missions) {
    MethodResult out;
    predict::PredictorConfig config = common;
    spec.adjust(config);
    for (const Mission& mission : missions) {
        const auto method = spec.make(spec.name);
        auto predictor =
            std::make_unique<predict::TargetPredictor<board::kObservationQueue>>(*method);
        if (predictor->configure(config) != Status::kOk) return out;
        const std::size_t step = mission.samples_per_observation;
        const auto stride = static_cast<std::size_t>(
            std::lround(kFutureStep / (kObservationPeriod / static_cast<double>(step))));
        for (std::size_t k = 0; k < mission.observations.size(); ++k) {
            const auto start = std::chrono::steady_clock::now();
            const predict::ObserveResult r = predictor->observe(mission.observations[k]);
            const auto stop = std::chrono::steady_clock::now();
            const std::size_t now_index = k * step;
            const bool scored = k + 1 >= config.window &&
                                now_index + kFutureSamples * stride < mission.truth.size();
            if (!scored) continue;
            if (r.fitted) {
                out.fit_us.push_back(
                    std::chrono::duration<double, std::micro>(stop - start).count());
                out.iterations.push_back(r.fit.solver_iterations);
            }
            const predict::TargetPrediction& p = predictor->prediction();
            if (!p.has_value()) continue;
            double error = 0.0;
            for (std::size_t i = 1; i <= kFutureSamples; ++i) {
                const sim::TargetSample& truth = mission.truth[now_index + i * stride];
                error += (p.position(Timestamp::from_seconds(truth.t)) - truth.position).norm();
            }
            out.error_sum += error / static_cast<double>(kFutureSamples);
            ++out.predictions;
        }
        out.degraded += predictor->stats().degraded_fits;
        out.failed += predictor->stats().failed_fits;
        out.rejected += predictor->rejects().total();
    }
    return out;
}

double truth_cv_error(const std::vector<Mission>& missions, std::size_t window) {
    double sum = 0.0;
    std::size_t count = 0;
    for (const Mission& mission : missions) {
        const std::size_t step = mission.samples_per_observation;
        const auto stride = static_cast<std::size_t>(
            std::lround(kFutureStep / (kObservationPeriod / static_cast<double>(step))));
        for (std::size_t k = window - 1; k < mission.observations.size(); ++k) {
            const std::size_t now_index = k * step;
            if (now_index + kFutureSamples * stride >= mission.truth.size()) break;
            const sim::TargetSample& now = mission.truth[now_index];
            double error = 0.0;
            for (std::size_t i = 1; i <= kFutureSamples; ++i) {
                const sim::TargetSample& future = mission.truth[now_index + i * stride];
                error +=
                    (now.position + now.velocity * (future.t - now.t) - future.position).norm();
            }
            sum += error / static_cast<double>(kFutureSamples);
            ++count;
        }
    }
    return count ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace kestrel::bench
