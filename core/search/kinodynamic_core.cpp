#include "search/kinodynamic_core.hpp"

#include <algorithm>
#include <cmath>

#include "search/obvp.hpp"
#include "search/segment_check.hpp"

namespace kestrel::search::detail {

Status SearchCore::configure(const SearchConfig& config) {
    if (config.validate() != Status::kOk) return Status::kInvalidArgument;
    config_ = config;
    tick_ = config.tick_s();
    horizon_ticks_ = static_cast<std::size_t>(std::ceil(config.horizon_s / tick_ - 1e-9));
    inputs_.clear();
    input_costs_.clear();
    const int n = config.input_levels;
    const double step = config.effective_axis_accel() / n;
    const double limit = config.max_accel * (1.0 + 1e-12);
    for (int z = -n; z <= n; ++z) {
        for (int y = -n; y <= n; ++y) {
            for (int x = -n; x <= n; ++x) {
                const Eigen::Vector3d u(step * x, step * y, step * z);
                if (u.norm() > limit) continue;  // outside the ball |u| <= a_max: skipped
                (void)inputs_.push_back(u);
                (void)input_costs_.push_back(u.squaredNorm() + config.time_weight);
            }
        }
    }
    return Status::kOk;
}

bool SearchCore::begin(const map::OccupancyQuery& map, const TargetFuture& target) {
    check_step_ = std::min(config_.check_step_m, map.resolution());
    goals_.clear();
    const Eigen::Vector3d p_now = target.position_at(0.0);
    const Eigen::Vector3d v_now = target.velocity_at(0.0);
    const double phi = config_.goal_blend;
    const std::size_t count = horizon_ticks_ + static_cast<std::size_t>(config_.duration_steps);
    for (std::size_t k = 0; k <= count && k < kMaxTicks; ++k) {
        const double tau = tick_ * static_cast<double>(k);
        KinoState goal;
        goal.position = (1.0 - phi) * p_now + phi * target.position_at(tau);
        goal.velocity = (1.0 - phi) * v_now + phi * target.velocity_at(tau);
        if (!goal.position.allFinite() || !goal.velocity.allFinite()) return false;
        (void)goals_.push_back(goal);
    }
    return true;
}

double SearchCore::heuristic(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                             std::size_t ticks) const {
    const KinoState& g = goals_[ticks];
    // D in a frame moving with a share of the goal's velocity (the goal keeps it while the
    // vehicle gets there). Frozen (0, the paper), a goal that runs away from a nearby vehicle
    // is best met at its speed after a run-up away from it; moving, by flying after it.
    const Eigen::Vector3d frame = config_.goal_motion * g.velocity;
    const double distance =
        obvp_min_cost(p, v - frame, g.position, g.velocity - frame, config_.time_weight).cost;
    const double remaining = config_.horizon_s - tick_ * static_cast<double>(ticks);
    return config_.heuristic_weight * distance +
           config_.horizon_weight * (remaining > 0.0 ? remaining : 0.0);
}

std::uint64_t SearchCore::voxel_key(const Eigen::Vector3d& p, const Eigen::Vector3d& v) const {
    // 16 bits per position axis (wraps only 6.5 km apart at 0.1 m), 5 bits per velocity axis.
    std::uint64_t key = 0;
    for (int i = 0; i < 3; ++i) {
        const auto cell = static_cast<std::int64_t>(std::floor(p[i] / config_.voxel_m));
        key |= (static_cast<std::uint64_t>(cell) & 0xFFFFu) << (16 * i);
    }
    if (config_.velocity_bin_mps > 0.0) {
        for (int i = 0; i < 3; ++i) {
            double bin = std::floor(v[i] / config_.velocity_bin_mps);
            bin = std::clamp(bin, -16.0, 15.0);
            key |= (static_cast<std::uint64_t>(static_cast<std::int64_t>(bin)) & 0x1Fu)
                   << (48 + 5 * i);
        }
    }
    return key;
}

bool SearchCore::try_analytic(const map::OccupancyQuery& map, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& v, std::size_t ticks, Segment& out,
                              SearchCounters& counters) const {
    ++counters.analytic_attempts;
    const KinoState& g = goals_[ticks];
    const ObvpCost best = obvp_min_cost(p, v, g.position, g.velocity, config_.time_weight);
    if (!(best.duration > 0.0) || best.duration > config_.analytic_max_s) return false;
    const ObvpInput input = obvp_input(p, v, g.position, g.velocity, best.duration);
    out.p0 = p;
    out.v0 = v;
    out.a0 = input.a0;
    out.jerk = input.jerk;
    out.duration = best.duration;
    if (max_accel_on(out) > config_.max_accel) return false;
    const double speed = max_speed_on(out);
    if (speed > config_.max_speed) return false;
    return segment_is_free(map, out, speed, check_step_, counters.collision_checks);
}

void build_path(const SearchCore& core, const IVector<KinoNode>& nodes, std::uint32_t last,
                const Segment* analytic, SearchResult& result) {
    std::uint32_t chain[kMaxPathSegments + 1];
    std::size_t length = 0;
    for (std::uint32_t i = last; i != kNoParent && length <= kMaxPathSegments;
         i = nodes[i].parent) {
        chain[length++] = i;
    }
    KESTREL_CHECK(nodes[chain[length - 1]].parent == kNoParent);
    result.path.clear();
    result.path.origin = nodes[chain[length - 1]].position;
    double speed = nodes[chain[length - 1]].velocity.norm();
    for (std::size_t k = length - 1; k > 0; --k) {
        const KinoNode& from = nodes[chain[k]];
        const KinoNode& to = nodes[chain[k - 1]];
        Segment s;
        s.p0 = from.position;
        s.v0 = from.velocity;
        s.a0 = core.input(to.input);
        s.duration = core.tick() * to.steps;
        (void)result.path.segments.push_back(s);
        speed = std::max(speed, to.velocity.norm());
    }
    const KinoNode& end = nodes[last];
    result.end_state.position = end.position;
    result.end_state.velocity = end.velocity;
    if (analytic != nullptr) {
        (void)result.path.segments.push_back(*analytic);
        speed = std::max(speed, max_speed_on(*analytic));
        result.end_state.position = analytic->position(analytic->duration);
        result.end_state.velocity = analytic->velocity(analytic->duration);
    }
    result.path.speed_limit = speed;
}

}  // namespace kestrel::search::detail
