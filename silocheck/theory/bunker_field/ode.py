"""DOP853 in plain Python floats: step-size control, dense output and terminal events.

Hairer, Norsett & Wanner (1993), *Solving Ordinary Differential Equations I*, section II.5
(the explicit Runge-Kutta pair of order 8 with error estimators of orders 5 and 3, and its
dense output of order 7) and section II.4 (step-size control and the starting step); the
coefficients are those of Dormand & Prince (1980) as published with Hairer's DOP853 code.

The bunker field integrates three equations at a time. scipy's ``solve_ivp`` does the same job
with numpy arrays of three elements, where numpy's per-call overhead dominates, and importing
it takes about 1 s (docs/performance.md#the-cli-end-to-end). :func:`dop853` takes the steps
``solve_ivp(method="DOP853")`` takes (the same starting step, error norm, controller and
event location); the step sizes differ only through the rounding of the error estimate, so
the two agree well within the tolerance. The right-hand side is called on lists of floats
and returns a sequence of floats.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from silocheck.theory.roots import brent_root

# DOP853 tableau (Hairer, Norsett & Wanner 1993, section II.5; Dormand & Prince 1980), as
# (column, coefficient) pairs of the non-zero entries. Rows 1-11 are the stages, row 12 the
# weights of the 8th-order solution (its stage is f at the new point, reused as the first
# stage of the next step), rows 13-15 the three extra stages of the dense output.
C = (
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
    1.0,
    0.1,
    0.2,
    0.7777777777777778,
)
A = (
    (),
    ((0, 0.05260015195876773),),
    ((0, 0.0197250569845379), (1, 0.0591751709536137)),
    ((0, 0.02958758547680685), (2, 0.08876275643042054)),
    ((0, 0.2413651341592667), (2, -0.8845494793282861), (3, 0.924834003261792)),
    ((0, 0.037037037037037035), (3, 0.17082860872947386), (4, 0.12546768756682242)),
    ((0, 0.037109375), (3, 0.17025221101954405), (4, 0.06021653898045596), (5, -0.017578125)),
    ((0, 0.03709200011850479), (3, 0.17038392571223998), (4, 0.10726203044637328), (5, -0.015319437748624402), (6, 0.008273789163814023)),
    (
        (0, 0.6241109587160757),
        (3, -3.3608926294469414),
        (4, -0.868219346841726),
        (5, 27.59209969944671),
        (6, 20.154067550477894),
        (7, -43.48988418106996),
    ),
    (
        (0, 0.47766253643826434),
        (3, -2.4881146199716677),
        (4, -0.590290826836843),
        (5, 21.230051448181193),
        (6, 15.279233632882423),
        (7, -33.28821096898486),
        (8, -0.020331201708508627),
    ),
    (
        (0, -0.9371424300859873),
        (3, 5.186372428844064),
        (4, 1.0914373489967295),
        (5, -8.149787010746927),
        (6, -18.52006565999696),
        (7, 22.739487099350505),
        (8, 2.4936055526796523),
        (9, -3.0467644718982196),
    ),
    (
        (0, 2.273310147516538),
        (3, -10.53449546673725),
        (4, -2.0008720582248625),
        (5, -17.9589318631188),
        (6, 27.94888452941996),
        (7, -2.8589982771350235),
        (8, -8.87285693353063),
        (9, 12.360567175794303),
        (10, 0.6433927460157636),
    ),
    (
        (0, 0.054293734116568765),
        (5, 4.450312892752409),
        (6, 1.8915178993145003),
        (7, -5.801203960010585),
        (8, 0.3111643669578199),
        (9, -0.1521609496625161),
        (10, 0.20136540080403034),
        (11, 0.04471061572777259),
    ),
    (
        (0, 0.056167502283047954),
        (6, 0.25350021021662483),
        (7, -0.2462390374708025),
        (8, -0.12419142326381637),
        (9, 0.15329179827876568),
        (10, 0.00820105229563469),
        (11, 0.007567897660545699),
        (12, -0.008298),
    ),
    (
        (0, 0.03183464816350214),
        (5, 0.028300909672366776),
        (6, 0.053541988307438566),
        (7, -0.05492374857139099),
        (10, -0.00010834732869724932),
        (11, 0.0003825710908356584),
        (12, -0.00034046500868740456),
        (13, 0.1413124436746325),
    ),
    (
        (0, -0.42889630158379194),
        (5, -4.697621415361164),
        (6, 7.683421196062599),
        (7, 4.06898981839711),
        (8, 0.3567271874552811),
        (12, -0.0013990241651590145),
        (13, 2.9475147891527724),
        (14, -9.15095847217987),
    ),
)
# error estimators of orders 3 and 5 (E3, E5: weights on the stages), and the rows of the dense output's
# coefficients F3..F6 on the 16 stages (Hairer et al. 1993, section II.5; Hairer's DOP853 code)
E3 = (
    (0, -0.18980075407240762),
    (5, 4.450312892752409),
    (6, 1.8915178993145003),
    (7, -5.801203960010585),
    (8, -0.4226823213237919),
    (9, -0.1521609496625161),
    (10, 0.20136540080403034),
    (11, 0.02265179219836082),
)
E5 = (
    (0, 0.01312004499419488),
    (5, -1.2251564463762044),
    (6, -0.4957589496572502),
    (7, 1.6643771824549864),
    (8, -0.35032884874997366),
    (9, 0.3341791187130175),
    (10, 0.08192320648511571),
    (11, -0.022355307863886294),
)
D = (
    (
        (0, -8.428938276109013),
        (5, 0.5667149535193777),
        (6, -3.0689499459498917),
        (7, 2.38466765651207),
        (8, 2.117034582445028),
        (9, -0.871391583777973),
        (10, 2.2404374302607883),
        (11, 0.6315787787694688),
        (12, -0.08899033645133331),
        (13, 18.148505520854727),
        (14, -9.194632392478356),
        (15, -4.436036387594894),
    ),
    (
        (0, 10.427508642579134),
        (5, 242.28349177525817),
        (6, 165.20045171727028),
        (7, -374.5467547226902),
        (8, -22.113666853125306),
        (9, 7.733432668472264),
        (10, -30.674084731089398),
        (11, -9.332130526430229),
        (12, 15.697238121770845),
        (13, -31.139403219565178),
        (14, -9.35292435884448),
        (15, 35.81684148639408),
    ),
    (
        (0, 19.985053242002433),
        (5, -387.0373087493518),
        (6, -189.17813819516758),
        (7, 527.8081592054236),
        (8, -11.57390253995963),
        (9, 6.8812326946963),
        (10, -1.0006050966910838),
        (11, 0.7777137798053443),
        (12, -2.778205752353508),
        (13, -60.19669523126412),
        (14, 84.32040550667716),
        (15, 11.99229113618279),
    ),
    (
        (0, -25.69393346270375),
        (5, -154.18974869023643),
        (6, -231.5293791760455),
        (7, 357.6391179106141),
        (8, 93.40532418362432),
        (9, -37.45832313645163),
        (10, 104.0996495089623),
        (11, 29.8402934266605),
        (12, -43.53345659001114),
        (13, 96.32455395918828),
        (14, -39.17726167561544),
        (15, -149.72683625798564),
    ),
)

N_STAGES = 12
#: step-size controller (Hairer et al. II.4, and solve_ivp's constants): safety factor,
#: largest shrink and growth per step, and the exponent -1/(q + 1) for the 7th-order estimator
SAFETY, MIN_FACTOR, MAX_FACTOR, ERROR_EXPONENT = 0.9, 0.2, 10.0, -1.0 / 8.0
EPS = 2.220446049250313e-16

FINISHED, EVENT, FAILED = 0, 1, -1
MESSAGES = {
    FINISHED: "reached the end of the integration interval",
    EVENT: "a terminal event occurred",
    FAILED: "the required step size is less than the spacing between numbers",
}


class DenseSolution:
    """The piecewise dense output of an integration: ``sol(t)`` for a float or an array of t.

    Each accepted step contributes the 7th-order interpolant of Hairer et al. (1993), section
    II.5 (Dense output), in the form y_old + x(F0 + (1-x)(F1 + x(F2 + ...))), x = (t - t_old)/h.
    A t outside the integrated range uses the first or last step's interpolant. A float t
    gives an array of shape (n,), an array of m values one of shape (n, m), as solve_ivp's
    ``sol``.
    """

    def __init__(self, t_old: list, h: list, y_old: list, F: list, t_end: float):
        self._t_old, self._h, self._y_old, self._F = t_old, h, y_old, F
        self.t_min, self.t_max = min(t_old[0], t_end), max(t_old[0], t_end)
        self._ascending = t_end >= t_old[0]
        self._arrays = None

    def _segment(self, t: float) -> int:
        n = len(self._t_old)
        lo, hi = 0, n  # first step whose start lies beyond t (in the direction of integration)
        t_old, up = self._t_old, self._ascending
        while lo < hi:
            mid = (lo + hi) // 2
            if (t_old[mid] < t) if up else (t_old[mid] > t):
                lo = mid + 1
            else:
                hi = mid
        return min(max(lo - 1, 0), n - 1)

    def __call__(self, t):
        if np.ndim(t) == 0:
            i = self._segment(float(t))
            return np.array(_interpolate(self._F[i], self._y_old[i], (float(t) - self._t_old[i]) / self._h[i]))
        t = np.asarray(t, dtype=float)
        if self._arrays is None:
            self._arrays = (np.array(self._t_old), np.array(self._h), np.array(self._y_old), np.array(self._F))
        t_old, h, y_old, F = self._arrays
        if self._ascending:
            idx = np.searchsorted(t_old, t, side="left")
        else:
            idx = t_old.size - np.searchsorted(t_old[::-1], t, side="right")
        idx = np.clip(idx - 1, 0, t_old.size - 1)
        x = ((t - t_old[idx]) / h[idx])[:, None]
        y = np.zeros((t.size, y_old.shape[1]))
        for i in range(F.shape[1] - 1, -1, -1):
            y += F[idx, i, :]
            y *= x if (F.shape[1] - 1 - i) % 2 == 0 else 1.0 - x
        y += y_old[idx]
        return y.T


def _interpolate(F, y_old, x):
    out = []
    last = len(F) - 1
    for m, y0 in enumerate(y_old):
        v = 0.0
        for i in range(last, -1, -1):
            v = (v + F[i][m]) * (x if (last - i) % 2 == 0 else 1.0 - x)
        out.append(y0 + v)
    return out


@dataclass
class OdeRun:
    """Outcome of :func:`dop853`, with the fields of solve_ivp's result that silocheck reads."""

    t: np.ndarray  #: the accepted step ends (or the t_eval points reached), shape (m,)
    y: np.ndarray  #: the solution there, shape (n, m)
    status: int  #: 0 reached the end, 1 a terminal event, -1 a step failed
    sol: DenseSolution | None  #: dense output (with ``dense_output=True``)
    t_events: list = field(default_factory=list)  #: per event, the array of its roots
    y_events: list = field(default_factory=list)  #: per event, the solution at each root, shape (k, n)
    nfev: int = 0
    n_steps: int = 0
    n_rejected: int = 0

    @property
    def success(self) -> bool:
        return self.status >= 0

    @property
    def message(self) -> str:
        return MESSAGES[self.status]


