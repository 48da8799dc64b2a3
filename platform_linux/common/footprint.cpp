#include "platform_linux/common/footprint.hpp"

#include <iomanip>

#include "board_config.hpp"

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
    out << "task rates:\n";
    row(out, "link", b::kLinkHz, "Hz");
    row(out, "sense", b::kSenseHz, "Hz");
    row(out, "plan", b::kPlanHz, "Hz");
    row(out, "setpoint", b::kSetpointHz, "Hz");
    row(out, "health", b::kHealthHz, "Hz");
}

}  // namespace kestrel::platform
