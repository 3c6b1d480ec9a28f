"""The radial stress field equations: coefficients A-F, axis series, wall branch, singular set.

Nedderman (1992), Eqs. (7.4.1)-(7.4.11); silocheck docs/theory/exact_fields.md#radial-stress-field.

The field is p = gamma r q(theta) with psi(theta) the angle from e_r to sigma_1 (towards
e_theta), so that, with s = sin(delta), c2 = cos 2psi and s2 = sin 2psi,

    sigma_rr = p (1 + s c2),  sigma_thth = p (1 - s c2),  tau_rth = p s s2,
    cone only: sigma_chichi = p (1 + kappa s)  (Haar-von Karman: the hoop stress is sigma_1
    when passive, sigma_3 when active).

Derivation (done for this module, independently of the incomplete copy of Nedderman (1992) the
project had; silocheck docs/theory/exact_fields.md#field-equations). Compression-positive
stresses satisfy div(sigma) = b with the body force b = -gamma e_z, e_z pointing up from the
apex: b_r = -gamma cos(theta), b_theta = +gamma sin(theta). In spherical coordinates with
axial symmetry (cone) the two components are

    d(sigma_rr)/dr + (1/r) d(tau_rth)/dtheta + (2 sigma_rr - sigma_thth - sigma_chichi
        + tau_rth cot(theta))/r = -gamma cos(theta)
    d(tau_rth)/dr + (1/r) d(sigma_thth)/dtheta + ((sigma_thth - sigma_chichi) cot(theta)
        + 3 tau_rth)/r = gamma sin(theta)

and in plane polar coordinates (wedge)

    d(sigma_rr)/dr + (1/r) d(tau_rth)/dtheta + (sigma_rr - sigma_thth)/r = -gamma cos(theta)
    d(tau_rth)/dr + (1/r) d(sigma_thth)/dtheta + 2 tau_rth/r = gamma sin(theta).

With p = gamma r q every d/dr gives a factor q and every term is proportional to gamma; after
dividing by gamma the equations read A q' + B psi' + C = 0 and D q' + E psi' + F = 0 with

    A = s s2,  B = 2 q s c2,  D = 1 - s c2,  E = 2 q s s2,
    cone:  C = q (1 + 4 s c2 - kappa s + s s2 cot(theta)) + cos(theta)
           F = q s (4 s2 - (c2 + kappa) cot(theta)) - sin(theta)
    wedge: C = q (1 + 3 s c2) + cos(theta),  F = 3 q s s2 - sin(theta),

and Delta = A E - B D = 2 q s (s - c2). This agrees term by term with Nedderman (1992)
eq. (7.4.3) and with the coefficients (7.4.6)-(7.4.11) as reconstructed (kappa = +1); the same
derivation gives the active (kappa = -1) case, where only the hoop stress changes, and shows
that kappa does not enter the wedge equations at all (no hoop stress). The tests check the
equations a third way, by finite differences of the reconstructed stresses of solved fields.

Everything in this module works on numpy arrays (one entry per trajectory) and in radians.
"""

from __future__ import annotations

import math

import numpy as np

from silocheck.theory.radial.dopri import NONPOSITIVE, RUNNING, SINGULAR
from silocheck.theory.radial.scalar import FOLD_GAP, FOLD_REACH, Fold

SHAPES = ("conical", "wedge")
STATES = {"passive": 1, "active": -1}

#: |s - cos 2psi| below which a trajectory is on the singular set (silocheck docs/theory/exact_fields.md#singular-set)
SINGULAR_EPS = 1e-6
#: q below which a trajectory is non-physical (silocheck docs/theory/exact_fields.md#singular-set)
Q_FLOOR = 1e-12


