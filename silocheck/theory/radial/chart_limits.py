"""The conical mass-flow limits of a whole chart, started from the chart's own trajectory family.

silocheck docs/theory/exact_fields.md#conical-existence-limit: the limit alpha_c of a wall
solves M(alpha_c) = psi_w, where M(alpha) = max over q0 of psi(alpha; q0). The field equations
contain neither phi_w nor alpha, so M is one curve that serves every phi_w of a chart, and the
chart's family over q0 (:func:`shooting.build_family`, with output points at every alpha of
the chart, and at whole degrees beyond its last alpha up to the largest limit) already samples
it: its maximum per column gives M and the maximising ln q0 at every angle
(:func:`shooting.family_maximum`). Each limit is bracketed between two columns and started by
linear interpolation there; then all limits are polished together, each iteration one
vectorised batch of shots for every wall:

- where the maximum is interior, Newton's method on (alpha, ln q0) at once, as the single-limit
  path of :func:`limits.conical_limit_values` does for one wall: a quadratic through shots at
  ln q0 - h, ln q0, ln q0 + h gives the maximiser and M, the envelope theorem gives dM/dalpha
  from the field equations at the stop;
- where psi(alpha; q0) still rises as q0 falls through the bottom of the scan (small alpha,
  large phi_w), M is the q0 -> 0 field: Newton's method on alpha along that one trajectory,
  which serves every such wall;
- where the maximiser changes between the two within a bracket, both, and the larger alpha.

Started within about 1e-4 rad, it needs 2-4 batches, against one 48-row family over up to 94
angles and 3-4 rounds of 7 shots per wall in the family search it replaces. Limits below the
chart's first angle are bracketed on the small angles of the family search (0.1-0.75 deg, a
small family of their own); a wall whose M lies clearly below psi_w at 0.1 deg is
"impossible", as there.

Only the clean case is handled here: delta >= DELTA_MIN = 28 deg (the maximum over q0 does
not sit at the edge of the valid fields, and the limit lies 0-1.2 deg above the closed form
theta_c for delta >= 30 deg, up to 2 deg for 28-30 deg), brackets at most 2 deg wide, and a
result inside the window theta_c - 0.5 .. theta_c + 2.5 deg. Every other wall is returned for
:func:`limits.conical_limit_values` to answer, so the results are those of that function to
its accuracy. Below 30 deg every limit found here gets the check of that function that the
limit really is the end of the fields (:func:`limits._check_edge`), on the chart's family.
"""

from __future__ import annotations

import math
import time

import numpy as np

from silocheck.errors import NotApplicable
from silocheck.theory.radial import equations as eq
from silocheck.theory.radial import shooting as sh
from silocheck.theory.radial.limits import _CONE_GRID, DELTA_EDGE, LimitValues, _check_edge, _limit_family, mass_flow_limit_closed_form

#: the limit lies this far around the closed form theta_c for delta >= 30 deg [deg] (the window
#: of the single-limit path: the result must fall inside it, else the family search answers)
WINDOW = (-0.5, 2.5)
#: largest spacing of the two family columns that bracket a limit [deg]
MAX_GAP = 2.0
#: the small angles of the family search's grid [deg] (limits.conical_limit_values): a wall
#: whose limit lies below the chart's first angle is bracketed there, and one below the first
#: of them (0.1 deg) is "impossible", as there
SMALL_ALPHAS = _CONE_GRID[_CONE_GRID < 1.0]
#: M(0.1 deg) must lie this far below psi_w for "impossible" to be decided here [rad]
IMPOSSIBLE_MARGIN = 1e-5
#: the first Newton steps run at this looser ODE tolerance (as the single-limit path)
LOOSE_TOL = 1e-6
MAX_ITER = 12
#: smallest delta tried here [deg]. For 28 <= delta < 30 deg the maximum over q0 is interior
#: for every wall of a chart up to phi_w = delta - 1 (delta = 28, 28.5, 29, 29.5), so each
#: limit is found here and only the check of the edge of the valid fields below 30 deg
#: (:func:`limits._check_edge`, on the chart's family) is added; at delta = 27 - 27.5 deg the
#: walls with phi_w >= 21-26 deg already sit at that edge and would go to the family search
DELTA_MIN = 28.0


def applies(prob: sh.Problem) -> bool:
    """Whether the chart limits of this problem are tried here (passive cone, delta >= DELTA_MIN).

    Further below 30 deg the maximum over q0 of most walls sits at the edge of the valid
    fields, where M depends on the family's nodes: those walls would all be handed on to the
    family search, which then builds its own family anyway, so trying here first only costs.
    """
    return prob.kappa == 1 and prob.shape == "conical" and prob.delta >= DELTA_MIN and not eq.gravity_free_floor(prob.s, 1, "conical")


