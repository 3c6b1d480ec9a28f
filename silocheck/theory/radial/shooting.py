"""Shooting on the axis value q0, for one wall condition or a whole chart at once.

The shooting of silocheck docs/theory/exact_fields.md#shooting-on-q0, organised for speed
(the mathematics is unchanged).

For fixed delta, shape and state the field equations do not contain phi_w or alpha: alpha is
only where a trajectory is stopped, and phi_w only enters the target psi(alpha) = psi_w. So one
*family* of trajectories over q0, integrated once (vectorised) with output points at every
alpha wanted, answers every (phi_w, alpha) pair of a chart:

1. the family gives g(u) = psi(alpha; q0) - psi_w on a uniform grid of u = ln q0;
2. the bracket is the first sign change met walking from the large-q0 end (silocheck
   docs/theory/exact_fields.md#shooting-on-q0, item 2: the main branch; the smaller-q0 root near
   the conical limit is never taken);
3. a local Lagrange polynomial through the nearest valid family members gives the root and
   the slopes dg/du and dq_w/du;
4. a few safeguarded Newton/secant steps with real integrations (all pairs in one batch)
   polish the root until the correction to q_w is below the requested accuracy, keeping the
   bracket so that a bad step falls back to bisection.

A trajectory that stops early at the singular set or at q <= 0 counts as "psi beyond the
singular set": g = +inf for the passive field, -inf for the active one. A trajectory stopped by
its step budget is different: it is neither a field nor evidence that psi passed psi_w, so it
counts as unknown, not as +inf, and the rows below it are not scanned (:func:`build_family`;
silocheck docs/theory/exact_fields.md#runs-that-stop-early).

Where the first sign change lies between a trajectory that stops early and a real field (the
edge of the valid fields, delta below about 30 deg), the root, if any, lies next to that edge,
where g varies like the logarithm of the distance to it. Three things keep that cheap:

- the search for a real field there takes EDGE_LEVELS halvings per round (2**EDGE_LEVELS - 1
  shots of one bracket at once) instead of one, up to the same EDGE_BISECTIONS halvings;
- those shots need only whether a field reaches alpha and the sign of g, so the problems of
  one alpha column, which bisect the same bracket whatever their phi_w, and the columns past
  the singular point the edge fields pass, share trajectories (:func:`shoot_shared`); every
  other batch integrates identical rows once (:func:`shoot`);
- the ODE tolerance of a problem is tightened (coarse and fine shots disagree) only on a real
  bracket and near the root, not while the sign of g is all that matters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from silocheck.theory.radial import equations as eq
from silocheck.theory.radial.integrator import BUDGET, DONE, FamilyRun, Handoff, integrate_rows
from silocheck.theory.radial.scalar import integrate_one

#: smallest theta at which a trajectory starts [rad] (silocheck docs/theory/exact_fields.md#axis-series); rows with a large
#: axis slope start closer to the axis so that psi1*theta0 <= _SERIES_PSI (the neglected series
#: terms are then O(1e-10) relative).
THETA0_DEFAULT = 1e-7
_SERIES_PSI = 1e-5
#: top of the passive q0 scan where psi1 never vanishes (5 s <= 1 cone, 3 s <= 1 wedge): there
#: psi(alpha; q0) falls towards the gravity-free field (q0 -> inf) as q0 grows, within about
#: 40 deg/q0 of it, so fields with q0 above the cap (q_w and ff above ~1e4) are not looked for
Q0_CAP = 1e4
#: absolute tolerance floor of q in the integrator
_ATOL_Q = 1e-14
#: ODE tolerance as a fraction of the requested accuracy (the DP5 global error in q_w is about
#: the local tolerance here, measured against LSODA at rtol 1e-12; every result also carries
#: its own coarse-vs-fine error estimate)
ODE_FRACTION = 0.1
#: the companion row that estimates the global ODE error runs this much tighter
FINE_FACTOR = 1.0 / 16.0
#: local interpolation stencil (points)
STENCIL = 6
#: step budget of a family row: regular rows need < 500 steps even at rtol 1e-10 (they are
#: uniform in ln theta); rows that need more crawl along the singular set (tiny q0 near
#: delta = 30 deg, where the q0 -> 0 field coincides with it) and are of no use to any root
FAMILY_ROW_STEPS = 1000
#: halvings allowed towards the edge of the valid fields before a bracket whose lower end
#: reached the singular set is declared a jump (no root): 2**-10 of the bracket
EDGE_BISECTIONS = 10
#: halvings per round of that search (2**EDGE_LEVELS - 1 shots per bracket at once)
EDGE_LEVELS = 3
#: step budget of a single polishing or walking shot (twice the family's: a root may sit on a
#: slow but real field)
SHOT_STEPS = 2000
#: the ODE tolerance of a problem is tightened only once |g| <= TIGHTEN_G * rtol [rad], by
#: the factor that brings the coarse-fine difference to rtol/4 but at most 1/TIGHTEN_MAX a
#: round (a larger factor at once over-tightens: the difference varies along the polish)
TIGHTEN_G = 1e3
TIGHTEN_MAX = 1.0 / 16.0
#: up to this many rows, shots run one by one in plain floats: the vectorised loop costs about
#: 0.6 ms per step whatever the row count below ~200, a scalar shot about 0.4 ms in total
SCALAR_ROWS = 48
#: a vectorised batch hands its last this-many rows to the scalar integrator (a loop iteration
#: costs about 0.35 ms, a scalar step about 10 us per row)
TAIL_ROWS = 16


@dataclass(frozen=True)
class Problem:
    """The fixed part of a radial-field computation: material, geometry and state."""

    delta: float  #: [deg]
    shape: str  #: "conical" | "wedge"
    kappa: int  #: +1 passive, -1 active
    theta0: float = THETA0_DEFAULT  #: [rad]

    @property
    def s(self) -> float:
        return math.sin(math.radians(self.delta))

    def q0_range(self) -> tuple[float, float]:
        """Scan range of q0: (1e-4 min(q_max, 1), (1 - 1e-9) q_max) passive
        (silocheck docs/theory/exact_fields.md#shooting-on-q0, item 1).

        Passive without a finite q_max (5 s <= 1 cone, 3 s <= 1 wedge): cap Q0_CAP = 1e4. The
        lower end is 1e-4 q_max but never above 1e-4: the passive root at small alpha scales
        like alpha (q0 ~ alpha/(4 s beta), 0.03-0.2 at alpha = 1 deg for every delta), not like
        q_max, so 1e-4 of a large q_max (or of the cap) would cut it off (delta < 11.5 deg: the
        scan started at q0 = 1). Active: (1e-6, 1e9); psi(alpha; q0) rises monotonically
        towards the gravity-free field as q0 grows, and the root scales like alpha for narrow
        hoppers (q0 ~ 0.002 at alpha = 0.1 deg), hence the low start.
        """
        if self.kappa == -1:
            return 1e-6, 1e9
        q_max = eq.q0_upper_bound(self.s, self.kappa, self.shape)
        if not math.isfinite(q_max):
            q_max = Q0_CAP
        hi = q_max * (1.0 - 1e-9)
        return 1e-4 * min(hi, 1.0), hi


def shoot(
    prob: Problem, q0: np.ndarray, stops: np.ndarray, rtol: np.ndarray, deadline: float | None, max_row_steps: int = SHOT_STEPS
) -> FamilyRun:
    """Integrate trajectories starting at the given q0 through their stops (theta [rad]).

    ``stops`` has shape (n, m) (each row strictly increasing, all above theta0). A row needing
    more than ``max_row_steps`` steps stops with status BUDGET (counted as invalid). Identical
    rows (same q0, stops and tolerance) are integrated once: the problems of a chart that
    share an alpha often share their shots too (next to the edge of the valid fields they
    bisect in step, whatever their phi_w).
    """
    q0 = np.asarray(q0, dtype=float)
    n = q0.size
    rtol = np.broadcast_to(np.asarray(rtol, dtype=float), (n,))
    if n > 1:
        key = np.column_stack([q0, rtol, stops])
        _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
        if first.size < n:
            run = shoot(prob, q0[first], stops[first], rtol[first], deadline, max_row_steps)
            inv = inv.reshape(-1)
            return FamilyRun(
                run.y_out[inv],
                run.psi_max[inv],
                run.psi_min[inv],
                run.n_reached[inv],
                run.status[inv],
                run.x_end[inv],
                run.n_steps[inv],
                run.n_rejected[inv],
                run.n_iterations,
                run.deadline_hit,
            )
    psi1 = eq.axis_slope(q0, prob.s, prob.kappa, prob.shape)
    th0 = np.minimum(prob.theta0, _SERIES_PSI / np.maximum(np.abs(psi1), 1e-300))
    if n <= SCALAR_ROWS:
        return _shoot_scalar(prob, q0, psi1, th0, stops, rtol, deadline, max_row_steps)
    y0 = np.stack([q0, eq.axis_psi(prob.kappa) + psi1 * th0])
    params = np.stack([np.full(n, prob.s), np.full(n, float(prob.kappa))])
    model = scalar_model(prob)
    return integrate_rows(
        eq.make_log_rhs(prob.shape, prob.s, prob.kappa),
        eq.leave_field,
        np.log(th0),
        y0,
        np.log(stops),
        rtol,
        _ATOL_Q,
        params,
        max_row_steps=max_row_steps,
        deadline=deadline,
        handoff=Handoff(eq.near_fold, lambda _par: model, TAIL_ROWS),
    )


def shoot_shared(prob: Problem, q0: np.ndarray, alpha: np.ndarray, rtol: np.ndarray, deadline: float | None) -> FamilyRun:
    """One stop per row (``alpha`` [rad]), integrated as one trajectory per distinct (q0, rtol).

    The rows of a group share the trajectory through all their stops: up to its first stop it
    is the single-stop shot, bit for bit; beyond, the steps clipped at the earlier stops change
    it at the level of the ODE tolerance. Used for the shots next to the edge of the valid
    fields, where only whether a field reaches alpha, and the sign of psi(alpha) - psi_w,
    matter: the problems of one alpha column there bisect at the same q0 whatever their phi_w,
    and the columns beyond the singular point of the edge share its separatrix.
    """
    q0 = np.asarray(q0, dtype=float)
    rtol = np.broadcast_to(np.asarray(rtol, dtype=float), q0.shape)
    key = np.column_stack([q0, rtol])
    _, first, grp = np.unique(key, axis=0, return_index=True, return_inverse=True)
    grp = grp.reshape(-1)
    n_g = first.size
    # the distinct stops of every group in increasing order: (group, alpha) pairs sorted by both
    pairs, pair_of_row = np.unique(np.column_stack([grp, alpha]), axis=0, return_inverse=True)
    pair_of_row = pair_of_row.reshape(-1)
    g_of_pair = pairs[:, 0].astype(np.int64)
    count = np.bincount(g_of_pair, minlength=n_g)
    start = np.concatenate([[0], np.cumsum(count)[:-1]])
    m = int(count.max())
    # pad with stops just beyond the last one (one short step each)
    last = pairs[start + count - 1, 1]
    pos = np.arange(m)[None, :]
    stops = last[:, None] * (1.0 + 1e-12 * (pos - count[:, None] + 1))
    stops[g_of_pair, np.arange(pairs.shape[0]) - start[g_of_pair]] = pairs[:, 1]
    run = shoot(prob, q0[first], stops, rtol[first], deadline)
    col = pair_of_row - start[grp]
    reached = run.n_reached[grp] > col
    # a row that did not reach its stop has the status its trajectory ended with
    status = np.where(reached, DONE, run.status[grp])
    y = np.where(reached[:, None], run.y_out[grp, col], np.nan)[:, None, :]
    pmax = np.where(reached, run.psi_max[grp, col], np.nan)[:, None]
    pmin = np.where(reached, run.psi_min[grp, col], np.nan)[:, None]
    return FamilyRun(
        y, pmax, pmin, reached.astype(np.int64), status, run.x_end[grp], run.n_steps[grp], run.n_rejected[grp], run.n_iterations, run.deadline_hit
    )


def scalar_model(prob: Problem) -> tuple:
    """(rhs, leave, fold) of :func:`scalar.integrate_one` for one problem."""
    rhs, leave = eq.make_log_rhs_scalar(prob.shape, prob.s, prob.kappa)
    return rhs, leave, eq.make_fold_scalar(prob.shape, prob.s, prob.kappa)


def _shoot_scalar(prob, q0, psi1, th0, stops, rtol, deadline, max_row_steps) -> FamilyRun:
    """The same shots one by one in plain Python floats (faster than numpy for few rows)."""
    n, m = stops.shape
    rhs, leave, fold = scalar_model(prob)
    y_out = np.full((n, m, 2), np.nan)
    pmax = np.full((n, m), np.nan)
    pmin = np.full((n, m), np.nan)
    n_reached = np.zeros(n, dtype=np.int64)
    status = np.zeros(n, dtype=np.int64)
    x_end = np.zeros(n)
    n_steps = np.zeros(n, dtype=np.int64)
    n_rej = np.zeros(n, dtype=np.int64)
    timed_out = False
    log_stops = np.log(stops)
    psi_axis = eq.axis_psi(prob.kappa)
    for i in range(n):
        run = integrate_one(
            rhs,
            leave,
            math.log(th0[i]),
            float(q0[i]),
            psi_axis + float(psi1[i] * th0[i]),
            log_stops[i].tolist(),
            float(rtol[i]),
            _ATOL_Q,
            max_steps=max_row_steps,
            deadline=deadline,
            fold=fold,
        )
        k = len(run.y_out)
        if k:
            arr = np.array(run.y_out)
            y_out[i, :k, 0], y_out[i, :k, 1], pmax[i, :k], pmin[i, :k] = arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3]
        n_reached[i], status[i], x_end[i] = k, run.status, run.x_end
        n_steps[i], n_rej[i] = run.n_steps, run.n_rejected
        timed_out |= run.deadline_hit
    return FamilyRun(y_out, pmax, pmin, n_reached, status, x_end, n_steps, n_rej, int(n_steps.max() + n_rej.max()), timed_out)


# ----------------------------------------------------------------------------------------------
# Local Lagrange interpolation on the uniform u grid (vectorised over problems)
# ----------------------------------------------------------------------------------------------


def _lagrange(t: np.ndarray, values: np.ndarray, length: int) -> tuple[np.ndarray, np.ndarray]:
    """Value and d/dt of the Lagrange polynomial through nodes 0..length-1 at t (per problem)."""
    val = np.zeros_like(t)
    der = np.zeros_like(t)
    for j in range(length):
        num = np.ones_like(t)
        dnum = np.zeros_like(t)
        den = 1.0
        for m in range(length):
            if m == j:
                continue
            dnum = dnum * (t - m) + num
            num = num * (t - m)
            den *= j - m
        val = val + values[:, j] * num / den
        der = der + values[:, j] * dnum / den
    return val, der


def _valid_run(valid: np.ndarray, i: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First and last index of the contiguous run of valid nodes containing node i (per problem)."""
    n = valid.shape[1]
    idx = np.arange(n)
    bad = ~valid
    # last invalid index <= i, first invalid index >= i
    left = np.where(bad & (idx[None, :] <= i[:, None]), idx[None, :], -1).max(axis=1) + 1
    right = np.where(bad & (idx[None, :] >= i[:, None]), idx[None, :], n).min(axis=1) - 1
    return left, right


def stencil_start(lo: np.ndarray, hi: np.ndarray, centre: np.ndarray, length: int) -> tuple[np.ndarray, np.ndarray]:
    """Start index and length of a stencil centred near ``centre`` inside [lo, hi]."""
    size = np.minimum(length, hi - lo + 1)
    j0 = np.clip(centre - (size - 1) // 2, lo, hi - size + 1)
    return j0, size


def interpolate(values: np.ndarray, j0: np.ndarray, size: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Polynomial value and d/dt at local coordinate t (t = 0 at node j0) for every problem."""
    val = np.zeros_like(t)
    der = np.zeros_like(t)
    rows = np.arange(values.shape[0])
    for length in np.unique(size):
        sel = size == length
        cols = j0[sel, None] + np.arange(length)[None, :]
        v, d = _lagrange(t[sel], values[rows[sel, None], cols], int(length))
        val[sel], der[sel] = v, d
    return val, der


def poly_root(values, j0, size, ta, tb) -> np.ndarray:
    """Root of the local polynomial in [ta, tb] (a sign change is assumed); safeguarded Newton."""
    fa, _ = interpolate(values, j0, size, ta)
    fb, _ = interpolate(values, j0, size, tb)
    a, b = ta.copy(), tb.copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(np.isfinite(fa) & np.isfinite(fb) & (fa != fb), a - fa * (b - a) / (fb - fa), 0.5 * (a + b))
    t = np.clip(t, a, b)
    for _ in range(40):
        f, d = interpolate(values, j0, size, t)
        same_a = np.sign(f) == np.sign(fa)
        a = np.where(same_a, t, a)
        b = np.where(same_a, b, t)
        with np.errstate(divide="ignore", invalid="ignore"):
            tn = t - f / d
        tn = np.where(np.isfinite(tn) & (tn > a) & (tn < b), tn, 0.5 * (a + b))
        if np.all(np.abs(tn - t) < 1e-13):
            t = tn
            break
        t = tn
    return t


def poly_max(values, j0, size, ta, tb) -> tuple[np.ndarray, np.ndarray]:
    """Location and value of the largest value of the local polynomial on [ta, tb]."""
    # dense sampling then Newton on the derivative (the polynomial has degree <= 5)
    grid = np.linspace(0.0, 1.0, 41)
    best_t = ta.copy()
    best_v = np.full_like(ta, -np.inf)
    for w in grid:
        t = ta + w * (tb - ta)
        v, _ = interpolate(values, j0, size, t)
        better = v > best_v
        best_t, best_v = np.where(better, t, best_t), np.where(better, v, best_v)
    h = 1e-4
    t = best_t
    for _ in range(8):
        _, d0 = interpolate(values, j0, size, t)
        _, d1 = interpolate(values, j0, size, t + h)
        with np.errstate(divide="ignore", invalid="ignore"):
            tn = t - d0 * h / (d1 - d0)
        t = np.where(np.isfinite(tn) & (tn >= ta) & (tn <= tb), tn, t)
    v, _ = interpolate(values, j0, size, t)
    better = v >= best_v
    return np.where(better, t, best_t), np.where(better, v, best_v)


# ----------------------------------------------------------------------------------------------
# Family and brackets
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Family:
    """A family of trajectories on a uniform grid of u = ln q0, sampled at shared stops."""

    u: np.ndarray  #: (N,) ln q0
    du: float
    alphas: np.ndarray  #: (m,) stop angles [rad]
    q: np.ndarray  #: (N, m)
    psi: np.ndarray  #: (N, m) [rad]
    psi_max: np.ndarray  #: (N, m) running max of psi [rad]
    psi_min: np.ndarray  #: (N, m)
    valid: np.ndarray  #: (N, m) bool
    budget_hit: bool  #: the wall-clock deadline stopped the family (its gaps mean nothing)
    floor: np.ndarray  #: (m,) lowest usable node per column: rows below a step-budget row are not scanned
    n_rows: int


def build_family(prob: Problem, alphas: np.ndarray, n_nodes: int, rtol_ode: float, deadline: float | None) -> Family:
    """Integrate n_nodes trajectories (uniform in ln q0 over the scan range) to every alpha."""
    lo, hi = prob.q0_range()
    u = np.linspace(math.log(lo), math.log(hi), n_nodes)
    stops = np.broadcast_to(alphas, (n_nodes, alphas.size))
    run = shoot(prob, np.exp(u), stops, np.full(n_nodes, rtol_ode), deadline, FAMILY_ROW_STEPS)
    reached = np.arange(alphas.size)[None, :] < run.n_reached[:, None]
    q = np.where(reached, run.y_out[:, :, 0], 0.0)
    psi = np.where(reached, run.y_out[:, :, 1], 0.0)
    pmax = np.where(reached, run.psi_max, 0.0)
    pmin = np.where(reached, run.psi_min, 0.0)
    # a row stopped by its step budget before a stop is "unknown" there, not "psi too large":
    # the scan of that column starts above the highest such row (they are the tiny-q0 rows that
    # crawl along the singular set near delta = 30 deg; no main-branch root lies among them)
    unknown = (run.status == BUDGET)[:, None] & ~reached
    idx = np.arange(n_nodes)[:, None]
    floor = np.where(unknown, idx, -1).max(axis=0) + 1
    return Family(u, float(u[1] - u[0]), alphas, q, psi, pmax, pmin, reached, run.deadline_hit, floor, n_nodes)


@dataclass
class Brackets:
    """Per-problem bracket on the family grid (node i and i + 1) and the initial root."""

    found: np.ndarray  #: bool
    i: np.ndarray  #: lower node index
    u0: np.ndarray  #: interpolated root [ln q0]
    dg_du: np.ndarray  #: slope of g at the root
    dq_du: np.ndarray  #: slope of q_w at the root
    q_est: np.ndarray  #: interpolated q_w
    u_lo: np.ndarray  #: bracket ends [ln q0]
    u_hi: np.ndarray
    g_lo_sign: np.ndarray  #: sign of g at u_lo
    j0: np.ndarray  #: stencil start of the local polynomial
    size: np.ndarray  #: stencil length
    t: np.ndarray  #: local coordinate of the root
    col: np.ndarray  #: family column of every problem

    def at_root(self, fam: Family, values: np.ndarray) -> np.ndarray:
        """Interpolate another family quantity (N, m) at the root of every problem."""
        v, _ = interpolate(values[:, self.col].T, self.j0, self.size, self.t)
        return v


def find_brackets(fam: Family, col: np.ndarray, psi_w: np.ndarray, kappa: int) -> Brackets:
    """Bracket and first estimate of the main-branch root for every problem (column, target)."""
    n = fam.u.size
    p = col.size
    valid = fam.valid[:, col].T  # (P, N)
    g = fam.psi[:, col].T - psi_w[:, None]
    g = np.where(valid, g, kappa * np.inf)
    sg = np.sign(g)
    change = sg[:, :-1] * sg[:, 1:] < 0  # (P, N-1)
    # the first change met walking down from the large-q0 end = the largest index
    idx = np.arange(n - 1)
    change &= idx[None, :] >= fam.floor[col][:, None]
    i = np.where(change, idx[None, :], -1).max(axis=1)
    found = i >= 0
    i = np.where(found, i, 0)
    u_lo = fam.u[i]
    u_hi = fam.u[i + 1]
    g_lo = g[np.arange(p), i]
    g_lo_sign = np.where(found, np.sign(g_lo), 0.0)
    # local polynomial on the valid run that contains the bracket
    both_valid = valid[np.arange(p), i] & valid[np.arange(p), np.minimum(i + 1, n - 1)]
    anchor = np.where(valid[np.arange(p), i], i, i + 1)
    lo, hi = _valid_run(valid, anchor)
    j0, size = stencil_start(lo, hi, i, STENCIL)  # nodes i-2 .. i+3: the bracket in the middle
    gv = np.where(valid, g, 0.0)
    qv = fam.q[:, col].T
    use_poly = found & both_valid & (size >= 2)
    ta = (i - j0).astype(float)
    tb = ta + 1.0
    t = np.where(use_poly, poly_root(gv, j0, np.maximum(size, 2), ta, tb), ta + 0.5)
    _, dg = interpolate(gv, j0, np.maximum(size, 2), t)
    qe, dq = interpolate(qv, j0, np.maximum(size, 2), t)
    u0 = fam.u[j0] + t * fam.du
    u0 = np.where(use_poly, u0, 0.5 * (u_lo + u_hi))
    dg_du = np.where(use_poly, dg / fam.du, np.nan)
    dq_du = np.where(use_poly, dq / fam.du, np.nan)
    q_est = np.where(use_poly, qe, np.nan)
    return Brackets(found, i, u0, dg_du, dq_du, q_est, u_lo, u_hi, g_lo_sign, j0, np.maximum(size, 2), t, col)


def family_maximum(fam: Family, col: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """max over q0 of psi(alpha; q0) per column: (found, u at the max, max psi [rad])."""
    valid = fam.valid[:, col].T
    psi = np.where(valid, fam.psi[:, col].T, -np.inf)
    k = np.argmax(psi, axis=1)
    found = np.isfinite(psi[np.arange(col.size), k])
    lo, hi = _valid_run(valid, k)
    j0, size = stencil_start(lo, hi, k, 5)
    ta = np.maximum(k - 1, lo) - j0
    tb = np.minimum(k + 1, hi) - j0
    pv = np.where(valid, psi, 0.0)
    t, vmax = poly_max(pv, j0, np.maximum(size, 1), ta.astype(float), tb.astype(float))
    return found, fam.u[j0] + t * fam.du, vmax


# ----------------------------------------------------------------------------------------------
# Root polishing with real integrations
# ----------------------------------------------------------------------------------------------


@dataclass
class Roots:
    """Polished roots: one entry per problem."""

    converged: np.ndarray  #: bool
    failed_reason: list  #: str or None per problem
    no_root: np.ndarray  #: bool: the bracket closed on a jump of g (trajectories stopping at the singular set)
    q0: np.ndarray
    q_w: np.ndarray
    psi_end: np.ndarray  #: psi(alpha) of the converged shot [rad]
    psi_max: np.ndarray  #: running max of psi over the field [rad]
    psi_min: np.ndarray
    accuracy: np.ndarray  #: estimated relative error of q_w
    n_shots: int


@dataclass
class _EdgeStep:
    """Outcome of :func:`_edge_round` for every problem still looking for the edge."""

    a: np.ndarray  #: new lower end (a shot of the lower end's sign: no field, or g of that sign)
    b: np.ndarray  #: new upper end (a real field, g of the other sign)
    found: np.ndarray  #: the lower end is now a real field: a true bracket of the root
    crawl: np.ndarray  #: a shot met on the way exhausted its steps: the edge does not resolve
    g_a: np.ndarray
    g_b: np.ndarray
    q_a: np.ndarray
    q_b: np.ndarray
    levels: np.ndarray  #: halvings of the bracket made
    n_shots: int
    deadline_hit: bool


def _edge_round(prob: Problem, a, b, sa, alpha, psi_w, tol, levels_left, deadline) -> _EdgeStep:
    """One round of the search between a shot with no field (``a``) and a real field (``b``).

    The bracket is cut into 2**L equal parts (L = EDGE_LEVELS, or fewer where fewer halvings
    are left); the 2**L - 1 inner points are shot at once (shared trajectories,
    :func:`shoot_shared`: the problems of one alpha column that bisect in step share them).
    Walking down from ``b`` as in silocheck docs/theory/exact_fields.md#shooting-on-q0, item 2, the first point whose g has the sign of
    the lower end ends the walk: the new bracket is that point and the one above it. If it is
    a real field (g of that sign, not "no field"), the root is bracketed. A shot that exhausts
    its steps before the walk ends means the edge does not resolve (a field crawling along the
    singular set). Only the tight shot is taken: whether a field exists and the sign of g are
    all the search needs.
    """
    n = a.size
    lv = np.clip(np.minimum(EDGE_LEVELS, levels_left), 1, None)
    out_a, out_b = a.copy(), b.copy()
    found, crawl = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    g_a, g_b = np.full(n, np.nan), np.full(n, np.nan)
    q_a, q_b = np.full(n, np.nan), np.full(n, np.nan)
    k_all = (2 ** lv) - 1
    rows = np.repeat(np.arange(n), k_all)
    frac = np.concatenate([np.arange(1, k + 1) / (k + 1) for k in k_all])
    uu = a[rows] + (b - a)[rows] * frac
    run = shoot_shared(prob, np.exp(uu), alpha[rows], tol[rows], deadline)
    valid = run.status == DONE
    g = np.where(valid, run.y_out[:, 0, 1] - psi_w[rows], sa[rows] * np.inf)
    q = run.y_out[:, 0, 0]
    start = np.concatenate([[0], np.cumsum(k_all)[:-1]])
    for i in range(n):
        s0, k = start[i], k_all[i]
        hi_u, hi_g, hi_q = b[i], np.nan, np.nan
        for m in range(k - 1, -1, -1):  # from the large-q0 end down
            r = s0 + m
            if run.status[r] == BUDGET:
                crawl[i] = True
                break
            if np.sign(g[r]) == sa[i]:
                out_a[i], out_b[i] = uu[r], hi_u
                found[i] = bool(valid[r])
                g_a[i], q_a[i], g_b[i], q_b[i] = g[r], q[r], hi_g, hi_q
                break
            hi_u, hi_g, hi_q = uu[r], g[r], q[r]
        else:
            out_b[i] = hi_u  # the sign change lies between a and the lowest point
    if np.any(found & ~np.isfinite(g_b)):
        # the upper end is the old b: its g and q are not at hand, take them from one more shot
        need = np.flatnonzero(found & ~np.isfinite(g_b))
        extra = shoot_shared(prob, np.exp(out_b[need]), alpha[need], tol[need], deadline)
        ok = extra.status == DONE  # else the slopes stay unknown and the polish bisects first
        g_b[need] = np.where(ok, extra.y_out[:, 0, 1] - psi_w[need], np.nan)
        q_b[need] = np.where(ok, extra.y_out[:, 0, 0], np.nan)
        n_extra, late = need.size, extra.deadline_hit
    else:
        n_extra, late = 0, False
    return _EdgeStep(out_a, out_b, found, crawl, g_a, g_b, q_a, q_b, lv, int(rows.size + n_extra), run.deadline_hit or late)


def polish_roots(
    prob: Problem,
    alpha: np.ndarray,
    psi_w: np.ndarray,
    br: Brackets,
    rtol: float,
    deadline: float | None,
    max_iter: int = 60,
) -> Roots:
    """Newton/secant with the family slopes, safeguarded by the bracket (bisection fallback).

    Each iteration integrates every unresolved problem twice, at the ODE tolerance and 16
    times tighter; the tighter shot gives g and q_w, and their difference estimates the global
    ODE error. A problem converges when |g| and the estimated change of q_w from one more
    Newton step are both below 0.2 rtol (relative for q_w, radians for psi) and the ODE error
    estimate is below 0.5 rtol; where it is not, and |g| <= TIGHTEN_G rtol, that problem's ODE
    tolerance is tightened. A problem whose bracket starts at a shot with no field first
    searches for a real field next to the edge (:func:`_edge_round`, EDGE_LEVELS halvings an
    iteration); after EDGE_BISECTIONS halvings without one, or at a shot that exhausts its
    steps there, g jumps at the edge: no root (``no_root``).
    """
    p = alpha.size
    tol_ode = np.full(p, ODE_FRACTION * rtol)  # tightened per problem when the ODE error is too large
    conv = np.zeros(p, dtype=bool)
    reason: list = [None] * p
    q0_out = np.exp(br.u0)
    qw = np.full(p, np.nan)
    pend = np.full(p, np.nan)
    pmax = np.full(p, np.nan)
    pmin = np.full(p, np.nan)
    acc = np.full(p, np.nan)
    u = br.u0.copy()
    a, b = br.u_lo.copy(), br.u_hi.copy()  # ga has the sign br.g_lo_sign
    sa = br.g_lo_sign.copy()
    slope = br.dg_du.copy()
    dq_du = br.dq_du.copy()
    prev_u = np.full(p, np.nan)
    prev_g = np.full(p, np.nan)
    prev_q = np.full(p, np.nan)
    active = br.found.copy()
    jump = np.zeros(p, dtype=bool)
    lo_valid = np.isfinite(br.q_est)  # the lower bracket end came from a real field
    edge_tries = np.zeros(p, dtype=np.int64)
    n_shots = 0
    tol_g = 0.2 * rtol
    for _ in range(max_iter):
        act = np.flatnonzero(active)
        if act.size == 0:
            break
        ed = act[~lo_valid[act]]
        act = act[lo_valid[act]]
        if ed.size:  # problems still looking for the edge of the valid fields
            e = _edge_round(prob, a[ed], b[ed], sa[ed], alpha[ed], psi_w[ed], tol_ode[ed] * FINE_FACTOR, EDGE_BISECTIONS - edge_tries[ed], deadline)
            n_shots += e.n_shots
            edge_tries[ed] += e.levels
            a[ed], b[ed] = e.a, e.b
            if e.deadline_hit:
                for j in ed:
                    reason[j] = "the step or time budget was exhausted while refining the root"
                active[ed] = False
            else:
                give_up = e.crawl | (~e.found & (edge_tries[ed] >= EDGE_BISECTIONS))
                for j in ed[give_up]:
                    jump[j] = True
                    reason[j] = "no root: the shots next to the edge of the valid fields do not resolve (singular set)"
                active[ed[give_up]] = False
                f = e.found
                fe = ed[f]
                lo_valid[fe] = True
                # a real bracket now: regula falsi inside it, the nearer end as the previous shot
                ga, gb, qa, qb = e.g_a[f], e.g_b[f], e.q_a[f], e.q_b[f]
                with np.errstate(invalid="ignore"):
                    rf = e.a[f] - ga * (e.b[f] - e.a[f]) / (gb - ga)
                u[fe] = np.where(np.isfinite(rf), rf, 0.5 * (e.a[f] + e.b[f]))
                near_a = ~(np.abs(gb) < np.abs(ga))  # also where g at b is unknown
                prev_u[fe] = np.where(near_a, e.a[f], e.b[f])
                prev_g[fe] = np.where(near_a, ga, gb)
                prev_q[fe] = np.where(near_a, qa, qb)
                slope[fe] = (gb - ga) / (e.b[f] - e.a[f])
                dq_du[fe] = (qb - qa) / (e.b[f] - e.a[f])
        if act.size == 0:
            continue
        q0 = np.exp(u[act])
        stops = alpha[act, None]
        run = shoot(
            prob,
            np.concatenate([q0, q0]),
            np.concatenate([stops, stops]),
            np.concatenate([tol_ode[act], tol_ode[act] * FINE_FACTOR]),
            deadline,
        )
        n_shots += 2 * act.size
        coarse, fine = slice(0, act.size), slice(act.size, 2 * act.size)
        ok_f = run.status[fine] == DONE
        ok_c = run.status[coarse] == DONE
        budget = np.full(act.size, run.deadline_hit)
        g = np.where(ok_f, run.y_out[fine, 0, 1] - psi_w[act], prob.kappa * np.inf)
        qf = run.y_out[fine, 0, 0]
        qc = run.y_out[coarse, 0, 0]
        ode_err = np.where(ok_f & ok_c, np.abs(qc - qf) / np.abs(qf), np.inf)
        # slopes: secant through the previous shot when there is one, else the family slope
        with np.errstate(divide="ignore", invalid="ignore"):
            sec = (g - prev_g[act]) / (u[act] - prev_u[act])
            secq = (qf - prev_q[act]) / (u[act] - prev_u[act])
        have_sec = np.isfinite(sec) & (sec != 0.0) & ok_f
        sl = np.where(have_sec, sec, slope[act])
        slq = np.where(have_sec & np.isfinite(secq), secq, dq_du[act])
        with np.errstate(divide="ignore", invalid="ignore"):
            du = -g / sl
            dq_rel = np.abs(du * slq / qf)
        ode_ok = ode_err <= 0.5 * rtol
        done_now = ok_f & ode_ok & (np.abs(g) <= tol_g) & np.isfinite(dq_rel) & (dq_rel <= 0.2 * rtol)
        # tighten the ODE tolerance where the coarse and fine shots disagree, but only on a
        # real bracket and near the root: far from it (the edge search, the first secant steps
        # of a root next to the edge) the sign of g is what counts, and the fine shot has it
        loose = ok_f & ok_c & ~ode_ok & (tol_ode[act] > 1e-13) & lo_valid[act] & (np.abs(g) <= TIGHTEN_G * rtol)
        tol_ode[act] = np.where(loose, tol_ode[act] * np.clip(0.25 * rtol / np.where(loose, ode_err, 1.0), TIGHTEN_MAX, 0.5), tol_ode[act])
        # results of this shot
        for arr, val in ((qw, qf), (pend, run.y_out[fine, 0, 1]), (pmax, run.psi_max[fine, 0]), (pmin, run.psi_min[fine, 0])):
            arr[act] = np.where(ok_f, val, arr[act])
        q0_out[act] = q0
        acc[act] = np.where(ok_f, np.maximum(ode_err, np.where(np.isfinite(dq_rel), dq_rel, np.inf)), np.inf)
        conv[act] = done_now
        # budget exhausted: stop that problem with a reason
        for j in np.flatnonzero(budget & ~done_now):
            reason[act[j]] = "the step or time budget was exhausted while refining the root"
        # update the bracket with the sign of g
        same = np.sign(g) == sa[act]
        a[act] = np.where(same, u[act], a[act])
        b[act] = np.where(same, b[act], u[act])
        un = u[act] + np.where(np.isfinite(du), du, 0.0)
        lo_b, hi_b = np.minimum(a[act], b[act]), np.maximum(a[act], b[act])
        inside = np.isfinite(du) & ok_f & (un > lo_b) & (un < hi_b)
        un = np.where(inside, un, 0.5 * (a[act] + b[act]))
        prev_u[act], prev_g[act], prev_q[act] = u[act], np.where(ok_f, g, np.nan), np.where(ok_f, qf, np.nan)
        slope[act] = np.where(np.isfinite(sl), sl, slope[act])
        dq_du[act] = np.where(np.isfinite(slq), slq, dq_du[act])
        u[act] = un
        # stop problems that converged, ran out of budget, or whose bracket collapsed
        collapsed = (hi_b - lo_b) < 1e-12 * np.maximum(1.0, np.abs(hi_b))
        stop = done_now | budget | collapsed
        for j in np.flatnonzero(collapsed & ~done_now & ~budget):
            reason[act[j]] = "the root bracket collapsed without meeting the accuracy (ill-conditioned root)"
        active[act[stop]] = False
    for j in np.flatnonzero(active & ~conv):
        reason[j] = f"the root refinement did not converge in {max_iter} iterations"
    return Roots(conv, reason, jump, q0_out, qw, pend, pmax, pmin, acc, n_shots)
