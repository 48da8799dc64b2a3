// Compile-time capacities and task rates of the sitl_x86_64 board. Every fixed-size buffer in
// Kestrel takes its size from here, so the memory footprint is known when the binary is built.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kestrel::board {

inline constexpr const char* kName = "sitl_x86_64";
inline constexpr const char* kArch = "x86_64";

// Capacities.
inline constexpr std::size_t kObservationQueue = 60;  // target observations kept for prediction
// Rolling occupancy map: cells along x and y (the window rolls with the vehicle) and along z
// (a fixed band from the ground to the ceiling); at 0.1 m that is 25.6 x 25.6 x 3.2 m.
inline constexpr std::size_t kMapCellsXY = 256;
inline constexpr std::size_t kMapCellsZ = 32;
inline constexpr std::size_t kMapRaysPerFrame = 80000;  // ray budget of one depth frame
inline constexpr std::size_t kSearchNodePool = 20000;   // hybrid A* nodes per search
inline constexpr std::size_t kOpenList = 20000;         // hybrid A* open-list entries
inline constexpr std::size_t kCorridorCubes = 64;       // cubes in one flight corridor
inline constexpr std::size_t kTrajectoryPieces = 32;    // pieces of one optimized trajectory
inline constexpr std::size_t kLbfgsDimension = 128;     // decision variables of the back-end
inline constexpr std::size_t kLbfgsHistory = 16;        // L-BFGS correction pairs

// Task rates in Hz (the scheduler's table).
inline constexpr std::uint32_t kLinkHz = 200;
inline constexpr std::uint32_t kSenseHz = 30;
inline constexpr std::uint32_t kPlanHz = 20;
inline constexpr std::uint32_t kSetpointHz = 50;
inline constexpr std::uint32_t kHealthHz = 10;

// Declared worst-case time of each task per run, in microseconds. The control lane's tasks
// (link, setpoint, health) share the tick (1 / kLinkHz); the planning lane's (sense, plan) share
// the shortest gap between two plan releases (the plan period on this board), within which a
// plan must be published: sense + plan must fit in it (FlightStack refuses the table otherwise).
// Measured times are compared against these for overrun counts, and scripts/wcet.sh checks the
// worst cases against them.
inline constexpr std::uint32_t kLinkBudgetUs = 300;
inline constexpr std::uint32_t kSenseBudgetUs = 17500;
inline constexpr std::uint32_t kPlanBudgetUs = 32500;
inline constexpr std::uint32_t kSetpointBudgetUs = 100;
inline constexpr std::uint32_t kHealthBudgetUs = 200;

// CPU class, used only to turn worst-case instruction counts into estimated times.
inline constexpr const char* kCpuClass = "desktop x86_64";
inline constexpr double kCpuClockGhz = 3.0;
inline constexpr double kAssumedInstructionsPerCycle = 2.0;

inline constexpr const char* kAutopilotUart = "/dev/ttyUSB0";

}  // namespace kestrel::board