def _theta_c(delta: float, phi_w: float) -> float | None:
    try:
        return mass_flow_limit_closed_form(delta, phi_w)
    except NotApplicable:
        return None


def extra_alphas(prob: sh.Problem, phi_w: np.ndarray, alpha_deg: np.ndarray) -> np.ndarray:
    """Family angles [deg] to add beyond the chart's largest alpha so that every limit is bracketed.

    Only angles beyond the chart's are added: a trajectory up to the chart's last angle is the
    same with or without later stops.
    """
    tc = [t for t in (_theta_c(prob.delta, float(v)) for v in phi_w if v < prob.delta) if t is not None and t > 0.0]
    if not tc:
        return np.empty(0)
    top = min(89.0, math.ceil(max(tc) + WINDOW[1] + 1.0))
    return np.arange(math.floor(float(np.max(alpha_deg))) + 1.0, top + 0.5, 1.0)


def conical_chart_limits(
    prob: sh.Problem, phi_w: np.ndarray, fam: sh.Family, rtol: float, deadline: float | None
) -> tuple[LimitValues, np.ndarray, tuple | None]:
    """Conical limits of every phi_w [deg] from the chart family ``fam``.

    Returns the limits, the indices of phi_w left for :func:`limits.conical_limit_values`
    (their entries in the limits are placeholders), and for delta < 30 deg the family search's
    own family (its ``family`` argument), which was built here, else None.
    """
    k_all = phi_w.size
    status, reason = ["ok"] * k_all, [""] * k_all
    alpha_c, q0c, acc = np.zeros(k_all), np.ones(k_all), np.zeros(k_all)
    kinds: dict[int, str] = {}
    rest: list[int] = []
    psi_w = np.radians([eq.wall_psi(prob.delta, float(v), 1) for v in phi_w])
    n_shots = 0
    if fam.budget_hit:
        return LimitValues(status, reason, alpha_c, q0c, acc, 0), np.arange(k_all), None
    tcs = [None if phi_w[j] >= prob.delta else _theta_c(prob.delta, float(phi_w[j])) for j in range(k_all)]
    columns = [_columns(fam)]
    if any(t is None or t + WINDOW[0] < float(np.degrees(fam.alphas[0])) + MAX_GAP for t in tcs):
        # limits below or near the chart's first angle: the family search's small angles too
        small = SMALL_ALPHAS[SMALL_ALPHAS < np.degrees(fam.alphas[0]) - 1e-9]
        if small.size:
            mini = sh.build_family(prob, np.radians(small), 48, sh.ODE_FRACTION * rtol, deadline)
            n_shots += mini.n_rows
            if mini.budget_hit:
                return LimitValues(status, reason, alpha_c, q0c, acc, n_shots), np.arange(k_all), None
            columns.insert(0, _columns(mini))
    grid, found, u_m, big_m, interior, bottom = (np.concatenate(v) for v in zip(*columns))
    newton: list[tuple[int, float, float, float]] = []  # (index, theta_c, alpha0 [rad], u0)
    edge: list[tuple[int, float, float]] = []  # (index, theta_c, alpha0 [rad]) of limits on the q0 -> 0 field
    both: list[int] = []  # walls whose maximiser changes branch inside the bracket
    for j in range(k_all):
        if phi_w[j] >= prob.delta:
            status[j], reason[j] = "failed", f"failed: wall is a characteristic (phi_w = delta = {prob.delta:g} deg)"
            continue
        tc = tcs[j]
        below = ~found | (big_m < psi_w[j])
        k = int(np.argmax(below)) if np.any(below) else -1
        if k == 0 and abs(grid[0] - SMALL_ALPHAS[0]) < 1e-9 and found[0] and big_m[0] < psi_w[j] - IMPOSSIBLE_MARGIN:
            status[j], kinds[j] = "not_applicable", "impossible"
            reason[j] = f"alpha_c < {SMALL_ALPHAS[0]:g} deg for delta = {prob.delta:g}, phi_w = {phi_w[j]:g}: mass flow is impossible"
            continue
        if tc is None or k < 1 or grid[k] - grid[k - 1] > MAX_GAP or not (tc + WINDOW[0] <= grid[k] and grid[k - 1] <= tc + WINDOW[1]):
            rest.append(j)
            continue
        w = (big_m[k - 1] - psi_w[j]) / (big_m[k - 1] - big_m[k])
        a0 = math.radians(grid[k - 1] + w * (grid[k] - grid[k - 1]))
        if interior[k - 1] and interior[k]:
            newton.append((j, tc, a0, float(u_m[k - 1] + w * (u_m[k] - u_m[k - 1]))))
        elif bottom[k - 1] and bottom[k]:
            edge.append((j, tc, a0))
        elif (bottom[k - 1] or bottom[k]) and (interior[k - 1] or interior[k]):
            # the maximiser leaves the end of the scan between the two columns: M is the larger
            # of the two branches, so alpha_c is the larger of their crossings
            edge.append((j, tc, a0))
            newton.append((j, tc, a0, float(u_m[k] if interior[k] else u_m[k - 1])))
            both.append(j)
        else:
            rest.append(j)
    both_edge = {}
    if edge:
        shots, left = _small_q0(prob, edge, psi_w, fam.u[0], rtol, deadline, alpha_c, q0c, acc)
        n_shots += shots
        rest += [j for j in left if j not in both]
        for j in both:
            both_edge[j] = None if j in left else (alpha_c[j], q0c[j], acc[j])
    if newton:
        shots, left = _newton(prob, newton, psi_w, fam.du, rtol, deadline, alpha_c, q0c, acc)
        n_shots += shots
        rest += [j for j in left if j not in both]
        for j in both:  # both branches must have converged
            if j in left or both_edge[j] is None:
                rest.append(j)
            elif both_edge[j][0] > alpha_c[j]:
                alpha_c[j], q0c[j], acc[j] = both_edge[j]
    undetermined: set[int] = set()
    search = None
    if prob.delta < DELTA_EDGE:
        search = _below_edge(prob, phi_w, psi_w, rtol, deadline, status, reason, alpha_c, kinds, rest, undetermined)
        if search is None:
            return LimitValues(status, reason, alpha_c, q0c, acc, n_shots), np.arange(k_all), None
        n_shots += search[1].n_rows + search[-1]
        search = search[:-1]
    return LimitValues(status, reason, alpha_c, q0c, acc, n_shots, undetermined, kinds), np.array(sorted(rest), dtype=int), search


