#include "corridor/corridor.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::corridor {

CorridorConfig CorridorConfig::from_params(const Params& params) {
    CorridorConfig c;
    c.max_growth_m = params.corridor_max_growth_m;
    c.growth_step_m = params.corridor_growth_step_m;
    c.overlap_m = params.corridor_overlap_m;
    return c;
}

Status CorridorConfig::validate() const {
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    return positive(max_growth_m) && positive(growth_step_m) && positive(overlap_m)
               ? Status::kOk
               : Status::kInvalidArgument;
}

const char* to_string(CorridorStatus status) {
    switch (status) {
        case CorridorStatus::kOk:
            return "ok";
        case CorridorStatus::kStartBlocked:
            return "start_blocked";
        case CorridorStatus::kBlocked:
            return "blocked";
        case CorridorStatus::kCapacity:
            return "capacity";
        case CorridorStatus::kInvalidInput:
            return "invalid_input";
    }
    return "unknown";
}

namespace {

// How far the path goes beyond the seed's sample, per face (-x, +x, -y, +y, -z, +z), before it
// first leaves the growth reach: what the first growth phase must cover.
struct Excursion {
    double face[6] = {0, 0, 0, 0, 0, 0};
};

// Samples the path at a spacing of at most `spacing` (through its speed bound).
class Sampler {
  public:
    Sampler(const PathCurve& path, double spacing, CorridorStats& stats)
        : path_(path), stats_(stats) {
        duration_ = path.duration();
        const double n = std::ceil(duration_ * path.speed_bound() / spacing);
        count_ = n < 1.0 ? 1 : static_cast<int>(n);
    }
    bool valid() const { return std::isfinite(duration_) && duration_ >= 0.0 && count_ < 10000000; }
    int last() const { return count_; }
    double time(int i) const { return duration_ * i / count_; }
    Eigen::Vector3d at(int i) const {
        ++stats_.samples;
        return path_.position(time(i));
    }

