#include "tracker/pose_history.hpp"

namespace kestrel::tracker {

namespace {

bool is_finite(const VehiclePose& p) {
    return p.position.allFinite() && p.velocity.allFinite() && p.orientation.coeffs().allFinite() &&
           p.orientation.norm() > 0.5;
}

}  // namespace

Status PoseHistoryBase::add(const VehiclePose& pose, bool* was_reset) {
    if (was_reset != nullptr) *was_reset = false;
    if (!is_finite(pose)) {
        rejects_.count(PoseReject::kNotFinite);
        return Status::kNotFinite;
    }
    if (!empty() && pose.reset_counter != get(size() - 1).reset_counter) {
        clear_storage();
        if (was_reset != nullptr) *was_reset = true;
    }
    if (!empty() && pose.stamp <= get(size() - 1).stamp) {
        rejects_.count(PoseReject::kOutOfOrder);
        return Status::kOutOfOrder;
    }
    VehiclePose normalized = pose;
    normalized.orientation.normalize();
    push(normalized);
    return Status::kOk;
}

Result<VehiclePose> PoseHistoryBase::at(Timestamp t, Duration max_extrapolation) const {
    if (empty()) return Status::kEmpty;
    const VehiclePose& newest = get(size() - 1);
    if (t >= newest.stamp) {
        if (t - newest.stamp > max_extrapolation) return Status::kNotReady;
        VehiclePose p = newest;
        p.position += newest.velocity * (t - newest.stamp).seconds();
        p.stamp = t;
        return p;
    }
    if (t < get(0).stamp) return Status::kNotFound;
    // Binary search for the last pose at or before t.
    std::size_t lo = 0, hi = size() - 1;
    while (hi - lo > 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (get(mid).stamp <= t) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    const VehiclePose& a = get(lo);
    const VehiclePose& b = get(hi);
    const double s =
        static_cast<double>((t - a.stamp).us()) / static_cast<double>((b.stamp - a.stamp).us());
    VehiclePose p = a;
    p.stamp = t;
    p.position = a.position + s * (b.position - a.position);
    p.velocity = a.velocity + s * (b.velocity - a.velocity);
    p.orientation = a.orientation.slerp(s, b.orientation);
    return p;
}

}  // namespace kestrel::tracker
