#include "predict/target_predictor.hpp"

namespace kestrel::predict {

Status TargetPredictorBase::configure(const PredictorConfig& config) {
    const Status status = config.validate(window_.capacity());
    if (status != Status::kOk) return status;
    config_ = config;
    // A shorter window takes effect at once; the newest observations are kept.
    while (window_.size() > config_.window) window_.erase(0);
    return Status::kOk;
}

void TargetPredictorBase::restart() {
    window_.clear();
    method_.reset();
    prediction_.clear();
    consecutive_outliers_ = 0;
}

void TargetPredictorBase::restart_with(const TargetObservation& observation) {
    restart();
    (void)window_.push_back(observation);
}

bool TargetPredictorBase::is_outlier(const TargetObservation& observation) const {
    if (!prediction_.has_value() || window_.empty()) return false;
    const double elapsed = (observation.stamp - window_.back().stamp).seconds();
    const double allowed = config_.outlier_margin_m + config_.outlier_speed * elapsed;
    const double deviation =
        (observation.position - prediction_.position(observation.stamp)).norm();
    return !(deviation <= allowed);
}

ObserveResult TargetPredictorBase::observe(const TargetObservation& observation) {
    ObserveResult result;
    const auto reject = [&](ObservationReject reason) {
        rejects_.count(reason);
        prediction_.mark_stale();
        result.reason = reason;
        return result;
    };
    if (!observation.position.allFinite()) return reject(ObservationReject::kNotFinite);

    if (!window_.empty()) {
        const Timestamp newest = window_.back().stamp;
        if (observation.stamp == newest) return reject(ObservationReject::kDuplicateTime);
        if (observation.stamp < newest) return reject(ObservationReject::kOutOfOrder);
    }

    if (!window_.empty() &&
        (observation.stamp - window_.back().stamp).seconds() > config_.max_gap_s) {
        // The old window says nothing about where the target is now.
        ++stats_.gap_restarts;
        restart_with(observation);
    } else if (is_outlier(observation)) {
        rejects_.count(ObservationReject::kOutlier);
        if (++consecutive_outliers_ < config_.outlier_reset_count) {
            prediction_.mark_stale();
            result.reason = ObservationReject::kOutlier;
            return result;
        }
        // Persistent disagreement: the prediction is what is wrong (e.g. the target was
        // re-detected elsewhere). Start again from this observation.
        ++stats_.outlier_restarts;
        restart_with(observation);
    } else {
        consecutive_outliers_ = 0;
        if (window_.size() >= config_.window) window_.erase(0);
        (void)window_.push_back(observation);
    }
    result.accepted = true;
    ++stats_.accepted;

    if (window_.size() < kMinObservations) return result;
    result.fitted = true;
    result.fit = method_.fit(window_, config_, candidate_);
    ++stats_.fits;
    if (result.fit.solver_iterations > stats_.max_solver_iterations) {
        stats_.max_solver_iterations = result.fit.solver_iterations;
    }
    switch (result.fit.outcome) {
        case FitOutcome::kOptimal:
            ++stats_.optimal_fits;
            prediction_ = candidate_;
            break;
        case FitOutcome::kDegraded:
            ++stats_.degraded_fits;
            prediction_ = candidate_;
            break;
        case FitOutcome::kFailed:
            ++stats_.failed_fits;
            prediction_.mark_stale();
            break;
    }
    return result;
}

}  // namespace kestrel::predict