def coefficients(theta, q, psi, s, kappa, shape: str):
    """The six coefficients A, B, C, D, E, F of the two field equations.

    Nedderman (1992), Eqs. (7.4.4)-(7.4.11) (cone); wedge [derived]:
    silocheck docs/theory/exact_fields.md#field-equations.

    Parameters
    ----------
    theta : array
        Angle from the axis [rad], > 0 for the cone.
    q, psi : array
        Dimensionless stress p/(gamma r) [-] and the angle psi [rad].
    s : float or array
        sin(delta) [-].
    kappa : float or array
        +1 passive, -1 active (enters the cone through the hoop stress only).
    shape : str
        "conical" or "wedge".

    Returns
    -------
    tuple of arrays
        (A, B, C, D, E, F).
    """
    c2, s2 = np.cos(2.0 * psi), np.sin(2.0 * psi)
    a = s * s2
    b = 2.0 * q * s * c2
    d = 1.0 - s * c2
    e = 2.0 * q * s * s2
    if shape == "conical":
        cot = 1.0 / np.tan(theta)
        c = q * (1.0 + 4.0 * s * c2 - kappa * s + s * s2 * cot) + np.cos(theta)
        f = q * s * (4.0 * s2 - (c2 + kappa) * cot) - np.sin(theta)
    else:
        c = q * (1.0 + 3.0 * s * c2) + np.cos(theta)
        f = 3.0 * q * s * s2 - np.sin(theta)
    return a, b, c, d, e, f


def field_derivatives(theta, q, psi, s, kappa, shape: str):
    """dq/dtheta and dpsi/dtheta from the two field equations (Cramer's rule).

    Nedderman (1992), Eqs. (7.4.4)-(7.4.5); silocheck docs/theory/exact_fields.md#field-equations.

    Delta = A E - B D = 2 q s (s - cos 2psi); q' = (B F - C E)/Delta, psi' = (C D - A F)/Delta.

    Returns
    -------
    tuple of arrays
        (dq/dtheta [-/rad], dpsi/dtheta [-]).
    """
    a, b, c, d, e, f = coefficients(theta, q, psi, s, kappa, shape)
    det = a * e - b * d
    return (b * f - c * e) / det, (c * d - a * f) / det


def make_log_rhs(shape: str, s: float | None = None, kappa: int | None = None):
    """Right-hand side in x = ln(theta) for :func:`integrator.integrate_rows`.

    Same equations as :func:`field_derivatives`, simplified: q' = (cos2psi F - sin2psi C)/(s -
    cos2psi) and psi' = (C (1 - s cos2psi) - s sin2psi F)/(2 q s (s - cos2psi)), both times
    theta because d/dx = theta d/dtheta. ``y`` is (q, psi) stacked as shape (2, n);
    ``params[0]`` is s and ``params[1]`` is kappa, unless ``s`` and ``kappa`` are given (one
    problem for all rows: the same arithmetic with scalars, which numpy does faster). Division
    by zero gives inf/NaN, which the integrator rejects; the caller silences the warnings.
    """
    cone = shape == "conical"
    fixed = s is not None

    def rhs(x, y, params):
        q, psi = y[0], y[1]
        if fixed:
            ss, ks = s, kappa * s
        else:
            ss = params[0]
            ks = params[1] * ss
        th = np.exp(x)
        two = 2.0 * psi
        c2, s2 = np.cos(two), np.sin(two)
        cth, sth = np.cos(th), np.sin(th)
        if cone:
            cot = cth / sth
            c = q * (1.0 + 4.0 * ss * c2 - ks + ss * s2 * cot) + cth
            f = q * (ss * (4.0 * s2 - c2 * cot) - ks * cot) - sth
        else:
            c = q * (1.0 + 3.0 * ss * c2) + cth
            f = 3.0 * q * ss * s2 - sth
        out = np.empty_like(y)
        g = th / (ss - c2)
        out[0] = g * (c2 * f - s2 * c)
        out[1] = g * (c * (1.0 - ss * c2) - ss * s2 * f) / (2.0 * q * ss)
        return out

    return rhs


