// The global voxel lattice and 3-D DDA ray traversal (Amanatides & Woo, 1987).
// Cells are indexed on one world-fixed lattice: x and y from the world origin, z from the bottom
// of the height band. The rolling window only chooses which part of the lattice is stored, so a
// ray visits the same cells whatever the window's position (what makes rolling exact).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

namespace kestrel::map {

struct CellIndex {
    std::int32_t x = 0;
    std::int32_t y = 0;
    std::int32_t z = 0;
    bool operator==(const CellIndex& o) const { return x == o.x && y == o.y && z == o.z; }
    bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

class GridGeometry {
  public:
    GridGeometry() = default;
    GridGeometry(double resolution, double z_origin)
        : resolution_(resolution), inverse_(1.0 / resolution), z_origin_(z_origin) {}

    double resolution() const { return resolution_; }
    double z_origin() const { return z_origin_; }
    // Continuous lattice coordinates: cell (i, j, k) spans [i, i + 1) x [j, j + 1) x [k, k + 1).
    Eigen::Vector3d to_lattice(const Eigen::Vector3d& p) const {
        return Eigen::Vector3d(p.x() * inverse_, p.y() * inverse_, (p.z() - z_origin_) * inverse_);
    }
    // The one point-to-cell rule of the map; callers must pass finite points of sane magnitude
    // (|coordinate| / resolution well inside int32).
    CellIndex cell_of(const Eigen::Vector3d& p) const {
        const Eigen::Vector3d u = to_lattice(p);
        return CellIndex{static_cast<std::int32_t>(std::floor(u.x())),
                         static_cast<std::int32_t>(std::floor(u.y())),
                         static_cast<std::int32_t>(std::floor(u.z()))};
    }
    Eigen::Vector3d center_of(const CellIndex& c) const {
        return Eigen::Vector3d((c.x + 0.5) * resolution_, (c.y + 0.5) * resolution_,
                               z_origin_ + (c.z + 0.5) * resolution_);
    }

  private:
    double resolution_ = 1.0;
    double inverse_ = 1.0;
    double z_origin_ = 0.0;
};

// Largest |coordinate| the map accepts, in metres: keeps cell indices far from int32 overflow.
inline constexpr double kMaxAbsCoordinate = 1.0e5;
inline bool is_sane_point(const Eigen::Vector3d& p) {
    return p.allFinite() && p.cwiseAbs().maxCoeff() < kMaxAbsCoordinate;
}

// Visits every cell the segment a -> b passes through, in order, from cell_of(a) to cell_of(b)
// inclusive, one face-neighbour step at a time (exactly |dx| + |dy| + |dz| steps, so it always
// ends in cell_of(b) even when rounding puts a crossing slightly off). `visit(cell)` returns false
// to stop early. Returns the number of cells visited.
namespace voxel_grid_detail {

// One axis of the traversal: the cell, its step, cells left, and the segment parameter of the
// next boundary (+infinity once no cells are left, at most DBL_MAX while some are).
struct Axis {
    std::int32_t cell = 0;
    std::int32_t step = 0;
    std::int32_t remaining = 0;
    double t_max = 0.0;
    double t_delta = 0.0;

    // Not std::fmin: that is a library call in the innermost loop of the map.
    static double finite_or_max(double t) {
        constexpr double kMax = std::numeric_limits<double>::max();
        return t < kMax ? t : kMax;
    }

    Axis(double from, double to) {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        cell = static_cast<std::int32_t>(std::floor(from));
        const auto end = static_cast<std::int32_t>(std::floor(to));
        const double d = to - from;
        if (end > cell) {
            step = 1;
            remaining = end - cell;
            t_delta = 1.0 / d;
            t_max = (static_cast<double>(cell) + 1.0 - from) / d;
        } else if (end < cell) {
            step = -1;
            remaining = cell - end;
            t_delta = -1.0 / d;
            t_max = (static_cast<double>(cell) - from) / d;
        } else {
            t_delta = kInf;
            t_max = kInf;
        }
        if (remaining > 0) t_max = finite_or_max(t_max);
    }
    void advance() {
        cell += step;
        --remaining;
        t_max = remaining > 0 ? finite_or_max(t_max + t_delta)
                              : std::numeric_limits<double>::infinity();
    }
};

}  // namespace voxel_grid_detail

// Visits every cell the segment a -> b passes through, in order, from cell_of(a) to cell_of(b)
// inclusive, one face-neighbour step at a time (exactly |dx| + |dy| + |dz| steps, so it always
// ends in cell_of(b) even when rounding puts a crossing slightly off). At a tie the x axis
// steps first, then y. `visit(cell)` returns false to stop early. Returns the cells visited.
template <typename Visit>
std::uint32_t traverse_segment(const GridGeometry& grid, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, Visit&& visit) {
    const Eigen::Vector3d ua = grid.to_lattice(a);
    const Eigen::Vector3d ub = grid.to_lattice(b);
    voxel_grid_detail::Axis x(ua.x(), ub.x());
    voxel_grid_detail::Axis y(ua.y(), ub.y());
    voxel_grid_detail::Axis z(ua.z(), ub.z());
    std::uint32_t visited = 1;
    if (!visit(CellIndex{x.cell, y.cell, z.cell})) return visited;
    while (x.remaining + y.remaining + z.remaining > 0) {
        if (x.t_max <= y.t_max && x.t_max <= z.t_max) {
            x.advance();
        } else if (y.t_max <= z.t_max) {
            y.advance();
        } else {
            z.advance();
        }
        ++visited;
        if (!visit(CellIndex{x.cell, y.cell, z.cell})) return visited;
    }
    return visited;
}

}  // namespace kestrel::map
