"""Coulomb's method of wedges for retaining walls: the closed forms.

Nedderman (1992), sections 4.2-4.4 and 4.7; silocheck docs/theory/walls.md#coulomb-wedges-vertical-wall-and-horizontal-fill.

For a vertical wall and a horizontal fill: the active f(alpha), alpha_m and f_max
(4.2.21)-(4.2.25), and the passive f_P(alpha), f_P,min and alpha_p (4.3.1) with their [derived]
forms. For a general wall inclination theta and backfill slope i: the Coulomb/Mueller-Breslau
K_a and K_p, the critical slip angle [derived] and the wall force with a uniform surcharge.
The numerical wedge is in :mod:`silocheck.theory.wedge_numerical`; the slip-plane estimates and
the trust diagnostics are in :mod:`silocheck.theory.slip_planes`.

Conventions (silocheck docs/theory/walls.md#sign-conventions): the heel of the back face is A, its top B; theta is
the inclination of the back face from the vertical, **positive when the face leans away from the
fill** (the fill rests on the face); i is the backfill slope, **positive when it rises away from
the wall**; alpha is the angle of the slip plane through A above the horizontal. Angles in deg,
lengths in m, gamma in N/m^3, stresses and surcharges in Pa, forces in N per metre run of wall.
kappa = -1 is active (P = max over alpha), kappa = +1 passive (P = min over alpha).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from silocheck.errors import DomainError, NotApplicable
from silocheck.theory._domain import angle_open, kappa_sign, non_negative, positive, wall_friction
from silocheck.theory.outcome import Outcome
from silocheck.theory.roots import brent_minimize

# --------------------------------------------------------------------------------------------
# 1. Vertical wall, horizontal fill
# --------------------------------------------------------------------------------------------


def wedge_active_factor(alpha: float, phi: float, phi_w: float) -> float:
    """Coulomb's active wedge factor f(alpha) = 2 P_n/(gamma h^2) for a trial slip plane.

    Nedderman (1992), Eq. (4.2.21) ((4.2.5) with phi_w = phi).

    Parameters
    ----------
    alpha : float
        Slip-plane angle above the horizontal [deg], phi <= alpha <= 90.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= phi.

    Returns
    -------
    float
        f = cot(alpha)/(tan(phi_w) + cot(alpha - phi)) [-]; 0 at both ends of the range (the
        limits alpha -> phi and alpha -> 90 deg are returned exactly).

    >>> round(wedge_active_factor(65.0, 40.0, 0.0), 3)  # N92 Table 4.2, phi_w = 0: f(alpha_T) = 0.217
    0.217
    """
    angle_open("phi", phi)
    wall_friction(phi_w, phi)
    if not (math.isfinite(alpha) and phi <= alpha <= 90.0):
        raise DomainError(f"alpha = {alpha:g} deg is out of range: an active slip plane must lie between phi = {phi:g} and 90 deg")
    if alpha == phi or alpha == 90.0:
        return 0.0  # the limit: no friction mobilised (alpha = phi) or no wedge (alpha = 90)
    a = math.radians(alpha)
    return (1.0 / math.tan(a)) / (math.tan(math.radians(phi_w)) + 1.0 / math.tan(a - math.radians(phi)))


def _k_ratio(phi: float, phi_w: float) -> float:
    angle_open("phi", phi)
    wall_friction(phi_w, phi)
    return math.tan(math.radians(phi_w)) / math.tan(math.radians(phi))


def wedge_active_slip_angle(phi: float, phi_w: float) -> float:
    """Angle alpha_m of the critical active slip plane, vertical wall, horizontal fill.

    Nedderman (1992), Eqs. (4.2.23)-(4.2.24) (the lower root of (4.2.22) is rejected).

    Parameters
    ----------
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= phi.

    Returns
    -------
    float
        alpha_m [deg], tan(alpha_m) = tan(phi) + sec(phi)/sqrt(1 + k), k = tan(phi_w)/tan(phi);
        45 + phi/2 for a smooth wall.

    >>> round(wedge_active_slip_angle(30.0, 20.0), 2)  # N92 section 4.8: alpha_m = 55.98 deg
    55.98
    """
    k = _k_ratio(phi, phi_w)
    r = math.radians(phi)
    return math.degrees(math.atan(math.tan(r) + 1.0 / (math.cos(r) * math.sqrt(1.0 + k))))


def wedge_active_factor_max(phi: float, phi_w: float) -> float:
    """Maximum active wedge factor f_max = f(alpha_m), vertical wall, horizontal fill.

    Nedderman (1992), Eq. (4.2.25); the wall normal stress is sigma_w = gamma h f_max (4.7.13).

    Parameters
    ----------
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= phi.

    Returns
    -------
    float
        f_max = cos^2(phi)/(1 + sqrt(1 + k) sin(phi))^2 [-]; K_A for a smooth wall.

    >>> round(wedge_active_factor_max(40.0, 20.0), 3)  # N92 Table 4.2: f(alpha_m) = 0.187
    0.187
    """
    k = _k_ratio(phi, phi_w)
    r = math.radians(phi)
    return math.cos(r) ** 2 / (1.0 + math.sqrt(1.0 + k) * math.sin(r)) ** 2


def wedge_passive_factor(alpha: float, phi: float, phi_w: float) -> float:
    """Coulomb's passive wedge factor f_P(alpha) = 2 P_n/(gamma h^2) for a trial slip plane.

    Nedderman (1992), Eq. (4.3.1) [reconstructed].

    Parameters
    ----------
    alpha : float
        Slip-plane angle above the horizontal [deg], 0 < alpha < 90 - phi - phi_w.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= phi.

    Returns
    -------
    float
        f_P = cot(alpha)/(cot(alpha + phi) - tan(phi_w)) [-], positive on the open range and
        unbounded at both ends.

    >>> round(wedge_passive_factor(30.0, 30.0, 0.0), 12)  # smooth wall at alpha = 45 - phi/2: K_P = 3
    3.0
    """
    angle_open("phi", phi)
    wall_friction(phi_w, phi)
    top = 90.0 - phi - phi_w
    if not (math.isfinite(alpha) and 0.0 < alpha < top):
        raise DomainError(
            f"alpha = {alpha:g} deg is out of range: a passive slip plane must lie strictly between 0 and 90 - phi - phi_w = {top:g} deg"
        )
    a = math.radians(alpha)
    return (1.0 / math.tan(a)) / (1.0 / math.tan(a + math.radians(phi)) - math.tan(math.radians(phi_w)))


def _passive_root_term(phi: float, phi_w: float) -> float:
    k = _k_ratio(phi, phi_w)
    term = math.sqrt(1.0 + k) * math.sin(math.radians(phi))
    if term >= 1.0 or phi + phi_w >= 90.0:  # the same condition; the second is exact at the boundary
        raise NotApplicable(
            f"no passive wedge for phi = {phi:g} deg, phi_w = {phi_w:g} deg: sqrt(1 + k) sin(phi) = {term:.6g} >= 1 "
            f"(phi_w >= 90 - phi), so no slip plane satisfies 0 < alpha < 90 - phi - phi_w and the planar "
            f"wedge gives no finite passive force"
        )
    return term


def wedge_passive_factor_min(phi: float, phi_w: float) -> float:
    """Minimum passive wedge factor f_P,min, vertical wall, horizontal fill.

    Nedderman (1992), Eq. (4.3.4) minimised in closed form [derived: silocheck docs/theory/walls.md#passive-closed-form].

    Derived by setting d f_P/d alpha = 0 in (4.3.1); it equals K_p cos(phi_w) of the
    Coulomb/Mueller-Breslau formula with theta = i = 0. Indicative only (Nedderman (1992) section 4.6).

    Parameters
    ----------
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= phi.

    Returns
    -------
    float
        f_P,min = cos^2(phi)/(1 - sqrt(1 + k) sin(phi))^2 [-]; K_P for a smooth wall.

    Raises
    ------
    NotApplicable
        If sqrt(1 + k) sin(phi) >= 1 (then phi_w >= 90 - phi and no passive slip plane exists).

    >>> round(wedge_passive_factor_min(30.0, 20.0), 5)  # cases.json N92-4.2-alpha-m-phi30-phiw20
    5.73716
    """
    term = _passive_root_term(phi, phi_w)
    return math.cos(math.radians(phi)) ** 2 / (1.0 - term) ** 2


def wedge_passive_slip_angle(phi: float, phi_w: float) -> float:
    """Angle alpha_p of the critical passive slip plane, vertical wall, horizontal fill.

    silocheck docs/theory/walls.md#passive-closed-form [derived] (stationary point of (4.3.1)).

    Parameters
    ----------
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= phi.

    Returns
    -------
    float
        alpha_p [deg], tan(alpha_p) = -tan(phi) + sec(phi)/sqrt(1 + k); 45 - phi/2 when smooth.

    >>> round(wedge_passive_slip_angle(30.0, 20.0), 3)  # cases.json N92-4.2-alpha-m-phi30-phiw20
    18.106
    """
    _passive_root_term(phi, phi_w)
    k = _k_ratio(phi, phi_w)
    r = math.radians(phi)
    return math.degrees(math.atan(-math.tan(r) + 1.0 / (math.cos(r) * math.sqrt(1.0 + k))))


# --------------------------------------------------------------------------------------------
# 2. General wall and backfill: Coulomb/Mueller-Breslau closed forms
# --------------------------------------------------------------------------------------------


def _check_general(phi: float, phi_w: float, theta: float, i: float) -> None:
    angle_open("phi", phi)
    wall_friction(phi_w, phi)
    angle_open("theta", theta, -90.0, 90.0)
    if not math.isfinite(i):
        raise DomainError(f"i = {i:g} deg is out of range: the backfill slope must be finite")
    if abs(i) > phi:
        raise NotApplicable(
            f"backfill slope i = {i:g} deg is steeper than phi = {phi:g} deg: a cohesionless backfill cannot "
            f"stand steeper than its angle of friction, so the backfill itself is unstable and no wedge applies"
        )


def coulomb_active_coefficient(phi: float, phi_w: float, theta: float = 0.0, i: float = 0.0) -> float:
    """Coulomb/Mueller-Breslau active coefficient K_a = 2 P_A/(gamma H^2).

    Coulomb (1776) and Mueller-Breslau (1906); Nedderman (1992) section 4.4; signs:
    silocheck docs/theory/walls.md#closed-forms-for-a-general-wall.

    P_A is the total active force, inclined at phi_w to the normal of the back face; H is the
    vertical height of the wall.

    Parameters
    ----------
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= phi.
    theta : float
        Inclination of the back face from the vertical [deg], -90 < theta < 90; > 0 when the
        face leans away from the fill.
    i : float
        Backfill slope [deg], |i| <= phi; > 0 when the fill rises away from the wall.

    Returns
    -------
    float
        K_a [-]; for theta = i = 0 it equals f_max/cos(phi_w) (4.2.25).

    Raises
    ------
    NotApplicable
        If |i| > phi (the backfill itself is unstable).

    >>> round(coulomb_active_coefficient(30.0, 20.0, theta=10.0), 6)  # cases.json PHYS-wedge-closed-form-vs-numerical
    0.376902
    """
    _check_general(phi, phi_w, theta, i)
    p, pw, t, ii = (math.radians(v) for v in (phi, phi_w, theta, i))
    den = math.cos(t + pw) * math.cos(t - ii)
    if den <= 0.0:
        raise DomainError(f"theta = {theta:g} deg is out of range: cos(theta + phi_w) and cos(theta - i) must be > 0")
    root = math.sqrt(math.sin(p + pw) * math.sin(p - ii) / den)
    return math.cos(p - t) ** 2 / (math.cos(t) ** 2 * math.cos(t + pw) * (1.0 + root) ** 2)


def coulomb_passive_coefficient(phi: float, phi_w: float, theta: float = 0.0, i: float = 0.0) -> float:
    """Coulomb/Mueller-Breslau passive coefficient K_p = 2 P_P/(gamma H^2) (planar wedge).

    Coulomb (1776) and Mueller-Breslau (1906); Nedderman (1992) section 4.4; signs:
    silocheck docs/theory/walls.md#closed-forms-for-a-general-wall.

    Indicative only: the passive slip surface curves and a planar wedge overestimates K_p when
    phi_w > 0 (Nedderman (1992) section 4.6).

    Parameters
    ----------
    phi, phi_w, theta, i : float
        As in :func:`coulomb_active_coefficient` [deg].

    Returns
    -------
    float
        K_p [-]; for theta = i = 0 it equals f_P,min/cos(phi_w).

    Raises
    ------
    NotApplicable
        If |i| > phi, or if the root term sqrt(sin(phi + phi_w) sin(phi + i)/(cos(phi_w - theta)
        cos(i - theta))) >= 1 (no admissible passive slip plane, no finite minimum).

    >>> round(coulomb_passive_coefficient(30.0, 10.0), 4)  # cases.json PHYS-wedge-closed-form-vs-numerical
    4.1433
    """
    _check_general(phi, phi_w, theta, i)
    p, pw, t, ii = (math.radians(v) for v in (phi, phi_w, theta, i))
    den = math.cos(pw - t) * math.cos(ii - t)
    if den <= 0.0:
        raise DomainError(f"theta = {theta:g} deg is out of range: cos(phi_w - theta) and cos(i - theta) must be > 0")
    root = math.sqrt(math.sin(p + pw) * math.sin(p + ii) / den)
    # root >= 1 exactly when the admissible range (i, 90 - phi - phi_w + theta) is empty; the
    # second test decides the boundary case, where rounding may leave root just below 1
    if root >= 1.0 or i >= 90.0 - phi - phi_w + theta:
        raise NotApplicable(
            f"no passive wedge for phi = {phi:g}, phi_w = {phi_w:g}, theta = {theta:g}, i = {i:g} deg: the root term "
            f"of K_p is {root:.6g} >= 1, so no admissible slip plane exists and the planar wedge gives no finite minimum"
        )
    return math.cos(p + t) ** 2 / (math.cos(t) ** 2 * math.cos(pw - t) * (1.0 - root) ** 2)


def coulomb_wall_force(k: float, H: float, gamma: float, q: float = 0.0, theta: float = 0.0, i: float = 0.0) -> float:
    """Wall force P = K (gamma H^2/2 + q H cos(i) cos(theta)/cos(theta - i)) for a planar backfill.

    Nedderman (1992), Eq. (4.7.5) generalised [derived:
    silocheck docs/theory/walls.md#uniform-surcharge-on-a-sloping-backfill].

    The uniform surcharge q acts per unit horizontal area on the whole backfill. The wedge
    weight and the surcharge on it are both proportional to the length BC of the backfill cut
    off by the slip plane, so the critical slip plane is unchanged and the same K applies.

    Parameters
    ----------
    k : float
        K_a or K_p [-], > 0.
    H : float
        Vertical height of the wall [m], > 0.
    gamma : float
        Weight density [N/m^3], > 0.
    q : float
        Uniform vertical surcharge [Pa], >= 0.
    theta, i : float
        Wall inclination and backfill slope [deg] (signs: silocheck docs/theory/walls.md#sign-conventions).

    Returns
    -------
    float
        P [N/m], inclined at phi_w to the normal of the back face.

    >>> k = coulomb_active_coefficient(35.0, 20.0, theta=10.0, i=15.0)
    >>> round(coulomb_wall_force(k, 2.0, 1.0, q=0.7, theta=10.0, i=15.0), 6)  # cases.json PHYS-wedge-closed-form-vs-numerical
    1.324126
    """
    positive("k", k, "-")
    positive("H", H, "m")
    positive("gamma", gamma, "N/m^3")
    non_negative("q", q, "Pa")
    angle_open("theta", theta, -90.0, 90.0)
    t, ii = math.radians(theta), math.radians(i)
    if math.cos(t - ii) <= 0.0:
        raise DomainError(f"theta - i = {theta - i:g} deg is out of range: it must lie strictly between -90 and 90 deg")
    return k * (0.5 * gamma * H * H + q * H * math.cos(ii) * math.cos(t) / math.cos(t - ii))


def wall_force_from_normal(force_normal: float, phi_w: float) -> float:
    """The wall force P from its component normal to the wall, P = P_n/cos(phi_w).

    Nedderman (1992), section 4.2: the resultant on the wall is inclined at phi_w to the wall
    normal, so P_n = P cos(phi_w) (silocheck docs/theory/walls.md#sign-conventions).

    Parameters
    ----------
    force_normal : float
        P_n, the force normal to the wall [N/m], finite.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w < 90.

    Returns
    -------
    float
        P [N/m], inclined at phi_w to the wall normal.

    >>> round(wall_force_from_normal(1000.0, 60.0), 9)
    2000.0
    """
    if not math.isfinite(force_normal):
        raise DomainError(f"force_normal = {force_normal:g} N/m is not a finite number")
    if not (math.isfinite(phi_w) and 0.0 <= phi_w < 90.0):
        raise DomainError(f"phi_w = {phi_w:g} deg is out of range: it must lie between 0 and 90 deg (90 excluded)")
    return force_normal / math.cos(math.radians(phi_w))


def _alpha_bounds(phi: float, phi_w: float, theta: float, lower, kappa: int):
    """Open range of admissible slip angles [deg] given the lowest alpha the surface allows (float or array)."""
    if kappa == -1:
        return np.maximum(phi, lower), 90.0 + theta
    return lower, 90.0 - phi - phi_w + theta


def coulomb_critical_slip_angle(phi: float, phi_w: float, kappa: int, theta: float = 0.0, i: float = 0.0) -> float:
    """Critical planar slip angle of the Coulomb wedge for a general wall and planar backfill.

    silocheck docs/theory/walls.md#critical-slip-angle-for-a-general-wall [derived]; reduces to (4.2.23) and to alpha_p for theta = i = 0.

    Derivation: with a = alpha + kappa phi and t = tan(a), the wedge force is proportional to G(t) = t (c1 - s1 t)/((s2 + c2 t)(c3 + s3 t)) with
    (c1, s1) = cos, sin of A1, (c2, s2) of A2, (c3, s3) of A3 and
    active A1 = phi - theta, A2 = phi - i, A3 = phi_w + theta;
    passive A1 = -(phi + theta), A2 = -(phi + i), A3 = theta - phi_w.
    G'(t) = 0 reduces to the quadratic (c1 d2 + s1 d1) t^2 + 2 s1 d0 t - c1 d0 = 0 with
    d0 = s2 c3, d1 = cos(A2 - A3), d2 = c2 s3 (the cubic terms cancel). The root inside the
    admissible range that maximises (active) or minimises (passive) the force is returned.

    Parameters
    ----------
    phi, phi_w : float
        Angles of internal and wall friction [deg], 0 <= phi_w <= phi < 90.
    kappa : int
        -1 active, +1 passive.
    theta, i : float
        Wall inclination and backfill slope [deg] (signs: silocheck docs/theory/walls.md#sign-conventions), |i| <= phi.

    Returns
    -------
    float
        alpha [deg] above the horizontal (may be negative in passive cases with i < 0).

    >>> round(coulomb_critical_slip_angle(30.0, 20.0, -1), 2)  # N92 section 4.8: alpha_m = 55.98 deg
    55.98
    """
    kappa_sign(kappa)
    if kappa == 1:
        coulomb_passive_coefficient(phi, phi_w, theta, i)  # raises NotApplicable outside its domain
        a1, a2, a3 = -(phi + theta), -(phi + i), theta - phi_w
    else:
        coulomb_active_coefficient(phi, phi_w, theta, i)
        a1, a2, a3 = phi - theta, phi - i, phi_w + theta
    r1, r2, r3 = (math.radians(v) for v in (a1, a2, a3))
    c1, s1, c2, s2, c3, s3 = math.cos(r1), math.sin(r1), math.cos(r2), math.sin(r2), math.cos(r3), math.sin(r3)
    d0, d1, d2 = s2 * c3, math.cos(r2 - r3), c2 * s3
    qa, qb, qc = c1 * d2 + s1 * d1, 2.0 * s1 * d0, -c1 * d0
    if abs(qa) < 1e-14:
        roots = [-qc / qb]
    else:
        disc = math.sqrt(max(qb * qb - 4.0 * qa * qc, 0.0))  # max() absorbs rounding at a double root
        roots = [(-qb + disc) / (2.0 * qa), (-qb - disc) / (2.0 * qa)]
    lo, hi = _alpha_bounds(phi, phi_w, theta, i, kappa)
    best = None
    for t in roots:
        alpha = math.degrees(math.atan(t)) - kappa * phi
        for cand in (alpha, alpha + 180.0, alpha - 180.0):
            if lo < cand < hi:
                g = _planar_force_shape(cand, phi, phi_w, theta, i, kappa)
                if best is None or -kappa * g > -kappa * best[1]:
                    best = (cand, g)
    if best is None:
        raise NotApplicable(f"no stationary slip plane inside the admissible range ({lo:g}, {hi:g}) deg")
    return best[0]


def _planar_force_shape(alpha: float, phi: float, phi_w: float, theta: float, i: float, kappa: int) -> float:
    """2 P/(gamma H^2) for a planar backfill and a trial slip angle (silocheck docs/theory/walls.md#force-polygon-with-cohesion-and-adhesion)."""
    a, p, pw, t, ii = (math.radians(v) for v in (alpha, phi, phi_w, theta, i))
    w = math.cos(t - ii) * math.cos(a - t) / (math.cos(t) ** 2 * math.sin(a - ii))
    return w * math.sin(a + kappa * p) / math.cos(a + kappa * (p + pw) - t)


def surcharged_wedge_force_factor(P_n: float, gamma: float, H: float, q0: float = 0.0) -> float:
    """The force factor f of a wall force: P_n = (gamma H^2/2 + Q0 H) f.

    Nedderman (1992), Eq. (4.7.5); for a vertical wall and a horizontal fill f is f_max of (4.2.25).

    Parameters
    ----------
    P_n : float
        Normal wall force per metre run [N/m].
    gamma : float
        Weight density [N/m^3], > 0.
    H : float
        Wall height [m], > 0.
    q0 : float
        Uniform surcharge [Pa], >= 0.

    >>> surcharged_wedge_force_factor(27000.0, 18000.0, 3.0)  # (18e3 * 9/2) f = 27e3
    0.3333333333333333
    """
    positive("gamma", gamma, "N/m^3")
    positive("H", H, "m")
    non_negative("q0", q0, "Pa")
    return P_n / (gamma * H**2 / 2.0 + q0 * H)


# --------------------------------------------------------------------------------------------
# 3. Pseudo-static earthquake loads: Mononobe-Okabe
# --------------------------------------------------------------------------------------------

#: Grid points of the slip-angle scan of the pseudo-static wedge before the Brent refinement.
SEISMIC_GRID = 400
#: Absolute tolerance of the slip-angle refinement of the pseudo-static wedge [deg].
SEISMIC_ALPHA_XTOL = 1e-10


def _check_seismic(kh: float, kv: float) -> None:
    if not (math.isfinite(kh) and 0.0 <= kh < 1.0):
        raise DomainError(f"k_h = {kh:g} is out of range: the horizontal seismic coefficient must lie in 0 <= k_h < 1")
    if not (math.isfinite(kv) and -1.0 < kv < 1.0):
        raise DomainError(f"k_v = {kv:g} is out of range: the vertical seismic coefficient must lie in -1 < k_v < 1")


def seismic_inertia_angle(kh: float, kv: float = 0.0) -> float:
    """Angle psi of the pseudo-static body force from the vertical, psi = atan(k_h/(1 - k_v)).

    Mononobe & Matsuo (1929); Okabe (1926); Kramer (1996) section 11.6.

    The wedge carries its weight W, the horizontal inertia force k_h W and the vertical inertia
    force k_v W (upwards for k_v > 0); their resultant W sqrt((1 - k_v)^2 + k_h^2) is inclined
    at psi to the vertical.

    Parameters
    ----------
    kh : float
        Horizontal seismic coefficient k_h = a_h/g [-], 0 <= k_h < 1.
    kv : float
        Vertical seismic coefficient k_v = a_v/g [-], -1 < k_v < 1; > 0 when the inertia force
        acts upwards.

    Returns
    -------
    float
        psi [deg].

    >>> round(math.radians(seismic_inertia_angle(0.24, -0.12)), 10)  # EN 1998-5 Annex E: atan(0.24/1.12) = 0.2110933332 rad
    0.2110933332
    """
    _check_seismic(kh, kv)
    return math.degrees(math.atan2(kh, 1.0 - kv))


def _seismic_limit(phi: float, i: float, psi: float, kappa: int) -> None:
    """Raise NotApplicable where the inclined body force leaves the backfill without a wedge solution."""
    margin = phi - i - psi if kappa == -1 else phi + i - psi
    if margin < 0.0:
        sign = "-" if kappa == -1 else "+"
        state = "active" if kappa == -1 else "passive"
        raise NotApplicable(
            f"phi {sign} i - psi = {phi:g} {sign} {i:g} - {psi:.4g} = {margin:.4g} deg < 0: the pseudo-static body force, inclined at psi = "
            f"atan(k_h/(1 - k_v)) to the vertical, makes the backfill itself slide, so the {state} wedge of Mononobe-Okabe has no solution"
        )


def mononobe_okabe_active_coefficient(phi: float, phi_w: float, kh: float, kv: float = 0.0, theta: float = 0.0, i: float = 0.0) -> float:
    """Mononobe-Okabe pseudo-static active coefficient K_AE, P_AE = K_AE (1 - k_v) gamma H^2/2.

    Okabe (1926); Mononobe & Matsuo (1929); Kramer (1996) section 11.6; EN 1998-5:2004 Annex E;
    signs: silocheck docs/theory/walls.md#pseudo-static-earthquake-loads-mononobe-okabe.

    K_AE = cos^2(phi - theta - psi) / (cos(psi) cos^2(theta) cos(phi_w + theta + psi)
    (1 + sqrt(sin(phi + phi_w) sin(phi - i - psi) / (cos(phi_w + theta + psi) cos(i - theta))))^2)
    with psi = atan(k_h/(1 - k_v)); k_h = k_v = 0 gives Coulomb's K_a exactly. P_AE is inclined at
    phi_w to the normal of the back face, like the static thrust.

    Parameters
    ----------
    phi, phi_w : float
        Angles of internal and wall friction [deg], 0 <= phi_w <= phi < 90.
    kh, kv : float
        Seismic coefficients [-] (:func:`seismic_inertia_angle`).
    theta, i : float
        Wall inclination and backfill slope [deg] (signs: silocheck docs/theory/walls.md#sign-conventions).

    Returns
    -------
    float
        K_AE [-].

    Raises
    ------
    NotApplicable
        If phi - i - psi < 0: no active wedge is in equilibrium under the inclined body force.

    >>> round(mononobe_okabe_active_coefficient(30.0, 0.0, 0.24, -0.12), 6)  # EN 1998-5 Annex E worked value K = 0.4856177 (docs/theory/walls.md)
    0.485618
    """
    _check_general(phi, phi_w, theta, i)
    psi = seismic_inertia_angle(kh, kv)
    _seismic_limit(phi, i, psi, -1)
    p, pw, t, ii, s = (math.radians(v) for v in (phi, phi_w, theta, i, psi))
    den = math.cos(pw + t + s) * math.cos(ii - t)
    if den <= 0.0:
        raise DomainError(f"theta = {theta:g} deg with psi = {psi:.4g} deg is out of range: cos(phi_w + theta + psi) and cos(i - theta) must be > 0")
    root = math.sqrt(math.sin(p + pw) * max(math.sin(p - ii - s), 0.0) / den)
    return math.cos(p - t - s) ** 2 / (math.cos(s) * math.cos(t) ** 2 * math.cos(pw + t + s) * (1.0 + root) ** 2)


def mononobe_okabe_passive_coefficient(phi: float, phi_w: float, kh: float, kv: float = 0.0, theta: float = 0.0, i: float = 0.0) -> float:
    """Mononobe-Okabe pseudo-static passive coefficient K_PE, P_PE = K_PE (1 - k_v) gamma H^2/2 (planar wedge).

    Kramer (1996) section 11.6; EN 1998-5:2004 Annex E;
    signs: silocheck docs/theory/walls.md#pseudo-static-earthquake-loads-mononobe-okabe.

    K_PE = cos^2(phi + theta - psi) / (cos(psi) cos^2(theta) cos(phi_w - theta + psi)
    (1 - sqrt(sin(phi + phi_w) sin(phi + i - psi) / (cos(phi_w - theta + psi) cos(i - theta))))^2),
    the horizontal inertia acting away from the wall (reducing the resistance). Indicative only,
    as the static passive wedge (Nedderman (1992) section 4.6).

    Parameters
    ----------
    phi, phi_w, kh, kv, theta, i
        As in :func:`mononobe_okabe_active_coefficient`.

    Returns
    -------
    float
        K_PE [-]; k_h = k_v = 0 gives Coulomb's K_p exactly.

    Raises
    ------
    NotApplicable
        If phi + i - psi < 0, or if the root term reaches 1 (no finite minimum).

    >>> round(mononobe_okabe_passive_coefficient(30.0, 0.0, 0.24, -0.12), 1)  # EN 1998-5 Annex E worked value K = 2.6 (docs/theory/walls.md)
    2.6
    """
    _check_general(phi, phi_w, theta, i)
    psi = seismic_inertia_angle(kh, kv)
    _seismic_limit(phi, i, psi, +1)
    p, pw, t, ii, s = (math.radians(v) for v in (phi, phi_w, theta, i, psi))
    den = math.cos(pw - t + s) * math.cos(ii - t)
    if den <= 0.0:
        raise DomainError(f"theta = {theta:g} deg with psi = {psi:.4g} deg is out of range: cos(phi_w - theta + psi) and cos(i - theta) must be > 0")
    root = math.sqrt(math.sin(p + pw) * math.sin(p + ii - s) / den)
    # root >= 1 exactly when no admissible slip plane exists; the second test decides the boundary, where rounding may leave root just below 1
    if root >= 1.0 or max(i, psi - phi) >= 90.0 - phi - phi_w + theta:
        raise NotApplicable(
            f"no pseudo-static passive wedge for phi = {phi:g}, phi_w = {phi_w:g}, theta = {theta:g}, i = {i:g}, psi = {psi:.4g} deg: "
            f"the root term of K_PE is {root:.6g} >= 1, so the planar wedge gives no finite minimum"
        )
    return math.cos(p + t - s) ** 2 / (math.cos(s) * math.cos(t) ** 2 * math.cos(pw - t + s) * (1.0 - root) ** 2)


def seismic_wall_force(k: float, H: float, gamma: float, kv: float = 0.0, q: float = 0.0, theta: float = 0.0, i: float = 0.0) -> float:
    """Pseudo-static wall force P_E = K_E (1 - k_v) (gamma H^2/2 + q H cos(i) cos(theta)/cos(theta - i)).

    Kramer (1996) section 11.6; the uniform surcharge as in :func:`coulomb_wall_force` [derived:
    silocheck docs/theory/walls.md#pseudo-static-earthquake-loads-mononobe-okabe]: the surcharge moves
    with the wedge, so it carries the same inertia and the critical slip plane is unchanged.

    Parameters
    ----------
    k : float
        K_AE or K_PE [-], > 0.
    H, gamma, q, theta, i
        As in :func:`coulomb_wall_force` (SI: m, N/m^3, Pa, deg).
    kv : float
        Vertical seismic coefficient [-], -1 < k_v < 1.

    Returns
    -------
    float
        P_E [N/m], inclined at phi_w to the normal of the back face.

    >>> round(seismic_wall_force(0.5, 2.0, 1.0, kv=0.5), 12)  # 0.5 x 0.5 x 2
    0.5
    """
    _check_seismic(0.0, kv)
    return coulomb_wall_force(k, H, gamma, q, theta, i) * (1.0 - kv)


@dataclass(frozen=True)
class SeismicWedgeResult(Outcome):
    """Outcome of :func:`seismic_wedge_force` (status, reason and warnings: :class:`~silocheck.theory.outcome.Outcome`).

    Attributes
    ----------
    kappa : int
        -1 active (max over alpha), +1 passive (min).
    psi : float
        Inclination of the pseudo-static body force from the vertical [deg].
    P : float or None
        Wall force [N/m], inclined at phi_w to the normal of the back face.
    alpha_deg : float or None
        Critical slip-plane angle above the horizontal [deg].
    """

    kappa: int
    psi: float
    P: float | None = None
    alpha_deg: float | None = None


def _seismic_force(alpha, H, phi, phi_w, gamma, kh, kv, kappa, theta, i, q, c, c_w):
    """P(alpha) [N/m] of the planar wedge with the inertia forces k_h W and k_v W (vectorised; NaN where inadmissible)."""
    a, p, pw, t, ii = np.radians(alpha), *(math.radians(v) for v in (phi, phi_w, theta, i))
    with np.errstate(divide="ignore", invalid="ignore"):
        reach = H * np.cos(a - t) / (math.cos(t) * np.sin(a - ii))  # horizontal extent of BC over cos(i)
        weight = 0.5 * gamma * H * math.cos(t - ii) / math.cos(t) * reach + q * math.cos(ii) * reach
        slip = H * math.cos(t - ii) / (math.cos(t) * np.sin(a - ii))
        wall = H / math.cos(t)
        body = (1.0 - kv) * np.sin(a + kappa * p) - kappa * kh * np.cos(a + kappa * p)
        num = weight * body + kappa * (c * slip * math.cos(p) + c_w * wall * np.sin(a + kappa * p - t))
        den = np.cos(a + kappa * (p + pw) - t)
        force = num / den
    return np.where((den > 0.0) & (slip > 0.0) & np.isfinite(force), force, np.nan)


def seismic_wedge_force(
    H: float,
    phi: float,
    phi_w: float,
    gamma: float,
    kh: float,
    kv: float = 0.0,
    kappa: int = -1,
    *,
    theta: float = 0.0,
    i: float = 0.0,
    q: float = 0.0,
    c: float = 0.0,
    c_w: float = 0.0,
) -> SeismicWedgeResult:
    """Pseudo-static wall force of the planar wedge with its inertia forces, found numerically.

    Mononobe & Matsuo (1929); Okabe (1926); Kramer (1996) section 11.6; force polygon:
    silocheck docs/theory/walls.md#pseudo-static-earthquake-loads-mononobe-okabe [derived].

    The forces of silocheck docs/theory/walls.md#force-polygon-with-cohesion-and-adhesion, plus the
    inertia forces k_h W (horizontal: towards the wall when active, away from it when passive)
    and k_v W (upwards for k_v > 0) on the wedge, W its weight with the surcharge on it.
    Resolving normal to the slip-plane reaction:

        P = [W ((1 - k_v) sin(a + kappa phi) - kappa k_h cos(a + kappa phi)) + kappa (c L cos(phi) + c_w L_w sin(a + kappa phi - theta))]
            / cos(a + kappa (phi + phi_w) - theta)

    maximised (active, kappa = -1) or minimised (passive, +1) over the slip angle a by a scan of
    ``SEISMIC_GRID`` angles and a bounded Brent refinement. With c = c_w = 0 it reproduces
    :func:`mononobe_okabe_active_coefficient` and :func:`mononobe_okabe_passive_coefficient`
    (tests/physics/test_seismic_wedge.py); with k_h = k_v = 0, Coulomb's wedge.

    Parameters
    ----------
    H, phi, phi_w, gamma : float
        Wall height [m], friction angles [deg] (0 <= phi_w <= phi), weight density [N/m^3].
    kh, kv : float
        Seismic coefficients [-] (:func:`seismic_inertia_angle`).
    kappa : int
        -1 active, +1 passive.
    theta, i : float
        Wall inclination and planar backfill slope [deg] (silocheck docs/theory/walls.md#sign-conventions).
    q : float
        Uniform vertical surcharge on the backfill [Pa] per unit horizontal area, >= 0.
    c, c_w : float
        Cohesion on the slip plane and adhesion on the wall [Pa], >= 0.

    Returns
    -------
    SeismicWedgeResult
        "not_applicable" (with the reason) beyond the limit phi - i - psi < 0 (active) or
        phi + i - psi < 0 (passive), or when no admissible slip plane exists; otherwise "ok"
        with P and alpha_deg.

    >>> r = seismic_wedge_force(1.0, 30.0, 0.0, 2.0, 0.24, -0.12)
    >>> round(r.P / 1.12, 6)  # K_AE of EN 1998-5 Annex E times (1 - k_v) gamma H^2/2 = 1.12 K_AE
    0.485618
    """
    kappa_sign(kappa)
    positive("H", H, "m")
    angle_open("phi", phi)
    wall_friction(phi_w, phi)
    positive("gamma", gamma, "N/m^3")
    angle_open("theta", theta, -90.0, 90.0)
    angle_open("i", i, -90.0, 90.0)
    non_negative("q", q, "Pa")
    non_negative("c", c, "Pa")
    non_negative("c_w", c_w, "Pa")
    psi = seismic_inertia_angle(kh, kv)
    try:
        _seismic_limit(phi, i, psi, kappa)
    except NotApplicable as exc:
        return SeismicWedgeResult(kappa, psi, status="not_applicable", reason=str(exc))
    if c == 0.0 and abs(i) > phi:
        return SeismicWedgeResult(kappa, psi, status="not_applicable", reason=f"backfill slope i = {i:g} deg is steeper than phi = {phi:g} deg: the backfill itself is unstable")
    if kappa == -1:
        lo, hi = max(i, phi - psi), 90.0 + theta
    else:
        lo, hi = max(i, psi - phi), 90.0 - phi - phi_w + theta
    if not lo < hi:
        return SeismicWedgeResult(kappa, psi, status="not_applicable", reason=f"no admissible slip plane: the range of alpha ({lo:g}, {hi:g}) deg is empty")
    args = (H, phi, phi_w, gamma, kh, kv, kappa, theta, i, q, c, c_w)
    grid = lo + (hi - lo) * (np.arange(SEISMIC_GRID) + 0.5) / SEISMIC_GRID
    obj = -kappa * _seismic_force(grid, *args)
    if not np.any(np.isfinite(obj)):
        return SeismicWedgeResult(kappa, psi, status="not_applicable", reason="no admissible slip plane gave a finite wall force")
    obj = np.where(np.isfinite(obj), obj, -np.inf)
    j = int(np.argmax(obj))
    left, right = (grid[j - 1] if j > 0 else lo), (grid[j + 1] if j + 1 < grid.size else hi)  # the extremum may lie at an end (i = phi)

    def neg(alpha: float) -> float:
        val = -kappa * float(_seismic_force(np.array([alpha]), *args)[0])
        return -val if math.isfinite(val) else math.inf

    res = brent_minimize(neg, left, right, xatol=SEISMIC_ALPHA_XTOL)
    alpha, best = (float(res.x), -float(res.fun)) if -float(res.fun) > obj[j] else (float(grid[j]), float(obj[j]))
    return SeismicWedgeResult(kappa, psi, -kappa * best, alpha)
