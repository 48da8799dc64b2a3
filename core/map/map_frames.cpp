#include "map/map_frames.hpp"

namespace kestrel::map {

const char* to_string(VoxelState state) {
    switch (state) {
        case VoxelState::kUnknown:
            return "unknown";
        case VoxelState::kFree:
            return "free";
        case VoxelState::kOccupied:
            return "occupied";
        case VoxelState::kOutside:
            return "outside";
    }
    return "?";
}

const char* to_string(MapReject reason) {
    switch (reason) {
        case MapReject::kFrameNotFinite:
            return "frame_not_finite";
        case MapReject::kFrameOutOfOrder:
            return "frame_out_of_order";
        case MapReject::kFrameMalformed:
            return "frame_malformed";
        case MapReject::kReadingInvalid:
            return "reading_invalid";
        case MapReject::kReadingTooNear:
            return "reading_too_near";
        case MapReject::kReadingMasked:
            return "reading_masked";
        case MapReject::kRayOverBudget:
            return "ray_over_budget";
        case MapReject::kCount:
            break;
    }
    return "?";
}

}  // namespace kestrel::map
