// LU factorization without pivoting of a square banded matrix stored in caller-owned memory,
// and solves with A and A^T for three right-hand sides (x, y, z). Without pivoting the fill-in
// stays inside the band, so storage is n * (lower + upper + 1) doubles and work is O(n).
// Used for the minimum-jerk system, whose row order keeps the pivots away from zero.
#pragma once

#include <cstddef>

namespace kestrel::backend {

class BandedLu {
  public:
    // `storage` holds at least capacity_rows * (lower + upper + 1) doubles.
    BandedLu(double* storage, std::size_t capacity_rows, std::size_t lower, std::size_t upper)
        : band_(storage), capacity_(capacity_rows), lower_(lower), upper_(upper) {}

    // Zeroes an n x n matrix; false when n exceeds the capacity.
    [[nodiscard]] bool reset(std::size_t n);
    std::size_t size() const { return n_; }
    // (i, j) must lie inside the band.
    double& at(std::size_t i, std::size_t j);
    double at(std::size_t i, std::size_t j) const;

    // In place; false when a pivot is not finite or below `min_pivot` in magnitude.
    [[nodiscard]] bool factorize(double min_pivot = 1.0e-300);
    // rhs is n x 3, row-major (row r at rhs + 3 r); overwritten with the solution.
    void solve(double* rhs) const;
    void solve_transposed(double* rhs) const;

  private:
    std::size_t width() const { return lower_ + upper_ + 1; }
    double* band_;
    std::size_t capacity_;
    std::size_t lower_;
    std::size_t upper_;
    std::size_t n_ = 0;
};

}  // namespace kestrel::backend
