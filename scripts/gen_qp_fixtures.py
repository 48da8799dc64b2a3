#!/usr/bin/python3
"""Generate oracle-checked QP fixtures for tests/qp/test_dense_qp.cpp.

Run with Debian's interpreter (it has numpy and python3-cvxopt):
    /usr/bin/python3 scripts/gen_qp_fixtures.py [output]
R's quadprog (r-cran-quadprog) is called through Rscript.

Problem: min 1/2 x'Hx + f'x  s.t.  A x = b,  C x <= d.
Oracles: cvxopt.solvers.qp (tight tolerances) for full-rank problems, quadprog (an exact
dual active-set method) for degenerate ones. Every problem with an optimum is solved by both
where both apply; the answers must agree and pass a KKT check here before they are written.
All seeds are fixed, so the output is reproducible.
"""

import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import cvxopt
import cvxopt.solvers

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_OUT = os.path.join(REPO, "tests", "data", "qp_fixtures.txt")

# Inputs are rounded to this many significant digits before solving: the rounded numbers are
# the problem, and short decimals keep the file small. Solutions keep full precision.
INPUT_DIGITS = 10

R_SCRIPT = r"""
suppressMessages(library(quadprog))
args <- commandArgs(trailingOnly = TRUE)
lines <- readLines(args[1])
nums <- function(k) { s <- trimws(lines[k]); if (nchar(s) == 0) numeric(0) else as.numeric(strsplit(s, " +")[[1]]) }
dims <- as.integer(nums(1)); nv <- dims[1]; ne <- dims[2]; ni <- dims[3]
H <- matrix(nums(2), nv, nv, byrow = TRUE); f <- nums(3)
A <- matrix(nums(4), ne, nv, byrow = TRUE); b <- nums(5)
C <- matrix(nums(6), ni, nv, byrow = TRUE); d <- nums(7)
# quadprog: min 1/2 x'Dx - dvec'x  s.t.  Amat' x >= bvec, first meq rows equalities.
Amat <- cbind(t(A), -t(C), matrix(0, nv, 1))  # trailing 0'x >= -1 keeps Amat non-empty
bvec <- c(b, -d, -1)
res <- tryCatch(solve.QP(H, -f, Amat, bvec, meq = ne), error = function(e) e)
fmt <- function(v) paste(sprintf("%.17g", v), collapse = " ")
if (inherits(res, "error")) {
  writeLines(c("error", conditionMessage(res)), args[2])
} else {
  writeLines(c("ok", fmt(res$solution), fmt(res$value), fmt(res$Lagrangian),
               paste(res$iact, collapse = " "), paste(res$iterations, collapse = " ")), args[2])
}
"""


def round_sig(a, digits=INPUT_DIGITS):
    a = np.asarray(a, dtype=float)
    flat = [float("%.*g" % (digits, v)) if np.isfinite(v) else v for v in a.ravel()]
    return np.array(flat, dtype=float).reshape(a.shape)


class Problem:
    def __init__(self, name, kind, H, f, A=None, b=None, C=None, d=None, group=None):
        self.name, self.kind, self.group = name, kind, group
        self.H = np.asarray(H, float)
        nv = self.H.shape[0]
        self.f = np.asarray(f, float).reshape(nv)
        self.A = np.zeros((0, nv)) if A is None else np.asarray(A, float).reshape(-1, nv)
        self.b = np.zeros(0) if b is None else np.asarray(b, float).reshape(-1)
        self.C = np.zeros((0, nv)) if C is None else np.asarray(C, float).reshape(-1, nv)
        self.d = np.zeros(0) if d is None else np.asarray(d, float).reshape(-1)
        self.expect = None
        self.oracle = "none"
        self.x = self.lam = self.mu = None
        self.obj = None
        self.active = []
        self.fallback = None
        self.note = ""

    @property
    def dims(self):
        return self.H.shape[0], self.A.shape[0], self.C.shape[0]


# ----------------------------------------------------------------------------- oracles

