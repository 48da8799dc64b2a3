#pragma once

// Exact Gram matrices of k-th derivatives of polynomial bases over an arbitrary absolute-time
// interval [a, b], plus monomial basis rows:
//   Bezier:   integral_a^b (d^k B/dt^k)^2 dt = c^T Q_k c, B = Bezier curve (1-D) on [t0, t0+T]
//   Monomial: integral_a^b (p^(k)(t))^2 dt   = a^T G_k a, p(t) = sum_j a_j (t - t_ref)^j
// [a, b] may lie inside, overlap, or lie completely outside the Bezier span.
//
// Method: each basis polynomial is expanded as a monomial in u = t - t_mid, centred on the
// interval midpoint, by multiplying its linear factors ((s and 1-s) for Bernstein, (t - t_ref)
// for monomials). Centring keeps |u| <= (b-a)/2, which avoids the cancellation a plain
// monomial-in-s expansion suffers when s reaches ~3 during extrapolation. The moments
// integral u^m du over [-h, h] are exact (0 for odd m), so the result is exact up to rounding.
// The result is exactly symmetric (the upper triangle is mirrored).

#include "math/bernstein.hpp"
#include "math/math_status.hpp"

namespace kestrel::math {

// Q_k ((n+1)x(n+1)) for a degree-n Bezier curve on [start_time, start_time + duration] over
// [interval_begin, interval_end]. interval_end == interval_begin gives the zero matrix;
// interval_end < interval_begin is kInvalidInterval. k > n gives the zero matrix.
MathStatus bezier_gram_matrix(int degree, double start_time, double duration, double interval_begin,
                              double interval_end, int derivative_order, BoundedMatrix* gram);

// Row r with p^(k)(t) = r * a: r_j = j!/(j-k)! (t - t_ref)^(j-k) for j >= k, else 0.
MathStatus monomial_basis_row(int degree, double reference_time, double t, int derivative_order,
                              BasisRow* row);

// G_k ((n+1)x(n+1)) for p(t) = sum_{j=0}^{n} a_j (t - reference_time)^j, n <= kMaxPolynomialDegree.
// Same interval conventions as bezier_gram_matrix; the interval may be on either side of (or
// contain) reference_time.
MathStatus monomial_gram_matrix(int degree, double reference_time, double interval_begin,
                                double interval_end, int derivative_order, BoundedMatrix* gram);

}  // namespace kestrel::math
