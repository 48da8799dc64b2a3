// Bytes -> a configuration and a stream of observations into the TargetPredictor front end.
//
// Header (6 bytes): method (bits 0..1: bezier, polynomial, Kalman) and window capacity (bit 2:
// the board's queue, else 8); window; degree (bits 0..2) and pin_latest (bit 3); QP iteration
// budget; max gap; outlier reset count. Then 7 bytes per observation:
//   byte 0 bits 0..2 the time step: 0..3 int16 x 100 us (bytes 1..2, negative allowed),
//          4 zero, 5 -1 us, 6 int16 x 2^40 us (huge jumps), 7 33 ms;
//          bits 3..5 the position: 0..4 a walk of int8 x 2 cm steps (bytes 3..5), 5 NaN,
//          6 +-Inf, 7 int8 x 10^(byte 4 % 310) (huge, overflowing to Inf);
//          bits 6..7 == 3: restart() before this observation.
// Timestamps are kept inside +-2^62 us (the monotonic clock's domain: 146 000 years from boot).
// Invariants: no crash; every observation is accepted or rejected with a reason, and the reject
// counters add up; the window stays ordered, finite and within its size; a prediction that has a
// value is finite over its whole validity window; a rejection leaves it stale.
#include <cmath>
#include <cstring>

#include "board_config.hpp"
#include "fuzz_targets.hpp"
#include "predict/bezier_regression.hpp"
#include "predict/kalman_cv.hpp"
#include "predict/polynomial_regression.hpp"
#include "predict/target_predictor.hpp"