def solve_quadprog(p):
    nv, ne, ni = p.dims
    with tempfile.TemporaryDirectory() as tmp:
        script = os.path.join(tmp, "qp.R")
        data = os.path.join(tmp, "in.txt")
        out = os.path.join(tmp, "out.txt")
        with open(script, "w") as fh:
            fh.write(R_SCRIPT)
        row = lambda v: " ".join(repr(float(x)) for x in np.ravel(v))
        with open(data, "w") as fh:
            fh.write("%d %d %d\n" % (nv, ne, ni))
            for v in (p.H, p.f, p.A, p.b, p.C, p.d):
                fh.write(row(v) + "\n")
        subprocess.run(["Rscript", script, data, out], check=True)
        with open(out) as fh:
            lines = fh.read().split("\n")
    if lines[0] != "ok":
        return {"status": "error", "message": lines[1]}
    x = np.array([float(v) for v in lines[1].split()])
    lag = np.array([float(v) for v in lines[3].split()])
    iact = [int(v) for v in lines[4].split() if int(v) > 0]
    # Inequality multipliers map directly (the rows were negated into >= form). The sign
    # convention of quadprog's equality multipliers is not documented, so lambda is recovered
    # from stationarity A' lambda = -(H x + f + C' mu) (least squares: minimum norm if A has
    # dependent rows).
    mu = lag[ne:ne + ni]
    lam = np.zeros(0)
    if ne:
        lam = np.linalg.lstsq(p.A.T, -(p.H @ x + p.f + p.C.T @ mu), rcond=None)[0]
    active = sorted(i - 1 - ne for i in iact if ne < i <= ne + ni)
    return {"status": "optimal", "x": x, "lam": lam, "mu": mu, "active": active}


def solve_cvxopt(p, tol=1e-12):
    nv, ne, ni = p.dims
    opts = {"show_progress": False, "abstol": tol, "reltol": tol, "feastol": tol,
            "refinement": 3, "maxiters": 200}
    m = lambda a: cvxopt.matrix(np.asarray(a, float))
    args = [m(p.H), m(p.f.reshape(-1, 1))]
    args += [m(p.C), m(p.d.reshape(-1, 1))] if ni else [None, None]
    args += [m(p.A), m(p.b.reshape(-1, 1))] if ne else [None, None]
    try:
        sol = cvxopt.solvers.qp(*args, options=opts)
    except (ArithmeticError, ValueError) as err:  # e.g. zero duality gap, or sqrt of < 0
        return {"status": "error (%s)" % type(err).__name__}
    res = {"status": sol["status"], "x": np.array(sol["x"]).ravel()}
    res["lam"] = np.array(sol["y"]).ravel() if ne else np.zeros(0)
    res["mu"] = np.array(sol["z"]).ravel() if ni else np.zeros(0)
    return res


def kkt_relative(p, x, lam, mu):
    """Same relative residuals as kestrel::qp::KktReport (infinity norms)."""
    ninf = lambda M: np.abs(M).sum(axis=1).max() if M.size else 0.0
    vinf = lambda v: np.abs(v).max() if v.size else 0.0
    stat = vinf(p.H @ x + p.f + p.A.T @ lam + p.C.T @ mu)
    exc = p.C @ x - p.d
    feas = max(vinf(p.A @ x - p.b), exc.max() if exc.size else 0.0, 0.0)
    comp = vinf(mu * exc)
    dual = max(0.0, -(mu.min() if mu.size else 0.0))
    nx, nmu = vinf(x), vinf(mu)
    return max(
        stat / (ninf(p.H) * nx + vinf(p.f) + ninf(p.A) * vinf(lam) + ninf(p.C) * nmu + 1),
        feas / (ninf(p.A) * nx + vinf(p.b) + ninf(p.C) * nx + vinf(p.d) + 1),
        comp / (nmu * (ninf(p.C) * nx + vinf(p.d)) + 1),
        dual / (nmu + 1))


def objective(p, x):
    return float(0.5 * x @ p.H @ x + p.f @ x)


def strongly_active(p, mu):
    if mu.size == 0:
        return []
    return [i for i in range(mu.size) if mu[i] > 1e-7 * max(1.0, np.abs(mu).max())]