def _below_edge(prob, phi_w, psi_w, rtol, deadline, status, reason, alpha_c, kinds, rest, undetermined):
    """delta < 30 deg: keep only the limits the family search would find in the same place (in place).

    Next to the edge of the valid fields M depends on the family's nodes, so the first grid
    interval where M falls below psi_w is taken from the family search's own family
    (:func:`limits._limit_family`, the same family it builds): a limit found here stands only
    where it lies in that interval and the maximum is interior at both its ends there, and a
    wall the family search would call "impossible" is handed on to it. Every limit that stands
    then gets that function's check that it really is the end of the fields
    (:func:`limits._check_edge`) on that family. Returns (grid, family, found, u_m, M, shots)
    for the family search of the walls handed on, or None on a budget hit.
    """
    grid, fam, found, u_m, big_m = _limit_family(prob, phi_w, psi_w, sh.ODE_FRACTION * rtol, deadline)
    if fam.budget_hit:
        return None
    interior = _columns(fam)[4]
    for j in range(phi_w.size):
        if status[j] == "failed" or j in rest:
            continue
        below = ~found | (big_m < psi_w[j])
        k = int(np.argmax(below)) if np.any(below) else -1
        if status[j] == "ok":
            keep = k >= 1 and interior[k - 1] and interior[k] and grid[k - 1] <= alpha_c[j] <= grid[k]
        else:  # "impossible" here: the family search says so where its first interval is the first one
            keep = k == 0
        if not keep:
            status[j], reason[j] = "ok", ""
            kinds.pop(j, None)
            rest.append(j)
    st = ["handed on" if j in rest else status[j] for j in range(phi_w.size)]
    found_edge, shots = _check_edge(prob, phi_w, psi_w, st, reason, alpha_c, rtol, deadline, fam, grid)
    for j in found_edge:
        status[j] = st[j]
        undetermined.add(j)
    return grid, fam, found, u_m, big_m, shots


def _columns(fam: sh.Family) -> tuple:
    """(alpha [deg], found, u at the max, M, interior max, max at the bottom of the scan) per column."""
    found, u_m, big_m = sh.family_maximum(fam, np.arange(fam.alphas.size))
    first = np.argmax(fam.valid, axis=0)  # lowest valid node per column (next to it: the edge of the valid fields)
    interior = found & (u_m > fam.u[np.minimum(first + 1, fam.u.size - 1)]) & (u_m < fam.u[-2])
    # the maximum at the bottom of the scan, or between its first two nodes, where psi(alpha; q0)
    # has levelled off towards the q0 -> 0 field (within about 1e-6 rad): the sup is that field
    bottom = found & (first == 0) & (u_m < fam.u[1])
    return np.degrees(fam.alphas), found, u_m, big_m, interior, bottom