namespace kestrel::fuzz {
namespace {

constexpr const char* kPredictorTarget = "predictor_stream";
constexpr std::size_t kHeader = 6;
constexpr std::size_t kRecord = 7;
constexpr std::size_t kMaxRecords = 400;  // keeps one input well under a second
constexpr std::size_t kSmallCapacity = 8;
constexpr std::int64_t kStampLimit = std::int64_t{1} << 62;

std::int16_t get_i16(const std::uint8_t* p) {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}

std::int64_t step_us(const std::uint8_t* r) {
    const std::int64_t raw = get_i16(r + 1);
    switch (r[0] & 7U) {
        case 4:
            return 0;
        case 5:
            return -1;
        case 6:
            return raw * (std::int64_t{1} << 40);
        case 7:
            return 33000;
        default:
            return raw * 100;
    }
}

Eigen::Vector3d next_position(const std::uint8_t* r, const Eigen::Vector3d& last) {
    const unsigned kind = (r[0] >> 3) & 7U;
    const auto s = [&](int i) { return static_cast<double>(static_cast<std::int8_t>(r[3 + i])); };
    Eigen::Vector3d p = last;
    const int axis = r[3] % 3;
    switch (kind) {
        case 5:
            p[axis] = std::nan("");
            break;
        case 6:
            p[axis] = (r[4] & 1U) != 0 ? -HUGE_VAL : HUGE_VAL;
            break;
        case 7:
            p[axis] = s(2) * std::pow(10.0, static_cast<double>(r[4] % 310));
            break;
        default:
            p += 0.02 * Eigen::Vector3d(s(0), s(1), s(2));
            break;
    }
    return p;
}

void check_prediction(const predict::TargetPrediction& prediction) {
    if (!prediction.has_value()) return;
    KESTREL_FUZZ_CHECK(kPredictorTarget, prediction.valid_from() <= prediction.valid_until());
    KESTREL_FUZZ_CHECK(
        kPredictorTarget,
        prediction.degree() >= 0 && prediction.degree() <= predict::TargetPrediction::kMaxDegree);
    KESTREL_FUZZ_CHECK(kPredictorTarget, prediction.coefficients().allFinite());
    const Duration span = prediction.valid_until() - prediction.valid_from();
    constexpr int kSamples = 8;
    for (int i = 0; i <= kSamples; ++i) {
        const Timestamp t = prediction.valid_from() + Duration::from_us(span.us() / kSamples * i);
        KESTREL_FUZZ_CHECK(kPredictorTarget, prediction.covers(t));
        KESTREL_FUZZ_CHECK(kPredictorTarget, prediction.position(t).allFinite());
        KESTREL_FUZZ_CHECK(kPredictorTarget, prediction.velocity(t).allFinite());
        KESTREL_FUZZ_CHECK(kPredictorTarget, prediction.acceleration(t).allFinite());
    }
    KESTREL_FUZZ_CHECK(kPredictorTarget, prediction.position(prediction.valid_until()).allFinite());
}

template <std::size_t Capacity>
void run(predict::PredictionMethod& method, const std::uint8_t* header, const std::uint8_t* data,
         std::size_t records) {
    predict::TargetPredictor<Capacity> predictor(method);
    predict::PredictorConfig config;
    config.window = predict::kMinObservations + header[1] % (Capacity - 1);  // may be too big
    config.degree = 2 + (header[2] & 7U) % 6;
    config.pin_latest = (header[2] & 8U) != 0;
    config.qp_max_iterations = 1 + header[3] % 64;
    config.max_gap_s = 0.05 + 0.05 * (header[4] % 40);
    config.outlier_reset_count = 1 + header[5] % 8;
    const Status configured = predictor.configure(config);
    if (config.window > Capacity) {
        KESTREL_FUZZ_CHECK(kPredictorTarget, configured == Status::kInvalidArgument);
        config.window = Capacity;
        KESTREL_FUZZ_CHECK(kPredictorTarget, predictor.configure(config) == Status::kOk);
    } else {
        KESTREL_FUZZ_CHECK(kPredictorTarget, configured == Status::kOk);
    }

    std::int64_t stamp = 1000000;
    Eigen::Vector3d position(1.0, 2.0, 1.5);
    std::uint64_t calls = 0;
    for (std::size_t n = 0; n < records; ++n) {
        const std::uint8_t* r = data + n * kRecord;
        if ((r[0] >> 6) == 3U) {
            predictor.restart();
            KESTREL_FUZZ_CHECK(kPredictorTarget, predictor.window().size() == 0);
            KESTREL_FUZZ_CHECK(kPredictorTarget, !predictor.prediction().has_value());
        }
        const std::int64_t step = step_us(r);
        stamp = step > 0 ? (stamp > kStampLimit - step ? kStampLimit : stamp + step)
                         : (stamp < -kStampLimit - step ? -kStampLimit : stamp + step);
        const Eigen::Vector3d candidate = next_position(r, position);
        if (candidate.allFinite()) position = candidate;
        predict::TargetObservation observation;
        observation.stamp = Timestamp::from_us(stamp);
        observation.position = candidate;

        const std::uint64_t accepted_before = predictor.stats().accepted;
        const predict::ObserveResult result = predictor.observe(observation);
        ++calls;  // restart() keeps the counters, so they count every call
        const predict::PredictorStats& stats = predictor.stats();
        KESTREL_FUZZ_CHECK(kPredictorTarget,
                           stats.accepted == accepted_before + (result.accepted ? 1 : 0));
        if (!result.accepted) {
            KESTREL_FUZZ_CHECK(kPredictorTarget,
                               result.reason < predict::ObservationReject::kCount);
            KESTREL_FUZZ_CHECK(kPredictorTarget, !result.fitted);
            KESTREL_FUZZ_CHECK(
                kPredictorTarget,
                predictor.prediction().quality() == predict::PredictionQuality::kNone ||
                    predictor.prediction().quality() == predict::PredictionQuality::kStale);
        }
        if (!candidate.allFinite()) KESTREL_FUZZ_CHECK(kPredictorTarget, !result.accepted);
        // An outlier that restarts the window is counted as an outlier and then accepted.
        KESTREL_FUZZ_CHECK(kPredictorTarget, predictor.rejects().total() ==
                                                 calls - stats.accepted + stats.outlier_restarts);
        KESTREL_FUZZ_CHECK(
            kPredictorTarget,
            stats.fits == stats.optimal_fits + stats.degraded_fits + stats.failed_fits);
        KESTREL_FUZZ_CHECK(kPredictorTarget,
                           stats.max_solver_iterations >= result.fit.solver_iterations);
        if (result.fitted) {
            KESTREL_FUZZ_CHECK(kPredictorTarget,
                               predictor.window().size() >= predict::kMinObservations);
        }
        if (result.fitted && result.fit.outcome != predict::FitOutcome::kFailed) {
            KESTREL_FUZZ_CHECK(kPredictorTarget, predictor.prediction().has_value());
            KESTREL_FUZZ_CHECK(kPredictorTarget, predictor.prediction().quality() !=
                                                     predict::PredictionQuality::kStale);
        }

        const IVector<predict::TargetObservation>& window = predictor.window();
        KESTREL_FUZZ_CHECK(kPredictorTarget, window.size() <= predictor.config().window);
        for (std::size_t i = 0; i < window.size(); ++i) {
            KESTREL_FUZZ_CHECK(kPredictorTarget, window[i].position.allFinite());
            if (i > 0) KESTREL_FUZZ_CHECK(kPredictorTarget, window[i - 1].stamp < window[i].stamp);
        }
        check_prediction(predictor.prediction());
    }
}

}  // namespace

int fuzz_predictor_stream(const std::uint8_t* data, std::size_t size) {
    if (size < kHeader) return 0;
    std::size_t records = (size - kHeader) / kRecord;
    if (records > kMaxRecords) records = kMaxRecords;
    // Methods keep warm starts and filter state; a fresh one per input keeps runs independent.
    predict::BezierRegression bezier;
    predict::PolynomialRegression polynomial;
    predict::ConstantVelocityKalman kalman;
    const unsigned which = (data[0] & 3U) % 3;
    predict::PredictionMethod& method = which == 0 ? static_cast<predict::PredictionMethod&>(bezier)
                                        : which == 1
                                            ? static_cast<predict::PredictionMethod&>(polynomial)
                                            : static_cast<predict::PredictionMethod&>(kalman);
    if ((data[0] & 4U) != 0) {
        run<board::kObservationQueue>(method, data, data + kHeader, records);
    } else {
        run<kSmallCapacity>(method, data, data + kHeader, records);
    }
    return 0;
}

}  // namespace kestrel::fuzz