def solve_with_oracles(p, primary):
    """Fill p.x etc. from the primary oracle; cross-check with the other where it applies."""
    qp = solve_quadprog(p)
    if qp["status"] != "optimal":
        raise RuntimeError("%s: quadprog failed: %s" % (p.name, qp["message"]))
    fallback_note = ""
    if primary == "cvxopt":
        # The interior point method often stops with status 'unknown' at tolerance 1e-12 on an
        # ill-conditioned H although its point is accurate; such a point is accepted only if
        # its own KKT residuals are tiny (it is still cross-checked against quadprog below).
        for tol in (1e-12, 1e-10):
            cv = solve_cvxopt(p, tol)
            if cv["status"] == "optimal":
                break
            if "x" in cv and kkt_relative(p, cv["x"], cv["lam"], cv["mu"]) <= 1e-12:
                fallback_note = " (cvxopt status %s at tol %g, KKT verified)" % (cv["status"], tol)
                break
        else:
            primary, fallback_note = "quadprog", " (cvxopt status %s)" % cv["status"]
    chosen = cv if primary == "cvxopt" else qp
    x, lam, mu = chosen["x"], chosen["lam"], chosen["mu"]
    kkt = kkt_relative(p, x, lam, mu)
    if kkt > 1e-9:
        raise RuntimeError("%s: oracle %s KKT %.3g" % (p.name, primary, kkt))
    scale = 1.0 + np.abs(x).max()
    if np.abs(qp["x"] - x).max() > 1e-7 * scale:
        raise RuntimeError("%s: oracles disagree by %.3g" % (p.name, np.abs(qp["x"] - x).max()))
    p.expect, p.oracle = "optimal", primary
    p.x, p.lam, p.mu = x, lam, mu
    p.obj = objective(p, x)
    p.active = qp["active"] if primary == "quadprog" else strongly_active(p, mu)
    p.note = "oracle agreement |dx| %.2e, kkt %.2e%s" % (np.abs(qp["x"] - x).max(), kkt,
                                                          fallback_note)
    return p


def expect_failure(p, expect, check):
    """Record an expected non-optimal status after confirming that the oracles reject it too.

    check: "oracles" (quadprog must report inconsistent constraints and cvxopt must not reach
    status optimal), "quadprog" (quadprog must refuse it), or "none" (input quadprog cannot
    even read, such as NaN; the expected status follows from the definition of BadInput).
    """
    p.expect = expect
    if check in ("oracles", "quadprog"):
        qp = solve_quadprog(p)
        if qp["status"] == "optimal":
            raise RuntimeError("%s: quadprog solved a problem expected %s" % (p.name, expect))
        p.oracle, p.note = "quadprog", "quadprog: " + qp["message"]
        if check == "oracles":
            if "inconsistent" not in qp["message"]:
                raise RuntimeError("%s: quadprog says %s" % (p.name, qp["message"]))
            st = solve_cvxopt(p)["status"]
            if st == "optimal":
                raise RuntimeError("%s: cvxopt solved a problem expected %s" % (p.name, expect))
            p.oracle, p.note = "quadprog+cvxopt", p.note + "; cvxopt status: " + st
    return p


# ----------------------------------------------------------------------------- generators

def random_spd(rng, n, cond_floor=0.1):
    M = rng.standard_normal((n, n))
    H = M.T @ M + cond_floor * n * np.eye(n)
    return round_sig(0.5 * (H + H.T))


