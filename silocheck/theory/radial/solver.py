"""Public solvers: one radial stress field, or a whole (phi_w, alpha) chart for one delta.

Jenike (1961, 1964); Nedderman (1992), section 7.4; silocheck docs/theory/exact_fields.md#radial-stress-field.

How the answer is found is in :mod:`silocheck.theory.radial.shooting`; the accuracy contract
is the same for both entry points: ``rtol`` is the requested relative accuracy of q_w (and the
absolute accuracy of psi in radians). The integrator tolerance is 0.1 rtol; every polished root
is integrated at that tolerance and 16 times tighter, and the reported ``accuracy`` is the
larger of their difference (the global ODE error) and the change one more Newton step would
make. The number of steps therefore follows rtol: no more steps than that accuracy needs.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from silocheck.errors import DomainError
from silocheck.theory._domain import angle_open, wall_friction
from silocheck.theory.outcome import Outcome
from silocheck.theory.radial import chart_limits, single
from silocheck.theory.radial import equations as eq
from silocheck.theory.radial import shooting as sh
from silocheck.theory.radial.scalar import integrate_one

#: confidence tag of the field (silocheck docs/theory/exact_fields.md#radial-stress-field), and
#: of the active extension (silocheck docs/theory/exact_fields.md#active-radial-field)
TAG_PASSIVE = "[reconstructed; wall condition derived]"
TAG_ACTIVE = "[derived]"

_RTOL_RANGE = (1e-11, 1e-2)
_STATUS_CODES = {"ok": 0, "not_applicable": 1, "failed": 2}


def _nodes_for(rtol: float) -> int:
    """Family size for a requested accuracy: enough for the local interpolant to land within
    one or two Newton steps of the root (its error falls as the 6th power of the spacing)."""
    return int(min(160, max(40, 24 + 8 * math.log10(1.0 / rtol))))


@dataclass(frozen=True)
class RadialFieldResult(Outcome):
    """One radial stress field p = gamma r q(theta), or the reason there is none.

    On any status other than ``"ok"`` the numbers are None and the profiles empty (never NaN).
    ``psi_wall`` is the value the integrated field reaches at the wall; it equals
    ``psi_wall_target`` to within ``accuracy`` radians.
    """

    delta: float  #: [deg]
    phi_w: float  #: [deg]
    alpha: float  #: hopper half-angle [deg]
    shape: str  #: "conical" | "wedge"
    state: str  #: "passive" | "active"
    psi_wall_target: float  #: psi_w on the wall branch [deg] (90 + beta passive, -(omega - phi_w)/2 active)
    q_axis: float | None = None  #: q0 = p/(gamma r) on the axis [-]
    q_wall: float | None = None  #: q_w = p/(gamma r) at the wall [-]
    psi_wall: float | None = None  #: psi reached at the wall [deg]
    psi_max: float | None = None  #: largest psi anywhere in the field [deg] (velocity criterion, silocheck docs/theory/exact_fields.md#velocity-criterion-at-the-wall)
    psi_min: float | None = None  #: smallest psi anywhere in the field [deg]
    theta: np.ndarray = field(default_factory=lambda: np.empty(0))  #: [deg], 0 (axis) .. alpha
    psi: np.ndarray = field(default_factory=lambda: np.empty(0))  #: [deg]
    q: np.ndarray = field(default_factory=lambda: np.empty(0))  #: [-]
    rtol: float = 1e-6  #: requested relative accuracy
    accuracy: float | None = None  #: estimated relative error of q_w (and absolute of psi, rad)
    n_steps: int = 0  #: accepted steps of the reported field integration (it also stops at every profile point)
    n_shots: int = 0  #: trajectories integrated in total
    tag: str = TAG_PASSIVE


def _validate(delta: float, phi_w: float, shape: str, state: str, rtol: float) -> int:
    angle_open("delta", delta)
    wall_friction(phi_w, delta, "delta")
    if shape not in eq.SHAPES:
        raise DomainError(f"shape = {shape!r} is invalid: use one of {', '.join(eq.SHAPES)}")
    if state not in eq.STATES:
        raise DomainError(f"state = {state!r} is invalid: use 'passive' (discharge) or 'active' (filling)")
    if not (math.isfinite(rtol) and _RTOL_RANGE[0] <= rtol <= _RTOL_RANGE[1]):
        raise DomainError(f"rtol = {rtol!r} is out of range: it must lie between {_RTOL_RANGE[0]:g} and {_RTOL_RANGE[1]:g}")
    return eq.STATES[state]


def _rough_wall_reason(delta: float) -> str:
    return (
        f"failed: wall is a characteristic (phi_w = delta = {delta:g} deg, a fully rough wall: psi_w = "
        f"135 + delta/2 lies on the singular set cos 2psi = sin delta; a characteristics solution is needed)"
    )


def solve_radial_field(
    delta: float,
    phi_w: float,
    alpha: float,
    shape: str = "conical",
    state: str = "passive",
    rtol: float = 1e-6,
    *,
    theta0: float = sh.THETA0_DEFAULT,
    n_points: int = 61,
    max_seconds: float = 10.0,
) -> RadialFieldResult:
    """Jenike's radial stress field in a conical or wedge hopper, shot from the axis.

    Nedderman (1992), Eqs. (7.4.1)-(7.4.11); silocheck docs/theory/exact_fields.md#radial-stress-field (active
    state: silocheck docs/theory/exact_fields.md#active-radial-field).

    Parameters
    ----------
    delta : float
        Effective angle of internal friction [deg], 0 < delta < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= delta (phi_w > delta raises DomainError;
        phi_w = delta is a fully rough wall and returns status "failed").
    alpha : float
        Hopper half-angle from the vertical [deg], 0 < alpha < 90 (alpha = 0 is the
        degenerate vertical channel: no converging field).
    shape : str
        "conical" (cone) or "wedge" (plane flow).
    state : str
        "passive" (discharge, sigma_1 horizontal on the axis, wall point W') or "active"
        (filling, sigma_1 vertical on the axis, wall point W) [derived].
    rtol : float
        Requested relative accuracy of q_w [-], 1e-11 .. 1e-2.
    theta0 : float
        Start angle of the axis series [rad] (rows with a steep start begin closer to the axis).
    n_points : int
        Points of the returned profiles (axis to wall), >= 2.
    max_seconds : float
        Wall-clock budget [s]; when it runs out the result has status "failed".

    Returns
    -------
    RadialFieldResult
        status "ok" with q0, q_w, psi_w and the profiles; "not_applicable" beyond the conical
        mass-flow limit (core flow expected), where no active field reaches W, or, for 5 sin
        delta <= 1 (cone) / 3 sin delta <= 1 (wedge), for a smooth wall (no passive field at
        all) and beyond the gravity-free bound; "failed" for a fully rough wall, a wedge without
        a root, or an exhausted budget.

    >>> r = solve_radial_field(45.0, 20.0, 20.0)
    >>> r.status, round(r.psi_wall, 6) == round(r.psi_wall_target, 6)
    ('ok', True)
    >>> round(2 * r.psi_wall_target - 180 - 20, 6) == round(wall_angle(45.0, 20.0), 6)  # wall-branch identity (docs/theory/exact_fields.md#wall-branch)
    True
    """
    kappa = _validate(delta, phi_w, shape, state, rtol)
    angle_open("alpha", alpha)
    if not (isinstance(n_points, int) and n_points >= 2):
        raise DomainError(f"n_points = {n_points!r} is invalid: it must be an integer >= 2")
    if not (math.isfinite(theta0) and 0.0 < theta0 <= 1e-3):
        raise DomainError(f"theta0 = {theta0!r} rad is out of range: it must lie in (0, 1e-3] rad")
    psi_w = eq.wall_psi(delta, phi_w, kappa)
    base = dict(
        delta=delta,
        phi_w=phi_w,
        alpha=alpha,
        shape=shape,
        state=state,
        psi_wall_target=psi_w,
        rtol=rtol,
        tag=TAG_PASSIVE if kappa == 1 else TAG_ACTIVE,
    )
    if phi_w == delta:
        return RadialFieldResult(status="failed", reason=_rough_wall_reason(delta), **base)
    if phi_w == 0.0 and eq.gravity_free_floor(math.sin(math.radians(delta)), kappa, shape):
        return RadialFieldResult(status="not_applicable", reason=eq.smooth_wall_reason(delta, shape), **base)
    deadline = time.perf_counter() + max_seconds
    prob = sh.Problem(delta, shape, kappa, theta0)
    a_rad, pw_rad = math.radians(alpha), math.radians(psi_w)
    warn: list = []
    n_shots = 0
    fraction = sh.ODE_FRACTION
    for _attempt in range(4):  # tighten the ODE tolerance while its error estimate exceeds rtol/2
        field_ = _one_field(prob, phi_w, alpha, a_rad, pw_rad, rtol, fraction, n_points, deadline)
        n_shots += field_["n_shots"]
        if field_["status"] != "ok":
            return RadialFieldResult(status=field_["status"], reason=field_["reason"], n_shots=n_shots, **base)
        if field_["ode_err"] <= 0.5 * rtol or fraction < 1e-4:
            break
        fraction *= max(1.0 / 64.0, 0.25 * rtol / field_["ode_err"])
    th, q, psi_rad, run, acc = field_["theta"], field_["q"], field_["psi"], field_["run"], field_["accuracy"]
    q0 = q[0]
    psi = np.degrees(psi_rad)
    if acc > max(100.0 * rtol, 1e-4):
        return RadialFieldResult(
            status="failed",
            reason=(
                f"failed: ill-conditioned root (estimated accuracy {acc:.1e} of q_w = {q[-1]:.4g}, requested {rtol:g}): the "
                f"field passes within {abs(eq.singular_psi(delta, kappa) - np.degrees(run.psi_max if kappa == 1 else run.psi_min)):.2g} "
                f"deg of the singular set"
            ),
            n_shots=n_shots,
            **base,
        )
    if acc > rtol:
        warn.append(f"the estimated accuracy {acc:.1e} is worse than the requested rtol = {rtol:g} (ill-conditioned root)")
    gap = abs(eq.singular_psi(delta, kappa) - np.degrees(run.psi_max if kappa == 1 else run.psi_min))
    if gap < 1.0:
        warn.append(
            f"the field passes within {gap:.2g} deg of the singular set cos 2psi = sin delta: it is close to a "
            f"characteristic and sensitive to the inputs"
        )
    return RadialFieldResult(
        status="ok",
        reason="",
        q_axis=float(q0),
        q_wall=float(q[-1]),
        psi_wall=float(psi[-1]),
        psi_max=float(np.degrees(max(run.psi_max, eq.axis_psi(kappa)))),
        psi_min=float(np.degrees(min(run.psi_min, eq.axis_psi(kappa)))),
        theta=np.degrees(th),
        psi=psi,
        q=q,
        accuracy=float(acc),
        n_steps=int(run.n_steps),
        n_shots=n_shots,
        warnings=tuple(warn),
        **base,
    )


def _one_field(prob, phi_w, alpha, a_rad, pw_rad, rtol, fraction, n_points, deadline) -> dict:
    """Root (fast path, family fallback) and the profile shot 16 times tighter."""
    kappa = prob.kappa
    one = single.solve_one(prob, a_rad, pw_rad, rtol, deadline, fraction)
    if one is not None and not one.found:
        rng = tuple(math.degrees(v) for v in one.g_range)
        st, why = _no_root(prob, phi_w, alpha, pw_rad, rng, rtol, deadline)
        return {"status": st, "reason": why, "n_shots": one.n_shots}
    if one is None:  # the fast path met something unusual: the family solver handles every case
        if not single.time_left(deadline):
            return {"status": "failed", "reason": "failed: the time budget ran out", "n_shots": 0}
        many = _solve_many(prob, np.array([math.degrees(pw_rad)]), np.array([alpha]), np.array([phi_w]), rtol, deadline)
        if many.status[0] != "ok":
            return {"status": many.status[0], "reason": many.reason[0], "n_shots": many.n_shots}
        q0, q_coarse, acc0, n_shots = float(many.q0[0]), float(many.q_w[0]), float(many.accuracy[0]), many.n_shots
        dg_du = dq_du = math.nan
        fine_tol = sh.ODE_FRACTION * rtol * sh.FINE_FACTOR
    else:
        q0, q_coarse, n_shots = one.q0, one.q_w, one.n_shots
        dg_du, dq_du, acc0 = one.dg_du, one.dq_du, 0.0
        fine_tol = one.ode_tol * sh.FINE_FACTOR
    th = np.linspace(0.0, a_rad, n_points)
    rhs, leave, fold = sh.scalar_model(prob)
    x0, qs, ps = single._Shooter(prob, a_rad, pw_rad, 1.0, None).start(q0)
    run = integrate_one(
        rhs,
        leave,
        x0,
        qs,
        ps,
        np.log(th[1:]).tolist(),
        fine_tol,
        sh._ATOL_Q,
        max_steps=2 * sh.SHOT_STEPS + 2 * n_points,
        deadline=deadline,
        fold=fold,
    )
    n_shots += 1
    if run.status != sh.DONE:
        reason = (
            "failed: the step or time budget was exhausted"
            if run.status == sh.BUDGET
            else (
                "failed: ill-conditioned root: integrated 16 times tighter, the converged field reaches the singular set "
                "cos 2psi = sin delta (it lies within the integration error of the fields that do)"
            )
        )
        return {"status": "failed", "reason": reason, "n_shots": n_shots}
    prof = np.array(run.y_out)[:, :2]
    q = np.concatenate([[q0], prof[:, 0]])
    psi_rad = np.concatenate([[eq.axis_psi(kappa)], prof[:, 1]])
    g_fine = psi_rad[-1] - pw_rad
    # accuracy: global ODE error (coarse vs fine) and the q_w change of one more Newton step
    newton = abs(g_fine / dg_du * dq_du) / q[-1] if math.isfinite(dg_du * dq_du) and dg_du != 0.0 else 0.0
    ode_err = abs(q[-1] - q_coarse) / q[-1]
    return {
        "status": "ok",
        "reason": "",
        "n_shots": n_shots,
        "theta": th,
        "q": q,
        "psi": psi_rad,
        "run": run,
        "ode_err": ode_err,
        "accuracy": max(acc0, ode_err, newton),
    }


def wall_angle(delta: float, phi_w: float) -> float:
    """omega [deg], sin(omega) = sin(phi_w)/sin(delta) (Nedderman (1992), Eq. (3.7.7))."""
    angle_open("delta", delta)
    wall_friction(phi_w, delta, "delta")
    return math.degrees(math.asin(min(math.sin(math.radians(phi_w)) / math.sin(math.radians(delta)), 1.0)))


# ----------------------------------------------------------------------------------------------
# Many problems at once (one delta, shape and state)
# ----------------------------------------------------------------------------------------------


@dataclass
class _Many:
    status: list
    reason: list
    q0: np.ndarray
    q_w: np.ndarray
    psi_end: np.ndarray
    psi_max: np.ndarray
    accuracy: np.ndarray
    warnings: list
    n_shots: int
    family: sh.Family | None = None


def _solve_many(
    prob: sh.Problem,
    psi_w_deg: np.ndarray,
    alpha_deg: np.ndarray,
    phi_w: np.ndarray,
    rtol: float,
    deadline: float,
    extra_alphas_deg: np.ndarray | None = None,
    n_nodes: int | None = None,
    limits_cache: dict | None = None,
    family: sh.Family | None = None,
) -> _Many:
    """Solve psi(alpha_p; q0) = psi_w_p for every problem p with one family.

    ``limits_cache`` maps phi_w to (status, alpha_c, reason) of conical limits already known;
    the limits still needed for the "beyond the mass-flow limit" reasons are computed in one
    vectorised call. ``family`` is the family of exactly these alphas (and extra alphas) when
    the caller has built it already (a chart, whose limits start from it).
    """
    p = alpha_deg.size
    status = ["ok"] * p
    reason = [""] * p
    warnings: list = [() for _ in range(p)]
    alphas = np.unique(np.concatenate([alpha_deg, extra_alphas_deg if extra_alphas_deg is not None else []]))
    fam = family if family is not None else sh.build_family(prob, np.radians(alphas), n_nodes or _nodes_for(rtol), sh.ODE_FRACTION * rtol, deadline)
    col = np.searchsorted(alphas, alpha_deg)
    psi_w = np.radians(psi_w_deg)
    if fam.budget_hit:
        why = "failed: the time budget was exhausted before the trajectory family was complete"
        nan = np.full(p, np.nan)
        return _Many(["failed"] * p, [why] * p, nan, nan, nan, nan, nan, warnings, fam.n_rows, fam)
    br = sh.find_brackets(fam, col, psi_w, prob.kappa)
    # the rescue looks for roots on both sides of an interior maximum of psi(alpha; q0) (near
    # the conical limit for larger delta); where the gravity-free field bounds psi(alpha) from
    # below (5 sin delta <= 1) there is no such maximum: with no sign change g > 0 throughout
    floor = eq.gravity_free_floor(prob.s, prob.kappa, prob.shape)
    if prob.kappa == 1 and prob.shape == "conical" and not floor and not np.all(br.found):
        _rescue_near_fold(prob, fam, col, psi_w, br, rtol, deadline)
    roots = sh.polish_roots(prob, np.radians(alpha_deg), psi_w, br, rtol, deadline)
    n_shots = fam.n_rows + roots.n_shots
    limits_cache = dict(limits_cache or {})
    absent = ~br.found | roots.no_root
    missing = np.array([v for v in np.unique(phi_w[absent]) if float(v) not in limits_cache])
    if prob.kappa == 1 and prob.shape == "conical" and missing.size:
        from silocheck.theory.radial.limits import conical_limit_values

        lim = conical_limit_values(prob.delta, missing, rtol=max(rtol, 1e-7), deadline=deadline)
        n_shots += lim.n_shots
        limits_cache = {float(v): (lim.status[k], float(lim.alpha_c[k]), lim.reason[k]) for k, v in enumerate(missing)}
    if prob.kappa == 1 and prob.shape == "wedge" and eq.gravity_free_floor(prob.s, 1, "wedge") and np.any(absent):
        limits_cache = _wedge_floor(prob, phi_w[absent], rtol, deadline)
    for j in range(p):
        if absent[j]:
            v = fam.valid[:, col[j]]
            rng = (
                (float(np.degrees(fam.psi[v, col[j]].min())), float(np.degrees(fam.psi[v, col[j]].max())))
                if np.any(v)
                else (math.nan, math.nan)
            )
            status[j], reason[j] = _no_root(prob, float(phi_w[j]), float(alpha_deg[j]), psi_w[j], rng, rtol, deadline, limits_cache)
        elif not roots.converged[j]:
            status[j], reason[j] = "failed", "failed: " + (roots.failed_reason[j] or "the root refinement failed")
        if status[j] != "failed" and not single.time_left(deadline) and not roots.converged[j]:
            status[j], reason[j] = "failed", "failed: the time budget was exhausted"
    ok = np.array([s == "ok" for s in status])
    return _Many(
        status, reason, roots.q0, np.where(ok, roots.q_w, np.nan), roots.psi_end, roots.psi_max, roots.accuracy, warnings, n_shots, fam
    )


def _rescue_near_fold(prob, fam, col, psi_w, br, rtol, deadline) -> None:
    """Near the conical limit both roots can fall between two family nodes: look at the max.

    If the interpolated maximum of psi(alpha; q0) over the family lies above psi_w, one shot at
    the maximum confirms it, and [u_max, next node above] brackets the main-branch root.
    """
    miss = np.flatnonzero(~br.found)
    cols, of_col = np.unique(col[miss], return_inverse=True)  # the maximum is one per column, whatever psi_w
    found, u_m, vmax = (v[of_col.reshape(-1)] for v in sh.family_maximum(fam, cols))
    cand = miss[found & (vmax > psi_w[miss])]
    if cand.size == 0:
        return
    um = u_m[found & (vmax > psi_w[miss])]
    run = sh.shoot(
        prob,
        np.exp(um),
        np.radians(np.degrees(fam.alphas[col[cand]]))[:, None],
        np.full(cand.size, sh.ODE_FRACTION * rtol * sh.FINE_FACTOR),
        deadline,
    )
    g = run.y_out[:, 0, 1] - psi_w[cand]
    good = (run.status == sh.DONE) & (g > 0.0)
    for j, u, ok in zip(cand, um, good, strict=True):
        if not ok:
            continue
        above = np.flatnonzero(fam.u > u)
        if above.size == 0:
            continue
        br.found[j] = True
        br.u_lo[j], br.u_hi[j] = u, fam.u[above[0]]
        br.g_lo_sign[j] = 1.0
        br.u0[j] = 0.5 * (br.u_lo[j] + br.u_hi[j])
        br.dg_du[j] = np.nan
        br.dq_du[j] = np.nan


def _wedge_floor(prob, phi_w: np.ndarray, rtol, deadline) -> dict:
    """phi_w -> half-angle [deg] beyond which no plane field exists (3 sin delta <= 1; nan if unknown)."""
    from silocheck.theory.radial.limits import gravity_free_limits

    pw = np.unique(phi_w[(phi_w > 0.0) & (phi_w < prob.delta)])
    if pw.size == 0:
        return {}
    psi_w = np.radians([eq.wall_psi(prob.delta, float(v), 1) for v in pw])
    a_inf, _, _, hit = gravity_free_limits(prob, psi_w, max(rtol, 1e-7), deadline)
    return {float(v): (math.nan if hit else float(a)) for v, a in zip(pw, a_inf, strict=True)}


def _no_root(prob, phi_w, alpha, psi_w, psi_range, rtol, deadline, cache: dict | None = None) -> tuple[str, str]:
    """Status and reason when no sign change was found (silocheck docs/theory/exact_fields.md#shooting-on-q0,
    item 4).

    ``psi_range`` is the (min, max) of psi(alpha) [deg] over the shots that reached alpha;
    ``cache`` maps phi_w to already computed conical limits (charts ask once per phi_w), or
    for a wedge with 3 sin delta <= 1 to the half-angle of its last plane field.
    """
    lo, hi = prob.q0_range()
    scan = f"q0 in [{lo:.3g}, {hi:.3g}]"
    floor = eq.gravity_free_floor(prob.s, prob.kappa, prob.shape)
    if floor and phi_w == 0.0:
        return "not_applicable", eq.smooth_wall_reason(prob.delta, prob.shape)
    if prob.kappa == -1:
        if not all(math.isfinite(v) for v in psi_range):
            rng = "every trajectory reaches the singular set first"
        else:
            rng = f"psi(alpha) ranges over [{psi_range[0]:.3f}, {psi_range[1]:.3f}] deg for {scan}"
        return "not_applicable", (
            f"active radial field: no field reaches the active wall point W (psi_w = {math.degrees(psi_w):.3f} deg) at "
            f"alpha = {alpha:g} deg for delta = {prob.delta:g}, phi_w = {phi_w:g}; {rng}. The active field "
            f"exists only for narrow hoppers with rough walls"
        )
    if prob.shape == "wedge" and floor:
        if cache is not None and phi_w in cache:
            a_inf = cache[phi_w]
        else:
            a_inf = _wedge_floor(prob, np.array([phi_w]), rtol, deadline)[phi_w]
        if math.isfinite(a_inf) and alpha > a_inf:
            return "not_applicable", (
                f"no plane radial field at alpha = {alpha:g} deg for delta = {prob.delta:g}, phi_w = {phi_w:g}: beyond the "
                f"gravity-free bound alpha = {a_inf:.2f} deg (3 sin delta <= 1: psi(alpha; q0) > 90 deg falls with q0 "
                f"towards the gravity-free field, and the field at the top of the scan, q0 = {hi:.3g}, already has "
                f"psi(alpha) > psi_w = {math.degrees(psi_w):.2f} deg; towards the bound q0, q_w and ff grow without bound)"
            )
    if prob.shape == "wedge":
        if all(math.isfinite(v) for v in psi_range):
            seen = f"the fields that reach the wall have psi(alpha) in [{psi_range[0]:.2f}, {psi_range[1]:.2f}] deg"
        else:
            seen = "no field reaches the wall"
        return "not_applicable", (
            f"no plane radial field at alpha = {alpha:g} deg for delta = {prob.delta:g}, phi_w = {phi_w:g}: {seen}, "
            f"not psi_w = {math.degrees(psi_w):.2f} deg ({scan}); the fields with smaller q0 reach the singular set "
            f"first (any root left lies within 1e-3 of the family spacing of that edge and is not resolvable)"
        )
    from silocheck.theory.radial.limits import conical_limit_values

    if cache is not None and phi_w in cache:
        st, a_c, why = cache[phi_w]
    else:
        lim = conical_limit_values(prob.delta, np.array([phi_w]), rtol=max(rtol, 1e-7), deadline=deadline)
        st, a_c, why = lim.status[0], float(lim.alpha_c[0]), lim.reason[0]
    if st == "ok" and alpha > a_c and floor:
        return "not_applicable", (
            f"beyond the radial-field existence limit alpha_c = {a_c:.2f} deg for delta = {prob.delta:g}, phi_w = {phi_w:g} "
            f"(5 sin delta <= 1: every field has psi(alpha) above psi_w = {math.degrees(psi_w):.2f} deg, bounded from below by "
            f"the gravity-free field, q0 = {hi:.3g} at the top of the scan; towards alpha_c q0, q_w and ff grow without "
            f"bound): core flow expected [uncertain]"
        )
    if st == "ok" and alpha > a_c:
        return "not_applicable", (
            f"beyond the mass-flow limit alpha_c = {a_c:.1f} deg for delta = {prob.delta:g}, phi_w = {phi_w:g}: core flow expected"
        )
    if st == "ok":
        return "failed", f"failed: no root found at alpha = {alpha:g} deg although alpha < alpha_c = {a_c:.3f} deg ({scan})"
    if st == "failed":
        return "failed", why
    return "not_applicable", f"no conical radial field at alpha = {alpha:g} deg ({why}): core flow expected"


# ----------------------------------------------------------------------------------------------
# Charts
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RadialFieldChart:
    """Radial-field values over a (phi_w, alpha) grid for one delta, shape and state.

    Value arrays are numpy masked arrays of shape (n_phi_w, n_alpha), masked wherever the
    status is not "ok" (never a bare NaN). ``status_code`` holds 0 ok, 1 not_applicable,
    2 failed; ``reasons`` maps (i, j) of every non-ok entry to its reason.
    """

    delta: float  #: [deg]
    shape: str
    state: str
    phi_w: np.ndarray  #: (n_phi,) [deg]
    alpha: np.ndarray  #: (n_alpha,) [deg]
    status_code: np.ndarray  #: (n_phi, n_alpha) int
    q_axis: np.ma.MaskedArray  #: q0 [-]
    q_wall: np.ma.MaskedArray  #: q_w [-]
    psi_wall: np.ma.MaskedArray  #: psi reached at the wall [deg]
    psi_max: np.ma.MaskedArray  #: largest psi in the field [deg]
    accuracy: np.ma.MaskedArray  #: estimated relative error of q_w
    mass_flow_limit: np.ma.MaskedArray  #: (n_phi,) alpha_c [deg] (cone: radial-field existence limit)
    mass_flow_status: tuple[str, ...]  #: per phi_w: "ok" | "not_applicable" | "failed"
    mass_flow_reason: tuple[str, ...]
    mass_flow_tag: str
    reasons: dict
    rtol: float
    n_shots: int
    seconds: float  #: wall time of the computation [s]


def solve_radial_fields(
    delta: float,
    phi_w,
    alpha,
    shape: str = "conical",
    state: str = "passive",
    rtol: float = 1e-6,
    *,
    mass_flow: bool = True,
    max_seconds: float = 60.0,
) -> RadialFieldChart:
    """Radial fields for every (phi_w, alpha) of a chart, plus the mass-flow limit per phi_w.

    silocheck docs/theory/exact_fields.md#shooting-on-q0 and #mass-flow-limit; one trajectory family per call (see
    :mod:`silocheck.theory.radial.shooting`).

    Parameters
    ----------
    delta : float
        Effective angle of internal friction [deg], 0 < delta < 90.
    phi_w : array_like
        Wall friction angles [deg], each 0 <= phi_w <= delta (phi_w = delta entries are
        "failed: wall is a characteristic").
    alpha : array_like
        Half-angles [deg], each in (0, 90).
    shape, state, rtol
        As :func:`solve_radial_field`.
    mass_flow : bool
        Also compute the mass-flow limit per phi_w (cone: radial-field existence limit,
        silocheck docs/theory/exact_fields.md#conical-existence-limit, tagged [uncertain] for
        delta < 30 deg;
        wedge: the conical limit + 10 deg, a design rule of thumb whose source was not verified,
        with the wall velocity cut-off tan phi_w < sin delta [uncertain]
        (silocheck docs/theory/exact_fields.md#plane-flow-limit), see
        :func:`silocheck.theory.radial.limits.plane_flow_limit`). Passive state only.
    max_seconds : float
        Wall-clock budget [s]; entries not finished in time are "failed".

    Returns
    -------
    RadialFieldChart
    """
    t_start = time.perf_counter()
    kappa = _validate(delta, 0.0, shape, state, rtol)
    pw = np.atleast_1d(np.asarray(phi_w, dtype=float))
    al = np.atleast_1d(np.asarray(alpha, dtype=float))
    for v in pw:
        wall_friction(float(v), delta, "delta")
    for v in al:
        angle_open("alpha", float(v))
    deadline = t_start + max_seconds
    prob = sh.Problem(delta, shape, kappa)
    n_phi, n_al = pw.size, al.size
    code = np.zeros((n_phi, n_al), dtype=np.int64)
    reasons: dict = {}
    rough = pw == delta
    P, A = np.meshgrid(pw, al, indexing="ij")
    psi_target = np.array([eq.wall_psi(delta, float(v), kappa) for v in pw])
    T = np.broadcast_to(psi_target[:, None], (n_phi, n_al))
    sel = ~rough[:, None] & np.ones((n_phi, n_al), dtype=bool)
    vals = {k: np.zeros((n_phi, n_al)) for k in ("q0", "qw", "pend", "pmax", "acc")}
    n_shots = 0
    cache: dict = {}
    extra, family = None, None
    # mass-flow limits first: the chart reuses them for its "beyond the limit" reasons
    mf_vals = np.zeros(n_phi)
    mf_status = ["not_applicable"] * n_phi
    mf_reason = ["mass-flow limit not requested"] * n_phi
    tag = ""
    if mass_flow and kappa == 1:
        from silocheck.theory.radial import limits

        if shape == "conical" and chart_limits.applies(prob) and np.any(sel):
            # the limits start from the chart's own family, which the fields then reuse
            extra = chart_limits.extra_alphas(prob, pw, al)
            alphas = np.unique(np.concatenate([A[sel], extra]))
            family = sh.build_family(prob, np.radians(alphas), _nodes_for(rtol), sh.ODE_FRACTION * rtol, deadline)
            lim = _chart_cone_limits(prob, pw, family, max(rtol, 1e-9), deadline)
            tag = limits.TAG_CONE if delta >= limits.DELTA_EDGE else limits.TAG_PLANE
        elif shape == "conical":
            lim = limits.conical_limit_values(delta, pw, rtol=max(rtol, 1e-9), deadline=deadline)
            tag = limits.TAG_CONE if delta >= limits.DELTA_EDGE else limits.TAG_PLANE
        else:
            lim = limits.plane_limit_values(delta, pw, rtol=max(rtol, 1e-9), deadline=deadline)
            tag = limits.TAG_PLANE
        n_shots += lim.n_shots
        mf_vals = np.where([s == "ok" for s in lim.status], lim.alpha_c, 0.0)
        mf_status, mf_reason = list(lim.status), list(lim.reason)
        if shape == "conical":
            cache = {float(v): (lim.status[k], float(lim.alpha_c[k]), lim.reason[k]) for k, v in enumerate(pw)}
    elif mass_flow:
        mf_reason = ["no mass-flow limit for the active (filling) state"] * n_phi
    if np.any(sel):
        many = _solve_many(prob, T[sel], A[sel], P[sel], rtol, deadline, extra, limits_cache=cache, family=family)
        n_shots += many.n_shots
        flat = np.flatnonzero(sel.ravel())
        for k, src in (
            ("q0", many.q0),
            ("qw", many.q_w),
            ("pend", np.degrees(many.psi_end)),
            ("pmax", np.degrees(many.psi_max)),
            ("acc", many.accuracy),
        ):
            vals[k].ravel()[flat] = src
        for m_idx, f_idx in enumerate(flat):
            st = many.status[m_idx]
            if st != "ok":
                i, j = divmod(int(f_idx), n_al)
                code[i, j] = _STATUS_CODES[st]
                reasons[(i, j)] = many.reason[m_idx]
    for i in np.flatnonzero(rough):
        for j in range(n_al):
            code[i, j] = _STATUS_CODES["failed"]
            reasons[(i, j)] = _rough_wall_reason(delta)
    mask = code != 0
    ma = {k: np.ma.masked_array(np.where(mask, 0.0, v), mask=mask) for k, v in vals.items()}
    mf = np.ma.masked_array(mf_vals, mask=[s != "ok" for s in mf_status])
    return RadialFieldChart(
        delta=delta,
        shape=shape,
        state=state,
        phi_w=pw,
        alpha=al,
        status_code=code,
        q_axis=ma["q0"],
        q_wall=ma["qw"],
        psi_wall=ma["pend"],
        psi_max=ma["pmax"],
        accuracy=ma["acc"],
        mass_flow_limit=mf,
        mass_flow_status=tuple(mf_status),
        mass_flow_reason=tuple(mf_reason),
        mass_flow_tag=tag,
        reasons=reasons,
        rtol=rtol,
        n_shots=n_shots,
        seconds=time.perf_counter() - t_start,
    )


def _chart_cone_limits(prob: sh.Problem, pw: np.ndarray, family: sh.Family, rtol: float, deadline: float):
    """Conical limits of a chart from its family (:mod:`chart_limits`); the walls it leaves
    go through :func:`limits.conical_limit_values` together."""
    from silocheck.theory.radial import limits

    lim, rest, search = chart_limits.conical_chart_limits(prob, pw, family, rtol, deadline)
    if rest.size:
        sub = limits.conical_limit_values(prob.delta, pw[rest], rtol=rtol, deadline=deadline, family=search)
        lim.n_shots += sub.n_shots
        for n_j, j in enumerate(rest.tolist()):
            lim.status[j], lim.reason[j] = sub.status[n_j], sub.reason[n_j]
            lim.alpha_c[j], lim.q0[j], lim.accuracy[j] = sub.alpha_c[n_j], sub.q0[n_j], sub.accuracy[n_j]
            if sub.kind(n_j) not in ("limit", "failed"):
                lim.kinds[j] = sub.kind(n_j)
            if n_j in sub.undetermined:
                lim.undetermined.add(j)
    return lim


# ----------------------------------------------------------------------------------------------
# Wall stresses
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RadialWallStresses:
    """Stresses on the hopper wall along the distance r from the virtual apex."""

    r: np.ndarray  #: distance from the apex along the wall [m]
    sigma_w: np.ndarray  #: wall normal stress sigma_thth [Pa]
    tau_w: np.ndarray  #: wall shear stress on the solid, pointing away from the apex [Pa]
    sigma_1: np.ndarray  #: major principal stress at the wall [Pa]


def radial_wall_stresses(result: RadialFieldResult, r, gamma: float) -> RadialWallStresses:
    """Wall normal, shear and major principal stress of a radial field along the wall.

    Nedderman (1992), Eq. (7.4.1); silocheck docs/theory/exact_fields.md#wall-branch.

    With p = gamma r q_w at the wall (normal e_theta): sigma_w = sigma_thth = p (1 - s cos
    2psi_w), tau_w = -tau_rth = -p s sin 2psi_w (the traction the wall exerts on the solid
    along +e_r), sigma_1 = p (1 + s). On the wall branch tau_w = tan(phi_w) sigma_w exactly
    (silocheck docs/theory/exact_fields.md#wall-branch), which the tests check.

    Parameters
    ----------
    result : RadialFieldResult
        A field with status "ok".
    r : float or array
        Distance from the virtual apex along the wall [m], > 0.
    gamma : float
        Bulk weight density [N/m^3], > 0.

    Returns
    -------
    RadialWallStresses
    """
    from silocheck.errors import MethodFailed
    from silocheck.theory._domain import positive

    if not result.ok:
        raise MethodFailed(f"no wall stresses: the radial field has status {result.status!r} ({result.reason})")
    positive("gamma", gamma, "N/m^3")
    r_arr = np.atleast_1d(np.asarray(r, dtype=float))
    if not (np.all(np.isfinite(r_arr)) and np.all(r_arr > 0.0)):
        raise DomainError("r is out of range: every distance from the apex must be finite and > 0 m")
    s = math.sin(math.radians(result.delta))
    two_psi = 2.0 * math.radians(result.psi_wall_target)
    p = gamma * r_arr * result.q_wall
    return RadialWallStresses(
        r=r_arr,
        sigma_w=p * (1.0 - s * math.cos(two_psi)),
        tau_w=-p * s * math.sin(two_psi),
        sigma_1=p * (1.0 + s),
    )