def _norm(v) -> float:
    """RMS norm, as solve_ivp's (Hairer et al. II.4, Eq. (4.11))."""
    return math.sqrt(sum(x * x for x in v) / len(v))


def _initial_step(fun, t0, y0, f0, t_bound, direction, rtol, atol) -> float:
    """Starting step of Hairer et al. (1993), section II.4 (Starting step size), for order 7 error."""
    length = abs(t_bound - t0)
    if length == 0.0:
        return 0.0
    scale = [a + abs(y) * rtol for y, a in zip(y0, atol)]
    d0 = _norm([y / sc for y, sc in zip(y0, scale)])
    d1 = _norm([f / sc for f, sc in zip(f0, scale)])
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, length)
    y1 = [y + h0 * direction * f for y, f in zip(y0, f0)]
    f1 = fun(t0 + h0 * direction, y1)
    d2 = _norm([(b - a) / sc for a, b, sc in zip(f0, f1, scale)]) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, length)


def _stage(K, row, y, h):
    """y + h * sum_j a_j K_j over the non-zero entries of one tableau row."""
    out = []
    for m, ym in enumerate(y):
        acc = 0.0
        for j, a in row:
            acc += a * K[j][m]
        out.append(ym + h * acc)
    return out


def _dense_coefficients(fun, K, t_old, y_old, y_new, f_new, h):
    """F0..F6 of the step's interpolant: the three extra stages, then Hairer's D-matrix."""
    for s in (13, 14, 15):
        K[s] = tuple(fun(t_old + C[s] * h, _stage(K, A[s], y_old, h)))
    n = len(y_old)
    dy = [y_new[m] - y_old[m] for m in range(n)]
    f_old = K[0]
    F = [dy, [h * f_old[m] - dy[m] for m in range(n)], [2.0 * dy[m] - h * (f_new[m] + f_old[m]) for m in range(n)]]
    for row in D:
        F.append([h * sum(d * K[j][m] for j, d in row) for m in range(n)])
    return F


