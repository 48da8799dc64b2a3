// The `map` suite: a 640 x 480 depth camera (the paper's simulated intrinsics) with the map
// parameters of this build's board file (pixel skip, sensor model, guard), flying forward at
// 0.1 m per frame through a cluttered scene (ground, pillars, boxes, a wall),
// integrated into the rolling map with each board's capacities. Wall-clock times are host
// times; rays cast and voxels touched are the machine-independent work counters.
#include "suite_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <memory>
#include <string>
#include <vector>

#include "base/rng.hpp"
#include "bench_stats.hpp"
#include "board_config.hpp"
#include "map/rolling_map.hpp"
#include "platform_linux/common/params_file.hpp"

namespace kestrel::bench {

namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
const map::PinholeIntrinsics kIntrinsics{385.3, 385.3, 319.4, 241.1};

using Clock = std::chrono::steady_clock;

Eigen::Isometry3d forward_camera() {
    Eigen::Matrix3d r;
    r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    return t;
}

// "outdoor": ground, a far wall and seeded pillars and boxes along the flight line (many
// readings beyond range). "indoor": a 4 m wide corridor with a ceiling and dense pillars (nearly
// every reading within range: the heavy case).
std::vector<Eigen::AlignedBox3d> make_scene(bool indoor) {
    std::vector<Eigen::AlignedBox3d> boxes;
    boxes.emplace_back(Eigen::Vector3d(-50, -50, -1), Eigen::Vector3d(80, 50, 0));  // ground
    boxes.emplace_back(Eigen::Vector3d(30, -50, 0), Eigen::Vector3d(30.5, 50, 6));  // far wall
    if (indoor) {
        boxes.emplace_back(Eigen::Vector3d(-50, 2.0, 0), Eigen::Vector3d(80, 2.3, 4));
        boxes.emplace_back(Eigen::Vector3d(-50, -2.3, 0), Eigen::Vector3d(80, -2.0, 4));
        boxes.emplace_back(Eigen::Vector3d(-50, -3, 2.7), Eigen::Vector3d(80, 3, 3));
    }
    Rng rng(indoor ? 2022 : 2021);
    for (int i = 0; i < (indoor ? 80 : 60); ++i) {
        const double x = rng.uniform(1.5, 28.0);
        // Indoors a 1.2 m lane along the flight line stays clear.
        const double side = rng.below(2) == 0 ? -1.0 : 1.0;
        const double y = indoor ? side * rng.uniform(0.6, 1.8) : rng.uniform(-6.0, 6.0);
        const double w = indoor ? rng.uniform(0.2, 0.5) : rng.uniform(0.2, 1.2);
        const double h = indoor ? 2.7 : rng.uniform(0.5, 4.0);
        const double y0 = indoor && side < 0 ? y - w : y;  // grow away from the lane
        boxes.emplace_back(Eigen::Vector3d(x, y0, 0), Eigen::Vector3d(x + w, y0 + w, h));
    }
    return boxes;
}

std::vector<std::uint16_t> render(const std::vector<Eigen::AlignedBox3d>& scene,
                                  const Eigen::Isometry3d& camera_to_world) {
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(kWidth * kHeight), 0);
    const Eigen::Vector3d o = camera_to_world.translation();
    for (int v = 0; v < kHeight; ++v) {
        for (int u = 0; u < kWidth; ++u) {
            const Eigen::Vector3d d = camera_to_world.linear() *
                                      Eigen::Vector3d((u - kIntrinsics.cx) / kIntrinsics.fx,
                                                      (v - kIntrinsics.cy) / kIntrinsics.fy, 1);
            double best = 60.0;  // the camera reports up to 60 m
            for (const auto& box : scene) {
                double t0 = 0.0, t1 = best;
                for (int i = 0; i < 3 && t0 <= t1; ++i) {
                    if (std::fabs(d[i]) < 1e-12) {
                        if (o[i] < box.min()[i] || o[i] > box.max()[i]) t0 = INFINITY;
                        continue;
                    }
                    double a = (box.min()[i] - o[i]) / d[i], b = (box.max()[i] - o[i]) / d[i];
                    if (a > b) std::swap(a, b);
                    t0 = std::max(t0, a);
                    t1 = std::min(t1, b);
                }
                if (t0 <= t1) best = std::min(best, t0);
            }
            if (best < 60.0)
                depth[static_cast<std::size_t>(v * kWidth + u)] =
                    static_cast<std::uint16_t>(std::lround(best * 1000.0));
        }
    }
    return depth;
}

struct Frames {
    std::vector<map::BodyPose> poses;
    std::vector<std::vector<std::uint16_t>> depth;
};

