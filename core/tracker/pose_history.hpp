// Recent vehicle poses from odometry, so a detection or depth frame taken at time t is put into
// the world frame with the pose the vehicle had at t, not the newest one. Poses are linearly
// interpolated (orientation by slerp). A change of the estimator's reset counter empties the
// history: poses from before a reset live in another frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>

#include "base/reject_counter.hpp"
#include "base/ring_buffer.hpp"
#include "base/status.hpp"
#include "base/time.hpp"

namespace kestrel::tracker {

struct VehiclePose {
    Timestamp stamp;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();               // world ENU
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body FLU -> world
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // world ENU
    std::uint8_t reset_counter = 0;
};

enum class PoseReject : std::uint8_t { kNotFinite, kOutOfOrder, kCount };

class PoseHistoryBase {
  public:
    // Adds the newest pose. Non-finite values and non-increasing stamps are rejected and counted.
    // A new reset counter clears the history first (returns true in `was_reset`).
    Status add(const VehiclePose& pose, bool* was_reset = nullptr);

    // The pose at `t`: interpolated inside the history; kNotFound when t is older than the
    // oldest pose kept (a late detection); kNotReady when t is newer than the newest pose by
    // more than `max_extrapolation` (a detection from the future), otherwise the newest pose is
    // extrapolated with its velocity; kEmpty when there is no pose.
    Result<VehiclePose> at(Timestamp t, Duration max_extrapolation) const;

    bool empty() const { return size() == 0; }
    virtual std::size_t size() const = 0;
    const RejectCounter<PoseReject>& rejects() const { return rejects_; }
    void clear() { clear_storage(); }

  protected:
    PoseHistoryBase() = default;
    ~PoseHistoryBase() = default;
    virtual const VehiclePose& get(std::size_t i) const = 0;  // 0 = oldest
    virtual void push(const VehiclePose& pose) = 0;           // drops the oldest when full
    virtual void clear_storage() = 0;

  private:
    RejectCounter<PoseReject> rejects_;
};

template <std::size_t Capacity>
class PoseHistory final : public PoseHistoryBase {
  public:
    std::size_t size() const override { return poses_.size(); }

  private:
    const VehiclePose& get(std::size_t i) const override { return poses_[i]; }
    void push(const VehiclePose& pose) override { poses_.push_overwrite(pose); }
    void clear_storage() override { poses_.clear(); }
    RingBuffer<VehiclePose, Capacity> poses_;
};

}  // namespace kestrel::tracker