#: the q0 -> 0 field is taken at this much below the bottom of the scan in ln q0 (psi(alpha)
#: changes by less than 1e-9 rad below it; at the bottom itself it is 2-3e-7 rad lower)
SMALL_Q0_BELOW = 8.0


def _small_q0(prob, starts, psi_w, u_bottom, rtol, deadline, alpha_c, q0c, acc) -> tuple[int, list[int]]:
    """Limits where the maximum over q0 is the q0 -> 0 field (results in place).

    Where psi(alpha; q0) rises as q0 falls through the bottom of the scan (small alpha, large
    phi_w), M(alpha) is the limit of the q0 -> 0 fields, which the closed form theta_c
    approximates. That is one trajectory for every wall: Newton's method on psi(alpha) =
    psi_w, d psi/d theta from the field equations at the stop, with every wall's alpha a stop
    of the same shot (16 times tighter than the ODE tolerance: one trajectory is cheap).
    """
    rhs, _ = eq.make_log_rhs_scalar(prob.shape, prob.s, prob.kappa)
    tol = sh.ODE_FRACTION * rtol * sh.FINE_FACTOR
    xtol = max(rtol, 1e-9)
    q_small = math.exp(u_bottom - SMALL_Q0_BELOW)
    alpha = {j: a0 for j, _, a0 in starts}
    theta_c = {j: tc for j, tc, _ in starts}
    step = {j: math.inf for j in alpha}
    active = list(alpha)
    left: list[int] = []
    n_shots = 0
    for _ in range(MAX_ITER):
        if not active or (deadline is not None and time.perf_counter() > deadline):
            break
        stops = np.unique([alpha[j] for j in active])
        run = sh.shoot(prob, np.array([q_small]), stops[None, :], np.array([tol]), deadline)
        n_shots += 1
        if run.deadline_hit:
            break
        still = []
        for j in active:
            col = int(np.searchsorted(stops, alpha[j]))
            if col >= run.n_reached[0]:
                left.append(j)
                continue
            q, p = float(run.y_out[0, col, 0]), float(run.y_out[0, col, 1])
            d = rhs(math.log(alpha[j]), q, p)[1] / alpha[j]
            if not (math.isfinite(d) and d < 0.0):
                left.append(j)
                continue
            step[j] = max(min((psi_w[j] - p) / d, 0.02), -0.02)
            alpha[j] += step[j]
            if abs(step[j]) >= xtol:
                still.append(j)
                continue
            a_deg = math.degrees(alpha[j])
            if not (theta_c[j] + WINDOW[0] <= a_deg <= theta_c[j] + WINDOW[1]):
                left.append(j)
                continue
            alpha_c[j], q0c[j] = a_deg, q_small
            acc[j] = math.degrees(abs(step[j]) + 10.0 * sh.ODE_FRACTION * rtol)
        active = still
    return n_shots, left + active


