// Every capacity the tracker is built with, in one bundle, so tests can instantiate small ones
// and the flight build takes them all from the board.
#pragma once

#include <cstddef>

#include "board_config.hpp"

namespace kestrel::tracker {

struct BoardCapacities {
    static constexpr std::size_t kObservations = board::kObservationQueue;
    static constexpr std::size_t kMapCellsXY = board::kMapCellsXY;
    static constexpr std::size_t kMapCellsZ = board::kMapCellsZ;
    static constexpr std::size_t kMapRays = board::kMapRaysPerFrame;
    static constexpr std::size_t kSearchNodes = board::kSearchNodePool;
    static constexpr std::size_t kOpenList = board::kOpenList;
    static constexpr std::size_t kGridNodes = board::kSearchNodePool;
    static constexpr std::size_t kCorridorCubes = board::kCorridorCubes;
    static constexpr std::size_t kTrajectoryPieces = board::kTrajectoryPieces;
    static constexpr std::size_t kLbfgsDimension = board::kLbfgsDimension;
    static constexpr std::size_t kLbfgsHistory = board::kLbfgsHistory;
    static constexpr std::size_t kPoseHistory = 128;  // 0.64 s of odometry at 200 Hz
    static constexpr std::size_t kPathPoints = 1024;  // re-locating polyline points
};

}  // namespace kestrel::tracker
