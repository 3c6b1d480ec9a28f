"""One radial field, fast: a scalar walk down from the large-q0 end, then Brent.

The shooting of silocheck docs/theory/exact_fields.md#shooting-on-q0, with the 160-point scan
replaced by an adaptive walk.

For a single (phi_w, alpha) a family of trajectories costs more than it saves: numpy's
per-call overhead on tiny arrays dominates. Here every shot is one trajectory integrated in
plain Python floats (:func:`scalar.integrate_one`, about 0.3-0.6 ms each) and the number of
shots is kept small:

1. walk down in u = ln q0 from the top of the scan range (silocheck
   docs/theory/exact_fields.md#shooting-on-q0, item 2: the first sign change met from the large-q0
   end is the main branch). Steps grow geometrically and jump to just beyond the secant
   prediction of the root, so a bracket is usually found in 3-5 shots;
2. if g = psi(alpha) - psi_w stops approaching zero before it changes sign, the walk has passed
   a hump of psi(alpha; q0) (near the conical mass-flow limit the two roots sit on either
   side of it): the hump is maximised and, if it rises above psi_w, [u_max, the point above]
   brackets the main-branch root (never the smaller-q0 one);
3. Brent's method (:func:`silocheck.theory.roots.brent_root`) refines the root in the bracket.

Anything unexpected (a trajectory that stops early inside the walk, a budget hit) is reported
as ``None`` so that the caller falls back to the family solver, which is slower but handles
every case.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from silocheck.theory.radial import equations as eq
from silocheck.theory.radial import shooting as sh
from silocheck.theory.radial.dopri import BUDGET, DONE
from silocheck.theory.radial.scalar import integrate_one
from silocheck.theory.roots import brent_minimize, brent_root

_STEP0, _STEP_MAX, _STEP_MIN = 0.3, 1.0, 0.02
_BIG = 10.0  # |g| used for a trajectory that stopped early, so that Brent stays finite [rad]
#: bisections towards the edge of the valid fields (a scalar shot is cheap, so the single solve
#: looks 2**-40 of the bracket close; the chart gives up after sh.EDGE_BISECTIONS)
EDGE_BISECTIONS_ONE = 40


@dataclass
class OneRoot:
    """Outcome of :func:`solve_one`: a root, or no root with the scan summary."""

    found: bool
    q0: float = 0.0
    q_w: float = 0.0  #: at the ODE tolerance
    psi_end: float = 0.0  #: [rad]
    dg_du: float = math.nan
    dq_du: float = math.nan
    n_shots: int = 0
    g_range: tuple[float, float] = (math.nan, math.nan)  #: min/max of psi(alpha) seen [rad]
    hit_singular: bool = False
    ode_tol: float = 0.0  #: ODE tolerance of the shots


class _Shooter:
    """Scalar shots for one problem, cached by u."""

    def __init__(self, prob: sh.Problem, alpha: float, psi_w: float, rtol_ode: float, deadline: float | None):
        self.prob, self.psi_w, self.rtol, self.deadline = prob, psi_w, rtol_ode, deadline
        self.rhs, self.leave, self.fold = sh.scalar_model(prob)
        self.x_alpha = math.log(alpha)
        self.cache: dict[float, tuple[float, float, int]] = {}
        self.n = 0
        self.psi_seen: list[float] = []
        self.budget = False
        self.crawl = False

    def start(self, q0: float) -> tuple[float, float, float]:
        psi1 = float(eq.axis_slope(q0, self.prob.s, self.prob.kappa, self.prob.shape))
        th0 = min(self.prob.theta0, sh._SERIES_PSI / max(abs(psi1), 1e-300))
        return math.log(th0), q0, eq.axis_psi(self.prob.kappa) + psi1 * th0

    def __call__(self, u: float) -> tuple[float, float, int]:
        """(g, q_w, status) at u = ln q0; g = kappa*inf when the shot stopped early."""
        if u in self.cache:
            return self.cache[u]
        x0, q0, p0 = self.start(math.exp(u))
        run = integrate_one(
            self.rhs,
            self.leave,
            x0,
            q0,
            p0,
            [self.x_alpha],
            self.rtol,
            sh._ATOL_Q,
            max_steps=sh.SHOT_STEPS,
            deadline=self.deadline,
            fold=self.fold,
        )
        self.n += 1
        if run.status == DONE:
            q, psi = run.y_out[0][:2]
            self.psi_seen.append(psi)
            val = (psi - self.psi_w, q, DONE)
        elif run.status == BUDGET:
            self.budget |= run.deadline_hit  # out of time: the caller reports "failed"
            self.crawl = True  # a step-budget row: unknown, not "psi too large"
            val = (math.nan, math.nan, BUDGET)
        else:
            val = (self.prob.kappa * math.inf, math.nan, int(run.status))
        self.cache[u] = val
        return val


def solve_one(
    prob: sh.Problem, alpha: float, psi_w: float, rtol: float, deadline: float | None, ode_fraction: float = sh.ODE_FRACTION
) -> OneRoot | None:
    """Main-branch root of psi(alpha; q0) = psi_w (angles in radians), or None to fall back.

    Shots run at the ODE tolerance ``ode_fraction * rtol``.
    """
    shoot = _Shooter(prob, alpha, psi_w, ode_fraction * rtol, deadline)
    lo, hi = prob.q0_range()
    u_bot, u_top = math.log(lo), math.log(hi)
    g_top, _, st = shoot(u_top)
    if st != DONE:
        return None
    sigma = 1.0 if g_top > 0.0 else -1.0

    def gt(u: float) -> float:  # -sigma*g: negative at the top, rising to a sign change
        g = shoot(u)[0]
        return -sigma * g

    pts = [(u_top, -sigma * g_top)]
    step = _STEP0
    bracket = None
    hump_done = False  # the current hump was maximised and stays below psi_w
    while pts[-1][0] > u_bot:
        u_l, v_l = pts[-1]
        u_n = u_l - step
        if len(pts) >= 2 and math.isfinite(pts[-2][1]):
            u_p, v_p = pts[-2]
            slope = (v_l - v_p) / (u_l - u_p)
            if slope < 0.0:
                u_star = u_l - v_l / slope
                u_n = max(u_star - 0.05 * (u_l - u_star) - _STEP_MIN, u_l - 3.0 * step)
                u_n = min(u_n, u_l - _STEP_MIN)
        u_n = max(u_n, u_bot)
        v_n = gt(u_n)
        if shoot.budget:
            return None
        if math.isnan(v_n):
            break  # a row that exhausts its steps: the scan ends here (tiny q0 crawling along the singular set)
        if v_n >= 0.0:
            bracket = (u_n, u_l)
            break
        if v_n > v_l:
            hump_done = False
        elif not hump_done:
            # passed a hump without a sign change: maximise it between u_n and the point above u_l
            u_up = pts[-2][0] if len(pts) >= 2 else u_l
            res = brent_minimize(lambda u: -gt(u) if math.isfinite(gt(u)) else _BIG, u_n, u_up, xatol=1e-4)
            if shoot.budget:
                return None
            if -res.fun > 0.0:
                bracket = (float(res.x), u_up if gt(u_up) < 0.0 else u_l)
                if gt(bracket[1]) >= 0.0:
                    return None
                break
            hump_done = True
        pts.append((u_n, v_n))
        step = min(step * 1.6, _STEP_MAX)
    if bracket is None:
        g_seen = (min(shoot.psi_seen), max(shoot.psi_seen)) if shoot.psi_seen else (math.nan, math.nan)
        return OneRoot(found=False, n_shots=shoot.n, g_range=g_seen, hit_singular=any(v[2] != DONE for v in shoot.cache.values()))
    a, b = bracket
    if not math.isfinite(gt(a)):
        # the lower end stopped early (singular set): bisect until it is a real field
        for _ in range(EDGE_BISECTIONS_ONE):
            mid = 0.5 * (a + b)
            v = gt(mid)
            if shoot.budget:
                return None
            if math.isnan(v):  # a crawling shot at the edge of the valid fields: no root here
                break
            if math.isfinite(v) and v < 0.0:
                b = mid
            elif math.isfinite(v):
                a = mid
                break
            else:
                a = mid
            if b - a < 1e-12:
                break
        if not math.isfinite(gt(a)):
            g_seen = (min(shoot.psi_seen), max(shoot.psi_seen)) if shoot.psi_seen else (math.nan, math.nan)
            return OneRoot(found=False, n_shots=shoot.n, g_range=g_seen, hit_singular=True)

    def fun(u: float) -> float:
        v = gt(u)
        return v if math.isfinite(v) else _BIG

    # both ends are now real fields, so g is continuous on [a, b] and Brent finds a true root;
    # near the singular set g can be so steep that xtol must shrink before |g| is small
    xtol = max(1e-3 * rtol, 1e-14)
    for _ in range(4):
        u_root = brent_root(fun, a, b, xtol=xtol, rtol=1e-15, maxiter=200)
        if shoot.budget:
            return None
        g, q_w, st = shoot(u_root)
        if st != DONE:
            return None
        if abs(g) <= 0.2 * rtol:
            break
        # keep the sub-bracket of the evaluated points around u_root and tighten
        valid = [(u, shoot.cache[u][0]) for u in shoot.cache if shoot.cache[u][2] == DONE and a <= u <= b]
        pos = [u for u, v in valid if -sigma * v > 0.0]
        neg = [u for u, v in valid if -sigma * v < 0.0]
        if not pos or not neg:
            break
        a, b = max(pos), min(neg)
        xtol = max(xtol * 1e-3, 4.0 * math.ulp(abs(u_root)))
    # slopes for the accuracy estimate, from the two closest evaluated neighbours
    near = sorted((abs(u - u_root), u) for u in shoot.cache if u != u_root and shoot.cache[u][2] == DONE)
    dg = dq = math.nan
    if near:
        u2 = near[0][1]
        g2, q2, _ = shoot.cache[u2]
        dg, dq = (g2 - g) / (u2 - u_root), (q2 - q_w) / (u2 - u_root)
    return OneRoot(True, math.exp(u_root), q_w, g + psi_w, dg, dq, shoot.n, ode_tol=ode_fraction * rtol)


def time_left(deadline: float | None) -> bool:
    """True while the wall-clock budget lasts."""
    return deadline is None or time.perf_counter() < deadline
