// One way of turning a window of observations into a prediction. The window handling, input
// checks and outlier gate are shared (TargetPredictor); methods only fit.
#pragma once

#include <cstdint>

#include "base/static_vector.hpp"
#include "predict/observation.hpp"
#include "predict/prediction.hpp"
#include "predict/predictor_config.hpp"

namespace kestrel::predict {

enum class FitOutcome : std::uint8_t {
    kOptimal,   // solved to optimality
    kDegraded,  // the work budget ran out; the answer is feasible but not optimal
    kFailed,    // no usable answer (the caller keeps its previous prediction)
};

struct FitReport {
    FitOutcome outcome = FitOutcome::kFailed;
    int solver_iterations = 0;  // summed over the axes (0 for methods without a solver)
};

class PredictionMethod {
  public:
    virtual ~PredictionMethod() = default;
    virtual const char* name() const = 0;
    // Fits the window (oldest first, strictly increasing stamps, size >= kMinObservations) and
    // writes `out` unless the outcome is kFailed.
    virtual FitReport fit(const IVector<TargetObservation>& window, const PredictorConfig& config,
                          TargetPrediction& out) = 0;
    // The window was restarted: forget warm starts and filter state.
    virtual void reset() {}
};

}  // namespace kestrel::predict