Frames make_frames(int count, bool indoor) {
    const auto scene = make_scene(indoor);
    Frames frames;
    for (int i = 0; i < count; ++i) {
        map::BodyPose body;
        body.position = Eigen::Vector3d(0.1 * i, (indoor ? 0.2 : 0.4) * std::sin(0.05 * i), 1.2);
        body.orientation = Eigen::Quaterniond(
            Eigen::AngleAxisd(0.3 * std::sin(0.03 * i), Eigen::Vector3d::UnitZ()));
        const Eigen::Isometry3d camera =
            Eigen::Translation3d(body.position) * body.orientation * forward_camera();
        frames.poses.push_back(body);
        frames.depth.push_back(render(scene, camera));
    }
    return frames;
}

struct BoardRow {
    const char* board;
    std::size_t cells_xy, cells_z, rays;
    std::size_t memory_bytes;
    bool timed;  // an instantiation of its own (jetson shares sitl's)
};

template <typename Map>
nlohmann::json run_board(const BoardRow& b, const map::MapConfig& config, const char* scene,
                         const Frames& frames, int repeats, std::ostream& text) {
    auto map_ptr = std::make_unique<Map>();  // allocated once, as on the vehicle
    Map& m = *map_ptr;
    std::vector<double> integrate_ms, recenter_ms, box_us;
    std::vector<double> rays, voxels, steps, readings, readings_hit;
    std::uint64_t budget_frames = 0;
    std::int64_t free_boxes = 0, boxes = 0;
    for (int rep = 0; rep < repeats; ++rep) {
        if (m.init(config, frames.poses.front().position) != Status::kOk) {
            text << "map: config does not fit " << b.board << "\n";
            return {};
        }
        for (std::size_t i = 0; i < frames.poses.size(); ++i) {
            const auto t0 = Clock::now();
            (void)m.recenter(frames.poses[i].position);
            const auto t1 = Clock::now();
            map::DepthFrame f;
            f.stamp = Timestamp::from_us(static_cast<std::int64_t>(i + 1) * 33333);
            f.width = kWidth;
            f.height = kHeight;
            f.depth_mm = frames.depth[i].data();
            f.intrinsics = kIntrinsics;
            f.camera_to_body = forward_camera();
            f.body = frames.poses[i];
            const map::IntegrationReport r = m.integrate(f);
            const auto t2 = Clock::now();
            recenter_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
            integrate_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
            if (rep == 0) {
                rays.push_back(r.rays_cast);
                voxels.push_back(r.voxels_hit + r.voxels_missed);
                steps.push_back(r.ray_steps);
                readings.push_back(r.readings);
                readings_hit.push_back(r.readings_hit);
                budget_frames += r.status == Status::kBudgetExhausted;
            }
        }
        // 0.5 m boxes around the vehicle, timed in batches of 1000.
        Rng rng(77 + static_cast<std::uint64_t>(rep));
        const Eigen::Vector3d c = frames.poses.back().position;
        std::vector<Eigen::AlignedBox3d> queries;
        for (int i = 0; i < 1000; ++i) {
            const Eigen::Vector3d lo =
                c + Eigen::Vector3d(rng.uniform(-3, 5), rng.uniform(-4, 4), rng.uniform(-0.8, 1.5));
            queries.emplace_back(lo, lo + Eigen::Vector3d::Constant(0.5));
        }
        for (int batch = 0; batch < 50; ++batch) {
            std::int64_t free_count = 0;
            const auto t0 = Clock::now();
            for (const auto& q : queries) free_count += m.is_box_free(q);
            const auto t1 = Clock::now();
            box_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() /
                             static_cast<double>(queries.size()));
            free_boxes += free_count;
            boxes += static_cast<std::int64_t>(queries.size());
        }
    }
    nlohmann::json row = {
        {"board", b.board},
        {"scene", scene},
        {"cells", {b.cells_xy, b.cells_xy, b.cells_z}},
        {"ray_budget", b.rays},
        {"frames", integrate_ms.size()},
        {"integrate_ms_median", percentile(integrate_ms, 0.5)},
        {"integrate_ms_p99", percentile(integrate_ms, 0.99)},
        {"recenter_ms_median", percentile(recenter_ms, 0.5)},
        {"recenter_ms_p99", percentile(recenter_ms, 0.99)},
        {"box_query_us_median", percentile(box_us, 0.5)},
        {"box_query_us_p99", percentile(box_us, 0.99)},
        {"box_free_rate",
         boxes > 0 ? static_cast<double>(free_boxes) / static_cast<double>(boxes) : 0.0},
        {"readings_per_frame_median", percentile(readings, 0.5)},
        {"readings_in_range_per_frame_median", percentile(readings_hit, 0.5)},
        {"rays_cast_per_frame_median", percentile(rays, 0.5)},
        {"rays_cast_per_frame_max", percentile(rays, 1.0)},
        {"voxels_touched_per_frame_median", percentile(voxels, 0.5)},
        {"ray_steps_per_frame_median", percentile(steps, 0.5)},
        {"frames_over_ray_budget", budget_frames},
        {"memory_bytes", b.memory_bytes}};
    text << std::left << std::setw(16) << b.board << std::setw(8) << scene << std::right
         << std::setw(7) << b.cells_xy << "x" << b.cells_z << std::fixed << std::setprecision(2)
         << std::setw(9) << percentile(integrate_ms, 0.5) << std::setw(9)
         << percentile(integrate_ms, 0.99) << std::setw(9) << percentile(recenter_ms, 0.5)
         << std::setprecision(3) << std::setw(9) << percentile(box_us, 0.5) << std::setprecision(0)
         << std::setw(9) << percentile(readings_hit, 0.5) << std::setw(8) << percentile(rays, 0.5)
         << std::setw(9) << percentile(voxels, 0.5) << std::setw(11) << b.memory_bytes << "\n";
    return row;
}

}  // namespace

