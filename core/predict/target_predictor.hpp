// The predictor front end: checks every observation, keeps the window of the newest ones, gates
// outliers against the current prediction, and refits with the chosen method. Rejected input
// never reaches the fit; a failed fit leaves the previous prediction in place, marked stale.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/reject_counter.hpp"
#include "base/static_vector.hpp"
#include "predict/prediction_method.hpp"

namespace kestrel::predict {

struct PredictorStats {
    std::uint64_t accepted = 0;
    std::uint64_t fits = 0;
    std::uint64_t optimal_fits = 0;
    std::uint64_t degraded_fits = 0;
    std::uint64_t failed_fits = 0;
    std::uint64_t gap_restarts = 0;      // window restarted after a long gap in observations
    std::uint64_t outlier_restarts = 0;  // window restarted after persistent "outliers"
    int max_solver_iterations = 0;
};

struct ObserveResult {
    bool accepted = false;
    ObservationReject reason = ObservationReject::kCount;  // valid when !accepted
    bool fitted = false;                                   // a fit ran on this observation
    FitReport fit;
};

class TargetPredictorBase {
  public:
    TargetPredictorBase(const TargetPredictorBase&) = delete;
    TargetPredictorBase& operator=(const TargetPredictorBase&) = delete;

    // kInvalidArgument when the configuration does not fit the window's capacity; the previous
    // configuration stays in force.
    Status configure(const PredictorConfig& config);
    const PredictorConfig& config() const { return config_; }

    ObserveResult observe(const TargetObservation& observation);
    void restart();

    const TargetPrediction& prediction() const { return prediction_; }
    const RejectCounter<ObservationReject>& rejects() const { return rejects_; }
    const PredictorStats& stats() const { return stats_; }
    const IVector<TargetObservation>& window() const { return window_; }
    const PredictionMethod& method() const { return method_; }

  protected:
    TargetPredictorBase(IVector<TargetObservation>& window, PredictionMethod& method)
        : window_(window), method_(method) {}
    ~TargetPredictorBase() = default;

  private:
    bool is_outlier(const TargetObservation& observation) const;
    void restart_with(const TargetObservation& observation);

    IVector<TargetObservation>& window_;
    PredictionMethod& method_;
    PredictorConfig config_;
    TargetPrediction prediction_;
    TargetPrediction candidate_;
    RejectCounter<ObservationReject> rejects_;
    PredictorStats stats_;
    int consecutive_outliers_ = 0;
};

namespace detail {
// Constructed before TargetPredictorBase, which keeps a reference to it.
template <std::size_t Capacity>
struct ObservationStorage {
    StaticVector<TargetObservation, Capacity> observations;
};
}  // namespace detail

// Capacity is the board's observation queue (board::kObservationQueue).
template <std::size_t Capacity>
class TargetPredictor : private detail::ObservationStorage<Capacity>, public TargetPredictorBase {
    static_assert(Capacity >= kMinObservations && Capacity <= kMaxWindow,
                  "observation window capacity out of range");
    using Storage = detail::ObservationStorage<Capacity>;

  public:
    explicit TargetPredictor(PredictionMethod& method)
        : Storage(), TargetPredictorBase(Storage::observations, method) {}
};

}  // namespace kestrel::predict