  private:
    const PathCurve& path_;
    CorridorStats& stats_;
    double duration_ = 0.0;
    int count_ = 1;
};

Eigen::AlignedBox3d cube_around(const Eigen::Vector3d& p, double half) {
    return Eigen::AlignedBox3d(p.array() - half, p.array() + half);
}

bool inside_with_margin(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p, double margin) {
    return (p.array() >= box.min().array() + margin).all() &&
           (p.array() <= box.max().array() - margin).all();
}

// Greedy growth in two phases: first only the faces the path goes through, each no further
// than the path goes beyond the seed (plus `slack`), so the cube reaches along the path before
// it widens (a face grown early to its limit can close the way for another the path needs);
// then all faces. Faces take turns; a face whose slab is not free halves its step (down to an
// eighth) and stops below that or at the growth limit.
Eigen::AlignedBox3d grow(const map::OccupancyQuery& map, const Eigen::AlignedBox3d& seed,
                         const Excursion& excursion, double slack, const CorridorConfig& config,
                         CorridorStats& stats) {
    Eigen::AlignedBox3d box = seed;
    double grown[6] = {0, 0, 0, 0, 0, 0};
    double face_step[6];
    for (double& step : face_step) step = config.growth_step_m;
    bool blocked[6] = {false, false, false, false, false, false};
    const double min_step = config.growth_step_m / 8.0;
    const double limit = config.max_growth_m;
    for (int phase = 0; phase < 2; ++phase) {
        bool active[6];
        double reach[6];
        for (int face = 0; face < 6; ++face) {
            active[face] = !blocked[face] && (phase == 1 || excursion.face[face] > 0.0);
            reach[face] = phase == 0 ? std::min(limit, excursion.face[face] + slack) : limit;
        }
        bool any = true;
        while (any) {
            any = false;
            for (int face = 0; face < 6; ++face) {
                const int axis = face / 2;
                const bool upper = face % 2 == 1;
                if (!active[face]) continue;
                const double step = std::min(face_step[face], reach[face] - grown[face]);
                if (step <= 1e-12) {
                    active[face] = false;
                    continue;
                }
                Eigen::AlignedBox3d slab = box;
                if (upper) {
                    slab.min()[axis] = box.max()[axis];
                    slab.max()[axis] = box.max()[axis] + step;
                } else {
                    slab.max()[axis] = box.min()[axis];
                    slab.min()[axis] = box.min()[axis] - step;
                }
                ++stats.box_checks;
                if (!map.is_box_free(slab)) {
                    // Halve the step up to the obstacle, so the cube can reach close to it.
                    face_step[face] *= 0.5;
                    if (face_step[face] < min_step) {
                        active[face] = false;
                        blocked[face] = true;  // and stays so in the second phase
                    }
                    any = true;
                    continue;
                }
                if (upper) {
                    box.max()[axis] = slab.max()[axis];
                } else {
                    box.min()[axis] = slab.min()[axis];
                }
                grown[face] += step;
                any = true;
            }
        }
    }
    return box;
}

// The path's excursions beyond sample `from`, up to the first sample outside the growth reach.
Excursion excursion_from(const Sampler& samples, int from, double reach) {
    const Eigen::Vector3d origin = samples.at(from);
    Excursion e;
    for (int i = from + 1; i <= samples.last(); ++i) {
        const Eigen::Vector3d d = samples.at(i) - origin;
        for (int axis = 0; axis < 3; ++axis) {
            e.face[2 * axis] = std::max(e.face[2 * axis], -d[axis]);
            e.face[2 * axis + 1] = std::max(e.face[2 * axis + 1], d[axis]);
        }
        if (d.cwiseAbs().maxCoeff() > reach) break;
    }
    return e;
}

// Splits the single cube at the path's middle sample along the axis the path travels most.
void split_single(const Sampler& samples, double margin, const CorridorConfig& config,
                  IVector<Eigen::AlignedBox3d>& cubes, IVector<Meeting>& meetings) {
    const Eigen::AlignedBox3d box = cubes[0];
    const int mid = samples.last() / 2;
    const Eigen::Vector3d m = samples.at(mid);
    const Eigen::Vector3d travel = samples.at(samples.last()) - samples.at(0);
    Eigen::Index axis = 0;
    travel.cwiseAbs().maxCoeff(&axis);
    Eigen::AlignedBox3d first = box, second = box;
    first.max()[axis] = std::min(box.max()[axis], m[axis] + config.overlap_m);
    second.min()[axis] = std::max(box.min()[axis], m[axis] - config.overlap_m);
    bool fits = true;
    for (int i = 0; i <= samples.last() && fits; ++i) {
        const Eigen::Vector3d p = samples.at(i);
        fits = inside_with_margin(i <= mid ? first : second, p, margin);
    }
    if (!fits) first = second = box;  // the path doubles back: two copies of the cube
    cubes[0] = first;
    (void)cubes.push_back(second);
    (void)meetings.push_back(Meeting{m, samples.time(mid)});
}

// First sample after `from` outside the box's `margin`-interior (samples.last() + 1 if none).
int leave_index(const Sampler& samples, const Eigen::AlignedBox3d& box, int from, double margin) {
    for (int i = from + 1; i <= samples.last(); ++i) {
        if (!inside_with_margin(box, samples.at(i), margin)) return i;
    }
    return samples.last() + 1;
}

// The last sample after `from`, before `leave`, up to which the path stays `half` inside the
// box, for the largest half in {delta, delta/2, delta/4} that gets past `from`; `from` if none.
int last_inside(const Sampler& samples, const Eigen::AlignedBox3d& box, int from, int leave,
                double delta, double& half) {
    half = delta;
    for (int attempt = 0; attempt < 3; ++attempt, half *= 0.5) {
        int i = from + 1;
        while (i < leave && inside_with_margin(box, samples.at(i), half)) ++i;
        if (i - 1 > from) return i - 1;
    }
    return from;
}

}  // namespace