def random_problems():
    out = []
    rng = np.random.default_rng(20240611)
    sizes = [2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 8, 9, 10, 11, 12]
    for rep in range(4):
        for k, n in enumerate(sizes):
            ne = int(rng.integers(0, min(n - 1, 4) + 1))
            ni = int(rng.integers(n // 2, 2 * n + 1))
            H = random_spd(rng, n)
            x_feas = rng.standard_normal(n)
            target = x_feas + 3.0 * rng.standard_normal(n)  # unconstrained optimum far away
            f = round_sig(-H @ target + 0.1 * rng.standard_normal(n))
            A = round_sig(rng.standard_normal((ne, n)))
            b = A @ x_feas  # full precision so that x_feas is a valid fallback point
            C = round_sig(rng.standard_normal((ni, n)))
            slack = np.where(rng.random(ni) < 0.5, 0.0, rng.random(ni))
            d = round_sig(C @ x_feas + slack + 1e-3)
            p = Problem("random_%02d_n%d_e%d_i%d" % (rep * len(sizes) + k, n, ne, ni), "random",
                        H, f, A, b, C, d)
            p.fallback = x_feas
            out.append(solve_with_oracles(p, "cvxopt"))
    return out


def bernstein(s, degree=5):
    return np.array([math.comb(degree, k) * s ** k * (1 - s) ** (degree - k)
                     for k in range(degree + 1)])


def bezier_gram_second_derivative(T, horizon, degree=5):
    """Q with c'Qc = integral over [t1, t1 + horizon] of B''(t)^2 dt, exact polynomials."""
    P = np.polynomial.Polynomial
    basis = [math.comb(degree, k) * P([0, 1]) ** k * P([1, -1]) ** (degree - k)
             for k in range(degree + 1)]
    second = [b.deriv(2) for b in basis]
    s_end = horizon / T
    Q = np.zeros((degree + 1, degree + 1))
    for i in range(degree + 1):
        for j in range(degree + 1):
            prod = (second[i] * second[j]).integ()
            # dt = T ds and B''(t) = B''(s) / T^2
            Q[i, j] = (prod(s_end) - prod(0.0)) / T ** 3
    return Q


def prediction_matrices(T, v_max, a_max):
    rows, rhs = [], []
    for i in range(5):
        r = np.zeros(6)
        r[i], r[i + 1] = -5.0 / T, 5.0 / T
        rows += [r, -r]
        rhs += [v_max, v_max]
    for i in range(4):
        r = np.zeros(6)
        r[i], r[i + 1], r[i + 2] = 20.0 / T ** 2, -40.0 / T ** 2, 20.0 / T ** 2
        rows += [r, -r]
        rhs += [a_max, a_max]
    return np.array(rows), np.array(rhs)


def prediction_problems():
    """The target predictor's per-axis fit: 30 samples at 20 Hz, degree-5 Bezier, 2.5 s ahead."""
    out = []
    rng = np.random.default_rng(77)
    n_obs, rate, w_p, extrapolate = 30, 20.0, 15.0, 2.5
    t = np.arange(n_obs) / rate
    T = t[-1] - t[0]
    s = (t - t[0]) / T
    with np.errstate(divide="ignore"):
        w = np.tanh(1.2 / (t[-1] - t))
    w[-1] = 1.0
    basis = np.array([bernstein(si) for si in s])  # n_obs x 6
    Q = bezier_gram_second_derivative(T, T + extrapolate)
    H = 2.0 * ((basis.T * w) @ basis + w_p * n_obs * Q)
    H = round_sig(0.5 * (H + H.T), 12)
    C_unit, _ = prediction_matrices(T, 1.0, 1.0)
    C_unit = round_sig(C_unit, 12)
    # Bounds as fractions of the unconstrained fit's peak |velocity| and |acceleration| over
    # the three axes, (velocity fraction, acceleration fraction, pin B(1) = p_L): from nothing
    # active to nearly everything active.
    fractions = [(1.5, 1.5, False), (0.9, 1.2, True), (0.6, 0.6, False), (0.4, 0.9, True),
                 (0.8, 0.3, False), (1.2, 0.4, True), (0.25, 0.25, False), (0.1, 0.1, True)]
    for sc, (frac_v, frac_a, pinned) in enumerate(fractions):
        p0 = rng.uniform(-5, 5, 3)
        v0 = rng.uniform(-4, 4, 3)
        acc = rng.uniform(-3, 3, 3)
        omega = rng.uniform(1, 4)
        positions = [p0[k] + v0[k] * t + 0.5 * acc[k] * t ** 2 + 0.4 * np.sin(omega * t + k) +
                     0.02 * rng.standard_normal(n_obs) for k in range(3)]
        linears = [round_sig(-2.0 * basis.T @ (w * pos), 12) for pos in positions]
        peaks = np.max([np.abs(C_unit @ np.linalg.solve(H, -f)) for f in linears], axis=0)
        v_max = float("%.4g" % (frac_v * peaks[:10].max()))
        a_max = float("%.4g" % (frac_a * peaks[10:].max()))
        C, d = prediction_matrices(T, v_max, a_max)
        C, d = round_sig(C, 12), round_sig(d, 12)
        for axis, name in enumerate("xyz"):
            pos, f = positions[axis], linears[axis]
            A = b = None
            if pinned:
                A, b = np.eye(6)[5:6], round_sig([pos[-1]], 12)
            p = Problem("pred_s%d_%s%s" % (sc, name, "_pinned" if pinned else ""),
                        "prediction", H, f, A, b, C, d, group="pred_s%d" % sc)
            # A constant curve has zero velocity and acceleration: always feasible.
            p.fallback = np.full(6, b[0] if pinned else pos.mean())
            out.append(solve_with_oracles(p, "cvxopt"))
    # Adversarial: very tight bounds, fast target, so every bound wants to be active.
    C, d = prediction_matrices(T, 0.01, 0.01)
    for axis, name in enumerate("xyz"):
        pos = 3.0 * np.sin(6.0 * t + axis) + (axis + 1) * 5.0 * t
        f = round_sig(-2.0 * basis.T @ (w * pos), 12)
        b = round_sig([pos[-1]], 12)
        p = Problem("pred_adversarial_%s_pinned" % name, "prediction_adversarial", H, f,
                    np.eye(6)[5:6], b, round_sig(C, 12), round_sig(d, 12), group="pred_adv")
        p.fallback = np.full(6, b[0])
        out.append(solve_with_oracles(p, "quadprog"))
    return out


def degenerate_problems():
    out = []
    rng = np.random.default_rng(5150)

    def add(p, fallback=None):
        p.fallback = fallback
        out.append(solve_with_oracles(p, "quadprog"))

    for k in range(4):  # exact duplicates of constraints that end up active
        n = 3 + k
        H = random_spd(rng, n)
        f = round_sig(rng.standard_normal(n) * 5)
        C = round_sig(rng.standard_normal((n, n)))
        d = round_sig(-np.abs(rng.standard_normal(n)))  # x=0 violates them all
        C, d = np.vstack([C, C[:2]]), np.concatenate([d, d[:2]])
        add(Problem("dup_ineq_%d" % k, "degenerate", H, f, None, None, C, d))
    for k in range(4):  # parallel rows: scaled copies and looser copies
        n = 2 + k
        H = random_spd(rng, n)
        x0 = -np.linalg.solve(H, np.ones(n))
        c = round_sig(rng.standard_normal(n))
        dd = round_sig(c @ x0 - 1.0)
        C = np.vstack([c, 2.0 * c, 0.5 * c, c, -c])
        d = np.array([dd, 2.0 * dd, 0.5 * dd, dd + 0.5, 100.0])
        add(Problem("parallel_ineq_%d" % k, "degenerate", H, round_sig(np.ones(n)), None, None,
                    C, d))
    for k in range(4):  # all constraints active at a vertex (ne + ni = nv)
        n = 2 + 2 * k
        ne = k
        H = random_spd(rng, n)
        M = round_sig(rng.standard_normal((n, n)))
        vertex = rng.standard_normal(n)
        # Choose f so the multipliers at the vertex are positive: H v + f = -M' m, m > 0.
        m = 1.0 + rng.random(n)
        f = round_sig(-H @ vertex - M.T @ m)
        rhs = round_sig(M @ vertex)
        add(Problem("all_active_%d" % k, "degenerate", H, f, M[:ne], rhs[:ne], M[ne:], rhs[ne:]))
    for k in range(3):  # degenerate vertex: more active constraints than variables
        n = 2 + k
        H = random_spd(rng, n)
        M = round_sig(rng.standard_normal((n + 2, n)))
        M[n] = M[0] + M[1]
        M[n + 1] = 2.0 * M[1] + M[0]
        vertex = round_sig(rng.standard_normal(n), 4)
        rhs = M @ vertex
        m = np.concatenate([1.0 + rng.random(n), [0.0, 0.0]])
        f = round_sig(-H @ vertex - M.T @ m)
        add(Problem("degenerate_vertex_%d" % k, "degenerate", H, f, None, None, M, rhs))
    for k in range(3):  # equality only
        n = 3 + 2 * k
        H = random_spd(rng, n)
        A = round_sig(rng.standard_normal((k + 1, n)))
        add(Problem("eq_only_%d" % k, "degenerate", H, round_sig(rng.standard_normal(n)),
                    A, round_sig(rng.standard_normal(k + 1))))
    for k in range(3):  # duplicate consistent equalities (and a dependent combination)
        n = 4 + k
        H = random_spd(rng, n)
        A = round_sig(rng.standard_normal((2, n)))
        b = round_sig(rng.standard_normal(2))
        A_full = np.vstack([A, A[0], A[0] + A[1]])
        b_full = np.concatenate([b, b[:1], [b[0] + b[1]]])
        C = round_sig(rng.standard_normal((3, n)))
        d = round_sig(np.abs(rng.standard_normal(3)))
        p = Problem("dup_eq_%d" % k, "degenerate", H, round_sig(rng.standard_normal(n) * 3),
                    A_full, b_full, C, d)
        # quadprog rejects dependent equality rows; solve the equivalent reduced problem.
        reduced = Problem(p.name, p.kind, H, p.f, A, b, C, d)
        solve_with_oracles(reduced, "quadprog")
        p.expect, p.oracle, p.x, p.obj = "optimal", "quadprog(dedup)", reduced.x, reduced.obj
        p.lam = np.concatenate([reduced.lam, [0.0, 0.0]])
        p.mu, p.active = reduced.mu, reduced.active
        if kkt_relative(p, p.x, p.lam, p.mu) > 1e-9:
            raise RuntimeError(p.name)
        p.note = "oracle solved with duplicate equality rows removed"
        out.append(p)
    # Tiny one-variable problems: unconstrained, bound active, bound inactive, equality.
    add(Problem("tiny_unconstrained", "degenerate", [[2.0]], [-3.0]))
    add(Problem("tiny_upper_active", "degenerate", [[2.0]], [-3.0], None, None, [[1.0]], [1.0]),
        np.array([0.0]))
    add(Problem("tiny_box_inactive", "degenerate", [[4.0]], [1.0], None, None,
                [[1.0], [-1.0]], [1.0, 1.0]), np.array([0.0]))
    add(Problem("tiny_lower_active", "degenerate", [[0.5]], [2.0], None, None,
                [[1.0], [-1.0], [-2.0]], [1.0, 1.0, 2.0]), np.array([0.0]))
    add(Problem("tiny_equality", "degenerate", [[1.0]], [1.0], [[2.0]], [3.0], [[1.0]], [5.0]))
    # Zero constraint rows that are trivially satisfied.
    H = random_spd(rng, 3)
    add(Problem("zero_rows", "degenerate", H, [1.0, -2.0, 0.5], None, None,
                [[0, 0, 0], [1, 1, 1], [0, 0, 0]], [0.0, -1.0, 2.0]), np.array([-1.0, 0, 0]))
    for k in range(5):  # badly scaled: entries spanning about 1e-4 .. 1e4
        n = 3 + k
        D = np.diag(10.0 ** rng.uniform(-2, 2, n))
        H = round_sig(D @ random_spd(rng, n) @ D)
        x_feas = np.linalg.solve(D, rng.standard_normal(n))
        f = round_sig(-H @ (x_feas + np.linalg.solve(D, 2.0 * rng.standard_normal(n))))
        C = round_sig(np.diag(10.0 ** rng.uniform(-2, 2, n + 2)) @
                      rng.standard_normal((n + 2, n)) @ D)
        d = round_sig(C @ x_feas + 1e-3 * np.abs(C).sum(axis=1) * np.abs(x_feas).max())
        A = round_sig(rng.standard_normal((1, n)) @ D) if k % 2 else None
        b = A @ x_feas if k % 2 else None
        add(Problem("badly_scaled_%d" % k, "degenerate", H, f, A, b, C, d), x_feas)
    return out


def infeasible_problems():
    out = []
    rng = np.random.default_rng(404)
    H = random_spd(rng, 1)
    out.append(expect_failure(Problem("infeasible_interval", "infeasible", H, [1.0], None, None,
                                      [[1.0], [-1.0]], [1.0, -2.0]), "infeasible", "oracles"))
    H = random_spd(rng, 2)
    out.append(expect_failure(Problem("infeasible_triangle", "infeasible", H, [0.5, -0.5], None,
                                      None, [[-1, 0], [0, -1], [1, 1]], [0.0, 0.0, -1.0]),
                              "infeasible", "oracles"))
    out.append(expect_failure(Problem("infeasible_zero_row", "infeasible", H, [0.5, -0.5], None,
                                      None, [[1, 1], [0, 0]], [1.0, -1.0]), "infeasible",
                              "oracles"))
    for k in range(4):  # random constraints plus a contradictory pair
        n = 3 + k
        H = random_spd(rng, n)
        C = round_sig(rng.standard_normal((n + 2, n)))
        d = round_sig(np.abs(rng.standard_normal(n + 2)))
        C = np.vstack([C, C[0] * -1.5])
        d = np.concatenate([d, [-1.5 * d[0] - 0.5]])
        out.append(expect_failure(Problem("infeasible_random_%d" % k, "infeasible", H,
                                          round_sig(rng.standard_normal(n)), None, None, C, d),
                                  "infeasible", "oracles"))
    for k in range(2):  # equalities that push x out of the inequality region
        n = 3 + k
        H = random_spd(rng, n)
        A = np.eye(n)[:1]
        C = np.vstack([np.eye(n)[0], -np.eye(n)[0]])
        out.append(expect_failure(Problem("infeasible_eq_vs_ineq_%d" % k, "infeasible", H,
                                          np.ones(n), A, [3.0], C, [1.0, 1.0]), "infeasible",
                                  "oracles"))
    n_obs = 30
    t = np.arange(n_obs) / 20.0
    T = t[-1]
    C, d = prediction_matrices(T, -0.1, 1.0)  # |v| <= -0.1
    H = round_sig(2.0 * np.eye(6) + 0.1, 12)
    out.append(expect_failure(Problem("infeasible_prediction_negative_bound", "infeasible", H,
                                      np.ones(6), None, None, round_sig(C, 12), d), "infeasible",
                              "oracles"))
    return out


def bad_input_problems():
    out = []
    rng = np.random.default_rng(666)
    M = rng.standard_normal((4, 4))
    indefinite = round_sig(M + M.T)
    assert np.linalg.eigvalsh(indefinite).min() < -0.1
    out.append(expect_failure(Problem("bad_indefinite_h", "bad_input", indefinite, np.ones(4)),
                              "bad_input", "quadprog"))
    w = np.array([[1.0], [1.0], [1.0], [0.0]])
    singular = np.diag([1.0, 2.0, 3.0, 0.0]) + w @ w.T  # last row and column zero
    out.append(expect_failure(Problem("bad_singular_h", "bad_input", singular, np.ones(4)),
                              "bad_input", "none"))
    out.append(expect_failure(Problem("bad_negative_definite_h", "bad_input", -np.eye(3),
                                      np.ones(3)), "bad_input", "quadprog"))
    H = random_spd(rng, 3)
    out.append(expect_failure(Problem("bad_nan_f", "bad_input", H, [1.0, float("nan"), 0.0]),
                              "bad_input", "none"))
    Hn = H.copy()
    Hn[1, 2] = Hn[2, 1] = float("nan")
    out.append(expect_failure(Problem("bad_nan_h", "bad_input", Hn, [1.0, 0.0, 0.0]),
                              "bad_input", "none"))
    out.append(expect_failure(Problem("bad_inf_c", "bad_input", H, np.ones(3), None, None,
                                      [[1.0, float("inf"), 0.0]], [1.0]), "bad_input", "none"))
    out.append(expect_failure(Problem("bad_inf_d", "bad_input", H, np.ones(3), None, None,
                                      [[1.0, 0.0, 0.0]], [float("-inf")]), "bad_input", "none"))
    A = round_sig(rng.standard_normal((2, 3)))
    out.append(expect_failure(Problem("bad_inconsistent_duplicate_eq", "bad_input", H,
                                      np.ones(3), np.vstack([A, A[0]]), [1.0, 2.0, 1.5]),
                              "bad_input", "none"))
    out.append(expect_failure(Problem("bad_inconsistent_combination_eq", "bad_input", H,
                                      np.ones(3), np.vstack([A, A[0] + A[1]]), [1.0, 2.0, 4.0]),
                              "bad_input", "none"))
    out.append(expect_failure(Problem("bad_zero_row_eq", "bad_input", H, np.ones(3),
                                      [[0.0, 0.0, 0.0]], [1.0]), "bad_input", "none"))
    return out


# ----------------------------------------------------------------------------- output

HEADER = """\
# QP fixtures for tests/qp/test_dense_qp.cpp, written by scripts/gen_qp_fixtures.py (fixed seeds).
# Problem: min 1/2 x'Hx + f'x  s.t.  A x = b,  C x <= d.   Lagrangian adds lambda'(Ax-b) + mu'(Cx-d).
# Format: one record per line, "<key> <count> <values...>" for arrays, "<key> <word>" otherwise.
# Reals are Python repr (round-trip exact; 'nan', 'inf', '-inf' allowed). Matrices are row-major.
# A problem is the lines from "problem <name>" to "end", in this order:
#   problem <name>
#   kind <random|prediction|prediction_adversarial|degenerate|infeasible|bad_input>
#   group <name>            problems sharing H and C (the x/y/z axes of one fit); "-" if none
#   oracle <cvxopt|quadprog|quadprog(dedup)|none>   solver whose answer is recorded
#   expect <optimal|infeasible|bad_input>
#   dims <nv> <ne> <ni>
#   H <nv*nv> ...   f <nv> ...   A <ne*nv> ...   b <ne> ...   C <ni*nv> ...   d <ni> ...
#   x <nv> ...  objective <1> v  lambda <ne> ...  mu <ni> ...   (count 0 unless expect optimal)
#   active <k> i...         inequalities strongly active at the oracle's optimum (0-based rows of C)
#   fallback <nv|0> ...     a point known to satisfy all constraints, if any
#   note <free text>
#   end
# Oracles: cvxopt.solvers.qp (abstol=reltol=feastol=1e-12, refinement 3; 1e-10 if it stalls) for
# full-rank problems, R quadprog::solve.QP (dual active set) for degenerate ones or when cvxopt
# does not reach status optimal (noted per problem). Every recorded optimum was checked
# against the other oracle (|dx| <= 1e-7 (1+|x|)) and for relative KKT residuals <= 1e-9.
"""


def write(problems, path):
    def arr(key, v):
        v = [] if v is None else np.ravel(v)
        return "%s %d%s\n" % (key, len(v), "".join(" " + repr(float(x)) for x in v))

    with open(path, "w") as fh:
        fh.write(HEADER)
        for p in problems:
            nv, ne, ni = p.dims
            fh.write("problem %s\nkind %s\ngroup %s\noracle %s\nexpect %s\n" %
                     (p.name, p.kind, p.group or "-", p.oracle, p.expect))
            fh.write("dims %d %d %d\n" % (nv, ne, ni))
            for key, v in (("H", p.H), ("f", p.f), ("A", p.A), ("b", p.b), ("C", p.C),
                           ("d", p.d)):
                fh.write(arr(key, v))
            fh.write(arr("x", p.x))
            fh.write(arr("objective", None if p.obj is None else [p.obj]))
            fh.write(arr("lambda", p.lam))
            fh.write(arr("mu", p.mu))
            fh.write("active %d%s\n" % (len(p.active), "".join(" %d" % i for i in p.active)))
            fh.write(arr("fallback", p.fallback))
            fh.write("note %s\nend\n" % (p.note or "-"))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_OUT
    problems = (random_problems() + prediction_problems() + degenerate_problems() +
                infeasible_problems() + bad_input_problems())
    for p in problems:
        if p.fallback is not None:
            x = p.fallback
            ok = (p.A.shape[0] == 0 or np.abs(p.A @ x - p.b).max() <= 1e-12 *
                  (1 + np.abs(p.b).max())) and (p.C.shape[0] == 0 or (p.C @ x - p.d).max() <= 0)
            if not ok:
                raise RuntimeError("%s: fallback point not feasible" % p.name)
    write(problems, out)
    counts = {}
    for p in problems:
        counts[p.kind] = counts.get(p.kind, 0) + 1
    print("wrote %d problems to %s (%d bytes): %s" % (len(problems), out, os.path.getsize(out),
                                                      counts))


if __name__ == "__main__":
    main()
