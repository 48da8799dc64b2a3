// The `predict_tune` suite: how Kestrel's prediction variant was chosen. A grid over the time
// weight, the regularizer, the future-speed weight and the bounds, scored on missions whose
// seeds are disjoint from the benchmark's (kTuningSeeds), so `predict` stays an honest test.
#include <algorithm>
#include <iomanip>
#include <string>
#include <vector>

#include "predict/bezier_regression.hpp"
#include "predict_eval.hpp"
#include "suites.hpp"

namespace kestrel::bench {

namespace {

struct Candidate {
    double time_weight;
    double regularizer_weight;
    double future_speed_weight;
    double bound;  // v_mp = a_mp
    double errors[3];
    double score;  // mean error over the three noise levels
};

}  // namespace

int run_predict_tune_suite(const SuiteArgs& args, nlohmann::json& rows) {
    if (!args.extra.empty()) {
        *args.text << "predict_tune: takes no flags\n";
        return 2;
    }
    constexpr int kMissions = 10;
    const double sigmas[3] = {0.05, 0.3, 0.6};
    const sim::TargetMotionConfig motion;
    std::vector<Mission> missions[3];
    for (int s = 0; s < 3; ++s)
        missions[s] = make_missions(kMissions, sigmas[s], motion, kTuningSeeds);

    predict::PredictorConfig common;  // n = 5, L = 30, horizon 2.5 s, as in Table I
    const MethodSpec spec{"bezier_candidate", as_is, make_bezier};
    std::vector<Candidate> candidates;
    for (double kt : {0.15, 0.3, 0.6, 1.2}) {
        for (double wp : {0.05, 0.15, 0.5, 1.5, 5.0, 15.0}) {
            for (double wv : {0.0, 0.1, 0.3, 1.0}) {
                for (double bound : {5.0, 3.0}) {
                    Candidate c{kt, wp, wv, bound, {0, 0, 0}, 0};
                    for (int s = 0; s < 3; ++s) {
                        predict::PredictorConfig config = common;
                        config.time_weight = kt;
                        config.regularizer_weight = wp;
                        config.future_speed_weight = wv;
                        config.max_speed = bound;
                        config.max_accel = bound;
                        c.errors[s] = evaluate(spec, config, missions[s]).mean_error();
                        c.score += c.errors[s] / 3.0;
                    }
                    candidates.push_back(c);
                }
            }
        }
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
    std::ostream& text = *args.text;
    text << "predict_tune: " << candidates.size() << " candidates on " << kMissions
         << " tuning missions per noise level (seeds disjoint from the benchmark's)\n";
    text << std::setw(6) << "k_t" << std::setw(7) << "w_p" << std::setw(7) << "w_v" << std::setw(7)
         << "bound" << std::setw(9) << "e0.05" << std::setw(9) << "e0.3" << std::setw(9) << "e0.6"
         << std::setw(9) << "mean"
         << "\n";
    for (const Candidate& c : candidates) {
        rows.push_back({{"time_weight", c.time_weight},
                        {"regularizer_weight", c.regularizer_weight},
                        {"future_speed_weight", c.future_speed_weight},
                        {"bound", c.bound},
                        {"error_m_sigma_0_05", c.errors[0]},
                        {"error_m_sigma_0_3", c.errors[1]},
                        {"error_m_sigma_0_6", c.errors[2]},
                        {"mean_error_m", c.score}});
    }
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const Candidate& c = candidates[i];
        const bool faithful = c.time_weight == 1.2 && c.regularizer_weight == 15.0 &&
                              c.future_speed_weight == 0.0 && c.bound == 5.0;
        if (i >= 15 && !faithful) continue;
        text << std::fixed << std::setprecision(2) << std::setw(6) << c.time_weight << std::setw(7)
             << c.regularizer_weight << std::setw(7) << c.future_speed_weight << std::setw(7)
             << c.bound << std::setprecision(3) << std::setw(9) << c.errors[0] << std::setw(9)
             << c.errors[1] << std::setw(9) << c.errors[2] << std::setw(9) << c.score
             << (faithful ? "   <- the paper's settings" : "") << "\n";
    }
    return 0;
}

}  // namespace kestrel::bench