CorridorStatus build_corridor(const map::OccupancyQuery& map, const PathCurve& path,
                              const CorridorConfig& config, IVector<Eigen::AlignedBox3d>& cubes,
                              IVector<Meeting>& meetings, CorridorStats& stats) {
    cubes.clear();
    meetings.clear();
    stats = CorridorStats{};
    if (config.validate() != Status::kOk || cubes.capacity() < 2 ||
        meetings.capacity() + 1 < cubes.capacity() || !(path.speed_bound() >= 0.0)) {
        return CorridorStatus::kInvalidInput;
    }
    const double delta = config.overlap_m;
    // Samples at most delta apart keep the next sample inside the seed cube; the curve between
    // two samples strays at most half a spacing from them, hence the containment margin.
    const double spacing = std::min(delta, map.resolution());
    const double margin = 0.5 * spacing;
    const Sampler samples(path, spacing, stats);
    if (!samples.valid() || !samples.at(0).allFinite()) return CorridorStatus::kInvalidInput;

    const double reach = config.max_growth_m + delta;
    // The first phase covers the path with room for the containment margin and the next seed.
    const double slack = margin + delta;
    const Eigen::AlignedBox3d first_seed = cube_around(samples.at(0), delta);
    ++stats.box_checks;
    if (!map.is_box_free(first_seed)) return CorridorStatus::kStartBlocked;
    (void)cubes.push_back(
        grow(map, first_seed, excursion_from(samples, 0, reach), slack, config, stats));
    int previous = 0;  // sample index of the current cube's seed
    int before = -1;   // ... and of the cube before it
    std::size_t reseeded = 0;
    for (;;) {
        const int leave = leave_index(samples, cubes.back(), previous, margin);
        if (leave > samples.last()) break;  // the rest of the path is in this cube
        // The next cube is seeded at the last sample before the path leaves the cube's
        // overlap-interior: the seed cube then lies inside the current (free) cube, so it is
        // free and is the overlap. Where the path runs nearer an obstacle than overlap_m, the
        // overlap halves (down to a quarter) rather than failing.
        double half = delta;
        const int meet = last_inside(samples, cubes.back(), previous, leave, delta, half);
        if (meet > previous) {
            if (cubes.full()) return CorridorStatus::kCapacity;
            (void)meetings.push_back(Meeting{samples.at(meet), samples.time(meet)});
            (void)cubes.push_back(grow(map, cube_around(samples.at(meet), half),
                                       excursion_from(samples, meet, reach), slack, config, stats));
            before = previous;
            previous = meet;
            continue;
        }
        // Stuck: the cube could not reach along the path (it was seeded where the path already
        // squeezes past an obstacle). Once per cube, seed it earlier inside the cube before.
        if (before < 0 || reseeded == cubes.size()) return CorridorStatus::kBlocked;
        reseeded = cubes.size();
        const Eigen::AlignedBox3d& back = cubes[cubes.size() - 2];
        const int stride = std::max(1, (previous - before) / 4);
        bool moved = false;
        for (int c = previous - stride; c > before && !moved; c -= stride) {
            const Eigen::Vector3d q = samples.at(c);
            double h = delta;
            while (h >= 0.25 * delta && !inside_with_margin(back, q, h)) h *= 0.5;
            if (h < 0.25 * delta) continue;
            const Eigen::AlignedBox3d grown = grow(
                map, cube_around(q, h), excursion_from(samples, c, reach), slack, config, stats);
            const int leave_grown = leave_index(samples, grown, c, margin);
            double unused = delta;
            if (leave_grown > samples.last() ||
                last_inside(samples, grown, c, leave_grown, delta, unused) > previous) {
                cubes.back() = grown;
                meetings.back() = Meeting{q, samples.time(c)};
                previous = c;
                moved = true;
            }
        }
        if (!moved) return CorridorStatus::kBlocked;
    }
    if (cubes.size() == 1) {
        split_single(samples, margin, config, cubes, meetings);
        stats.split = true;
    }
    stats.cubes = static_cast<std::uint32_t>(cubes.size());
    return CorridorStatus::kOk;
}

}  // namespace kestrel::corridor
