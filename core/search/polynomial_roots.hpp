// Real roots of cubics and quartics in closed form (Cardano / trigonometric, Ferrari), each
// polished by two Newton steps. Used by the OBVP (optimal time) and the velocity-limit check.
#pragma once

namespace kestrel::search {

// Real roots of c3 x^3 + c2 x^2 + c1 x + c0 = 0 (degenerates to lower degrees when leading
// coefficients vanish). Writes up to 3 roots; returns how many. An all-zero polynomial has 0.
int solve_cubic(double c3, double c2, double c1, double c0, double roots[3]);

// Real roots of x^4 + p x^2 + q x + r = 0 (a depressed quartic). Writes up to 4; returns count.
int solve_depressed_quartic(double p, double q, double r, double roots[4]);

}  // namespace kestrel::search