def make_log_rhs_scalar(shape: str, s: float, kappa: int):
    """Plain-float versions of :func:`make_log_rhs` and :func:`leave_field` for one trajectory.

    Returns ``(rhs(x, q, psi) -> (dq/dx, dpsi/dx), leave(q, psi) -> status)``. Where the
    determinant vanishes the derivatives are inf/NaN; the integrator rejects that step.

    ``rhs`` is called six times a step by :func:`scalar.integrate_one`, so there is one closure
    per shape, with the constant products (4 s, 3 s) taken out; that changes no rounding (4.0 *
    s * c2 is (4 s) c2 evaluated left to right), and every other operation is that of
    :func:`make_log_rhs`, in its order.
    """
    ks = kappa * s
    s4, s3 = 4.0 * s, 3.0 * s
    inf = math.inf
    exp, cos, sin = math.exp, math.cos, math.sin
    q_floor, eps = Q_FLOOR, SINGULAR_EPS
    nonpositive, singular, running = NONPOSITIVE, SINGULAR, RUNNING

    def rhs_cone(x: float, q: float, psi: float) -> tuple[float, float]:
        th = exp(x)
        two = 2.0 * psi
        c2, s2 = cos(two), sin(two)
        cth = cos(th)
        cot = cth / sin(th)
        c = q * (1.0 + s4 * c2 - ks + s * s2 * cot) + cth
        f = q * (s * (4.0 * s2 - c2 * cot) - ks * cot) - sin(th)
        den = s - c2
        if den == 0.0 or q == 0.0:
            return inf, inf
        g = th / den
        return g * (c2 * f - s2 * c), g * (c * (1.0 - s * c2) - s * s2 * f) / (2.0 * q * s)

    def rhs_wedge(x: float, q: float, psi: float) -> tuple[float, float]:
        th = exp(x)
        two = 2.0 * psi
        c2, s2 = cos(two), sin(two)
        c = q * (1.0 + s3 * c2) + cos(th)
        f = 3.0 * q * s * s2 - sin(th)
        den = s - c2
        if den == 0.0 or q == 0.0:
            return inf, inf
        g = th / den
        return g * (c2 * f - s2 * c), g * (c * (1.0 - s * c2) - s * s2 * f) / (2.0 * q * s)

    def leave(q: float, psi: float) -> int:
        if q <= q_floor:
            return nonpositive
        if kappa * (s - cos(2.0 * psi)) <= eps:
            return singular
        return running

    return (rhs_cone if shape == "conical" else rhs_wedge), leave


def make_fold_scalar(shape: str, s: float, kappa: int) -> Fold:
    """The singular set cos 2psi = s as a :class:`scalar.Fold`, for steps in psi next to it.

    With psi as the independent variable the field equations read dx/dpsi = 2 q s (s - cos2psi)
    / (theta N) and dq/dpsi = 2 q s (cos2psi F - sin2psi C)/N, N = C (1 - s cos2psi) - s
    sin2psi F (the numerator of dpsi/dx, see :func:`make_log_rhs`): both are regular on the
    singular set, where dx/dpsi vanishes, and singular where N = 0 (psi turns). ``rhs_psi``
    returns (dx/dpsi, dq/dpsi, N). The gap is kappa (s - cos 2psi), positive on the side the
    field starts from (the leave test ends a trajectory where it falls to SINGULAR_EPS).
    """
    cone = shape == "conical"
    ks = kappa * s
    inf = math.inf
    exp, cos, sin = math.exp, math.cos, math.sin

    def rhs_psi(psi: float, x: float, q: float) -> tuple[float, float]:
        if not (-700.0 < x < 1.0 and abs(psi) < 100.0):  # a stage far off the trajectory: reject the step
            return inf, inf, math.nan
        th = exp(x)
        c2, s2 = cos(2.0 * psi), sin(2.0 * psi)
        cth, sth = cos(th), sin(th)
        if cone:
            cot = cth / sth
            c = q * (1.0 + 4.0 * s * c2 - ks + s * s2 * cot) + cth
            f = q * (s * (4.0 * s2 - c2 * cot) - ks * cot) - sth
        else:
            c = q * (1.0 + 3.0 * s * c2) + cth
            f = 3.0 * q * s * s2 - sth
        nn = c * (1.0 - s * c2) - s * s2 * f
        if nn == 0.0:
            return inf, inf, 0.0
        w = 2.0 * q * s / nn
        return w * (s - c2) / th, w * (c2 * f - s2 * c), nn

    def gap(psi: float) -> tuple[float, float]:
        return kappa * (s - cos(2.0 * psi)), 2.0 * kappa * sin(2.0 * psi)

    return Fold(rhs_psi, gap, math.radians(singular_psi(math.degrees(math.asin(s)), kappa)))


