#include "platform_linux/common/footprint.hpp"

#include <iomanip>

#include "backend/trajectory_optimizer.hpp"
#include "board_config.hpp"
#include "map/rolling_map.hpp"
#include "predict/bezier_regression.hpp"
#include "predict/target_predictor.hpp"

namespace kestrel::platform {

namespace {

void row(std::ostream& out, const char* what, std::size_t value, const char* unit) {
    out << "  " << std::left << std::setw(28) << what << std::right << std::setw(12) << value << " "
        << unit << "\n";
}

}  // namespace

void print_board_footprint(std::ostream& out) {
    namespace b = kestrel::board;
    out << "board " << b::kName << " (" << b::kArch << ", " << b::kCpuClass << ")\n";
    out << "capacities:\n";
    row(out, "observation queue", b::kObservationQueue, "observations");
    row(out, "map cells x/y", b::kMapCellsXY, "cells");
    row(out, "map cells z", b::kMapCellsZ, "cells");
    row(out, "map rays per frame", b::kMapRaysPerFrame, "rays");
    row(out, "search node pool", b::kSearchNodePool, "nodes");
    row(out, "search open list", b::kOpenList, "entries");
    row(out, "corridor cubes", b::kCorridorCubes, "cubes");
    row(out, "trajectory pieces", b::kTrajectoryPieces, "pieces");
    row(out, "L-BFGS dimension", b::kLbfgsDimension, "variables");
    row(out, "L-BFGS history", b::kLbfgsHistory, "pairs");
    out << "memory of the fixed-size structures (allocated once at start-up):\n";
    using Map = map::RollingMap<b::kMapCellsXY, b::kMapCellsZ, b::kMapRaysPerFrame>;
    using Optimizer =
        backend::TrajectoryOptimizer<b::kTrajectoryPieces, b::kLbfgsDimension, b::kLbfgsHistory>;
    const std::size_t predictor =
        sizeof(predict::TargetPredictor<b::kObservationQueue>) + sizeof(predict::BezierRegression);
    row(out, "occupancy map", Map::footprint_bytes(), "bytes");
    row(out, "target predictor", predictor, "bytes");
    row(out, "back-end optimizer", sizeof(Optimizer), "bytes");
    row(out, "total so far", Map::footprint_bytes() + predictor + sizeof(Optimizer), "bytes");
    out << "task rates:\n";
    row(out, "link", b::kLinkHz, "Hz");
    row(out, "sense", b::kSenseHz, "Hz");
    row(out, "plan", b::kPlanHz, "Hz");
    row(out, "setpoint", b::kSetpointHz, "Hz");
    row(out, "health", b::kHealthHz, "Hz");
}

}  // namespace kestrel::platform