def _newton(prob, starts, psi_w, du_family, rtol, deadline, alpha_c, q0c, acc) -> tuple[int, list[int]]:
    """Newton on (alpha, ln q0) for every wall at once, each step one batch of shots (results in place).

    Per wall the steps are those of the single-limit path: three shots at u - h, u, u + h to
    alpha give the vertex of a quadratic in u (the maximiser, at most 2 h away) and M there,
    and the slopes d psi/d theta at the stop give dM/dalpha (envelope theorem); alpha takes a
    Newton step on M(alpha) = psi_w (at most 0.02 rad). The first steps run at LOOSE_TOL; once
    the alpha step is below 1e-4 rad and the error of M from the maximiser's position (c du^2)
    below 1e-6 the ODE tolerance is ODE_FRACTION * rtol, and once that error is below 1% of
    it one shot at the maximiser a step is enough. A wall converges when the alpha step is
    below rtol [rad] (at least 1e-9) and that error below the ODE tolerance.
    """
    rhs, _ = eq.make_log_rhs_scalar(prob.shape, prob.s, prob.kappa)
    rtol_ode = sh.ODE_FRACTION * rtol
    xtol = max(rtol, 1e-9)
    idx = [s[0] for s in starts]
    theta_c = {s[0]: s[1] for s in starts}
    alpha = {s[0]: s[2] for s in starts}
    uc = {s[0]: s[3] for s in starts}
    tol = {j: max(rtol_ode, LOOSE_TOL) for j in idx}
    h = {j: max(0.15 * du_family, 30.0 * math.sqrt(tol[j])) for j in idx}
    err_m = {j: math.inf for j in idx}
    step_a = {j: math.inf for j in idx}
    active = list(idx)
    left: list[int] = []
    n_shots = 0
    for _ in range(MAX_ITER):
        if not active:
            break
        if deadline is not None and time.perf_counter() > deadline:
            break
        one = {j: tol[j] == rtol_ode and err_m[j] < 0.01 * rtol_ode for j in active}
        q0, stops, tols, where = [], [], [], {}
        for j in active:
            us = [uc[j]] if one[j] else [uc[j] - h[j], uc[j], uc[j] + h[j]]
            where[j] = len(q0)
            q0 += [math.exp(u) for u in us]
            stops += [alpha[j]] * len(us)
            tols += [tol[j]] * len(us)
        run = sh.shoot(prob, np.array(q0), np.array(stops)[:, None], np.array(tols), deadline)
        n_shots += len(q0)
        if run.deadline_hit:
            break
        still = []
        for j in active:
            r = where[j]
            a = alpha[j]
            x = math.log(a)
            if one[j]:
                if run.status[r] != sh.DONE:
                    left.append(j)
                    continue
                d = rhs(x, float(run.y_out[r, 0, 0]), float(run.y_out[r, 0, 1]))[1] / a
                if not (math.isfinite(d) and d < 0.0):
                    left.append(j)
                    continue
                step_a[j] = max(min((psi_w[j] - float(run.y_out[r, 0, 1])) / d, 0.02), -0.02)
                alpha[j] = a + step_a[j]
                if abs(step_a[j]) < xtol:
                    _finish(j, alpha, uc, step_a, err_m, rtol_ode, theta_c, alpha_c, q0c, acc, left)
                else:
                    still.append(j)
                continue
            if not np.all(run.status[r : r + 3] == sh.DONE):
                left.append(j)
                continue
            p, q = run.y_out[r : r + 3, 0, 1], run.y_out[r : r + 3, 0, 0]
            dpsi = [rhs(x, float(q[i]), float(p[i]))[1] / a for i in range(3)]
            hj = h[j]
            b = (p[2] - p[0]) / (2.0 * hj)
            c = (p[2] - 2.0 * p[1] + p[0]) / (2.0 * hj * hj)
            if c < 0.0:
                step_u = max(min(-b / (2.0 * c), 2.0 * hj), -2.0 * hj)
            else:
                step_u = 2.0 * hj if p[2] > p[0] else -2.0 * hj
            big_m = p[1] + b * step_u + c * step_u * step_u
            d = dpsi[1] + 0.5 * (step_u / hj) * (dpsi[2] - dpsi[0])
            if not (math.isfinite(d) and d < 0.0 and math.isfinite(big_m)):
                left.append(j)
                continue
            step_a[j] = max(min((psi_w[j] - big_m) / d, 0.02), -0.02)
            alpha[j] = a + step_a[j]
            uc[j] += step_u
            err_m[j] = abs(c) * step_u * step_u
            if tol[j] == rtol_ode and abs(step_a[j]) < xtol and err_m[j] < rtol_ode:
                _finish(j, alpha, uc, step_a, err_m, rtol_ode, theta_c, alpha_c, q0c, acc, left)
                continue
            if abs(step_a[j]) < 1e-4 and err_m[j] < 1e-6:
                tol[j] = rtol_ode
            h_min = 30.0 * math.sqrt(tol[j])
            h[j] = min(2.0 * hj, 0.15 * du_family) if abs(step_u) >= 2.0 * hj else max(min(hj, abs(step_u)), h_min)
            still.append(j)
        active = still
    return n_shots, left + active


def _finish(j, alpha, uc, step_a, err_m, rtol_ode, theta_c, alpha_c, q0c, acc, left) -> None:
    """Store a converged limit, or hand the wall on where it left the window around theta_c."""
    a_deg = math.degrees(alpha[j])
    if not (theta_c[j] + WINDOW[0] <= a_deg <= theta_c[j] + WINDOW[1]):
        left.append(j)
        return
    alpha_c[j] = a_deg
    q0c[j] = math.exp(uc[j])
    acc[j] = math.degrees(abs(step_a[j]) + err_m[j] + 10.0 * rtol_ode)
