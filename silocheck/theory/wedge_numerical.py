"""Coulomb's method of wedges for retaining walls: the numerical wedge and its wall stress profile.

Nedderman (1992), sections 4.2-4.4 and 4.7 (fig. 4.28); silocheck docs/theory/walls.md#general-wall-and-backfill-the-numerical-wedge.

:func:`coulomb_wedge_force` finds the active (max) or passive (min) force of a planar wedge
through the heel numerically, for a polyline top surface, strip surcharges, cohesion c and wall
adhesion c_w; :func:`wedge_wall_stress_profile` gives the wall stress sigma_w(h) = dP_n/dh from
the wedge of every sub-wall (Eq. (4.7.13) generalised). The closed forms it reproduces are in
:mod:`silocheck.theory.wedges`.

Conventions (silocheck docs/theory/walls.md#sign-conventions): the heel of the back face is A, its top B; theta is
the inclination of the back face from the vertical, **positive when the face leans away from the
fill** (the fill rests on the face); i is the backfill slope, **positive when it rises away from
the wall**; alpha is the angle of the slip plane through A above the horizontal. Angles in deg,
lengths in m, gamma in N/m^3, stresses and surcharges in Pa, forces in N per metre run of wall.
kappa = -1 is active (P = max over alpha), kappa = +1 passive (P = min over alpha).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from silocheck.errors import DomainError
from silocheck.theory._domain import angle_open, kappa_sign, non_negative, positive, wall_friction
from silocheck.theory.outcome import Outcome
from silocheck.theory.roots import brent_minimize
from silocheck.theory.wedges import _alpha_bounds

#: Grid points of the alpha scan (silocheck docs/theory/walls.md#search-over-slip-angles).
N_GRID = 200
#: Absolute tolerance of the slip-angle refinement [deg].
ALPHA_XTOL = 1e-10
#: Largest number of depth points a wall stress profile may use.
MAX_PROFILE_POINTS = 50_000
#: Finest depth grid of a profile: H/PROFILE_DIVISIONS. Each depth costs a scan over about 250
#: slip angles, so a finer grid costs seconds without changing the forces it integrates.
PROFILE_DIVISIONS = 5000

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True)
class WedgeResult(Outcome):
    """Outcome of :func:`coulomb_wedge_force` (status, reason and warnings: :class:`Outcome`).

    Attributes
    ----------
    kappa : int
        -1 active, +1 passive.
    P : float or None
        Resultant wall force [N/m], inclined at phi_w to the normal of the back face
        (active: max over alpha; passive: min). Negative for an active cohesive fill that
        stands unsupported over this height.
    P_n : float or None
        Normal component P cos(phi_w) [N/m].
    P_t : float or None
        Component along the face P sin(phi_w) [N/m]; downwards on the wall when active,
        upwards when passive.
    alpha_deg : float or None
        Critical slip-plane angle above the horizontal [deg].
    """

    kappa: int
    P: float | None = None
    P_n: float | None = None
    P_t: float | None = None
    alpha_deg: float | None = None


@dataclass(frozen=True)
class _Wedge:
    """Validated inputs of the numerical wedge (surface relative to the top of the wall B)."""

    phi: float
    phi_w: float
    gamma: float
    kappa: int
    theta: float
    c: float
    c_w: float
    vx: np.ndarray
    vz: np.ndarray
    strips: tuple[tuple[float, float, float], ...]


def _validate_surface(surface, i: float) -> tuple[np.ndarray, np.ndarray]:
    if surface is None:
        if not (math.isfinite(i) and -90.0 < i < 90.0):
            raise DomainError(f"i = {i:g} deg is out of range: it must lie strictly between -90 and 90 deg")
        return np.array([0.0, 1.0]), np.array([0.0, math.tan(math.radians(i))])
    if i != 0.0:
        raise DomainError("give either the backfill slope i or a polyline surface, not both")
    pts = np.asarray(surface, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2 or not np.all(np.isfinite(pts)):
        raise DomainError("surface must be a list of at least two finite (x, z) points [m]")
    if pts[0, 0] != 0.0 or pts[0, 1] != 0.0:
        raise DomainError(f"surface must start at the top of the wall, (0, 0); got ({pts[0, 0]:g}, {pts[0, 1]:g}) m")
    if np.any(np.diff(pts[:, 0]) <= 0.0):
        raise DomainError("surface x coordinates must increase strictly (horizontal distance from the top of the wall)")
    return pts[:, 0].copy(), pts[:, 1].copy()


def _validate_strips(strips) -> tuple[tuple[float, float, float], ...]:
    out = []
    for n, strip in enumerate(strips):
        try:
            x1, x2, q = (float(v) for v in strip)
        except (TypeError, ValueError):
            raise DomainError(f"strip {n} must be a triple (x1 [m], x2 [m], q [Pa])") from None
        if not (math.isfinite(x1) and x1 >= 0.0 and x2 > x1 and not math.isnan(x2)):
            raise DomainError(f"strip {n} = ({x1:g}, {x2:g}) m is invalid: it needs 0 <= x1 < x2 (x2 may be inf)")
        if not (math.isfinite(q) and q >= 0.0):
            raise DomainError(f"strip {n} intensity q = {q:g} Pa is out of range: it must be finite and >= 0 Pa")
        out.append((x1, x2, q))
    return tuple(out)


def _surface_height(w: _Wedge, x):
    """Height of the surface above B at horizontal distance x >= 0 from B [m] (last segment extended)."""
    x = np.asarray(x, dtype=float)
    slope = (w.vz[-1] - w.vz[-2]) / (w.vx[-1] - w.vx[-2])
    inner = np.interp(x, w.vx, w.vz)
    return np.where(x > w.vx[-1], w.vz[-1] + (x - w.vx[-1]) * slope, inner)


def _prepare(H, phi, phi_w, gamma, kappa, theta, i, surface, c, c_w, strips) -> _Wedge | str:
    """Validate inputs; return the wedge, or the reason the method does not apply."""
    kappa_sign(kappa)
    positive("H", H, "m")
    angle_open("phi", phi)
    wall_friction(phi_w, phi)
    positive("gamma", gamma, "N/m^3")
    angle_open("theta", theta, -90.0, 90.0)
    non_negative("c", c, "Pa")
    non_negative("c_w", c_w, "Pa")
    vx, vz = _validate_surface(surface, i)
    w = _Wedge(phi, phi_w, gamma, kappa, theta, c, c_w, vx, vz, _validate_strips(strips))
    slopes = np.degrees(np.arctan(np.diff(vz) / np.diff(vx)))
    steep = np.abs(slopes) > phi * (1.0 + 1e-12)
    if steep[-1] or (c == 0.0 and np.any(steep)):
        j = int(np.argmax(steep)) if c == 0.0 else len(slopes) - 1
        what = "the backfill" if surface is None else f"surface segment {j}"
        extra = "" if c == 0.0 else " (it extends without limit, so no cohesion can hold it)"
        return (
            f"backfill unstable: {what} slopes at {slopes[j]:g} deg, steeper than phi = {phi:g} deg{extra}; "
            f"a cohesionless slope cannot stand steeper than its angle of friction, so no wedge applies"
        )
    heel_x = H * math.tan(math.radians(theta))
    if float(_surface_height(w, heel_x)) <= -H:
        raise DomainError("the heel of the wall lies above the backfill surface: the surface drops too steeply in front of the wall")
    return w


def _wedge_force(w: _Wedge, h, alpha):
    """Wall force P(h, alpha) [N/m], vectorised; NaN where the slip plane does not meet the surface.

    ``h`` has shape (n, 1) (heights of the wall [m]), ``alpha`` shape (n, m) [deg]. The
    surface vertices are relative to B; the heel of the wall of height h is A = (h tan(theta), -h).
    The slip plane from A meets the surface first at C = A + t (cos alpha, sin alpha); the wedge
    is the polygon A, B, vertices, C (area by the shoelace fan from A).
    """
    th = math.radians(w.theta)
    ax, az = h * math.tan(th), -h
    a = np.radians(alpha)
    dx, dz = np.cos(a)[..., None], np.sin(a)[..., None]  # (n, m, 1)
    rx, rz = (w.vx - ax[..., None]), (w.vz - az[..., None])  # (n, 1, M+1): vertices seen from A
    ex, ez = np.diff(w.vx), np.diff(w.vz)  # (M,)
    with np.errstate(divide="ignore", invalid="ignore"):
        den = dx * ez - dz * ex
        t = (rx[..., :-1] * ez - rz[..., :-1] * ex) / den
        s = (rx[..., :-1] * dz - rz[..., :-1] * dx) / den
    s_hi = np.ones(ex.shape)
    s_hi[-1] = np.inf  # the last segment continues without end
    ok = (den != 0.0) & (t > 0.0) & (s >= 0.0) & (s < s_hi)
    t = np.where(ok, t, np.inf)
    k = np.argmin(t, axis=-1)[..., None]
    t_c = np.take_along_axis(t, k, axis=-1)[..., 0]
    found = np.isfinite(t_c)
    t_c = np.where(found, t_c, 0.0)
    fan = rx[..., :-1] * rz[..., 1:] - rz[..., :-1] * rx[..., 1:]  # twice the fan triangles
    cum = np.concatenate([np.zeros(fan.shape[:-1] + (1,)), np.cumsum(fan, axis=-1)], axis=-1)
    cum_k = np.take_along_axis(np.broadcast_to(cum, t.shape[:-1] + (cum.shape[-1],)), k, axis=-1)[..., 0]
    rx_k = np.take_along_axis(np.broadcast_to(rx, t.shape[:-1] + (rx.shape[-1],)), k, axis=-1)[..., 0]
    rz_k = np.take_along_axis(np.broadcast_to(rz, t.shape[:-1] + (rz.shape[-1],)), k, axis=-1)[..., 0]
    area = -0.5 * (cum_k + t_c * (rx_k * dz[..., 0] - rz_k * dx[..., 0]))
    reach = ax + t_c * dx[..., 0]  # horizontal distance B -> C
    load = np.zeros_like(area)
    for x1, x2, q in w.strips:
        load = load + q * np.clip(np.minimum(reach, x2) - x1, 0.0, None)
    weight = w.gamma * area + load
    p, pw = math.radians(w.phi), math.radians(w.phi_w)
    wall_len = h / math.cos(th)
    kap = w.kappa
    num = weight * np.sin(a + kap * p) + kap * (w.c * t_c * math.cos(p) + w.c_w * wall_len * np.sin(a + kap * p - th))
    with np.errstate(divide="ignore", invalid="ignore"):
        force = num / np.cos(a + kap * (p + pw) - th)
    return np.where(found, force, np.nan)


def _lower_alpha(w: _Wedge, h: np.ndarray) -> np.ndarray:
    """Lowest slip angle [deg] that can meet the surface, per wall height (shape (n,))."""
    ax, az = h * math.tan(math.radians(w.theta)), -h
    last = math.degrees(math.atan2(w.vz[-1] - w.vz[-2], w.vx[-1] - w.vx[-2]))
    ang = np.degrees(np.arctan2(w.vz[None, 1:] - az[:, None], w.vx[None, 1:] - ax[:, None]))
    return np.minimum(ang.min(axis=1), last)


def _kink_angles(w: _Wedge, h: np.ndarray) -> np.ndarray:
    """Slip angles [deg] through surface vertices and strip edges, shape (n, K) (K may be 0)."""
    xs = list(w.vx[1:])
    for x1, x2, _q in w.strips:
        xs += [x for x in (x1, x2) if 0.0 < x < math.inf]
    if not xs:
        return np.empty((h.size, 0))
    xs = np.asarray(xs)
    zs = _surface_height(w, xs)
    ax, az = h * math.tan(math.radians(w.theta)), -h
    return np.degrees(np.arctan2(zs[None, :] - az[:, None], xs[None, :] - ax[:, None]))


def _objective(w: _Wedge, h, alpha):
    """Quantity to maximise: P (active) or -P (passive); -inf where inadmissible."""
    val = -w.kappa * _wedge_force(w, h, alpha)
    return np.where(np.isfinite(val), val, -np.inf)


def _scan(w: _Wedge, h: np.ndarray):
    """Grid + kink scan for every height; return (lo, hi, alpha_best, obj_best, left, right)."""
    lower = _lower_alpha(w, h)
    lo, hi = _alpha_bounds(w.phi, w.phi_w, w.theta, lower, w.kappa)
    lo = np.broadcast_to(np.asarray(lo, dtype=float), h.shape).copy()
    hi = np.broadcast_to(np.asarray(hi, dtype=float), h.shape).copy()
    u = (np.arange(N_GRID) + 0.5) / N_GRID
    grid = lo[:, None] + (hi - lo)[:, None] * u[None, :]
    kinks = _kink_angles(w, h)
    kinks = np.where((kinks > lo[:, None]) & (kinks < hi[:, None]), kinks, np.nan)
    alphas = np.sort(np.concatenate([grid, kinks], axis=1), axis=1)  # NaN sorts last
    obj = np.where(np.isnan(alphas), -np.inf, _objective(w, h[:, None], np.nan_to_num(alphas, nan=0.0)))
    j = np.argmax(obj, axis=1)
    rows = np.arange(h.size)
    n_valid = np.sum(~np.isnan(alphas), axis=1)
    left = np.where(j > 0, alphas[rows, np.maximum(j - 1, 0)], lo)
    right = np.where(j + 1 < n_valid, alphas[rows, np.minimum(j + 1, alphas.shape[1] - 1)], hi)
    return lo, hi, alphas[rows, j], obj[rows, j], left, right


def _golden_refine(w: _Wedge, h: np.ndarray, left: np.ndarray, right: np.ndarray):
    """Vectorised golden-section maximisation of the objective on [left, right] per height."""
    a, b = left.copy(), right.copy()
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    hh = h[:, None]
    fc = _objective(w, hh, c[:, None])[:, 0]
    fd = _objective(w, hh, d[:, None])[:, 0]
    while np.max(b - a) > ALPHA_XTOL:
        keep_left = fc > fd
        a = np.where(keep_left, a, c)
        b = np.where(keep_left, d, b)
        new = np.where(keep_left, b - _GOLDEN * (b - a), a + _GOLDEN * (b - a))
        fnew = _objective(w, hh, new[:, None])[:, 0]
        c, d = np.where(keep_left, new, d), np.where(keep_left, c, new)
        fc, fd = np.where(keep_left, fnew, fd), np.where(keep_left, fc, fnew)
    best_c = fc >= fd
    return np.where(best_c, c, d), np.where(best_c, fc, fd)


def _brent_refine(w: _Wedge, h: float, left: float, right: float) -> tuple[float, float]:
    """Bounded Brent maximisation of the objective on [left, right] for one wall height."""
    hh = np.array([[h]])

    def neg(alpha: float) -> float:
        val = float(_objective(w, hh, np.array([[alpha]]))[0, 0])
        return -val if math.isfinite(val) else math.inf

    res = brent_minimize(neg, left, right, xatol=ALPHA_XTOL)
    return float(res.x), -float(res.fun)


def _result(w: _Wedge, alpha: float, obj: float) -> WedgeResult:
    if not math.isfinite(obj):
        return WedgeResult(w.kappa, status="not_applicable", reason="no admissible slip plane gave a finite wall force on the alpha grid")
    force = -w.kappa * obj
    pw = math.radians(w.phi_w)
    notes: tuple[str, ...] = ()
    if w.kappa == -1 and force < 0.0:
        notes = ("P_A < 0: the cohesive fill stands without support over this height (tension cracks are not modelled)",)
    return WedgeResult(w.kappa, force, force * math.cos(pw), force * math.sin(pw), alpha, warnings=notes)


def coulomb_wedge_force(
    H: float,
    phi: float,
    phi_w: float,
    gamma: float,
    kappa: int = -1,
    *,
    theta: float = 0.0,
    i: float = 0.0,
    surface: Sequence[tuple[float, float]] | None = None,
    c: float = 0.0,
    c_w: float = 0.0,
    strips: Sequence[tuple[float, float, float]] = (),
) -> WedgeResult:
    """Active (max) or passive (min) wall force of the planar Coulomb wedge, found numerically.

    Nedderman (1992), sections 4.2-4.4 and 4.7 (fig. 4.28); silocheck docs/theory/walls.md#force-polygon-with-cohesion-and-adhesion.

    Force polygon (derived: silocheck docs/theory/walls.md#force-polygon-with-cohesion-and-adhesion; x horizontal into the fill, z up, heel A at the
    origin, face direction A -> B = (-sin theta, cos theta), slip plane A -> C = (cos a, sin a)).
    On the wedge act its weight W (soil plus the vertical surface load on B-C), the wall force
    P inclined at phi_w to the face normal, the slip-plane reaction R inclined at phi to the
    plane normal, the cohesive force c*L along the slip plane (L = |AC|) and the adhesive force
    c_w*L_w along the face (L_w = H/cos theta), both resisting the motion of the wedge.
    Active (wedge slides down): P = P (cos(theta + phi_w), sin(theta + phi_w)),
    R = R (-sin(a - phi), cos(a - phi)), c*L (cos a, sin a), c_w*L_w (-sin theta, cos theta).
    Resolving along (cos(a - phi), sin(a - phi)), normal to R, eliminates R:

        P = [W sin(a - phi) - c L cos(phi) - c_w L_w sin(a - phi - theta)] / cos(a - phi - phi_w - theta)

    Passive (wedge pushed up) reverses every friction and cohesion term:

        P = [W sin(a + phi) + c L cos(phi) + c_w L_w sin(a + phi - theta)] / cos(a + phi + phi_w - theta)

    With c = c_w = 0 these reduce to the cohesionless wedge that reproduces Coulomb/Mueller-Breslau
    (silocheck docs/theory/walls.md#closed-forms-for-a-general-wall).

    Search: a scan of ``N_GRID`` slip angles over the open admissible range (active
    (max(phi, i_low), 90 + theta), passive (i_low, 90 - phi - phi_w + theta), where i_low is the
    lowest angle at which a slip plane can meet the surface), plus the kink angles (planes
    through every surface vertex and strip edge); the best point is refined with bounded Brent
    minimisation between its neighbours, and the best scanned value is kept if it is better.

    Parameters
    ----------
    H : float
        Vertical height of the wall [m], > 0.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= phi.
    gamma : float
        Weight density [N/m^3], > 0.
    kappa : int
        -1 active, +1 passive.
    theta : float
        Inclination of the back face from the vertical [deg], > 0 when leaning away from the fill.
    i : float
        Slope of a planar backfill [deg] (ignored with ``surface``, which then needs i = 0).
    surface : sequence of (x, z), optional
        Top surface as a polyline [m]: x is the horizontal distance from the top of the wall B
        into the fill, z the height above B. It must start at (0, 0), with x strictly
        increasing; the last segment continues without end (e.g. a heap at the angle of repose
        and then flat: [(0, 0), (L, L tan(i)), (L + 1, L tan(i))]).
    c : float
        Cohesion of the fill on the slip plane [Pa], >= 0.
    c_w : float
        Adhesion on the wall [Pa], >= 0.
    strips : sequence of (x1, x2, q)
        Vertical surcharges q [Pa] per unit horizontal area between horizontal distances
        x1 < x2 [m] from the top of the wall (uniform: (0, inf, q); strip of width b: (0, b, q)).

    Returns
    -------
    WedgeResult
        status "not_applicable" if a cohesionless surface segment (or the unbounded last
        segment) is steeper than phi, or if no passive slip plane is admissible; "failed" if no
        finite force was found; otherwise "ok" with P, P_n, P_t and alpha_deg.

    >>> r = coulomb_wedge_force(1.0, 30.0, 20.0, 2.0)
    >>> round(r.P_n, 6), round(r.alpha_deg, 2)  # gamma h^2 f_max/2 = f_max; N92 section 4.8: alpha_m = 55.98
    (0.279384, 55.98)
    """
    w = _prepare(H, phi, phi_w, gamma, kappa, theta, i, surface, c, c_w, strips)
    if isinstance(w, str):
        return WedgeResult(kappa, status="not_applicable", reason=w)
    h = np.array([float(H)])
    lo, hi, a_grid, f_grid, left, right = _scan(w, h)
    if not lo[0] < hi[0]:
        return WedgeResult(kappa, status="not_applicable", reason=_empty_range_reason(w, lo[0], hi[0]))
    if not math.isfinite(f_grid[0]):
        return _result(w, float(a_grid[0]), float(f_grid[0]))
    a_ref, f_ref = _brent_refine(w, float(H), float(left[0]), float(right[0]))
    if f_ref > f_grid[0]:
        return _result(w, a_ref, f_ref)
    return _result(w, float(a_grid[0]), float(f_grid[0]))


def _empty_range_reason(w: _Wedge, lo: float, hi: float) -> str:
    mode = "passive" if w.kappa == 1 else "active"
    return (
        f"no admissible {mode} slip plane: the range of alpha ({lo:g}, {hi:g}) deg is empty for phi = {w.phi:g}, "
        f"phi_w = {w.phi_w:g}, theta = {w.theta:g} deg"
    )


@dataclass(frozen=True)
class WedgeProfile(Outcome):
    """Wall stress profile of :func:`wedge_wall_stress_profile` (status, reason and warnings: :class:`Outcome`).

    Attributes
    ----------
    depth : numpy.ndarray or None
        Vertical depth h below the top of the wall [m], from 0 to H.
    P_n : numpy.ndarray or None
        Normal wall force on the sub-wall from the top down to depth h [N/m] (0 at h = 0).
    sigma_w : numpy.ndarray or None
        Wall normal stress [Pa], cos(theta) dP_n/dh (the force per unit length of the face).
    alpha_deg : numpy.ndarray or None
        Critical slip angle of each sub-wall [deg] (NaN at h = 0, where there is no wedge).
    resultant_depth : float or None
        Depth of the point of application of the resultant below the top [m],
        integral(sigma_w h dh)/integral(sigma_w dh); None when integral(sigma_w dh) <= 0.
    """

    depth: np.ndarray | None = None
    P_n: np.ndarray | None = None
    sigma_w: np.ndarray | None = None
    alpha_deg: np.ndarray | None = None
    resultant_depth: float | None = None


def _profile_step(w: _Wedge, H: float, max_step: float | None) -> tuple[float, tuple[str, ...]]:
    """The depth step: H/400, b/200 of every strip and segment, max_step; never finer than H/PROFILE_DIVISIONS."""
    features = [x2 - x1 for x1, x2, _q in w.strips if math.isfinite(x2)]
    features += [x1 for x1, _x2, _q in w.strips if x1 > 0.0]
    features += list(np.hypot(np.diff(w.vx), np.diff(w.vz))[:-1])
    step = min([H / 400.0] + [f / 200.0 for f in features])
    if max_step is not None:
        positive("max_step", max_step, "m")
        step = min(step, max_step)
    finest = H / PROFILE_DIVISIONS
    if step < finest:
        asked = "max_step" if max_step is not None and max_step <= step else "the narrowest strip or surface segment"
        note = (
            f"the depth step is limited to H/{PROFILE_DIVISIONS} = {finest:.3g} m ({PROFILE_DIVISIONS + 1} depths); {asked} asked for "
            f"{step:.3g} m, which would take {math.ceil(H / step) + 1} depths for no change in the forces"
        )
        return finest, (note,)
    return step, ()


def wedge_wall_stress_profile(
    H: float,
    phi: float,
    phi_w: float,
    gamma: float,
    kappa: int = -1,
    *,
    theta: float = 0.0,
    i: float = 0.0,
    surface: Sequence[tuple[float, float]] | None = None,
    c: float = 0.0,
    c_w: float = 0.0,
    strips: Sequence[tuple[float, float, float]] = (),
    max_step: float | None = None,
) -> WedgeProfile:
    """Wall normal stress sigma_w(h) = dP_n/dh from the planar wedge of every sub-wall.

    Nedderman (1992), section 4.7, Eq. (4.7.13) generalised (silocheck docs/theory/walls.md#wall-stress-from-the-wedge-force).

    P_n(h) is the critical wedge force on the sub-wall from the top of the wall down to depth h,
    found at each depth as in :func:`coulomb_wedge_force` (grid + kink candidates; the
    refinement is a vectorised golden-section search over all depths at once). Where a strip
    surcharge puts the maximiser on the plane through its edge the envelope theorem fails, so
    sigma_w is the central difference of P_n(h) on a uniform grid whose spacing is at most
    H/400, b/200 for the narrowest strip width or offset b, and 1/200 of the shortest finite
    surface segment. sigma_w need not be monotonic. For an inclined face sigma_w is per unit
    length of the face: cos(theta) dP_n/dh.

    Parameters
    ----------
    H, phi, phi_w, gamma, kappa, theta, i, surface, c, c_w, strips
        As in :func:`coulomb_wedge_force` (SI: m, deg, N/m^3, Pa).
    max_step : float, optional
        Upper bound on the depth step [m].

    Returns
    -------
    WedgeProfile
        depth [m], P_n [N/m], sigma_w [Pa], alpha_deg [deg] and the resultant depth [m].

    >>> prof = wedge_wall_stress_profile(2.0, 30.0, 20.0, 1.0)
    >>> round(float(prof.sigma_w[-1]) / 2.0, 6), round(prof.resultant_depth, 4)  # (4.7.13): f_max; 2H/3
    (0.279384, 1.3333)
    """
    w = _prepare(H, phi, phi_w, gamma, kappa, theta, i, surface, c, c_w, strips)
    if isinstance(w, str):
        return WedgeProfile(status="not_applicable", reason=w)
    step, step_notes = _profile_step(w, H, max_step)
    n = math.ceil(H / step)
    if n + 1 > MAX_PROFILE_POINTS:
        return WedgeProfile(
            status="failed",
            reason=f"the depth grid would need {n + 1} points (more than {MAX_PROFILE_POINTS}); the strips or segments are too narrow for H = {H:g} m",
        )
    depth = np.linspace(0.0, H, n + 1)
    h = depth[1:]
    lo, hi, a_grid, f_grid, left, right = _scan(w, h)
    if np.any(lo >= hi):
        k = int(np.argmax(lo >= hi))
        return WedgeProfile(status="not_applicable", reason=_empty_range_reason(w, lo[k], hi[k]) + f" at depth {h[k]:g} m")
    if not np.all(np.isfinite(f_grid)):
        k = int(np.argmax(~np.isfinite(f_grid)))
        return WedgeProfile(status="not_applicable", reason=f"no admissible slip plane gave a finite wall force at depth {h[k]:g} m")
    a_ref, f_ref = _golden_refine(w, h, left, right)
    better = f_ref > f_grid
    alpha = np.concatenate([[np.nan], np.where(better, a_ref, a_grid)])
    force = -w.kappa * np.where(better, f_ref, f_grid)
    p_n = np.concatenate([[0.0], force * math.cos(math.radians(phi_w))])
    sigma = math.cos(math.radians(theta)) * np.gradient(p_n, depth, edge_order=2)
    total = np.trapezoid(sigma, depth)
    where = float(np.trapezoid(sigma * depth, depth) / total) if total > 0.0 else None
    notes = step_notes + (() if where is not None else ("the integrated wall stress is not positive, so the resultant has no point of application",))
    return WedgeProfile(depth, p_n, sigma, alpha, where, warnings=notes)
