#include "platform_linux/sim/fault_report.hpp"

namespace kestrel::sim {

namespace {

nlohmann::json counts_json(const std::vector<std::pair<std::string, std::uint64_t>>& list) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, value] : list) j[name] = value;
    return j;
}

}  // namespace

nlohmann::json fault_report_json(const FaultReport& r) {
    nlohmann::json injected = nlohmann::json::array();
    for (const FaultActivity& a : r.faults) {
        nlohmann::json f = {{"type", to_string(a.spec.type)},
                            {"start_s", a.spec.start_s},
                            {"duration_s", a.spec.duration_s},
                            {"acted", a.acted}};
        if (a.spec.type == FaultType::kDepthNan) f["readings_invalidated"] = a.readings_invalidated;
        if (a.spec.type == FaultType::kUartCorruption) f["applied"] = false;  // simulator: no UART
        injected.push_back(f);
    }
    const FaultCounted& c = r.counted;
    nlohmann::json transitions = nlohmann::json::array();
    for (const FaultTransition& t : r.transitions) {
        transitions.push_back({{"t", t.t},
                               {"from", to_string(t.from)},
                               {"to", to_string(t.to)},
                               {"reason", to_string(t.reason)}});
    }
    return {{"injected", injected},
            {"kestrel",
             {{"detections_used", c.detections_used},
              {"detection_rejects", counts_json(c.detection_rejects)},
              {"depth_frames", c.depth_frames},
              {"depth_frames_deferred", c.depth_frames_deferred},
              {"map_rejects", counts_json(c.map_rejects)},
              {"link_losses", c.link_losses},
              {"link_frames_dropped", c.link_frames_dropped},
              {"estimator_resets", c.estimator_resets},
              {"plans_failed", c.plans_failed},
              {"plans_failed_injected", c.plans_failed_injected},
              {"brakes", c.brakes}}},
            {"transitions", transitions},
            {"max_speed_mps", r.max_speed_mps}};
}

void print_fault_summary(const FaultReport& r, std::ostream& out) {
    if (r.faults.empty()) return;
    for (const FaultActivity& a : r.faults) {
        out << "  fault " << to_string(a.spec.type) << " at " << a.spec.start_s << " s for "
            << a.spec.duration_s << " s: acted " << a.acted;
        if (a.spec.type == FaultType::kDepthNan)
            out << " frames, " << a.readings_invalidated << " readings invalidated";
        if (a.spec.type == FaultType::kUartCorruption) out << " (ignored: HIL only)";
        out << "\n";
    }
    const FaultCounted& c = r.counted;
    out << "  kestrel counted: outliers "
        << FaultCounted::get(c.detection_rejects, "predictor.outlier") << ", depth frames "
        << c.depth_frames << ", invalid readings "
        << FaultCounted::get(c.map_rejects, "reading_invalid") << ", link losses " << c.link_losses
        << ", estimator resets " << c.estimator_resets << ", injected plan failures "
        << c.plans_failed_injected << "\n";
}

}  // namespace kestrel::sim
