#include "backend/banded_lu.hpp"

#include <algorithm>
#include <cmath>

#include "base/check.hpp"

namespace kestrel::backend {

bool BandedLu::reset(std::size_t n) {
    if (n > capacity_) return false;
    n_ = n;
    std::fill(band_, band_ + n * width(), 0.0);
    return true;
}

double& BandedLu::at(std::size_t i, std::size_t j) {
    KESTREL_CHECK(i < n_ && j < n_ && j + lower_ >= i && j <= i + upper_);
    return band_[i * width() + (j + lower_ - i)];
}

double BandedLu::at(std::size_t i, std::size_t j) const {
    KESTREL_CHECK(i < n_ && j < n_ && j + lower_ >= i && j <= i + upper_);
    return band_[i * width() + (j + lower_ - i)];
}

bool BandedLu::factorize(double min_pivot) {
    const std::size_t w = width();
    for (std::size_t k = 0; k < n_; ++k) {
        // Rows as pointers shifted so that row[j] is element (i, j).
        const double* pivot_row = band_ + k * w + lower_ - k;
        const double pivot = pivot_row[k];
        if (!std::isfinite(pivot) || std::abs(pivot) < min_pivot) return false;
        const std::size_t row_end = std::min(k + lower_, n_ - 1);
        const std::size_t col_end = std::min(k + upper_, n_ - 1);
        for (std::size_t i = k + 1; i <= row_end; ++i) {
            double* row = band_ + i * w + lower_ - i;
            if (row[k] == 0.0) continue;
            const double l = row[k] / pivot;
            row[k] = l;
            for (std::size_t j = k + 1; j <= col_end; ++j) row[j] -= l * pivot_row[j];
        }
    }
    return true;
}

void BandedLu::solve(double* rhs) const {
    const std::size_t w = width();
    // L y = b (unit lower), then U x = y.
    for (std::size_t i = 0; i < n_; ++i) {
        const double* row = band_ + i * w + lower_ - i;
        double x0 = rhs[3 * i], x1 = rhs[3 * i + 1], x2 = rhs[3 * i + 2];
        for (std::size_t j = i > lower_ ? i - lower_ : 0; j < i; ++j) {
            const double l = row[j];
            x0 -= l * rhs[3 * j];
            x1 -= l * rhs[3 * j + 1];
            x2 -= l * rhs[3 * j + 2];
        }
        rhs[3 * i] = x0;
        rhs[3 * i + 1] = x1;
        rhs[3 * i + 2] = x2;
    }
    for (std::size_t i = n_; i-- > 0;) {
        const double* row = band_ + i * w + lower_ - i;
        double x0 = rhs[3 * i], x1 = rhs[3 * i + 1], x2 = rhs[3 * i + 2];
        const std::size_t j1 = std::min(i + upper_, n_ - 1);
        for (std::size_t j = i + 1; j <= j1; ++j) {
            const double u = row[j];
            x0 -= u * rhs[3 * j];
            x1 -= u * rhs[3 * j + 1];
            x2 -= u * rhs[3 * j + 2];
        }
        const double inv = 1.0 / row[i];
        rhs[3 * i] = x0 * inv;
        rhs[3 * i + 1] = x1 * inv;
        rhs[3 * i + 2] = x2 * inv;
    }
}

void BandedLu::solve_transposed(double* rhs) const {
    const std::size_t w = width();
    // A^T = U^T L^T: U^T z = b (forward, lower triangular), then L^T x = z (backward, unit).
    // Column-oriented: once x_i is final, subtract its column from the rows still open.
    for (std::size_t i = 0; i < n_; ++i) {
        const double* row = band_ + i * w + lower_ - i;
        const double inv = 1.0 / row[i];
        const double x0 = rhs[3 * i] * inv, x1 = rhs[3 * i + 1] * inv, x2 = rhs[3 * i + 2] * inv;
        rhs[3 * i] = x0;
        rhs[3 * i + 1] = x1;
        rhs[3 * i + 2] = x2;
        const std::size_t j1 = std::min(i + upper_, n_ - 1);
        for (std::size_t j = i + 1; j <= j1; ++j) {  // (U^T)(j, i) = U(i, j)
            const double u = row[j];
            rhs[3 * j] -= u * x0;
            rhs[3 * j + 1] -= u * x1;
            rhs[3 * j + 2] -= u * x2;
        }
    }
    for (std::size_t i = n_; i-- > 0;) {
        const double* row = band_ + i * w + lower_ - i;
        const double x0 = rhs[3 * i], x1 = rhs[3 * i + 1], x2 = rhs[3 * i + 2];
        for (std::size_t j = i > lower_ ? i - lower_ : 0; j < i; ++j) {  // (L^T)(j, i) = L(i, j)
            const double l = row[j];
            rhs[3 * j] -= l * x0;
            rhs[3 * j + 1] -= l * x1;
            rhs[3 * j + 2] -= l * x2;
        }
    }
}

}  // namespace kestrel::backend
