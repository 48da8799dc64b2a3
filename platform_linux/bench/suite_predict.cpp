// The `predict` suite: the paper's Table I, every method on the same paths and the same noise.
// Fit times are wall-clock per observe() call (input checks + gate + window + fit).
#include <algorithm>
#include <iomanip>
#include <string>

#include "platform_linux/common/params_file.hpp"
#include "predict_eval.hpp"
#include "suites.hpp"

namespace kestrel::bench {

namespace {

// The paper's common parameters for Table I, over the board's defaults for the rest.
bool table_one_config(std::ostream& text, predict::PredictorConfig& config) {
    Params params;
    std::string error;
    if (!platform::load_params_file(platform::board_params_path(), params, error)) {
        text << "predict: " << error << "\n";
        return false;
    }
    config = predict::PredictorConfig::from_params(params);
    config.degree = 5;
    config.window = 30;
    config.horizon_s = 2.5;
    config.regularizer_weight = 15.0;
    return true;
}

}  // namespace

int run_predict_suite(const SuiteArgs& args, nlohmann::json& rows) {
    bool quick = false;
    if (!parse_quick_flag(args, "predict", quick)) return 2;
    std::ostream& text = *args.text;
    predict::PredictorConfig common;
    if (!table_one_config(text, common)) return 1;

    const sim::TargetMotionConfig motion;  // the "medium" scenario
    const int mission_count = quick ? 3 : 30;
    text << "predict: " << mission_count << " missions x " << kMissionSeconds
         << " s; target mean/max speed " << motion.mean_speed << "/" << motion.max_speed
         << " m/s, max accel " << motion.max_accel << " m/s^2; n=5 L=30 horizon 2.5 s w_p=15\n";
    text << std::left << std::setw(15) << "method" << std::right << std::setw(7) << "sigma"
         << std::setw(10) << "error m" << std::setw(11) << "fit us med" << std::setw(11)
         << "fit us p99" << std::setw(11) << "fit us max" << std::setw(9) << "iter avg"
         << std::setw(9) << "iter max" << std::setw(7) << "degr." << std::setw(6) << "rej."
         << std::setw(12) << "predictions"
         << "\n";
    for (const double sigma : {0.05, 0.3, 0.6}) {
        const std::vector<Mission> missions =
            make_missions(mission_count, sigma, motion, kBenchmarkSeeds);
        predict::PredictorConfig config = common;
        config.kf_meas_sigma_m = sigma;  // the filter is told the true noise: no handicap
        const double reference = truth_cv_error(missions, config.window);
        text << std::left << std::setw(15) << "(truth_cv)" << std::right << std::fixed
             << std::setprecision(2) << std::setw(7) << sigma << std::setprecision(3)
             << std::setw(10) << reference << "   reference: true state, constant velocity\n";
        rows.push_back({{"method", "truth_cv"},
                        {"sigma", sigma},
                        {"mean_error_m", reference},
                        {"reference_only", true}});
        for (const MethodSpec& spec : prediction_methods()) {
            const MethodResult r = evaluate(spec, config, missions);
            double iter_sum = 0.0;
            for (double v : r.iterations) iter_sum += v;
            const double iter_mean =
                r.iterations.empty() ? 0.0 : iter_sum / static_cast<double>(r.iterations.size());
            const double iter_max =
                r.iterations.empty() ? 0.0
                                     : *std::max_element(r.iterations.begin(), r.iterations.end());
            const double fit_max =
                r.fit_us.empty() ? 0.0 : *std::max_element(r.fit_us.begin(), r.fit_us.end());
            text << std::left << std::setw(15) << spec.name << std::right << std::fixed
                 << std::setprecision(2) << std::setw(7) << sigma << std::setprecision(3)
                 << std::setw(10) << r.mean_error() << std::setprecision(2) << std::setw(11)
                 << percentile(r.fit_us, 0.5) << std::setw(11) << percentile(r.fit_us, 0.99)
                 << std::setw(11) << fit_max << std::setw(9) << iter_mean << std::setw(9)
                 << iter_max << std::setw(7) << r.degraded << std::setw(6) << r.rejected
                 << std::setw(12) << r.predictions << "\n";
            rows.push_back({{"method", spec.name},
                            {"sigma", sigma},
                            {"mean_error_m", r.mean_error()},
                            {"fit_us_median", percentile(r.fit_us, 0.5)},
                            {"fit_us_p99", percentile(r.fit_us, 0.99)},
                            {"fit_us_max", fit_max},
                            {"qp_iterations_mean", iter_mean},
                            {"qp_iterations_max", iter_max},
                            {"degraded_fits", r.degraded},
                            {"failed_fits", r.failed},
                            {"rejected_observations", r.rejected},
                            {"predictions", r.predictions}});
        }
    }
    return 0;
}

}  // namespace kestrel::bench