def near_fold(y, dy, params):
    """Rows heading into the singular set: the vectorised :func:`scalar.heads_into_fold`.

    Within FOLD_GAP of it, with the square-root model gap**2 ~ (x* - x) putting it within
    FOLD_REACH in x (``y`` and ``dy`` = dy/dx of shape (2, n), ``params`` as :func:`make_log_rhs`).
    Returns (that mask, the gap kappa (s - cos 2psi) of every row).
    """
    kap = params[1]
    two = 2.0 * y[1]
    g = kap * (params[0] - np.cos(two))
    rate = 2.0 * kap * np.sin(two) * dy[1]
    return (g < FOLD_GAP) & (rate < 0.0) & (g < -2.0 * FOLD_REACH * rate), g


def leave_field(y, params):
    """Status after an accepted step: SINGULAR on (or across) cos 2psi = s, NONPOSITIVE if q <= 0.

    silocheck docs/theory/exact_fields.md#singular-set. The passive field starts with s - cos 2psi = 1 + s > 0
    and the active field with s - 1 < 0; kappa (s - cos 2psi) <= SINGULAR_EPS therefore means
    the trajectory has reached or jumped across the singular set.
    """
    s, kap = params[0], params[1]
    code = np.where(kap * (s - np.cos(2.0 * y[1])) <= SINGULAR_EPS, SINGULAR, RUNNING)
    return np.where(y[0] <= Q_FLOOR, NONPOSITIVE, code)


def axis_slope(q0, s, kappa, shape: str):
    """psi1 = dpsi/dtheta on the axis, from the regular series psi = psi_axis + psi1 theta.

    silocheck docs/theory/exact_fields.md#axis-series [derived], passive and active.

    cone: psi1 = kappa (1 + q0 (1 - 5 kappa s))/(4 q0 s); wedge: psi1 = kappa (1 + q0 (1 - 3
    kappa s))/(2 q0 s). For the cone it is the consistency condition of the regular solution
    at the singular axis (the general solution adds K/theta); for the wedge it is psi'(0).

    >>> round(float(axis_slope(0.2, 0.5, 1, "conical")), 12)  # (1 + 0.2*(1 - 2.5))/(4*0.2*0.5)
    1.75
    """
    k = 5.0 if shape == "conical" else 3.0
    j = 4.0 if shape == "conical" else 2.0
    return kappa * (1.0 + q0 * (1.0 - k * kappa * s)) / (j * q0 * s)


def axis_psi(kappa: int) -> float:
    """psi on the axis [rad]: pi/2 passive (sigma_1 horizontal), 0 active (sigma_1 vertical)."""
    return math.pi / 2.0 if kappa == 1 else 0.0


def q0_upper_bound(s: float, kappa: int, shape: str) -> float:
    """q_max where the passive axis slope psi1 vanishes: 1/(5s - 1) cone, 1/(3s - 1) wedge.

    silocheck docs/theory/exact_fields.md#axis-series. Returns inf where there is no bound (5s <= 1, 3s <= 1, or
    the active state, whose psi1 never vanishes).
    """
    k = 5.0 if shape == "conical" else 3.0
    if kappa == -1 or k * s <= 1.0:
        return math.inf
    return 1.0 / (k * s - 1.0)