int run_map_suite(const SuiteArgs& args, nlohmann::json& rows) {
    bool quick = false;
    if (!parse_quick_flag(args, "map", quick)) return 2;
    std::ostream& text = *args.text;
    // The boards' capacities (boards/*/board_config.hpp); this build's board is checked below.
    using BigMap = map::RollingMap<256, 32, 80000>;    // sitl_x86_64, jetson_orin_nx
    using SmallMap = map::RollingMap<128, 32, 20000>;  // rpi4
    static_assert(board::kMapCellsZ == 32, "update the board table of the map suite");
    const BoardRow boards[] = {
        {"sitl_x86_64", 256, 32, 80000, BigMap::footprint_bytes(), true},
        {"jetson_orin_nx", 256, 32, 80000, BigMap::footprint_bytes(), false},
        {"rpi4", 128, 32, 20000, SmallMap::footprint_bytes(), true},
    };
    Params params;
    std::string error;
    if (!platform::load_params_file(platform::board_params_path(), params, error)) {
        text << "map: " << error << "\n";
        return 1;
    }
    map::MapConfig config = map::MapConfig::from_params(params);
    config.max_rays_per_frame = 0;  // each board's own capacity
    const int frame_count = quick ? 20 : 120;
    const int repeats = quick ? 1 : 3;
    text << "map: " << kWidth << "x" << kHeight << " depth, pixel skip " << config.pixel_skip
         << ", range " << config.min_range << "-" << config.max_range << " m, hit neighbours "
         << (config.guard_hit_neighbours ? "guarded" : "not guarded") << ", " << frame_count
         << " frames x " << repeats << " runs flying 0.1 m/frame (host times)\n";
    const Frames outdoor = make_frames(frame_count, false);
    const Frames indoor = make_frames(frame_count, true);
    text << std::left << std::setw(16) << "board" << std::setw(8) << "scene" << std::right
         << std::setw(10) << "cells" << std::setw(9) << "int. med" << std::setw(9) << "int. p99"
         << std::setw(9) << "roll med" << std::setw(9) << "box us" << std::setw(9) << "in range"
         << std::setw(8) << "rays" << std::setw(9) << "voxels" << std::setw(11) << "bytes"
         << "\n";
    for (const BoardRow& b : boards) {
        if (!b.timed) {
            rows.push_back({{"board", b.board},
                            {"cells", {b.cells_xy, b.cells_xy, b.cells_z}},
                            {"ray_budget", b.rays},
                            {"memory_bytes", b.memory_bytes},
                            {"note", "same instantiation as sitl_x86_64; not timed on the host"}});
            text << std::left << std::setw(16) << b.board << std::setw(8) << "-" << std::right
                 << std::setw(7) << b.cells_xy << "x" << b.cells_z << "   (as sitl_x86_64)"
                 << std::setw(49) << b.memory_bytes << "\n";
            continue;
        }
        for (const bool is_indoor : {false, true}) {
            const char* scene = is_indoor ? "indoor" : "outdoor";
            const Frames& frames = is_indoor ? indoor : outdoor;
            nlohmann::json row = b.cells_xy == 256
                                     ? run_board<BigMap>(b, config, scene, frames, repeats, text)
                                     : run_board<SmallMap>(b, config, scene, frames, repeats, text);
            if (row.is_null()) return 1;
            rows.push_back(row);
        }
    }
    const std::size_t voxels = BigMap::kVoxels;
    text << "memory of the " << BigMap::kCellsXY << "x" << BigMap::kCellsXY << "x"
         << BigMap::kCellsZ << " map: log-odds " << voxels << " B, inflation counts " << 2 * voxels
         << " B, frame stamps " << voxels << " B, column masks "
         << 2 * sizeof(BigMap::ColumnBits) * BigMap::kColumns << " B, ray merging "
         << 2 * ((map::kMergeCells + 63) / 64) * 8 << " B + ray list " << 4 * BigMap::kMaxRays
         << " B\n";
    return 0;
}

}  // namespace kestrel::bench
