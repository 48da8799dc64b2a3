// A closed loop small enough for unit tests: the flight stack with small capacities, a fake
// autopilot that flies its setpoints perfectly and answers commands as PX4 would, a scripted
// target seen by one camera, and a map made fully known (free arena) with optional obstacles.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <ostream>
#include <thread>
#include <vector>

#include "hal/fakes.hpp"
#include "tracker/flight_stack.hpp"

namespace kestrel::tracker {
// gtest prints states by name.
inline void PrintTo(TrackerState state, std::ostream* out) { *out << to_string(state); }
inline void PrintTo(TransitionReason reason, std::ostream* out) { *out << to_string(reason); }
}  // namespace kestrel::tracker

namespace kestrel::tracker::test {

struct SmallCapacities {
    static constexpr std::size_t kObservations = 40;
    static constexpr std::size_t kMapCellsXY = 128;
    static constexpr std::size_t kMapCellsZ = 32;
    static constexpr std::size_t kMapRays = 2000;
    static constexpr std::size_t kSearchNodes = 4000;
    static constexpr std::size_t kOpenList = 4000;
    static constexpr std::size_t kGridNodes = 8000;
    static constexpr std::size_t kCorridorCubes = 48;
    static constexpr std::size_t kTrajectoryPieces = 32;
    static constexpr std::size_t kLbfgsDimension = 128;
    static constexpr std::size_t kLbfgsHistory = 8;
    static constexpr std::size_t kPoseHistory = 64;
    static constexpr std::size_t kPathPoints = 512;
};

using Stack = FlightStack<SmallCapacities>;

inline TrackerConfig test_config() {
    TrackerConfig config = TrackerConfig::from_params(Params());
    // The board's task table decides when a plan may stitch (FlightStack::configure).
    config.replan_latency_s = replan_latency_window(TaskRates())[1];
    config.fence =
        Eigen::AlignedBox3d(Eigen::Vector3d(-30, -30, 0.5), Eigen::Vector3d(30, 30, 2.6));
    return config;
}

class Harness {
  public:
    explicit Harness(const TrackerConfig& config = test_config())
        : stack_(std::make_unique<Stack>(clock_, link_, cameras_, nullptr, &log_)) {
        EXPECT_EQ(stack_->configure(config), Status::kOk);
        state_.stamp = clock_.now();
        state_.mode = hal::FlightMode::kManual;
        link_.set_state(state_);
        target = [](double t) { return Eigen::Vector3d(2.0 + 1.0 * t, 0.0, 1.0); };
    }

    Stack& stack() { return *stack_; }
    Tracker<SmallCapacities>& tracker() { return stack_->tracker(); }
    hal::FakeAutopilotLink<256>& link() { return link_; }
    hal::VehicleState& vehicle() { return state_; }
    double time() const { return clock_.now().seconds(); }

    // A perfect sensor: the space around the vehicle is known, free except for the walls.
    void observe_around_vehicle() { observe_around(state_.position); }
    void observe_around(const Eigen::Vector3d& p) {
        tracker().occupancy().mark_free(
            Eigen::AlignedBox3d(Eigen::Vector3d(p.x() - 3.5, p.y() - 3.5, 0.0),
                                Eigen::Vector3d(p.x() + 3.5, p.y() + 3.5, 3.0)));
        for (const Eigen::AlignedBox3d& wall : walls_) mark_wall(wall);
    }
    void add_wall(const Eigen::AlignedBox3d& box) {
        walls_.push_back(box);
        mark_wall(box);
    }

    // Runs `seconds` of 1 ms ticks of the scheduler (it runs at its own 200 Hz inside).
    void run(double seconds, const std::function<void()>& each_tick = {}) {
        const int ticks = static_cast<int>(std::lround(seconds / 0.005));
        for (int i = 0; i < ticks; ++i) {
            clock_.advance(Duration::from_ms(5));
            fly_autopilot();
            if (detections_on) see_target();
            if (planning_stalled)
                stack_->tick_lane(sched::kControlLane);  // a planning lane stuck in a long task
            else
                stack_->tick();
            if (++observe_phase_ % 20 == 1) observe_around_vehicle();  // 10 Hz
            if (each_tick) each_tick();
        }
    }