def gravity_free_floor(s: float, kappa: int, shape: str) -> bool:
    """True where the passive axis slope psi1 never vanishes (5 s <= 1 cone, 3 s <= 1 wedge).

    There psi1 = (1 + q0 (1 - k s))/(j q0 s) > 0 for every q0 > 0 and, at psi = 90 deg, the
    field equations give dpsi/dtheta = C/(2 q s) with C = q (1 - k s) + cos(theta) > 0 (A = 0,
    D = 1 + s, Delta = 2 q s (1 + s) there): psi > 90 deg everywhere off the axis. psi(alpha;
    q0) falls as q0 grows, towards the gravity-free field (q0 -> inf), which is therefore the
    lower end of the values a field can reach at the wall; the fields next to the edge of the
    valid fields reach up to the singular set (derived by the project:
    docs/theory/exact_fields.md#small-delta).
    """
    return kappa == 1 and not math.isfinite(q0_upper_bound(s, kappa, shape))


def smooth_wall_reason(delta: float, shape: str) -> str:
    """Reason why no passive field reaches a smooth wall (phi_w = 0) where gravity_free_floor holds.

    Derived by the project: docs/theory/exact_fields.md#small-delta.
    """
    k = 5 if shape == "conical" else 3
    d_max = math.degrees(math.asin(1.0 / k))
    return (
        f"no passive radial stress field for a smooth wall (phi_w = 0) with delta = {delta:g} deg <= {d_max:.2f} deg "
        f"({k} sin delta <= 1, {shape}): on psi = 90 deg the field equations give dpsi/dtheta = (q (1 - {k} sin delta) "
        f"+ cos theta)/(2 q sin delta) > 0 and the axis slope is positive for every q0, so psi > 90 deg everywhere off "
        f"the axis and never returns to psi_w = 90 deg (the smooth-wall field needs q0 ~ 1/({k} sin delta - 1), "
        f"unbounded as delta falls to {d_max:.2f} deg; silocheck docs/theory/exact_fields.md#small-delta)"
    )


def wall_psi(delta: float, phi_w: float, kappa: int) -> float:
    """psi at the wall [deg] on the branch the field reaches: W' (passive) or W (active).

    silocheck docs/theory/exact_fields.md#wall-branch [derived] (passive and active).

    With beta = (omega + phi_w)/2 and sin(omega) = sin(phi_w)/sin(delta):

    - passive: psi_w = 90 + beta (point W'), reached continuously from psi = 90 on the axis;
    - active: psi_w = -(omega - phi_w)/2 (point W, the same direction as 180 - (omega -
      phi_w)/2), reached continuously from psi = 0 on the axis.

    Both satisfy -s sin 2psi_w/(1 - s cos 2psi_w) = tan(phi_w): the wall shear on the solid
    points away from the apex (the solid moves or settles towards the outlet).

    >>> round(wall_psi(30.0, 20.0, 1) - 90.0, 2)  # beta = (43.16 + 20)/2, N92 omega = 43.16
    31.58
    """
    s = math.sin(math.radians(delta))
    ratio = min(math.sin(math.radians(phi_w)) / s, 1.0)  # ratio <= 1 is guaranteed by the caller
    omega = math.degrees(math.asin(ratio))
    if kappa == 1:
        return 90.0 + 0.5 * (omega + phi_w)
    return -0.5 * (omega - phi_w)


def singular_psi(delta: float, kappa: int) -> float:
    """psi [deg] of the singular set cos 2psi = sin(delta) on the branch of the field.

    silocheck docs/theory/exact_fields.md#singular-set: 135 + delta/2 (passive), -(45 - delta/2) (active).
    """
    return 135.0 + 0.5 * delta if kappa == 1 else -(45.0 - 0.5 * delta)