def dop853(
    fun: Callable[..., Sequence[float]],
    t_span: tuple[float, float],
    y0: Sequence[float],
    *,
    rtol: float,
    atol: float | Sequence[float],
    args: tuple = (),
    events: Callable | Sequence[Callable] | None = None,
    dense_output: bool = False,
    t_eval: Sequence[float] | None = None,
) -> OdeRun:
    """Integrate y' = fun(t, y, *args) from t_span[0] to t_span[1] with DOP853.

    Hairer, Norsett & Wanner (1993), sections II.4-II.5. A step is accepted when the error
    norm of Hairer's two-estimator formula (orders 5 and 3, scaled by atol + rtol max(|y|,
    |y_new|)) is below 1; the next step is h (0.9 err^(-1/8)) limited to 0.2..10 (no growth
    right after a rejection). The step fails (status -1) when it would fall below ten
    spacings of floating-point numbers at t.

    Events are functions g(t, y, *args) with optional attributes ``terminal`` and
    ``direction`` (as solve_ivp's). A sign change of g over an accepted step is located by
    Brent's method on the step's dense output to 4 eps; a terminal one ends the integration
    there (status 1), with the last point of ``t``/``y`` on the event.

    Parameters
    ----------
    fun : callable
        fun(t, y, *args) -> sequence of n floats, y a list of n floats.
    t_span : (float, float)
        Start and end; the end may lie below the start.
    y0 : sequence of float
        Initial state.
    rtol : float
        Relative tolerance, >= 100 eps.
    atol : float or sequence of float
        Absolute tolerance (one per component, or one for all).
    args : tuple
        Extra arguments of fun and of the events.
    events : callable or sequence of callables, optional
    dense_output : bool
        Keep the interpolant of every step (``sol``).
    t_eval : sequence of float, optional
        Report the solution at these t (sorted in the direction of integration) instead of
        at the step ends.

    Returns
    -------
    OdeRun

    >>> run = dop853(lambda t, y: [-y[0]], (0.0, 1.0), [1.0], rtol=1e-10, atol=1e-12)
    >>> run.status, bool(abs(run.y[0, -1] - math.exp(-1.0)) < 1e-10)
    (0, True)
    """
    t0, t_bound = float(t_span[0]), float(t_span[1])
    if not rtol >= 100 * EPS:
        raise ValueError(f"rtol = {rtol!r} is below 100 eps")
    y = [float(v) for v in y0]
    n = len(y)
    atol_v = [float(a) for a in atol] if isinstance(atol, (list, tuple, np.ndarray)) else [float(atol)] * n
    if len(atol_v) != n:
        raise ValueError(f"atol has {len(atol_v)} entries for {n} equations")
    direction = 1.0 if t_bound >= t0 else -1.0
    f = (lambda t, y: fun(t, y, *args)) if args else fun
    evs = [] if events is None else ([events] if callable(events) else list(events))
    ev_funs = [(lambda t, y, e=e: e(t, y, *args)) for e in evs]
    terminal = [bool(getattr(e, "terminal", False)) for e in evs]
    ev_dir = [float(getattr(e, "direction", 0.0)) for e in evs]
    t_events: list[list[float]] = [[] for _ in evs]
    y_events: list[list] = [[] for _ in evs]
    te = None if t_eval is None else np.asarray(t_eval, dtype=float)
    i_eval = 0

    nfev = 1
    fy = tuple(f(t0, y))
    t = t0
    h_abs = _initial_step(f, t0, y, fy, t_bound, direction, rtol, atol_v)
    nfev += 1
    ts, ys = ([t0], [list(y)]) if te is None else ([], [])
    dense: tuple[list, list, list, list] = ([], [], [], [])
    g = [e(t0, y) for e in ev_funs]
    K: list = [None] * 16
    status = None
    n_acc = n_rej = 0
    if t0 == t_bound:
        status = FINISHED
    while status is None:
        min_step = 10.0 * abs(math.nextafter(t, direction * math.inf) - t)
        h_abs = max(h_abs, min_step)
        rejected = False
        while True:
            if h_abs < min_step:
                status = FAILED
                break
            t_new = t + h_abs * direction
            if direction * (t_new - t_bound) > 0.0:
                t_new = t_bound
            h = t_new - t
            h_abs = abs(h)
            K[0] = fy
            try:
                for s in range(1, N_STAGES):
                    K[s] = tuple(f(t + C[s] * h, _stage(K, A[s], y, h)))
                y_new = _stage(K, A[N_STAGES], y, h)
                f_new = tuple(f(t + h, y_new))
                K[N_STAGES] = f_new
                err5 = err3 = 0.0
                for m in range(n):
                    sc = atol_v[m] + max(abs(y[m]), abs(y_new[m])) * rtol
                    e5 = sum(c * K[j][m] for j, c in E5) / sc
                    e3 = sum(c * K[j][m] for j, c in E3) / sc
                    err5 += e5 * e5
                    err3 += e3 * e3
                if err5 == 0.0 and err3 == 0.0:
                    err = 0.0
                else:
                    err = h_abs * err5 / math.sqrt((err5 + 0.01 * err3) * n)
            except (ZeroDivisionError, OverflowError):  # a trial stage left the domain: as inf, reject
                err = math.nan
            nfev += N_STAGES
            if err < 1.0:
                factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**ERROR_EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= max(MIN_FACTOR, SAFETY * err**ERROR_EXPONENT) if err == err else MIN_FACTOR
            rejected = True
            n_rej += 1
        if status == FAILED:
            break
        n_acc += 1
        t_old, y_old = t, y
        F = None
        if dense_output:
            F = _dense_coefficients(f, K, t_old, y_old, y_new, f_new, h)
            nfev += 3
        t, y, fy = t_new, y_new, f_new
        if t == t_bound or direction * (t - t_bound) >= 0.0:
            status = FINISHED
        if ev_funs:
            g_new = [e(t, y) for e in ev_funs]
            active = []
            for k, (ga, gb) in enumerate(zip(g, g_new)):
                up, down = ga <= 0.0 <= gb, ga >= 0.0 >= gb
                if (up and ev_dir[k] > 0) or (down and ev_dir[k] < 0) or ((up or down) and ev_dir[k] == 0):
                    active.append(k)
            if active:
                if F is None:
                    F = _dense_coefficients(f, K, t_old, y_old, y_new, f_new, h)
                    nfev += 3
                roots = []
                for k in active:

                    def on_step(tt, k=k, F=F, y_old=y_old, t_old=t_old, h=h):
                        return ev_funs[k](tt, _interpolate(F, y_old, (tt - t_old) / h))

                    root = brent_root(on_step, t_old, t, xtol=4 * EPS, rtol=4 * EPS)
                    roots.append((root, k))
                roots.sort(key=lambda rk: direction * rk[0])
                stop = next((i for i, (_, k) in enumerate(roots) if terminal[k]), None)
                if stop is not None:
                    roots = roots[: stop + 1]
                for root, k in roots:
                    t_events[k].append(root)
                    y_events[k].append(_interpolate(F, y_old, (root - t_old) / h))
                if stop is not None:
                    status = EVENT
                    t = roots[stop][0]
                    y = _interpolate(F, y_old, (t - t_old) / h)
            g = g_new
        if te is None:
            ts.append(t)
            ys.append(list(y))
        else:
            stop_at = i_eval
            while stop_at < te.size and direction * (te[stop_at] - t) <= 0.0:
                stop_at += 1
            if stop_at > i_eval:
                Fe = F if F is not None else _dense_coefficients(f, K, t_old, y_old, y_new, f_new, h)
                if F is None:
                    nfev += 3
                F = Fe
                for tt in te[i_eval:stop_at]:
                    ts.append(float(tt))
                    ys.append(_interpolate(Fe, y_old, (float(tt) - t_old) / h))
                i_eval = stop_at
        if dense_output:
            dense[0].append(t_old)
            dense[1].append(h)
            dense[2].append(y_old)
            dense[3].append(F)
    sol = None
    if dense_output:
        if dense[0]:
            sol = DenseSolution(*dense, t_end=t)
        else:  # no step taken: the constant solution
            sol = DenseSolution([t0], [1.0], [list(y)], [[[0.0] * n for _ in range(7)]], t_end=t0)
    return OdeRun(
        t=np.array(ts, dtype=float),
        y=np.array(ys, dtype=float).reshape(len(ys), n).T,
        status=status,
        sol=sol,
        t_events=[np.array(v, dtype=float) for v in t_events],
        y_events=[np.array(v, dtype=float).reshape(len(v), n) for v in y_events],
        nfev=nfev,
        n_steps=n_acc,
        n_rejected=n_rej,
    )
