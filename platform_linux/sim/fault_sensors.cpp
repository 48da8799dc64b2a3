#include "platform_linux/sim/fault_sensors.hpp"

namespace kestrel::sim {

std::size_t FaultyTargetCameras::poll(IVector<hal::TargetDetection>& out) {
    const std::size_t before = out.size();
    cameras_.poll(out);
    std::size_t i = before;
    while (i < out.size()) {
        if (faults_.filter_detection(out[i])) {
            ++i;
        } else {
            out.erase(i);
        }
    }
    return out.size() - before;
}

bool FaultyDepthCamera::poll(map::DepthFrame& out) {
    if (!camera_.poll(out)) return false;
    if (faults_.drop_depth_frame()) return false;
    if (!faults_.depth_corruption_active() || out.depth_mm == nullptr) return true;
    const int stride = out.row_stride > 0 ? out.row_stride : out.width;
    const std::size_t count =
        static_cast<std::size_t>(stride) * static_cast<std::size_t>(out.height);
    copy_.assign(out.depth_mm, out.depth_mm + count);
    faults_.corrupt_depth(copy_.data(), count);
    out.depth_mm = copy_.data();
    return true;
}

}  // namespace kestrel::sim