    // Both lanes in threads of their own, for `seconds` of 5 ms ticks: this thread advances the
    // clock, flies the autopilot and ticks the control lane; a second thread ticks the planning
    // lane as often as it can, so the lanes meet at whatever points the threads' timing gives.
    // No target; the planning thread marks the map around where the tracker last saw the
    // vehicle (the map is the planning lane's).
    void run_threaded(double seconds) {
        std::atomic<bool> done{false};
        std::thread planning([&]() {
            while (!done.load()) {
                observe_around(tracker().vehicle().position);
                stack_->tick_lane(sched::kPlanningLane);
                std::this_thread::sleep_for(std::chrono::microseconds(100));
            }
        });
        const int ticks = static_cast<int>(std::lround(seconds / 0.005));
        for (int i = 0; i < ticks; ++i) {
            clock_.advance(Duration::from_ms(5));
            fly_autopilot();
            stack_->tick_lane(sched::kControlLane);
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        done.store(true);
        planning.join();
    }

    bool detections_on = true;
    bool planning_stalled = false;  // tick only the control lane
    std::function<Eigen::Vector3d(double)> target;
    // Set on the fake autopilot's side; applied on the next state.
    Eigen::Vector3d reset_offset = Eigen::Vector3d::Zero();

    std::uint64_t count_commands(hal::AutopilotCommand c) const {
        std::uint64_t n = 0;
        const auto& commands = link_.commands();
        for (std::size_t i = 0; i < commands.size(); ++i) n += commands[i].command == c;
        return n;
    }

  private:
    // A perfect flight controller: in offboard the vehicle is where its last setpoint says.
    void fly_autopilot() {
        const auto& commands = link_.commands();
        const std::uint64_t total = link_.commands_sent();
        while (commands_seen_ < total) {
            const std::uint64_t back = total - commands_seen_;
            ++commands_seen_;
            if (back > commands.size()) continue;  // overwritten before we looked
            const auto& c = commands[commands.size() - static_cast<std::size_t>(back)];
            switch (c.command) {
                case hal::AutopilotCommand::kArm:
                    state_.armed = true;
                    break;
                case hal::AutopilotCommand::kDisarm:
                    state_.armed = false;
                    break;
                case hal::AutopilotCommand::kEnterOffboard:
                    if (link_.setpoints_sent() > 0) state_.mode = hal::FlightMode::kOffboard;
                    break;
                case hal::AutopilotCommand::kLand:
                    state_.mode = hal::FlightMode::kLand;
                    break;
                case hal::AutopilotCommand::kHold:
                    state_.mode = hal::FlightMode::kHold;
                    break;
                case hal::AutopilotCommand::kTakeoff:
                    break;
            }
        }
        const auto& setpoints = link_.setpoints();
        if (state_.mode == hal::FlightMode::kOffboard && !setpoints.empty()) {
            const hal::Setpoint& s = setpoints[setpoints.size() - 1];
            state_.position = s.position;
            state_.velocity = s.velocity;
            state_.orientation =
                Eigen::Quaterniond(Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()));
        } else if (state_.mode == hal::FlightMode::kLand) {
            state_.velocity = Eigen::Vector3d(0, 0, -0.5);
            state_.position.z() = std::max(0.0, state_.position.z() - 0.5 * 0.005);
            if (state_.position.z() <= 0.0) {
                state_.armed = false;
                state_.velocity.setZero();
            }
        }
        if (reset_offset.norm() > 0.0) {
            state_.position += reset_offset;
            ++state_.reset_counter;
            reset_offset.setZero();
        }
        state_.stamp = clock_.now();
        link_.set_state(state_);
    }

    void mark_wall(const Eigen::AlignedBox3d& box) {
        const double step = 0.05;
        for (double x = box.min().x(); x <= box.max().x(); x += step)
            for (double y = box.min().y(); y <= box.max().y(); y += step)
                for (double z = box.min().z(); z <= box.max().z(); z += step)
                    tracker().occupancy().mark_occupied(Eigen::Vector3d(x, y, z));
    }

    void see_target() {
        if (++detection_phase_ % 10 != 0) return;  // 20 Hz
        hal::TargetDetection d;
        d.camera_id = 0;
        d.stamp = clock_.now();
        // Camera 0's extrinsic is the identity: the camera frame is the body frame here.
        d.position = state_.orientation.conjugate() * (target(time()) - state_.position);
        cameras_.inject(d);
    }

    hal::ManualClock clock_;
    hal::FakeAutopilotLink<256> link_;
    hal::FakeTargetCameras<64> cameras_;
    hal::FakeLog<64> log_;
    std::unique_ptr<Stack> stack_;
    hal::VehicleState state_;
    std::uint64_t commands_seen_ = 0;
    int detection_phase_ = 0;
    int observe_phase_ = 0;
    std::vector<Eigen::AlignedBox3d> walls_;
};

// Take-off and climb after a start-tracking command, until the tracker follows the target.
inline void start_tracking(Harness& h, double seconds = 5.5) {
    h.tracker().command_start_tracking();
    h.run(seconds);
    ASSERT_EQ(h.tracker().state(), TrackerState::kTracking);
}

}  // namespace kestrel::tracker::test
