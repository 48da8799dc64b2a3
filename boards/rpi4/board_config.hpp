// Compile-time capacities and task rates of the rpi4 board. Every fixed-size buffer in Kestrel
// takes its size from here, so the memory footprint is known when the binary is built.
#pragma once

#include <cstddef>
#include <cstdint>

namespace kestrel::board {

inline constexpr const char* kName = "rpi4";
inline constexpr const char* kArch = "armhf";

// Capacities.
inline constexpr std::size_t kObservationQueue = 40;  // target observations kept for prediction
// Rolling occupancy map: cells along x and y (the window rolls with the vehicle) and along z
// (a fixed band from the ground to the ceiling); at 0.1 m that is 12.8 x 12.8 x 3.2 m.
inline constexpr std::size_t kMapCellsXY = 128;
inline constexpr std::size_t kMapCellsZ = 32;
inline constexpr std::size_t kMapRaysPerFrame = 20000;  // ray budget of one depth frame
inline constexpr std::size_t kSearchNodePool = 8000;    // hybrid A* nodes per search
inline constexpr std::size_t kOpenList = 8000;          // hybrid A* open-list entries
inline constexpr std::size_t kCorridorCubes = 32;       // cubes in one flight corridor
inline constexpr std::size_t kTrajectoryPieces = 16;    // pieces of one optimized trajectory
inline constexpr std::size_t kLbfgsDimension = 64;      // decision variables of the back-end
inline constexpr std::size_t kLbfgsHistory = 8;         // L-BFGS correction pairs

// Task rates in Hz (the scheduler's table).
inline constexpr std::uint32_t kLinkHz = 200;
inline constexpr std::uint32_t kSenseHz = 15;
inline constexpr std::uint32_t kPlanHz = 10;
inline constexpr std::uint32_t kSetpointHz = 50;
inline constexpr std::uint32_t kHealthHz = 10;

// Declared worst-case time of each task per run, in microseconds. The control lane's tasks
// (link, setpoint, health) share the tick (1 / kLinkHz); the planning lane's (sense, plan) share
// the shortest gap between two plan releases (the plan period on this board), within which a
// plan must be published: sense + plan must fit in it (FlightStack refuses the table otherwise).
// Measured times are compared against these for overrun counts, and scripts/wcet.sh checks the
// worst cases against them.
inline constexpr std::uint32_t kLinkBudgetUs = 300;
inline constexpr std::uint32_t kSenseBudgetUs = 26000;
inline constexpr std::uint32_t kPlanBudgetUs = 74000;
inline constexpr std::uint32_t kSetpointBudgetUs = 100;
inline constexpr std::uint32_t kHealthBudgetUs = 200;

// CPU class, used only to turn worst-case instruction counts into estimated times.
inline constexpr const char* kCpuClass = "Cortex-A72";
inline constexpr double kCpuClockGhz = 1.5;
inline constexpr double kAssumedInstructionsPerCycle = 1.0;

inline constexpr const char* kAutopilotUart = "/dev/serial0";

}  // namespace kestrel::board
