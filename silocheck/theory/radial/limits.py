"""Mass-flow limits: conical (radial-field existence, closed form) and plane flow [uncertain].

Jenike (1961, 1964); Leung et al. (2019); silocheck docs/theory/exact_fields.md#mass-flow-limit.

- Cone: the radial field exists only while psi_w <= max over q0 of psi(alpha; q0). The limit
  alpha_c solves max_q0 psi(alpha_c; q0) = psi_w (:func:`mass_flow_limit`); the closed form
  theta_c (:func:`mass_flow_limit_closed_form`) is its q0 -> 0 approximation for delta > 30
  deg. Below 30 deg the q0 -> 0 fields reach the singular set, the maximum sits at the edge of
  the valid fields and alpha_c is tagged [uncertain].
- Small delta (5 sin delta <= 1 cone, 3 sin delta <= 1 wedge: delta <= 11.54 / 19.47 deg):
  psi > 90 deg everywhere off the axis, psi(alpha; q0) falls with q0 towards the gravity-free
  field, and that field bounds the fields from below: a smooth wall (phi_w = 0) has no field,
  and a rough one only up to the half-angle where the field at the top of the scan reaches
  psi_w (:func:`gravity_free_limits`; q0, q_w and ff grow without bound towards it). For the
  cone that is alpha_c; for the wedge it caps the plane-flow rule below.
- Wedge: the plane field exists for every alpha (3 sin delta > 1), so existence gives no limit. The boundary
  implemented here (:func:`plane_flow_limit`, tagged [uncertain]) is a design rule of thumb
  whose source was not verified: a wedge allows about 10 deg (8-12) more than a cone, applied
  to the conical radial-field limit (silocheck docs/theory/exact_fields.md#plane-flow-limit),
  with Jenike's velocity criterion at the wall (tan phi_w <= sin delta, N92 (3.7.14)) as a hard
  cut-off. Why not a field criterion: see :func:`plane_flow_limit`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

import numpy as np

from silocheck.errors import DomainError, NotApplicable
from silocheck.theory._domain import angle_open, wall_friction
from silocheck.theory.outcome import Outcome
from silocheck.theory.radial import equations as eq
from silocheck.theory.radial import shooting as sh
from silocheck.theory.radial.dopri import DONE
from silocheck.theory.radial.scalar import integrate_one

TAG_CONE = "[reconstructed]"
#: below this delta the small-q0 conical fields reach the singular set (the q0 -> 0 field
#: psi + theta = 90 + theta_c0 lies on it exactly at delta = 30 deg) [deg]
DELTA_EDGE = 30.0
LOW_DELTA_WARNING = (
    "delta < 30 deg: the small-q0 fields reach the singular set, so max over q0 of psi(alpha; q0) is approached at "
    "the edge of the valid fields (logarithmically slowly); alpha_c is the limit over the resolved fields, may lie "
    "far above the closed form, and fields slightly beyond it can still be found [uncertain]"
)
#: 5 sin(delta) <= 1 (delta <= 11.54 deg): the limit is the other end of the range of psi(alpha; q0)
GRAVITY_FREE_WARNING = (
    "5 sin(delta) <= 1 (delta <= 11.54 deg): psi(alpha; q0) > 90 deg for every field and falls towards the "
    "gravity-free field as q0 grows, so alpha_c is where the field at the top of the scan (q0 = {cap:g}) reaches "
    "psi_w; below it a field exists for every psi_w up to the singular set, and towards it q0, q_w and ff grow "
    "without bound (q_axis is that top value; fields with larger q0 extend alpha_c by at most the accuracy) [uncertain]"
)
TAG_PLANE = "[uncertain]"
TAG_CLOSED_FORM = "[confirmed]"
#: delta below which (1 - s)/(2 s) > 1 and the closed form has no value [deg]
CLOSED_FORM_DELTA_MIN = math.degrees(math.asin(1.0 / 3.0))
#: half-angles at which the limit family is sampled [deg]
_CONE_GRID = np.concatenate([[0.1, 0.2, 0.35, 0.5, 0.75], np.arange(1.0, 89.5, 1.0)])
_PLANE_GRID = np.concatenate([[0.25, 0.5], np.arange(1.0, 89.5, 1.0)])
_PSI_VELOCITY = 0.75 * math.pi  # 135 deg
_LOCAL = 7  # nodes of a local family around the maximum


def mass_flow_limit_closed_form(delta: float, phi_w: float) -> float:
    """Closed-form conical mass-flow limit theta_c [deg].

    Leung et al. (2019), Eqs. (5)-(6) [confirmed]; relation to alpha_c:
    silocheck docs/theory/exact_fields.md#closed-form.

    theta_c = 90 - acos((1 - sin delta)/(2 sin delta))/2 - beta, beta = (phi_w + omega)/2,
    sin(omega) = sin(phi_w)/sin(delta). For delta > 30 deg it is the q0 -> 0 limit of the
    radial field's existence condition
    (silocheck docs/theory/exact_fields.md#conical-existence-limit); below 30 deg it is not,
    because the small-q0 fields reach the singular set
    (silocheck docs/theory/exact_fields.md#below-delta-30-deg). Either way it serves as a
    sanity band for :func:`mass_flow_limit`.

    Parameters
    ----------
    delta : float
        Effective angle of internal friction [deg], 19.47 <= delta < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= delta.

    Returns
    -------
    float
        theta_c [deg], > 0.

    Raises
    ------
    NotApplicable
        delta < 19.47 deg ((1 - s)/(2 s) > 1), or theta_c <= 0 (mass flow impossible with that
        wall).

    >>> round(mass_flow_limit_closed_form(45.0, 12.0), 3)  # cases.json TRANS-mass-flow-closed-form
    36.427
    """
    angle_open("delta", delta)
    wall_friction(phi_w, delta, "delta")
    s = math.sin(math.radians(delta))
    arg = (1.0 - s) / (2.0 * s)
    if arg > 1.0:
        raise NotApplicable(
            f"closed-form mass-flow limit not available for delta = {delta:g} deg: it needs delta >= {CLOSED_FORM_DELTA_MIN:.2f} deg"
        )
    omega = math.degrees(math.asin(min(math.sin(math.radians(phi_w)) / s, 1.0)))
    beta = 0.5 * (phi_w + omega)
    theta_c = 90.0 - 0.5 * math.degrees(math.acos(arg)) - beta
    if theta_c <= 0.0:
        raise NotApplicable(
            f"closed-form mass-flow limit theta_c = {theta_c:.3f} deg <= 0 for delta = {delta:g}, phi_w = "
            f"{phi_w:g}: mass flow is impossible with this wall"
        )
    return theta_c


def closed_form_beta(delta: float, phi_w: float) -> float:
    """beta = (phi_w + omega)/2 [deg], the wall-branch angle (silocheck docs/theory/exact_fields.md#wall-branch)."""
    angle_open("delta", delta)
    wall_friction(phi_w, delta, "delta")
    s = math.sin(math.radians(delta))
    return 0.5 * (phi_w + math.degrees(math.asin(min(math.sin(math.radians(phi_w)) / s, 1.0))))


#: What a mass-flow limit result means, beyond its status.
LIMIT_KINDS = {
    "limit": "alpha_c is the largest half-angle with a radial field (status ok)",
    "unbounded": "the field exists at every half-angle the search covers: existence sets no mass-flow limit",
    "impossible": "no half-angle allows mass flow with this wall (the limit lies below the smallest one searched)",
    "no_field": "no passive radial field exists at all for this solid and wall",
    "undetermined": (
        "the mass-flow limit is not determined: below delta = 30 deg the existence limit lies at the edge of the valid "
        "fields (theta_c, when given, is the published approximation), and for 5 sin delta <= 1 the existence bound is "
        "no mass-flow criterion"
    ),
    "failed": "the search failed (time budget, no convergence, or a fully rough wall, which needs a characteristics solution)",
}


@dataclass(frozen=True)
class MassFlowLimit(Outcome):
    """A mass-flow limit half-angle, or the reason there is none.

    ``kind`` says what a result that is not ok means (:data:`LIMIT_KINDS`): for example
    "unbounded" (the field exists at every half-angle, so mass flow is not limited by it),
    "impossible", "no_field" or "undetermined" (delta below 30 deg, where the maximum over q0
    lies at the edge of the valid fields; ``theta_c`` is then the published approximation a
    caller may use). Callers decide on ``kind``, never on the text of ``reason``.
    """

    delta: float  #: [deg]
    phi_w: float  #: [deg]
    shape: str
    criterion: str  #: "existence" (cone) | "cone+offset" (wedge, uncertain) | "none"
    alpha_c: float | None = None  #: limit half-angle [deg]
    theta_c: float | None = None  #: closed form (cone only) [deg], when available
    q_axis: float | None = None  #: q0 of the limiting field [-]
    accuracy: float | None = None  #: estimated absolute error of alpha_c [deg]
    tag: str = TAG_CONE
    n_shots: int = 0
    kind: str = "limit"  #: a key of :data:`LIMIT_KINDS`
    tag_reason: str = ""  #: why ``tag`` is what it is, when it is weaker than [reconstructed] (for ``MethodOutput.flag``)



@dataclass
class LimitValues:
    """Vectorised limits (one per phi_w) used by the chart and the single-value functions."""

    status: list
    reason: list
    alpha_c: np.ndarray  #: [deg]
    q0: np.ndarray
    accuracy: np.ndarray  #: [deg]
    n_shots: int
    undetermined: set[int] = field(default_factory=set)  #: indices whose existence limit is not determined
    kinds: dict[int, str] = field(default_factory=dict)  #: index -> LimitKind, where it is not "limit" / "failed"

    def kind(self, j: int) -> str:
        """What the j-th result means (:data:`LIMIT_KINDS`)."""
        if j in self.undetermined:
            return "undetermined"
        return self.kinds.get(j, "limit" if self.status[j] == "ok" else "failed")


def _local_max(
    prob: sh.Problem, u_c: np.ndarray, du: float, alpha: np.ndarray, rtol_ode: float, deadline: float | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """max over q0 of psi(alpha; q0) near u_c (ln q0) for every problem: (ok, u_max, psi_max)."""
    k = u_c.size
    offs = (np.arange(_LOCAL) - _LOCAL // 2) * du
    u = u_c[:, None] + offs[None, :]
    run = sh.shoot(prob, np.exp(u.ravel()), np.repeat(alpha, _LOCAL)[:, None], rtol_ode, deadline, sh.FAMILY_ROW_STEPS)
    valid = (run.status == sh.DONE).reshape(k, _LOCAL)
    psi = np.where(valid, run.y_out[:, 0, 1].reshape(k, _LOCAL), -np.inf)
    kk = np.argmax(psi, axis=1)
    ok = np.isfinite(psi[np.arange(k), kk])
    lo, hi = sh._valid_run(valid, kk)
    j0, size = sh.stencil_start(lo, hi, kk, 5)
    ta = (np.maximum(kk - 1, lo) - j0).astype(float)
    tb = (np.minimum(kk + 1, hi) - j0).astype(float)
    t, vmax = sh.poly_max(np.where(valid, psi, 0.0), j0, np.maximum(size, 1), ta, tb)
    return ok, u_c + (j0 + t - _LOCAL // 2) * du, vmax, k * _LOCAL


def _limit_family(prob: sh.Problem, phi_w: np.ndarray, psi_w: np.ndarray, rtol_ode: float, deadline: float | None):
    """Family sampled where the limits can be: a narrow window above the closed form when
    delta >= 30 deg (the radial limit lies 0-1.2 deg above it there) and every window brackets
    its crossing, else the full grid 0.1-89 deg."""
    ok_phi = phi_w < prob.delta
    if prob.delta >= 30.0 and np.any(ok_phi):
        tc = []
        for v in phi_w[ok_phi]:
            try:
                tc.append(mass_flow_limit_closed_form(prob.delta, float(v)))
            except NotApplicable:
                tc.append(None)
        if all(t is not None for t in tc):
            grid = np.unique(np.concatenate([np.clip(t + np.array([-0.5, 0.5, 1.5, 2.5]), 0.05, 89.5) for t in tc]))
            fam = sh.build_family(prob, np.radians(grid), 24 if phi_w.size == 1 else 48, rtol_ode, deadline)
            found, u_m, big_m = sh.family_maximum(fam, np.arange(grid.size))
            brackets = True
            for t, pw in zip(tc, psi_w[ok_phi], strict=True):
                k_lo = int(np.searchsorted(grid, max(t - 0.5, 0.05) - 1e-12))
                k_hi = int(np.searchsorted(grid, min(t + 2.5, 89.5) - 1e-12))
                brackets &= bool(found[k_lo] and big_m[k_lo] >= pw and (not found[k_hi] or big_m[k_hi] < pw))
            if brackets:
                return grid, fam, found, u_m, big_m
    fam = sh.build_family(prob, np.radians(_CONE_GRID), 48, rtol_ode, deadline)
    found, u_m, big_m = sh.family_maximum(fam, np.arange(_CONE_GRID.size))
    return _CONE_GRID, fam, found, u_m, big_m


#: spacing of the stops on the gravity-free (top-of-scan) trajectory [deg]
_FLOOR_STEP = 0.25


def gravity_free_limits(
    prob: sh.Problem, psi_w: np.ndarray, rtol: float = 1e-7, deadline: float | None = None, q0: float | None = None
) -> tuple[np.ndarray, np.ndarray, int, bool]:
    """Half-angle where the top-of-scan field reaches psi_w [deg], for every psi_w [rad].

    Where :func:`equations.gravity_free_floor` holds (5 sin delta <= 1 cone, 3 sin delta <= 1
    wedge, passive), psi(alpha; q0) falls as q0 grows towards the gravity-free field, and the
    top of the scan (q0 = Q0_CAP) is the lowest psi(alpha) any scanned field reaches; the
    fields next to the edge of the valid fields reach up to the singular set. A field with
    psi(alpha) = psi_w therefore exists exactly while psi(alpha; Q0_CAP) < psi_w: this returns
    the alpha where that trajectory reaches psi_w, by bisection on one trajectory per step
    (every problem's midpoint is a stop of the same trajectory).

    ``q0`` replaces the top of the scan (a larger one approaches the gravity-free field itself).
    Returns (alpha_inf [deg] (inf where the trajectory stays below psi_w up to 89.5 deg),
    accuracy [deg], shots, budget_hit).
    """
    q_top = prob.q0_range()[1] if q0 is None else q0
    n = psi_w.size
    tol = np.array([sh.ODE_FRACTION * rtol])
    grid = np.radians(np.arange(_FLOOR_STEP, 89.5 + 1e-9, _FLOOR_STEP))

    def psi_at(alphas: np.ndarray) -> tuple[np.ndarray, bool]:
        """psi(alpha; q_top) at increasing alphas [rad]; +inf beyond the end of the field."""
        run = sh.shoot(prob, np.array([q_top]), alphas[None, :], tol, deadline, sh.SHOT_STEPS + 4 * alphas.size)
        out = np.full(alphas.size, np.inf)
        k = int(run.n_reached[0])
        out[:k] = run.y_out[0, :k, 1]
        unknown = run.status[0] == sh.BUDGET and k < alphas.size
        return out, bool(run.deadline_hit or unknown)

    on_grid, hit = psi_at(grid)
    shots = 1
    above = on_grid[None, :] >= psi_w[:, None]  # (n, grid): reached psi_w, or the field ended
    alpha_inf = np.full(n, np.inf)
    accuracy = np.zeros(n)
    if hit:
        return alpha_inf, accuracy, shots, True
    has = np.any(above, axis=1)
    k = np.argmax(above, axis=1)
    a = np.where(k > 0, grid[np.maximum(k - 1, 0)], 10.0 * prob.theta0)  # psi -> 90 deg < psi_w on the axis (phi_w > 0)
    b = grid[k]
    xtol = max(rtol, 1e-9)
    while np.any(has & (b - a > xtol)):
        mid = 0.5 * (a + b)
        todo = has & (b - a > xtol)
        stops, inv = np.unique(mid[todo], return_inverse=True)
        vals, hit = psi_at(stops)
        shots += 1
        if hit:
            return alpha_inf, accuracy, shots, True
        up = np.zeros(n, dtype=bool)
        up[todo] = vals[inv.reshape(-1)] >= psi_w[todo]
        b = np.where(todo & up, mid, b)
        a = np.where(todo & ~up, mid, a)
    alpha_inf = np.where(has, np.degrees(0.5 * (a + b)), np.inf)
    # bisection half-width plus the ODE error of psi mapped through dpsi/dalpha ~ 1
    accuracy = np.where(has, np.degrees(0.5 * (b - a) + 10.0 * tol[0]), 0.0)
    return alpha_inf, accuracy, shots, False


def _gravity_free_conical(prob: sh.Problem, phi_w: np.ndarray, psi_w: np.ndarray, rtol: float, deadline) -> LimitValues:
    """Conical existence limits where the gravity-free field bounds psi(alpha) from below.

    5 sin delta <= 1 (delta <= 11.54 deg): see :func:`gravity_free_limits`. The limit is where
    the field of the top of the scan (q0 = Q0_CAP) reaches psi_w: below it a field exists for
    every psi_w up to the singular set (those next to the edge of the valid fields reach it
    at alpha), beyond it every field has psi(alpha) > psi_w. As alpha approaches the limit, q0
    and q_w (so ff) grow without bound. A smooth wall (phi_w = 0) has no field at all. The
    accuracy includes the gap to the q0 -> inf limit (fields with q0 > Q0_CAP, which the scan
    does not look for, continue up to 0.03 deg further), taken from a shot at Q0_CAP**2.
    """
    kk = phi_w.size
    status = ["ok"] * kk
    reason = [""] * kk
    rough = phi_w >= prob.delta
    smooth = phi_w == 0.0
    use = ~rough & ~smooth
    alpha_c = np.zeros(kk)
    acc = np.zeros(kk)
    n_shots = 0
    if np.any(use):
        a_inf, a_acc, n_shots, hit = gravity_free_limits(prob, psi_w[use], rtol, deadline)
        if not hit:
            far, _, n2, hit = gravity_free_limits(prob, psi_w[use], rtol, deadline, q0=sh.Q0_CAP**2)
            n_shots += n2
            both = np.isfinite(a_inf) & np.isfinite(far)
            gap = np.zeros_like(a_inf)
            gap[both] = np.abs(far[both] - a_inf[both])  # no inf - inf where a limit is not found
            a_acc = np.maximum(a_acc, gap)
        alpha_c[use], acc[use] = np.where(np.isfinite(a_inf), a_inf, 0.0), a_acc
    kinds: dict[int, str] = {}
    for j in range(kk):
        if rough[j]:
            status[j], reason[j] = "failed", f"failed: wall is a characteristic (phi_w = delta = {prob.delta:g} deg)"
        elif smooth[j]:
            status[j], reason[j], kinds[j] = "not_applicable", eq.smooth_wall_reason(prob.delta, prob.shape), "no_field"
        elif hit:
            status[j], reason[j] = "failed", "failed: the time budget was exhausted before the gravity-free bound was found"
        elif alpha_c[j] == 0.0:
            status[j], kinds[j] = "not_applicable", "unbounded"
            reason[j] = "the conical field exists at every half-angle up to 89.5 deg: no limit found"
    q0c = np.full(kk, prob.q0_range()[1])
    return LimitValues(status, reason, alpha_c, q0c, acc, n_shots, kinds=kinds)


#: the fast single-limit path (delta >= 30 deg, :func:`_fast_limit`): rows of its coarse scan over
#: q0, the ODE tolerance of the scan and of the loose level, the error of M the loose level aims
#: at, and the most iterations (most of them cost no shot: only alpha moved)
_FAST_ROWS = 8
_FAST_SCAN_TOL = 1e-5
_FAST_LOOSE_M = 1e-6
_FAST_ITER = 40
#: the scan stops at a row this many ODE tolerances below the best
_FAST_DROP = 10.0
#: the stencil width in u = ln q0 at ODE tolerance tol is _FAST_WIDTH sqrt(tol): wide enough
#: that the ODE error does not swamp the curvature of psi in u
_FAST_WIDTH = 30.0
#: a vertex closer than this fraction of the stencil width to a sample adds no shot there
_FAST_MIN_GAP = 0.1
#: a bracket at most this many stencil widths wide has a vertex the cubic term hardly moves
_FAST_NARROW = 8.0
#: ratio of the two sides of a bracket beyond which the next trajectory goes into the long one
_FAST_SKEW = 2.0
#: a bracket whose cubic error of M (:func:`_fast_cubic`) is below this fraction of the aim is
#: narrow enough too, as long as the four samples of that estimate lie within _FAST_CUBIC_SPAN in u
_FAST_CUBIC = 0.1
_FAST_CUBIC_SPAN = 1.0
#: where the scan's highest row is its bottom one, rows are added below it one scan spacing
#: apart, at most this many (:func:`_fast_edge`)
_FAST_EDGE_ROWS = 12


class _FastGiveUp(Exception):
    """The fast path met something it does not expect (a trajectory that ends early): the family search answers."""


@dataclass
class _Sample:
    """One trajectory of the fast path: u = ln q0, its ODE tolerance, and its state (x = ln theta,
    q, psi) at the base stop (below every alpha the path visits) and at the last alpha reached."""

    u: float
    tol: float
    base: tuple[float, float, float]
    last: tuple[float, float, float]


def _fast_shoot(prob: sh.Problem, us: list[float], a_lo: float, tol: float, deadline: float | None) -> list[_Sample | None]:
    """Trajectories at q0 = exp(u), shot from the axis to the base stop a_lo [rad] (None where one ends early)."""
    run = sh.shoot(prob, np.exp(us), np.full((len(us), 1), a_lo), np.full(len(us), tol), deadline, sh.FAMILY_ROW_STEPS)
    if run.deadline_hit:
        raise _FastGiveUp
    x = math.log(a_lo)
    out: list[_Sample | None] = []
    for i, u in enumerate(us):
        state = (x, float(run.y_out[i, 0, 0]), float(run.y_out[i, 0, 1]))
        out.append(_Sample(float(u), tol, state, state) if run.status[i] == DONE else None)
    return out


def _fast_psi(model: tuple, smp: _Sample, alpha: float, deadline: float | None) -> tuple[float, float] | None:
    """(psi, d psi/d theta) of a sample at alpha [rad], by continuing its trajectory there (None if it ends first).

    The trajectory goes on from its last state, or from the base stop when alpha lies below
    that: a step or two instead of a new shot from the axis, so that a move of alpha alone
    costs no shot. The slope is the field equations' at the stop
    (silocheck docs/theory/exact_fields.md#field-equations).
    """
    rhs, leave, fold = model
    x = math.log(alpha)
    x0, q, psi = smp.last if smp.last[0] <= x else smp.base
    if x != x0:
        run = integrate_one(rhs, leave, x0, q, psi, [x], smp.tol, sh._ATOL_Q, max_steps=sh.SHOT_STEPS, deadline=deadline, fold=fold)
        if run.status != DONE or run.deadline_hit:
            return None
        q, psi = float(run.y_out[0][0]), float(run.y_out[0][1])
        smp.last = (x, q, psi)
    return psi, rhs(x, q, psi)[1] / alpha


def _fast_bracket(model: tuple, samples: list[_Sample], i: int, alpha: float, deadline: float | None):
    """The best sample at alpha near index i and its two neighbours in u: (index of the best, [(u, psi, d)] * 3).

    Only the samples next to i are brought to alpha; the window moves while a neighbour is
    higher. Where the highest lies at an end of ``samples`` (sorted by u) the triple is that
    end and its two neighbours, and the index that of the end: no bracket.
    """
    n = len(samples)
    vals: dict[int, tuple[float, float]] = {}

    def psi(j: int) -> float:
        if j not in vals:
            v = _fast_psi(model, samples[j], alpha, deadline)
            if v is None:
                raise _FastGiveUp
            vals[j] = v
        return vals[j][0]

    i = min(max(i, 1), n - 2)
    while True:
        if psi(i - 1) > psi(i) and i > 1:
            i -= 1
        elif psi(i + 1) > psi(i) and i < n - 2:
            i += 1
        else:
            tri = [(samples[j].u, *vals[j]) for j in (i - 1, i, i + 1)]
            best = i - 1 if psi(i - 1) > psi(i) else i + 1 if psi(i + 1) > psi(i) else i
            return best, tri


def _fast_vertex(tri: list[tuple[float, float, float]], reach: float) -> tuple[float, float, float, float]:
    """Vertex of the quadratic through three samples, kept within ``reach`` (in u) of the highest.

    Returns (u there, M = psi there, d psi/d theta there from the quadratic through the three
    slopes, c = half the second derivative of psi in u there). Where the middle sample is the
    highest, the quadratic is in q0 = exp(u) (psi is a smooth function of q0 down to the q0 -> 0
    field of the closed form, so that near a maximum at small q0 a quadratic in q0 fits where
    one in ln q0 does not) and its vertex lies between the outer two; else (no bracket) it is
    in u and the vertex is the point ``reach`` beyond the highest end unless the quadratic
    turns before.
    """
    (u0, p0, d0), (u1, p1, d1), (u2, p2, d2) = tri
    bracket = p1 >= p0 and p1 >= p2
    w0, w1, w2 = (math.exp(u0), math.exp(u1), math.exp(u2)) if bracket else (u0, u1, u2)
    f01, f12 = (p1 - p0) / (w1 - w0), (p2 - p1) / (w2 - w1)
    c = (f12 - f01) / (w2 - w0)
    if bracket:
        wv = w1 if c == 0.0 else 0.5 * (w0 + w1) - f01 / (2.0 * c)
        v = math.log(wv)
    else:
        top = u0 if p0 > p2 else u2
        v = top + (reach if top == u2 else -reach)
        if c < 0.0:
            v = min(max(0.5 * (u0 + u1) - f01 / (2.0 * c), top - reach), top + reach)
        wv = v
    g01, g12 = (d1 - d0) / (w1 - w0), (d2 - d1) / (w2 - w1)
    cd = (g12 - g01) / (w2 - w0)
    big_m = p0 + f01 * (wv - w0) + c * (wv - w0) * (wv - w1)
    scale = wv * wv if bracket else 1.0  # d2psi/du2 = q0^2 d2psi/dq0^2 where dpsi/dq0 = 0
    return v, big_m, d0 + g01 * (wv - w0) + cd * (wv - w0) * (wv - w1), c * scale


def _fast_next(tri: list[tuple[float, float, float]], v: float, gap: float, h_min: float, last_move: float) -> float:
    """Where the next trajectory of a bracket goes: the vertex v, or into the long side.

    Successive parabolas alone can keep a far point for ever and converge only linearly from
    one side. Where one side of the bracket is over _FAST_SKEW times the other, v does not lie
    on it and the parabolic step has not shrunk to below half the last move (``last_move``,
    from the best sample then to the trajectory shot), or where v sits on a sample (``gap``
    below _FAST_MIN_GAP h_min) while the bracket is still too wide, the trajectory goes a third
    of the way into the long side instead (the safeguard of Brent's method, with its
    golden-section step).
    """
    (u0, _, _), (u1, _, _), (u2, _, _) = tri
    left, right = u1 - u0, u2 - u1
    on_sample = gap <= _FAST_MIN_GAP * h_min
    stalled = abs(v - u1) >= 0.5 * last_move
    if right >= left and (on_sample or (right > _FAST_SKEW * left and v <= u1 + left and stalled)):
        return u1 + right / 3.0
    if left > right and (on_sample or (left > _FAST_SKEW * right and v >= u1 - right and stalled)):
        return u1 - left / 3.0
    return v


def _fast_cubic(model: tuple, samples: list[_Sample], best: int, tri, v: float, alpha: float, deadline: float | None) -> float:
    """Error of M from the cubic term of psi in q0, estimated with a fourth sample next to the bracket.

    With k the third divided difference in w = q0 through the four samples, the quadratic
    through the bracket (w0, w1, w2) misses the slope at w1 by k (w1 - w0)(w1 - w2), which
    moves the vertex by that over 2 |c| and M by its square times |c|, and misses psi at the
    vertex by k (v - w0)(v - w1)(v - w2). Returns inf without a fourth sample, or where the four
    span more than _FAST_CUBIC_SPAN in u (there the next terms are not smaller).
    """
    j = best - 2 if best >= 2 and (best + 2 >= len(samples) or samples[best + 1].u - samples[best - 2].u < samples[best + 2].u - samples[best - 1].u) else best + 2
    if not 0 <= j < len(samples) or max(tri[2][0], samples[j].u) - min(tri[0][0], samples[j].u) > _FAST_CUBIC_SPAN:
        return math.inf
    val = _fast_psi(model, samples[j], alpha, deadline)
    if val is None:
        raise _FastGiveUp
    pts = sorted([(math.exp(u), p) for u, p, _ in tri] + [(math.exp(samples[j].u), val[0])])
    (w0, p0), (w1, p1), (w2, p2), (w3, p3) = pts
    f01, f12, f23 = (p1 - p0) / (w1 - w0), (p2 - p1) / (w2 - w1), (p3 - p2) / (w3 - w2)
    c012, c123 = (f12 - f01) / (w2 - w0), (f23 - f12) / (w3 - w1)
    k = (c123 - c012) / (w3 - w0)
    (a, _, _), (b, _, _), (e, _, _) = tri
    wa, wb, we, wv = math.exp(a), math.exp(b), math.exp(e), math.exp(v)
    c = c012 if j > best else c123
    if c >= 0.0:
        return math.inf
    slope = k * (wb - wa) * (wb - we)
    return slope * slope / (4.0 * -c) + abs(k * (wv - wa) * (wv - wb) * (wv - we))


def _fast_converged(tri, bracket: bool, v: float, c: float, gap: float, h_min: float, aim: float, cubic: float) -> tuple[str, float]:
    """Whether the maximiser in u is known well enough at this level that M is to ``aim``, and M's error.

    Returns ("flat", |c| du^2) where psi is flat across the bracket (du the distance from the
    vertex v to its far end, |c| du^2 < aim: no u in it changes M by aim, but neither is the
    maximiser located); ("narrow", |c| gap^2) where the bracket is at most _FAST_NARROW stencil
    widths h_min wide (so that the cubic term hardly moves the vertex) and the vertex lies on
    a sample (``gap`` below _FAST_MIN_GAP h_min) or within sqrt(aim/|c|) of one; else ("",
    |c| gap^2), also without a bracket (the highest sample at an end).
    """
    err = abs(c) * gap * gap
    if not bracket:
        return "", err
    far = max(v - tri[0][0], tri[2][0] - v)  # the maximiser lies in the bracket, at most this far from v
    if abs(c) * far * far < aim:
        return "flat", abs(c) * far * far
    if (tri[2][0] - tri[0][0] <= _FAST_NARROW * h_min or cubic < _FAST_CUBIC * aim) and (err < aim or gap <= _FAST_MIN_GAP * h_min):
        return "narrow", err
    return "", err


def _fast_edge(tri: list[tuple[float, float, float]]) -> float:
    """How much psi can still gain below the lowest of three samples, where it rises towards q0 -> 0.

    Where the scan's highest row is its bottom one, psi(alpha; q0) approaches the q0 -> 0 field
    of the closed form from below (psi = P0 - k q0^p, p = 1 or 2), or has a maximum at a q0 so
    small that psi there exceeds the lowest sample by little. Both are bounded by the larger of
    the secant bound d1 w0 / (w1 - w0) (d1 = psi(w0) - psi(w1), w = q0 of the two lowest
    samples; a bound wherever psi is concave in q0 below w0) and the rise to q0 = 0 of the
    quadratic in q0 through the three samples (exact for psi = P0 + a q0 + b q0^2, convex too).
    """
    (u0, p0, _), (u1, p1, _), (u2, p2, _) = tri
    w0, w1, w2 = math.exp(u0), math.exp(u1), math.exp(u2)
    secant = (p0 - p1) * w0 / (w1 - w0)
    quad = p0 * w1 * w2 / ((w0 - w1) * (w0 - w2)) + p1 * w0 * w2 / ((w1 - w0) * (w1 - w2)) + p2 * w0 * w1 / ((w2 - w0) * (w2 - w1))
    return max(secant, quad - p0, 0.0)


def _fast_impossible(prob: sh.Problem, psi_w: float, rtol: float, deadline: float | None) -> int | None:
    """Shots of a check that no field reaches psi_w at the smallest half-angle the family searches, or None.

    Where the closed form has no value (theta_c <= 0) the limit usually lies below that
    half-angle (_CONE_GRID[0]), and the family search says "impossible" after 48 shots. Here
    _FAST_ROWS trajectories over the q0 range at ODE tolerance ODE_FRACTION rtol give an upper
    bound of M = max over q0 of psi there: at an interior highest row, that row plus its drop to
    the lower neighbour (the vertex of a smooth maximum between them rises less); at the bottom
    row (psi rising towards q0 -> 0, the usual case) that row plus :func:`_fast_edge`, with rows
    added below one spacing apart until that bound is settled. The answer is "impossible" only
    where the bound lies clearly (_FAST_DROP tol) below psi_w; anything else (a trajectory that
    ends early, the highest row at the top, a bound near or above psi_w) is left to the family
    search.
    """
    try:
        return _fast_floor_check(prob, psi_w, rtol, deadline)
    except _FastGiveUp:
        return None


def _fast_floor_check(prob: sh.Problem, psi_w: float, rtol: float, deadline: float | None) -> int | None:
    """The check of :func:`_fast_impossible` (raises _FastGiveUp where the time budget runs out)."""
    alpha = math.radians(_CONE_GRID[0])
    tol = sh.ODE_FRACTION * rtol
    lo, hi = prob.q0_range()
    us = np.linspace(math.log(lo), math.log(hi), _FAST_ROWS).tolist()
    rows = _fast_shoot(prob, us, alpha, tol, deadline)
    shots = len(us)
    if any(r is None for r in rows):
        return None
    du = us[1] - us[0]
    tri = [(r.u, r.base[2], 0.0) for r in rows]
    for _ in range(_FAST_EDGE_ROWS):
        k = max(range(len(tri)), key=lambda i: tri[i][1])
        if k == len(tri) - 1:
            return None  # the highest at the top of the q0 range
        if k > 0:
            bound = tri[k][1] + (tri[k][1] - tri[k - 1][1])
        else:
            bound = tri[0][1] + _fast_edge(tri[:3])
        if bound < psi_w - _FAST_DROP * tol:
            return shots
        if k > 0 or tri[0][1] >= psi_w - _FAST_DROP * tol:
            return None  # a field may reach psi_w: the family search decides
        new = _fast_shoot(prob, [tri[0][0] - du], alpha, tol, deadline)[0]
        shots += 1
        if new is None:
            return None
        tri.insert(0, (new.u, new.base[2], 0.0))
    return None


def _fast_scan(prob: sh.Problem, model: tuple, a_lo: float, alpha: float, tol: float, deadline: float | None):
    """Coarse scan over u = ln q0 at alpha: up to _FAST_ROWS trajectories over the whole q0 range.

    The rows are shot from the top of the range down (the rows at small q0 cost the most
    steps), and the scan stops at the first row that lies clearly (_FAST_DROP tol) below the
    best so far, once the best is not the top row: the maximum is then bracketed. Returns (the
    samples, sorted by u, index of the best, rows shot, edge) with edge True where all rows
    were shot and the best is the bottom one (the maximiser lies below the scan, or psi rises
    towards q0 -> 0: the iteration then extends the scan downwards), or None where a row ends
    early (or before alpha) before the maximum is bracketed, or the best is the top row.
    """
    lo, hi = prob.q0_range()
    us = np.linspace(math.log(lo), math.log(hi), _FAST_ROWS).tolist()[::-1]
    rows: list[_Sample] = []
    vals: list[float] = []
    n_shot = 0
    for u in us:
        row = _fast_shoot(prob, [u], a_lo, tol, deadline)[0]
        n_shot += 1
        val = None if row is None else _fast_psi(model, row, alpha, deadline)
        if val is None:
            break  # the rows below end early too (the small-q0 fields reach the singular set)
        rows.append(row)
        vals.append(val[0])
        k = max(range(len(vals)), key=vals.__getitem__)
        if 0 < k < len(vals) - 1 and vals[-1] < vals[k] - _FAST_DROP * tol:
            break
    k = max(range(len(vals)), key=vals.__getitem__) if vals else 0
    if k == len(vals) - 1 and len(vals) == _FAST_ROWS:
        return rows[::-1], 0, n_shot, True  # highest at the bottom row: the maximiser lies at smaller q0
    if k in (0, len(vals) - 1):
        return None
    return rows[::-1], len(vals) - 1 - k, n_shot, False


def _fast_limit(prob: sh.Problem, psi_w: float, theta_c: float, rtol: float, deadline: float | None):
    """One conical existence limit from the closed form: Newton in alpha, successive parabolas in ln q0.

    The limit is where M(alpha) = max over q0 of psi(alpha; q0) = psi_w. Every trajectory is
    shot once from the axis to a base stop at theta_c - 0.5 deg (the limit lies 0-1.2 deg above
    the closed form for delta >= 30 deg) and then continued to each alpha the iteration visits
    (:func:`_fast_psi`, a step or two), so that moving alpha costs no shot. A coarse scan over u
    = ln q0 at alpha = theta_c + 0.5 deg, from large q0 down, brackets the maximiser
    (:func:`_fast_scan`). Each iteration brings the best sample and its neighbours to alpha;
    the quadratic through them (:func:`_fast_vertex`) gives the maximiser, M and (from the
    slopes d psi/d theta at the stop, the field equations there) dM/dalpha by the envelope
    theorem, and alpha takes a Newton step on M(alpha) = psi_w. A new trajectory is shot
    (:func:`_fast_next`: successive parabolic interpolation, safeguarded) until M is known to
    the level's aim (:func:`_fast_converged`). The first level runs at ODE tolerance
    _FAST_SCAN_TOL with the scan's rows and aims at _FAST_LOOSE_M, the last at ODE_FRACTION *
    rtol and aims at that: it starts from three new trajectories around the loose maximiser,
    at most _FAST_NARROW stencil widths _FAST_WIDTH sqrt(tol) wide (widened outwards where
    they do not bracket it), or, where psi was flat across the loose bracket (the loose level
    does not see the maximum), across that whole bracket. It stops when u has converged at
    the last level and the alpha step is below rtol [rad]. Where the scan's highest row is its
    bottom one (large delta and phi_w: the maximiser lies at q0 ~ 1e-6 or psi rises towards
    the q0 -> 0 field of the closed form, so that alpha_c is theta_c to the accuracy), and
    where at the last level the lowest sample is the highest a second time, rows are added
    below one scan spacing apart until what psi can still gain below the lowest
    (:func:`_fast_edge`) is below the aim; M is then that sample plus half of it. Returns
    (alpha_c [deg], q0, accuracy [deg], shots), or None where the structure is not the
    expected one (the highest row at the top of the scan, a trajectory that ends early, M not
    falling with alpha, no convergence, psi still rising _FAST_EDGE_ROWS spacings below the
    scan, a result outside theta_c - 0.5 .. theta_c + 2.5 deg): the family search then
    answers.
    """
    try:
        return _fast_newton(prob, psi_w, theta_c, rtol, deadline)
    except _FastGiveUp:
        return None


def _fast_newton(prob: sh.Problem, psi_w: float, theta_c: float, rtol: float, deadline: float | None):
    """The iteration of :func:`_fast_limit` (raises _FastGiveUp where a trajectory ends early)."""
    rtol_ode = sh.ODE_FRACTION * rtol
    xtol = max(rtol, 1e-9)
    a_lo = math.radians(max(theta_c - 0.5, 0.5 * theta_c))  # the base stop, above the axis
    alpha = math.radians(theta_c + 0.5)
    model = sh.scalar_model(prob)
    tol = max(rtol_ode, _FAST_SCAN_TOL)
    scan = _fast_scan(prob, model, a_lo, alpha, tol, deadline)
    if scan is None:
        return None
    samples, best, shots, edge = scan
    du = samples[1].u - samples[0].u  # the scan's spacing, that of the rows below it too
    u_floor = samples[0].u - _FAST_EDGE_ROWS * du
    last = tol == rtol_ode  # the scan's level is the last one
    aim = rtol_ode if last else _FAST_LOOSE_M
    step_a = err_m = math.inf
    last_move = 0.0
    low_end = False
    for _ in range(_FAST_ITER):
        h_min = _FAST_WIDTH * math.sqrt(tol)
        best, tri = _fast_bracket(model, samples, best, alpha, deadline)
        bracket = tri[1][0] == samples[best].u
        # psi rising towards q0 -> 0 below the lowest sample: below the scan, or at the last level
        # a second time (the narrow stencil creeps down a flat psi otherwise)
        at_edge = not bracket and best == 0 and (edge or (last and low_end))
        low_end = last and not bracket and best == 0
        if not bracket and not last and not at_edge:
            return None  # the loose maximiser lies at an end of the scan's rows
        if at_edge:  # psi still rises towards q0 -> 0 below the lowest sample
            v, d = tri[0][0], tri[0][2]
            rest = _fast_edge(tri)
            big_m, err_m = tri[0][1] + 0.5 * rest, 0.5 * rest
            conv = "edge" if rest < aim else ""
            if not (math.isfinite(d) and d < 0.0 and math.isfinite(big_m)):
                return None
        else:
            v, big_m, d, c = _fast_vertex(tri, 2.0 * (tri[2][0] - tri[0][0]))
            if not (math.isfinite(d) and d < 0.0 and math.isfinite(big_m)):
                return None
            gap = min(abs(v - s.u) for s in samples)
            cubic = _fast_cubic(model, samples, best, tri, v, alpha, deadline) if bracket else math.inf
            conv, err_m = _fast_converged(tri, bracket, v, c, gap, h_min, aim, cubic)
        step_a = max(min((psi_w - big_m) / d, 0.02), -0.02)  # Newton on M(alpha) = psi_w, at most about 1 deg
        alpha += step_a
        if alpha < a_lo:
            return None
        if not conv:
            if at_edge and v - du < u_floor:
                return None  # still rising this far below the scan
            u_new = v - du if at_edge else _fast_next(tri, v, gap, h_min, last_move) if bracket else v
            last_move = abs(u_new - tri[1][0])
            new = _fast_shoot(prob, [u_new], a_lo, tol, deadline)[0]
            shots += 1
            if new is None:
                return None
            samples = sorted([*samples, new], key=lambda s: s.u)
            best = samples.index(new)
            continue
        if last:
            if abs(step_a) < xtol:
                break
        elif abs(step_a) < 1e-4:
            tol, aim, last = rtol_ode, rtol_ode, True
            if conv == "edge":  # the lowest loose sample, and one scan spacing either side of it
                us = [v - du, v, v + du]
            elif conv == "flat":  # the loose level cannot locate the maximum: the whole loose bracket, centred on v
                far = max(v - tri[0][0], tri[2][0] - v)
                us = [v - far, v, v + far]
            else:  # the loose maximiser, in a stencil narrow at once
                h = min(h_min, 0.4 * _FAST_NARROW * _FAST_WIDTH * math.sqrt(tol))
                us = [v - h, v, v + h]
            samples = _fast_shoot(prob, us, a_lo, tol, deadline)
            shots += 3
            if any(s is None for s in samples):
                return None
            best, last_move = 1, 0.0
    else:
        return None
    alpha_c = math.degrees(alpha)
    if not (theta_c - 0.5 <= alpha_c <= theta_c + 2.5):
        return None
    return alpha_c, math.exp(v), math.degrees(abs(step_a) + err_m + 10.0 * rtol_ode), shots


def conical_limit_values(
    delta: float, phi_w: np.ndarray, rtol: float = 1e-7, deadline: float | None = None, family: tuple | None = None
) -> LimitValues:
    """Radial-field existence limit alpha_c for every phi_w (silocheck docs/theory/exact_fields.md#conical-existence-limit).

    One family over q0, sampled on a grid of alpha, gives M(alpha) = max over q0 of psi and so
    the first grid interval where M falls below psi_w; an Illinois (modified regula falsi)
    iteration on alpha then polishes alpha_c, each step evaluating M with a local family of
    seven shots around the maximising q0 (:func:`_family_limit_values`). For delta >= 30 deg
    and up to _FAST_MAX walls, each limit is instead found from the closed form by Newton's
    method in alpha and successive parabolas in ln q0 (:func:`_fast_limit`, 9-20 shots
    instead of 40-60), and a wall without a closed form (theta_c <= 0) is shown "impossible"
    by a few shots at 0.1 deg (:func:`_fast_impossible`), with the family path where either
    gives way. For 5 sin delta <= 1 (delta <= 11.54 deg) the
    bound is the other end of the range of psi(alpha; q0), the gravity-free field
    (:func:`_gravity_free_conical`).

    ``family`` is what :func:`_limit_family` returns for this delta and tolerance, where the
    caller has built it already (below delta = 30 deg it does not depend on phi_w): the family
    path then uses it instead of building it again.
    """
    prob = sh.Problem(delta, "conical", 1)
    psi_w = np.radians([eq.wall_psi(delta, float(v), 1) for v in phi_w])
    if eq.gravity_free_floor(prob.s, 1, "conical"):
        return _gravity_free_conical(prob, phi_w, psi_w, rtol, deadline)
    if delta >= DELTA_EDGE and 0 < np.count_nonzero(phi_w < delta) <= _FAST_MAX:
        fast = _fast_limits(prob, phi_w, psi_w, rtol, deadline)
        if fast is not None:
            return fast
    return _family_limit_values(prob, phi_w, psi_w, rtol, deadline, family)


#: at most this many phi_w go through the fast single-limit path (:func:`_fast_limit`, 9-20
#: shots each, about 13 ms); more share one family (:func:`_limit_family`, about 0.5-0.8 s for
#: any number of walls: 26 walls at delta 30/45/60 took 0.77/0.53/0.54 s that way against
#: 0.33-0.36 s one by one, which also avoids the family's bias at delta = 30)
_FAST_MAX = 32


def _fast_limits(prob: sh.Problem, phi_w: np.ndarray, psi_w: np.ndarray, rtol: float, deadline: float | None) -> LimitValues | None:
    """:func:`_fast_limit` for every phi_w < delta (the rough wall fails as in the family path), or
    :func:`_fast_impossible` where the closed form has no value; a limit below the family's
    smallest half-angle (0.1 deg) is "impossible", as the family would say. The phi_w where
    they give way go through the family path together."""
    delta = prob.delta
    kk = phi_w.size
    status, reason = ["ok"] * kk, [""] * kk
    alpha_c, q0c, acc = np.zeros(kk), np.ones(kk), np.zeros(kk)
    n_shots = 0
    rest = []
    kinds: dict[int, str] = {}
    for j in range(kk):
        if phi_w[j] >= delta:
            status[j], reason[j] = "failed", f"failed: wall is a characteristic (phi_w = delta = {delta:g} deg)"
            continue
        try:
            theta_c = mass_flow_limit_closed_form(delta, float(phi_w[j]))
        except NotApplicable:
            shots = _fast_impossible(prob, float(psi_w[j]), rtol, deadline)
            if shots is None:
                rest.append(j)
            else:
                n_shots += shots
                status[j], kinds[j] = "not_applicable", "impossible"
                reason[j] = f"alpha_c < {_CONE_GRID[0]:g} deg for delta = {delta:g}, phi_w = {phi_w[j]:g}: mass flow is impossible"
            continue
        one = _fast_limit(prob, float(psi_w[j]), theta_c, rtol, deadline)
        if one is None:
            rest.append(j)
            continue
        n_shots += one[3]
        if one[0] < _CONE_GRID[0]:  # below the family's smallest half-angle: "impossible", as the family says
            status[j], kinds[j] = "not_applicable", "impossible"
            reason[j] = f"alpha_c < {_CONE_GRID[0]:g} deg for delta = {delta:g}, phi_w = {phi_w[j]:g}: mass flow is impossible"
            continue
        alpha_c[j], q0c[j], acc[j], _ = one
    if deadline is not None and time.perf_counter() > deadline:
        return None
    if rest:
        idx = np.array(rest)
        sub = _family_limit_values(prob, phi_w[idx], psi_w[idx], rtol, deadline)
        n_shots += sub.n_shots
        for n_j, j in enumerate(rest):
            status[j], reason[j] = sub.status[n_j], sub.reason[n_j]
            alpha_c[j], q0c[j], acc[j] = sub.alpha_c[n_j], sub.q0[n_j], sub.accuracy[n_j]
            if n_j in sub.kinds:
                kinds[j] = sub.kinds[n_j]
    return LimitValues(status, reason, alpha_c, q0c, acc, n_shots, kinds=kinds)


def _family_limit_values(
    prob: sh.Problem, phi_w: np.ndarray, psi_w: np.ndarray, rtol: float, deadline: float | None, family: tuple | None = None
) -> LimitValues:
    """The existence limits from one family over q0 and an Illinois iteration on alpha (see :func:`conical_limit_values`)."""
    delta = prob.delta
    kk = phi_w.size
    status = ["ok"] * kk
    reason = [""] * kk
    alpha_c = np.zeros(kk)
    q0c = np.ones(kk)
    acc = np.zeros(kk)
    rtol_ode = sh.ODE_FRACTION * rtol
    grid, fam, found, u_m, big_m = family if family is not None else _limit_family(prob, phi_w, psi_w, rtol_ode, deadline)
    n_shots = 0 if family is not None else fam.n_rows
    if fam.budget_hit:
        why = "failed: the time budget was exhausted before the mass-flow limit family was complete"
        return LimitValues(["failed"] * kk, [why] * kk, alpha_c, q0c, acc, n_shots)
    a = np.zeros(kk)
    b = np.zeros(kk)
    ra = np.zeros(kk)
    rb = np.zeros(kk)
    ua = np.zeros(kk)
    ub = np.zeros(kk)
    active = np.zeros(kk, dtype=bool)
    kinds: dict[int, str] = {}
    for j in range(kk):
        if phi_w[j] >= delta:
            status[j], reason[j] = "failed", f"failed: wall is a characteristic (phi_w = delta = {delta:g} deg)"
            continue
        below = ~found | (big_m < psi_w[j])
        if not np.any(below):
            status[j], kinds[j] = "not_applicable", "unbounded"
            reason[j] = f"the conical field exists at every half-angle up to {grid[-1]:g} deg: no limit found"
            continue
        k = int(np.argmax(below))
        if k == 0:
            status[j], kinds[j] = "not_applicable", "impossible"
            reason[j] = f"alpha_c < {grid[0]:g} deg for delta = {delta:g}, phi_w = {phi_w[j]:g}: mass flow is impossible"
            continue
        a[j], b[j] = math.radians(grid[k - 1]), math.radians(grid[k])
        ra[j] = big_m[k - 1] - psi_w[j]
        rb[j] = big_m[k] - psi_w[j] if found[k] else -np.inf
        ua[j] = u_m[k - 1]
        ub[j] = u_m[k] if found[k] else u_m[k - 1]
        active[j] = True
    xtol = max(rtol, 1e-9)  # rad
    side = np.zeros(kk)  # Illinois bookkeeping: which end was kept last time
    for _ in range(60):
        act = np.flatnonzero(active)
        if act.size == 0:
            break
        if deadline is not None and time.perf_counter() > deadline:
            for j in act:
                status[j], reason[j] = "failed", "failed: the time budget ran out while polishing the mass-flow limit"
            active[act] = False
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            x = b[act] - rb[act] * (b[act] - a[act]) / (rb[act] - ra[act])
        bad = ~np.isfinite(x) | (x <= a[act]) | (x >= b[act])
        x = np.where(bad, 0.5 * (a[act] + b[act]), x)
        w = (x - a[act]) / (b[act] - a[act])
        u_c = ua[act] + w * (ub[act] - ua[act])
        ok, u_new, vmax, used = _local_max(prob, u_c, 0.5 * fam.du, x, rtol_ode, deadline)
        n_shots += used
        r = np.where(ok, vmax - psi_w[act], -np.inf)
        pos = r > 0.0
        # Illinois: halve the residual of the end that stays twice in a row
        for n_i, j in enumerate(act):
            if pos[n_i]:
                a[j], ra[j], ua[j] = x[n_i], r[n_i], u_new[n_i]
                if side[j] == 1:
                    rb[j] *= 0.5
                side[j] = 1
            else:
                b[j], rb[j] = x[n_i], r[n_i]
                if ok[n_i]:
                    ub[j] = u_new[n_i]
                if side[j] == -1:
                    ra[j] *= 0.5
                side[j] = -1
        width = b[act] - a[act]
        small_r = np.isfinite(r) & (np.abs(r) < 0.01 * rtol_ode)
        done = (width < xtol) | small_r
        for n_i, j in enumerate(act):
            if done[n_i]:
                alpha_c[j] = math.degrees(x[n_i] if small_r[n_i] else 0.5 * (a[j] + b[j]))
                q0c[j] = math.exp(u_new[n_i] if ok[n_i] else ua[j])
                # bracket half-width plus the ODE error of psi mapped through dM/dalpha ~ -1
                acc[j] = math.degrees(0.5 * width[n_i] + 10.0 * rtol_ode)
                active[j] = False
    for j in np.flatnonzero(active):
        status[j], reason[j] = "failed", "failed: the mass-flow limit iteration did not converge"
    if delta < DELTA_EDGE:
        undetermined, shots = _check_edge(prob, phi_w, psi_w, status, reason, alpha_c, rtol, deadline, fam, grid)
        return LimitValues(status, reason, alpha_c, q0c, acc, n_shots + shots, undetermined, kinds)
    return LimitValues(status, reason, alpha_c, q0c, acc, n_shots, kinds=kinds)


def _check_edge(prob, phi_w, psi_w, status, reason, alpha_c, rtol, deadline, fam=None, grid=None) -> tuple[set[int], int]:
    """delta < 30 deg: is the resolved limit really the end of the fields? (status and reason in place)

    Returns the indices whose limit is not determined, and the number of shots.

    The maximum over q0 may sit at the edge of the valid fields, approached only as q0 closes
    in on the fields that reach the singular set. Fields next to that edge are looked at 0.5
    deg beyond the resolved limit, 2**-40 of a family bracket close to it; if one still
    reaches psi_w, the existence limit is not determined and the result says so instead of
    giving a number. Where the edge is the same for every phi_w (beyond the singular point
    that the edge fields pass, the usual case) one shared bisection with a stop at every angle
    looks for all phi_w at once (:func:`_edge_ladder`); elsewhere a single solve per phi_w
    does (:func:`single.solve_one`, which bisects 2**-40 of its own bracket).
    """
    from silocheck.theory.radial import single

    todo = [j for j in range(phi_w.size) if status[j] == "ok" and alpha_c[j] + 0.5 < 89.5]
    beyond = np.array([alpha_c[j] + 0.5 for j in todo])
    found: list = [None] * len(todo)
    undetermined: set[int] = set()
    shots = 0
    if fam is not None and todo:
        found, shots = _edge_ladder(prob, fam, grid, beyond, psi_w[todo], max(rtol, 1e-6) * sh.ODE_FRACTION, deadline)
    for n_j, j in enumerate(todo):
        if found[n_j] is None:
            # only whether a root exists counts here, which the walk and the search next to the
            # edge decide before Brent's method starts: the shots keep the ODE tolerance
            # ODE_FRACTION max(rtol, 1e-6), the root itself is refined only to _EDGE_ROOT_RTOL
            tol_ode = max(rtol, 1e-6) * sh.ODE_FRACTION
            one = single.solve_one(prob, math.radians(beyond[n_j]), float(psi_w[j]), _EDGE_ROOT_RTOL, deadline, tol_ode / _EDGE_ROOT_RTOL)
            shots += one.n_shots if one is not None else 0
            found[n_j] = one is not None and one.found
        if found[n_j]:
            undetermined.add(j)
            status[j] = "not_applicable"
            reason[j] = (
                f"conical radial-field limit not determined for delta = {prob.delta:g} < {DELTA_EDGE:g} deg, phi_w = "
                f"{phi_w[j]:g}: the maximum of psi(alpha; q0) lies at the edge of the fields that reach the singular set, "
                f"and fields next to that edge still reach psi_w at alpha = {beyond[n_j]:.1f} deg, beyond the resolved "
                f"{alpha_c[j]:.1f} deg [uncertain]"
            )
    return undetermined, shots


#: halvings of the family bracket at the edge (the single solve of :func:`_check_edge`
#: bisects its own bracket 40 times, or until it is narrower than 1e-12 in ln q0)
_EDGE_HALVINGS = 40
#: the single solve of :func:`_check_edge` refines its root only to this rtol (Brent's xtol
#: 1e-3 of it in ln q0): the check needs whether there is a root, not where it lies
_EDGE_ROOT_RTOL = 1e-3


def _edge_ladder(prob, fam, grid, beyond, psi_w, rtol_ode, deadline) -> tuple[list, int]:
    """Do fields next to the edge of the valid fields reach psi_w[j] at beyond[j] [deg]?

    For every angle, the edge is the highest family node that does not reach it (all nodes
    above do). Angles with the same edge node share one bisection between it and the node
    above, with one trajectory per q0 stopping at all of them: the fields below the edge
    reach the singular set before the smallest angle (at the singular point the edge fields
    pass), those above reach every angle. The answer for angle j is whether any field above
    the edge met on the way has psi(beyond[j]) >= psi_w[j], as in the single solve's
    bisection. None where that structure does not hold (a field partly through the stops, a
    node above the edge already at psi_w, no edge): the single solve answers there.
    """
    found: list = [None] * beyond.size
    shots = 0
    cols = np.searchsorted(grid, beyond)
    groups: dict = {}
    for j, k in enumerate(cols):
        if k >= grid.size:
            continue
        v = fam.valid[:, k]
        bad = np.flatnonzero(~v)
        if bad.size == 0 or bad[-1] >= v.size - 1:
            continue
        i = int(bad[-1])
        c0 = max(k - 1, 0)
        w = 0.0 if c0 == k else (beyond[j] - grid[c0]) / (grid[k] - grid[c0])
        above = fam.valid[i + 1 :, c0] & fam.valid[i + 1 :, k]
        psi_at = (1.0 - w) * fam.psi[i + 1 :, c0] + w * fam.psi[i + 1 :, k]
        if not np.all(above) or np.any(psi_at >= psi_w[j]):
            continue  # a family field above the edge reaches psi_w already: not an edge question
        groups.setdefault(i, []).append(j)
    for i, js in groups.items():
        angles = np.unique(beyond[js])
        stops = np.radians(angles)[None, :]
        tol = np.array([rtol_ode])

        def shot(u, stops=stops, tol=tol):
            return sh.shoot(prob, np.array([math.exp(u)]), stops, tol, deadline)

        lo, hi = shot(fam.u[i]), shot(fam.u[i + 1])
        shots += 2
        if lo.deadline_hit or hi.deadline_hit or not (lo.n_reached[0] == 0 and lo.status[0] != sh.BUDGET and hi.status[0] == sh.DONE):
            continue
        best = hi.y_out[0, :, 1].copy()
        a, b = float(fam.u[i]), float(fam.u[i + 1])
        ok = True
        for _ in range(_EDGE_HALVINGS):
            if b - a < 1e-12:
                break
            mid = 0.5 * (a + b)
            run = shot(mid)
            shots += 1
            if run.deadline_hit:
                ok = False
                break
            if run.status[0] == sh.DONE:
                b = mid
                best = np.maximum(best, run.y_out[0, :, 1])
            elif run.status[0] == sh.BUDGET and run.n_reached[0] == 0:
                break  # a shot crawling along the singular set at the edge: no closer look
            elif run.n_reached[0] == 0:
                a = mid
            else:
                ok = False  # the edge differs between the angles: the single solves decide
                break
        if ok:
            for j in js:
                found[j] = bool(best[int(np.searchsorted(angles, beyond[j]))] >= psi_w[j])
    return found, shots


#: design rule of thumb whose source was not verified: a wedge (plane-flow) hopper allows about
#: this much more half-angle than a cone for the same solid and wall (band 8-12 deg) [uncertain]
#: (silocheck docs/theory/exact_fields.md#plane-flow-limit)
PLANE_OFFSET = 10.0
PLANE_OFFSET_BAND = (8.0, 12.0)


def plane_limit_values(
    delta: float, phi_w: np.ndarray, rtol: float = 1e-7, deadline: float | None = None, offset: float = PLANE_OFFSET
) -> LimitValues:
    """Plane-flow limit alpha_p = alpha_c(cone) + offset, zero where tan phi_w >= sin delta [uncertain].

    See :func:`plane_flow_limit` for the reasoning.
    """
    s = math.sin(math.radians(delta))
    cone = conical_limit_values(delta, phi_w, rtol, deadline)
    status, reason = list(cone.status), list(cone.reason)
    kinds = {j: cone.kind(j) for j in range(phi_w.size) if cone.kind(j) not in ("limit", "failed")}
    alpha_p = cone.alpha_c + offset
    n_shots = cone.n_shots
    if eq.gravity_free_floor(s, 1, "wedge"):
        # 3 sin delta <= 1: the plane field itself ends where the gravity-free field reaches
        # psi_w (see gravity_free_limits); a boundary beyond the last plane field means nothing
        use = (phi_w > 0.0) & (phi_w < delta)
        a_inf = np.full(phi_w.size, np.inf)
        if np.any(use):
            psi_w = np.radians([eq.wall_psi(delta, float(v), 1) for v in phi_w[use]])
            a_inf[use], _, more, _ = gravity_free_limits(sh.Problem(delta, "wedge", 1), psi_w, rtol, deadline)
            n_shots += more
        for j, pw in enumerate(phi_w):
            if pw == 0.0:
                status[j], reason[j], kinds[j] = "not_applicable", eq.smooth_wall_reason(delta, "wedge"), "no_field"
        alpha_p = np.minimum(alpha_p, a_inf)
    for j, pw in enumerate(phi_w):
        if phi_w[j] >= delta or (pw == 0.0 and eq.gravity_free_floor(s, 1, "wedge")):
            continue  # already "failed: wall is a characteristic", or no plane field at all
        if math.tan(math.radians(pw)) >= s:
            status[j], kinds[j] = "not_applicable", "impossible"
            reason[j] = (
                f"mass flow impossible in plane flow: tan(phi_w) = {math.tan(math.radians(pw)):.4f} >= sin(delta) = "
                f"{s:.4f}, so psi_w >= 135 deg and Jenike's radial velocity vanishes at the wall (N92 (3.7.14))"
            )
        elif status[j] == "ok" and alpha_p[j] >= 90.0:
            status[j], kinds[j] = "not_applicable", "unbounded"
            reason[j] = f"alpha_c(cone) + {offset:g} deg = {alpha_p[j]:.1f} deg >= 90 deg: no plane-flow limit below 90 deg"
        elif status[j] != "ok":
            reason[j] = f"no conical limit to offset ({reason[j]})"
    return LimitValues(status, reason, alpha_p, cone.q0, cone.accuracy, n_shots, cone.undetermined, kinds)


def mass_flow_limit(
    delta: float,
    phi_w: float,
    shape: str = "conical",
    rtol: float = 1e-7,
    *,
    plane_criterion: str | None = None,
    plane_offset: float = PLANE_OFFSET,
    max_seconds: float = 20.0,
) -> MassFlowLimit:
    """The largest hopper half-angle for mass flow.

    Jenike (1964); silocheck docs/theory/exact_fields.md#conical-existence-limit (cone) and
    #plane-flow-limit (wedge).

    Cone: the radial-field existence limit alpha_c, max over q0 of psi(alpha_c; q0) = psi_w,
    reported with the closed form theta_c for comparison; for 5 sin delta <= 1 (delta <= 11.54
    deg) the other end of the range, where the gravity-free field (the top of the q0 scan)
    reaches psi_w, and no limit (status "not_applicable": no field at all) for a smooth wall. Wedge: not available by default
    (silocheck docs/theory/exact_fields.md#plane-flow-limit: the plane field exists for every alpha); with ``plane_criterion="offset"``
    the rule-of-thumb boundary of :func:`plane_flow_limit` [uncertain].

    Parameters
    ----------
    delta : float
        Effective angle of internal friction [deg], 0 < delta < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= delta.
    shape : str
        "conical" or "wedge".
    rtol : float
        Accuracy of the limit [rad] (and relative accuracy of the fields), 1e-10 .. 1e-3.
    plane_criterion : str or None
        None (default) or "offset" (wedge only, see :func:`plane_flow_limit`).
    plane_offset : float
        Offset over the cone for ``plane_criterion="offset"`` [deg].
    max_seconds : float
        Wall-clock budget [s].

    Returns
    -------
    MassFlowLimit

    >>> lim = mass_flow_limit(45.0, 20.0)
    >>> lim.status, round(lim.alpha_c, 1), round(lim.theta_c, 1)
    ('ok', 26.6, 26.5)
    """
    angle_open("delta", delta)
    wall_friction(phi_w, delta, "delta")
    if shape not in eq.SHAPES:
        raise DomainError(f"shape = {shape!r} is invalid: use one of {', '.join(eq.SHAPES)}")
    if not (math.isfinite(rtol) and 1e-10 <= rtol <= 1e-3):
        raise DomainError(f"rtol = {rtol!r} is out of range: it must lie between 1e-10 and 0.001")
    if plane_criterion not in (None, "offset"):
        raise DomainError(f"plane_criterion = {plane_criterion!r} is invalid: use None or 'offset'")
    deadline = time.perf_counter() + max_seconds
    if shape == "wedge":
        if plane_criterion is None:
            exists = "the plane field exists for every alpha: silocheck docs/theory/exact_fields.md#plane-flow-limit"
            kind = "unbounded"
            s = math.sin(math.radians(delta))
            if eq.gravity_free_floor(s, 1, "wedge"):
                if phi_w == 0.0:
                    exists, kind = eq.smooth_wall_reason(delta, "wedge"), "no_field"
                elif phi_w < delta:
                    a_inf, _, _, _ = gravity_free_limits(
                        sh.Problem(delta, "wedge", 1), np.radians([eq.wall_psi(delta, phi_w, 1)]), rtol, deadline
                    )
                    exists = (
                        f"3 sin(delta) <= 1: the plane field exists only below alpha = {a_inf[0]:.2f} deg, where the field at "
                        f"the top of the scan (q0 = {sh.Q0_CAP:g}, next to the gravity-free field) reaches psi_w; that "
                        f"existence bound is not a mass-flow criterion"
                    )
            return MassFlowLimit(
                status="not_applicable",
                reason=(
                    f"mass-flow limit for plane flow: not available from the radial field ({exists}); "
                    "plane_criterion='offset' gives the [uncertain] rule-of-thumb boundary alpha_c(cone) + 10 deg"
                ),
                delta=delta,
                phi_w=phi_w,
                shape=shape,
                criterion="none",
                tag=TAG_PLANE,
                kind=kind,
            )
        lim = plane_limit_values(delta, np.array([float(phi_w)]), rtol, deadline, plane_offset)
        lo, hi = PLANE_OFFSET_BAND
        res = _limit_result(
            lim,
            delta,
            phi_w,
            shape,
            "cone+offset",
            None,
            TAG_PLANE,
            (
                f"plane-flow limit = conical radial-field limit + {plane_offset:g} deg (rule of thumb, band "
                f"{lo:g}-{hi:g} deg) [uncertain]; read Jenike's plane-flow chart for design",
            )
            + (
                (
                    "3 sin(delta) <= 1 (delta <= 19.47 deg): capped at the last plane radial field, where the field at "
                    "the top of the scan (next to the gravity-free field) reaches psi_w",
                )
                if eq.gravity_free_floor(math.sin(math.radians(delta)), 1, "wedge")
                else ()
            ),
        )
        return replace(res, q_axis=None)  # the q0 found belongs to the cone, not to a plane field
    try:
        theta_c = mass_flow_limit_closed_form(delta, phi_w)
    except NotApplicable:
        theta_c = None
    lim = conical_limit_values(delta, np.array([float(phi_w)]), rtol, deadline)
    warn: tuple[str, ...] = ()
    tag = TAG_CONE
    if eq.gravity_free_floor(math.sin(math.radians(delta)), 1, "conical"):
        tag = TAG_PLANE
        warn = (GRAVITY_FREE_WARNING.format(cap=sh.Q0_CAP),)
    elif delta < DELTA_EDGE:
        tag = TAG_PLANE
        warn = (LOW_DELTA_WARNING,)
    return _limit_result(lim, delta, phi_w, shape, "existence", theta_c, tag, warn)


def _limit_result(lim: LimitValues, delta, phi_w, shape, criterion, theta_c, tag, warn) -> MassFlowLimit:
    if lim.status[0] != "ok":
        return MassFlowLimit(
            status=lim.status[0],
            reason=lim.reason[0],
            delta=delta,
            phi_w=phi_w,
            shape=shape,
            criterion=criterion,
            theta_c=theta_c,
            tag=tag,
            n_shots=lim.n_shots,
            warnings=warn,
            kind=lim.kind(0),
        )
    return MassFlowLimit(
        status="ok",
        reason="",
        delta=delta,
        phi_w=phi_w,
        shape=shape,
        criterion=criterion,
        alpha_c=float(lim.alpha_c[0]),
        theta_c=theta_c,
        q_axis=float(lim.q0[0]),
        accuracy=float(lim.accuracy[0]),
        tag=tag,
        n_shots=lim.n_shots,
        warnings=warn,
    )


def plane_flow_limit(
    delta: float, phi_w: float, rtol: float = 1e-7, *, offset: float = PLANE_OFFSET, max_seconds: float = 20.0
) -> MassFlowLimit:
    """Plane-flow (wedge) mass-flow limit: the conical limit plus a rule-of-thumb offset [uncertain].

    A design rule of thumb whose source was not verified [uncertain]
    (silocheck docs/theory/exact_fields.md#plane-flow-limit), and Jenike's velocity criterion at the wall,
    Nedderman (1992) eq. (3.7.14) [derived: silocheck docs/theory/exact_fields.md#velocity-criterion-at-the-wall].

    alpha_p = alpha_c + offset (default 10 deg, band 8-12 deg), where alpha_c is the conical
    radial-field existence limit for the same delta and phi_w, but never beyond the last plane
    field (3 sin delta <= 1, delta <= 19.47 deg: :func:`gravity_free_limits`); mass flow is impossible
    (status "not_applicable") where tan(phi_w) >= sin(delta), because psi_w >= 135 deg and the
    radial velocity of Jenike's coaxial field vanishes at the wall.

    Why this and not a field criterion: the plane field exists for every alpha, so existence
    gives nothing; applying the velocity criterion (psi <= 135 deg) to the whole plane field
    was tried and gives limits 30-45 deg above the cone (and none at all for delta = 40 deg up
    to tan phi_w = sin delta), far from Jenike's plane-flow charts and from the 8-12 deg of the
    design rule. The offset rule is the commonly used practice; the wall criterion is the one
    part with a derivation. Treat the result as a screening value and read Jenike's
    plane-flow chart for design.

    Parameters
    ----------
    delta : float
        Effective angle of internal friction [deg], 0 < delta < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= delta.
    rtol : float
        Accuracy of the conical limit [rad].
    offset : float
        Offset over the cone [deg], 0 <= offset <= 20 (8-12 is the quoted band).
    max_seconds : float
        Wall-clock budget [s].

    Returns
    -------
    MassFlowLimit
        criterion "cone+offset", tag "[uncertain]".

    >>> lim = plane_flow_limit(50.0, 20.0)
    >>> lim.status, round(lim.alpha_c - mass_flow_limit(50.0, 20.0).alpha_c, 6)
    ('ok', 10.0)
    """
    if not (math.isfinite(offset) and 0.0 <= offset <= 20.0):
        raise DomainError(f"offset = {offset!r} deg is out of range: it must lie between 0 and 20 deg")
    return mass_flow_limit(delta, phi_w, "wedge", rtol, plane_criterion="offset", plane_offset=offset, max_seconds=max_seconds)


def hopper_mass_flow_limit(delta: float, phi_w: float, shape: str, rtol: float = 1e-7) -> MassFlowLimit:
    """The mass-flow limit of a hopper: the conical existence limit, or the plane-flow rule for a wedge.

    Cone: :func:`mass_flow_limit` (radial-field existence, [reconstructed]); wedge:
    :func:`plane_flow_limit` (conical limit + 10 deg, [uncertain]). This is the rule every
    flow method uses, so that they agree on the regime of a hopper. For 5 sin delta <= 1
    (delta <= 11.54 deg) the existence bound of the radial field is returned as kind
    "undetermined", not as a limit: it rises with wall friction (delta = 10 deg: phi_w = 1 ->
    17.4 deg, 8 -> 77.2 deg), the opposite of a mass-flow boundary, so no regime is decided
    from it (silocheck docs/theory/exact_fields.md#small-delta).

    ``rtol`` is the accuracy of the limit [rad] (1e-10 .. 1e-3; a method passes its own, so
    that ``[run] accuracy`` reaches the limit; a coarser one is cheaper).

    >>> hopper_mass_flow_limit(45.0, 20.0, "conical").alpha_c == mass_flow_limit(45.0, 20.0).alpha_c
    True
    """
    limit = plane_flow_limit(delta, phi_w, rtol) if shape == "wedge" else mass_flow_limit(delta, phi_w, shape, rtol)
    if limit.tag == TAG_PLANE:
        limit = replace(limit, tag_reason=_tag_reason(delta, shape))
    if limit.ok and eq.gravity_free_floor(math.sin(math.radians(delta)), 1, "conical"):
        return replace(
            limit,
            status="not_applicable",
            kind="undetermined",
            alpha_c=None,
            q_axis=None,
            accuracy=None,
            warnings=(),  # the reason says it all; the existence warning would speak of an alpha_c it withdraws
            reason=(
                f"the mass-flow limit is not determined for delta = {delta:g} deg: with 5 sin(delta) <= 1 (delta <= "
                f"{SMALL_DELTA_CONE:.2f} deg) radial fields reach this wall up to alpha = {limit.alpha_c:.1f} deg, but that "
                "existence bound grows with wall friction, the opposite of a mass-flow boundary, and Jenike's charts begin "
                "at delta = 30 deg (silocheck docs/theory/exact_fields.md#small-delta) [uncertain]"
            ),
        )
    return limit


def _tag_reason(delta: float, shape: str) -> str:
    """Why a hopper's mass-flow limit is tagged [uncertain] (the reason a method flags)."""
    if shape == "wedge":
        return "wedge hopper: the plane-flow mass-flow limit is the rule 'conical limit + 10 deg' (silocheck docs/theory/exact_fields.md#plane-flow-limit)"
    if eq.gravity_free_floor(math.sin(math.radians(delta)), 1, "conical"):
        return "5 sin(delta) <= 1: the radial field gives only an existence bound (silocheck docs/theory/exact_fields.md#small-delta)"
    return (
        f"delta = {delta:g} < {DELTA_EDGE:g} deg: the conical limit lies at the edge of the valid fields "
        "(silocheck docs/theory/exact_fields.md#below-delta-30-deg)"
    )


#: delta at which 5 sin(delta) = 1 [deg]: below it no mass-flow limit is decided from the radial field
SMALL_DELTA_CONE = math.degrees(math.asin(0.2))


#: Time budget of one family of limits [s]: the single solve's 20 s, and 5 s more per phi_w.
FAMILY_SECONDS, PER_PHI_SECONDS = 20.0, 5.0


def hopper_mass_flow_limits(delta: float, phi_w: Iterable[float], shape: str, rtol: float = 1e-7) -> dict[float, MassFlowLimit]:
    """:func:`hopper_mass_flow_limit` for many phi_w of one (delta, shape), from one limit family.

    Parameters
    ----------
    delta : float
        Effective angle of internal friction [deg], 0 < delta < 90.
    phi_w : iterable of float
        Wall friction angles [deg], each 0 <= phi_w <= delta.
    shape : str
        "conical" or "wedge".
    rtol : float
        Accuracy of the limits [rad], as for :func:`hopper_mass_flow_limit`.

    Returns
    -------
    dict
        phi_w -> MassFlowLimit, as the single function gives it (n_shots is the family's).

    >>> lim = hopper_mass_flow_limits(45.0, [10.0, 20.0], "conical")
    >>> abs(lim[20.0].alpha_c - hopper_mass_flow_limit(45.0, 20.0, "conical").alpha_c) < 1e-6
    True
    """
    pw = np.array(sorted({float(v) for v in phi_w}), dtype=float)
    if pw.size == 0:
        return {}
    deadline = time.perf_counter() + FAMILY_SECONDS + PER_PHI_SECONDS * pw.size
    if shape == "wedge":
        values = plane_limit_values(delta, pw, rtol, deadline, PLANE_OFFSET)
    else:
        values = conical_limit_values(delta, pw, rtol, deadline)
    return {float(v): _one(values, j, delta, float(v), shape) for j, v in enumerate(pw)}


def _one(values: LimitValues, j: int, delta: float, phi_w: float, shape: str) -> MassFlowLimit:
    """The j-th limit of a family as :func:`hopper_mass_flow_limit` returns it (mirrors mass_flow_limit and its wrappers)."""
    kind = values.kind(j)
    piece = LimitValues(
        [values.status[j]],
        [values.reason[j]],
        values.alpha_c[j : j + 1],
        values.q0[j : j + 1],
        values.accuracy[j : j + 1],
        values.n_shots,
        {0} if kind == "undetermined" else set(),
        {} if kind in ("limit", "failed", "undetermined") else {0: kind},
    )
    s = math.sin(math.radians(delta))
    if shape == "wedge":
        lo, hi = PLANE_OFFSET_BAND
        warn: tuple[str, ...] = (
            f"plane-flow limit = conical radial-field limit + {PLANE_OFFSET:g} deg (rule of thumb, band "
            f"{lo:g}-{hi:g} deg) [uncertain]; read Jenike's plane-flow chart for design",
        )
        if eq.gravity_free_floor(s, 1, "wedge"):
            warn += (
                "3 sin(delta) <= 1 (delta <= 19.47 deg): capped at the last plane radial field, where the field at "
                "the top of the scan (next to the gravity-free field) reaches psi_w",
            )
        limit = replace(_limit_result(piece, delta, phi_w, shape, "cone+offset", None, TAG_PLANE, warn), q_axis=None)
    else:
        try:
            theta_c = mass_flow_limit_closed_form(delta, phi_w)
        except NotApplicable:
            theta_c = None
        tag, warn = TAG_CONE, ()
        if eq.gravity_free_floor(s, 1, "conical"):
            tag, warn = TAG_PLANE, (GRAVITY_FREE_WARNING.format(cap=sh.Q0_CAP),)
        elif delta < DELTA_EDGE:
            tag, warn = TAG_PLANE, (LOW_DELTA_WARNING,)
        limit = _limit_result(piece, delta, phi_w, shape, "existence", theta_c, tag, warn)
    if limit.tag == TAG_PLANE:
        limit = replace(limit, tag_reason=_tag_reason(delta, shape))
    if limit.ok and eq.gravity_free_floor(s, 1, "conical"):
        # the small-delta withdrawal of hopper_mass_flow_limit: an existence bound, not a limit
        return replace(
            limit,
            status="not_applicable",
            kind="undetermined",
            alpha_c=None,
            q_axis=None,
            accuracy=None,
            warnings=(),
            reason=(
                f"the mass-flow limit is not determined for delta = {delta:g} deg: with 5 sin(delta) <= 1 (delta <= "
                f"{SMALL_DELTA_CONE:.2f} deg) radial fields reach this wall up to alpha = {limit.alpha_c:.1f} deg, but that "
                "existence bound grows with wall friction, the opposite of a mass-flow boundary, and Jenike's charts begin "
                "at delta = 30 deg (silocheck docs/theory/exact_fields.md#small-delta) [uncertain]"
            ),
        )
    return limit
