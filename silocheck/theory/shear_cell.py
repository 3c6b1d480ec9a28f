"""Shear-cell reduction: yield loci, Mohr circles, flowability, wall loci and compressibility.

Nedderman (1992), sections 6.5-6.6; Jenike (1964); Schulze (2008); silocheck
docs/theory/lab_data.md#yield-locus-fit.

One function per named equation. Stresses in Pa, angles in degrees, densities in kg/m^3.
Each function raises :class:`~silocheck.errors.DomainError` outside its domain (the message
names the argument, the value and the valid range); none returns NaN. The reduction of a whole
workbook, with its flags, is :func:`silocheck.labdata.reduce.reduce_workbook`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from silocheck.errors import DomainError
from silocheck.theory._domain import angle_open, non_negative, positive

#: A negative discriminant of the steady-state-circle quadratic smaller than this fraction of
#: the squared linear coefficient is rounding (E on the locus) and is set to 0
#: (silocheck docs/theory/lab_data.md#rounding-when-e-lies-on-the-locus).
DISCRIMINANT_ROUNDING = 1e-10

#: Reference stress of the compressibility law and of the power flow function [Pa] (1 kPa).
REFERENCE_STRESS = 1000.0

#: Jenike's flowability classes: (lower bound of ff_c, class), ascending (Jenike (1964)).
FLOWABILITY_CLASSES: tuple[tuple[float, str], ...] = (
    (0.0, "not flowing"),
    (1.0, "very cohesive"),
    (2.0, "cohesive"),
    (4.0, "easy flowing"),
    (10.0, "free flowing"),
)


class PreshearAboveLocus(DomainError):
    """The preshear point E lies above the fitted yield locus: no steady-state circle exists.

    Nedderman (1992), section 6.6; silocheck docs/theory/lab_data.md#e-above-the-locus.

    ``excess`` [Pa] is how far E lies above the locus at sigma_E: tau_E - tau_locus(sigma_E) > 0.
    """

    def __init__(self, message: str, excess: float) -> None:
        super().__init__(message)
        self.excess = excess


class LinearFit(NamedTuple):
    """A least-squares line tau = c + sigma tan(phi): c [Pa], phi [deg], rms [Pa], r2 [-] (None if undefined)."""

    c: float
    phi: float
    rms: float
    r2: float | None


class MohrCircle(NamedTuple):
    """A Mohr circle: centre p and radius R [Pa] on the sigma axis."""

    p: float
    R: float


class WarrenSpringFit(NamedTuple):
    """A Warren Spring locus (tau/C)^n = (sigma + T)/T: C, T [Pa], n [-], rms [Pa], r2 [-] (None if undefined)."""

    C: float
    T: float
    n: float
    rms: float
    r2: float | None


class PowerFit(NamedTuple):
    """A power law y = y_1 (x / 1 kPa)^beta fitted in log space: y_1, beta, rms (in y's unit), r2 [-] (of y, None if undefined)."""

    y_1: float
    beta: float
    rms: float
    r2: float | None


def _points(sigma: Sequence[float], tau: Sequence[float], minimum: int, what: str) -> tuple[np.ndarray, np.ndarray]:
    s = np.asarray(sigma, dtype=float)
    t = np.asarray(tau, dtype=float)
    if s.ndim != 1 or s.shape != t.shape:
        raise DomainError(f"sigma and tau must be equal-length sequences: got {s.shape} and {t.shape}")
    if len(s) < minimum:
        raise DomainError(f"{what} needs at least {minimum} points: got {len(s)}")
    if not (np.all(np.isfinite(s)) and np.all(np.isfinite(t))):
        raise DomainError(f"{what}: every sigma and tau must be a finite number")
    if np.ptp(s) == 0.0:
        raise DomainError(f"{what}: sigma = {s[0]:g} Pa at every point: at least two different normal stresses are needed")
    return s, t


def _quality(y: np.ndarray, pred: np.ndarray) -> tuple[float, float | None]:
    res = y - pred
    rms = float(np.sqrt(np.mean(res**2)))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    return rms, (None if ss_tot == 0.0 else 1.0 - float(np.sum(res**2)) / ss_tot)


def linear_yield_locus_fit(sigma: Sequence[float], tau: Sequence[float]) -> LinearFit:
    """Least-squares yield locus tau = c + sigma tan(phi_lin) through the shear points.

    Schulze (2008) (linearised yield locus); Nedderman (1992), section 6.5.

    Fit the shear points of one consolidation level, *without* the preshear point E.

    Parameters
    ----------
    sigma, tau : sequence of float
        Normal and shear stresses of the shear points [Pa], at least 2, with at least two
        different sigma.

    Returns
    -------
    LinearFit
        ``(c, phi, rms, r2)``: cohesion c [Pa] (may come out negative), slope angle phi_lin
        [deg] (may come out <= 0: the caller judges the fit), RMS residual of tau [Pa], R^2
        (None when every tau is equal).

    >>> fit = linear_yield_locus_fit([1000.0, 2000.0, 3000.0], [1077.35, 1654.70, 2232.05])
    >>> round(fit.c, 2), round(fit.phi, 4)
    (500.0, 30.0)
    """
    s, t = _points(sigma, tau, 2, "a yield-locus fit")
    slope, c = np.polyfit(s, t, 1)
    rms, r2 = _quality(t, c + slope * s)
    return LinearFit(float(c), math.degrees(math.atan(slope)), rms, r2)


def linear_yield_locus_fit_through_origin(sigma: Sequence[float], tau: Sequence[float]) -> LinearFit:
    """Least-squares yield locus tau = sigma tan(phi_lin) with c = 0 (the fit with c >= 0 when the free fit gives c < 0).

    Schulze (2008); silocheck docs/theory/lab_data.md#negative-cohesion.

    Parameters
    ----------
    sigma, tau : sequence of float
        Shear points [Pa], at least 1, every sigma > 0.

    Returns
    -------
    LinearFit
        ``(0.0, phi, rms, r2)`` as :func:`linear_yield_locus_fit`.

    >>> round(linear_yield_locus_fit_through_origin([1000.0, 2000.0], [500.0, 1000.0]).phi, 4)
    26.5651
    """
    s = np.asarray(sigma, dtype=float)
    t = np.asarray(tau, dtype=float)
    if s.ndim != 1 or s.shape != t.shape or len(s) < 1:
        raise DomainError(f"sigma and tau must be equal-length non-empty sequences: got {s.shape} and {t.shape}")
    for v in s:
        positive("sigma", float(v), "Pa")
    slope = float(np.dot(s, t) / np.dot(s, s))
    rms, r2 = _quality(t, slope * s)
    return LinearFit(0.0, math.degrees(math.atan(slope)), rms, r2)


def unconfined_yield_strength(c: float, phi: float) -> float:
    """Unconfined yield strength f_c = 2c(1 + sin phi)/cos phi of a linear yield locus.

    Nedderman (1992), section 6.6 (the Mohr circle through the origin tangent to the locus);
    Jenike (1964).

    Parameters
    ----------
    c : float
        Cohesion [Pa], >= 0.
    phi : float
        Slope angle of the locus phi_lin [deg], 0 < phi < 90.

    Returns
    -------
    float
        f_c [Pa] (0 when c = 0).

    >>> round(unconfined_yield_strength(613.249, 30.0), 1)  # case TRANS-shear-cell-circle: 2124.4 Pa
    2124.4
    """
    non_negative("c", c, "Pa")
    angle_open("phi", phi)
    r = math.radians(phi)
    return 2.0 * c * (1.0 + math.sin(r)) / math.cos(r)


def preshear_excess(sigma_E: float, tau_E: float, c: float, phi: float) -> float:
    """How far E lies above the linear locus: tau_E - (c + sigma_E tan phi) [Pa] (negative: below).

    Nedderman (1992), section 6.6; silocheck docs/theory/lab_data.md#e-above-the-locus.

    >>> round(preshear_excess(5000.0, 3500.0, 500.0, 30.0), 3)
    113.249
    """
    return tau_E - (c + sigma_E * math.tan(math.radians(phi)))


def steady_state_circle(sigma_E: float, tau_E: float, c: float, phi: float) -> MohrCircle:
    """Jenike's steady-state Mohr circle: through E and tangent to the locus at sigma_t <= sigma_E.

    Nedderman (1992), section 6.6; Jenike (1964); the root choice:
    silocheck docs/theory/lab_data.md#steady-state-circle.

    Tangency R = c cos phi + p sin phi and (sigma_E - p)^2 + tau_E^2 = R^2 give
    cos^2(phi) p^2 - 2 B p + C0 = 0 with B = sigma_E + c sin phi cos phi and
    C0 = sigma_E^2 + tau_E^2 - c^2 cos^2 phi. Its (quarter) discriminant is
    cos^2(phi) [(c + sigma_E tan phi)^2 - tau_E^2], negative exactly when E lies above the
    locus. The smaller root is kept: its tangent point p - R sin phi lies at or below sigma_E
    (the vertex of the quadratic has its tangent point at sigma_E exactly).

    Parameters
    ----------
    sigma_E, tau_E : float
        Preshear (steady-state) point [Pa], both > 0.
    c : float
        Cohesion of the locus [Pa], >= 0.
    phi : float
        Slope angle of the locus [deg], 0 < phi < 90.

    Returns
    -------
    MohrCircle
        ``(p, R)`` [Pa]. sigma_1 = p + R, sigma_2 = p - R, sin(delta) = R/p.

    Raises
    ------
    PreshearAboveLocus
        E lies above the locus by more than rounding; ``excess`` [Pa] says by how much.

    >>> circle = steady_state_circle(5000.0, 3500.0, 5000.0 * 0.7 - 5000.0 * math.tan(math.radians(30.0)), 30.0)
    >>> round(circle.p + circle.R, 1)  # case TRANS-shear-cell-circle: sigma_1 = 11.0622 kPa
    11062.2
    """
    positive("sigma_E", sigma_E, "Pa")
    positive("tau_E", tau_E, "Pa")
    non_negative("c", c, "Pa")
    angle_open("phi", phi)
    r = math.radians(phi)
    s, co = math.sin(r), math.cos(r)
    b = sigma_E + c * s * co
    c0 = sigma_E**2 + tau_E**2 - (c * co) ** 2
    tau_locus = c + sigma_E * math.tan(r)
    quarter_disc = co**2 * (tau_locus - tau_E) * (tau_locus + tau_E)
    if quarter_disc < 0.0:
        if -quarter_disc > DISCRIMINANT_ROUNDING * b**2:
            excess = tau_E - tau_locus
            raise PreshearAboveLocus(
                f"tau_E = {tau_E:g} Pa at sigma_E = {sigma_E:g} Pa lies {excess:.4g} Pa above the yield locus "
                f"(tau = {tau_locus:g} Pa there): it must lie on or below the locus for a steady-state circle to exist",
                excess,
            )
        quarter_disc = 0.0
    if c0 <= 0.0:
        raise DomainError(
            f"c = {c:g} Pa is out of range for E = ({sigma_E:g}, {tau_E:g}) Pa: c cos(phi) must be smaller than the distance of E from the origin"
        )
    p = c0 / (b + math.sqrt(quarter_disc))  # the smaller root, in the form free of cancellation
    return MohrCircle(p, c * co + p * s)


def tangent_point_stress(circle: MohrCircle, phi: float) -> float:
    """Normal stress sigma_t = p - R sin(phi) [Pa] where a circle touches a linear locus of slope phi [deg].

    Nedderman (1992), section 6.6; silocheck docs/theory/lab_data.md#steady-state-circle.

    >>> tangent_point_stress(MohrCircle(2000.0, 1000.0), 30.0)
    1500.0
    """
    angle_open("phi", phi)
    return circle.p - circle.R * math.sin(math.radians(phi))


def major_principal_stress(circle: MohrCircle) -> float:
    """Major principal stress sigma_1 = p + R [Pa] of a Mohr circle (the major consolidation stress of the steady-state circle).

    Nedderman (1992), section 6.6.

    >>> major_principal_stress(MohrCircle(2000.0, 1000.0))
    3000.0
    """
    positive("p", circle.p, "Pa")
    non_negative("R", circle.R, "Pa")
    return circle.p + circle.R


def minor_principal_stress(circle: MohrCircle) -> float:
    """Minor principal stress of the circle, p - R [Pa] (sigma_2 of the steady-state circle in the shear-cell literature; sigma_3 in N92).

    Nedderman (1992), section 6.6.

    >>> minor_principal_stress(MohrCircle(2000.0, 1000.0))
    1000.0
    """
    positive("p", circle.p, "Pa")
    non_negative("R", circle.R, "Pa")
    return circle.p - circle.R


def effective_friction_angle(circle: MohrCircle) -> float:
    """Effective angle of internal friction, sin(delta) = R/p [deg] (the line through the origin tangent to the circle).

    Nedderman (1992), section 6.6; Jenike (1964).

    Parameters
    ----------
    circle : MohrCircle
        Steady-state circle, 0 <= R <= p [Pa].

    >>> round(effective_friction_angle(MohrCircle(2000.0, 1000.0)), 6)
    30.0
    """
    positive("p", circle.p, "Pa")
    non_negative("R", circle.R, "Pa")
    if circle.R > circle.p:
        raise DomainError(f"R = {circle.R:g} Pa exceeds p = {circle.p:g} Pa: the circle must lie in sigma >= 0 (R <= p)")
    return math.degrees(math.asin(circle.R / circle.p))


def _jenike_args(sigma_E: float, tau_E: float, phi: float) -> tuple[float, float, float]:
    positive("sigma_E", sigma_E, "Pa")
    non_negative("tau_E", tau_E, "Pa")
    angle_open("phi", phi)
    r = math.radians(phi)
    return tau_E / sigma_E, math.tan(r), 1.0 / math.cos(r)


def jenike_major_consolidation_stress(sigma_E: float, tau_E: float, phi: float) -> float:
    """sigma_1 = sigma_E (1 + tan(Lambda)(tan phi + 1/cos phi)), tan(Lambda) = tau_E/sigma_E, E on the locus.

    Nedderman (1992), Eq. (6.6.5).

    Parameters
    ----------
    sigma_E, tau_E : float
        End point E of the yield locus [Pa], sigma_E > 0, tau_E >= 0.
    phi : float
        Slope angle of the locus [deg], 0 < phi < 90.

    >>> round(jenike_major_consolidation_stress(5000.0, 3500.0, 30.0), 1)  # case TRANS-shear-cell-circle: 11.0622 kPa
    11062.2
    """
    tl, tp, sec = _jenike_args(sigma_E, tau_E, phi)
    return sigma_E * (1.0 + tl * (tp + sec))


def jenike_minor_consolidation_stress(sigma_E: float, tau_E: float, phi: float) -> float:
    """sigma_3 = sigma_E (1 + tan(Lambda)(tan phi - 1/cos phi)) of Jenike's circle, E on the locus.

    Nedderman (1992), Eq. (6.6.6).

    >>> round(jenike_minor_consolidation_stress(5000.0, 3500.0, 30.0), 1)  # case TRANS-shear-cell-circle: 2.9793 kPa
    2979.3
    """
    tl, tp, sec = _jenike_args(sigma_E, tau_E, phi)
    return sigma_E * (1.0 + tl * (tp - sec))


def jenike_effective_friction_angle(sigma_E: float, tau_E: float, phi: float) -> float:
    """sin(delta) = sin(Lambda)/cos(Lambda - phi), tan(Lambda) = tau_E/sigma_E, E on the locus [deg].

    Nedderman (1992), Eqs. (6.6.7)-(6.6.8).

    >>> round(jenike_effective_friction_angle(5000.0, 3500.0, 30.0), 3)  # case TRANS-shear-cell-circle: 35.145 deg
    35.145
    """
    tl, _, _ = _jenike_args(sigma_E, tau_E, phi)
    lam = math.atan(tl)
    return math.degrees(math.asin(math.sin(lam) / math.cos(lam - math.radians(phi))))


def steady_state_friction_angle(sigma_E: float, tau_E: float) -> float:
    """Angle of internal friction at steady-state flow, phi_sf = atan(tau_E/sigma_E) [deg].

    Schulze (2008).

    >>> round(steady_state_friction_angle(5000.0, 3500.0), 4)
    34.992
    """
    positive("sigma_E", sigma_E, "Pa")
    non_negative("tau_E", tau_E, "Pa")
    return math.degrees(math.atan(tau_E / sigma_E))


def flowability(sigma_1: float, f_c: float) -> float:
    """Jenike's flowability ff_c = sigma_1/f_c [-] (math.inf for f_c = 0, a free-flowing solid).

    Jenike (1964); Schulze (2008).

    >>> round(flowability(11062.2, 2124.4), 3)  # case TRANS-shear-cell-circle: 5.207
    5.207
    """
    positive("sigma_1", sigma_1, "Pa")
    non_negative("f_c", f_c, "Pa")
    return math.inf if f_c == 0.0 else sigma_1 / f_c


def flowability_class(ff_c: float) -> str:
    """Jenike's class of a flowability ff_c: < 1 not flowing, 1-2 very cohesive, 2-4 cohesive, 4-10 easy flowing, > 10 free flowing.

    Jenike (1964); Schulze (2008) [uncertain as quoted]. A value on a boundary
    belongs to the better-flowing class (:data:`FLOWABILITY_CLASSES`).

    Parameters
    ----------
    ff_c : float
        Flowability [-], > 0 (math.inf allowed).

    >>> flowability_class(5.207)
    'easy flowing'
    """
    if math.isnan(ff_c) or not ff_c > 0.0:
        raise DomainError(f"ff_c = {ff_c:g} is out of range: it must be > 0")
    label = FLOWABILITY_CLASSES[0][1]
    for low, name in FLOWABILITY_CLASSES:
        if ff_c >= low:
            label = name
    return label


# --- Warren Spring locus -------------------------------------------------------------------


def _warren_spring_args(C: float, T: float, n: float) -> None:
    positive("C", C, "Pa")
    positive("T", T, "Pa")
    if not (math.isfinite(n) and 1.0 <= n <= 2.0):
        raise DomainError(f"n = {n:g} is out of range: it must lie between 1 and 2")


def warren_spring_shear_stress(sigma: float, C: float, T: float, n: float) -> float:
    """Shear stress on the Warren Spring locus, tau = C ((sigma + T)/T)^(1/n) [Pa].

    Nedderman (1992), Eq. (6.5.8).

    Parameters
    ----------
    sigma : float
        Normal stress [Pa], >= -T.
    C, T : float
        Cohesion and tensile strength [Pa], > 0.
    n : float
        Shear index [-], 1 <= n <= 2.

    >>> round(warren_spring_shear_stress(3000.0, 500.0, 1000.0, 2.0), 6)
    1000.0
    """
    _warren_spring_args(C, T, n)
    if not (math.isfinite(sigma) and sigma >= -T):
        raise DomainError(f"sigma = {sigma:g} Pa is out of range: it must be >= -T = {-T:g} Pa")
    return C * ((sigma + T) / T) ** (1.0 / n)


def warren_spring_slope_angle(sigma: float, C: float, T: float, n: float) -> float:
    """Local slope angle of the Warren Spring locus, tan(psi) = dtau/dsigma = (C/(n T)) ((sigma + T)/T)^(1/n - 1) [deg].

    Nedderman (1992), Eq. (6.5.8) differentiated; used in place of phi at E, Eq. (6.5.9).

    Parameters
    ----------
    sigma : float
        Normal stress [Pa], > -T.

    >>> round(warren_spring_slope_angle(3000.0, 500.0, 1000.0, 2.0), 4)  # tan psi = 0.125
    7.125
    """
    _warren_spring_args(C, T, n)
    if not (math.isfinite(sigma) and sigma > -T):
        raise DomainError(f"sigma = {sigma:g} Pa is out of range: it must be > -T = {-T:g} Pa")
    return math.degrees(math.atan(C / (n * T) * ((sigma + T) / T) ** (1.0 / n - 1.0)))


def curved_locus_effective_cohesion(sigma_E: float, tau_E: float, slope: float) -> float:
    """Cohesion of the line through E with the local slope of a curved locus, c_e = tau_E - sigma_E tan(slope) [Pa].

    Nedderman (1992), Eq. (6.5.9) [uncertain: silocheck docs/theory/lab_data.md#warren-spring-locus].

    Parameters
    ----------
    sigma_E, tau_E : float
        Preshear point [Pa], sigma_E > 0, tau_E >= 0.
    slope : float
        Local slope angle of the locus at sigma_E [deg], 0 < slope < 90.

    >>> round(curved_locus_effective_cohesion(3000.0, 1000.0, math.degrees(math.atan(0.125))), 6)
    625.0
    """
    positive("sigma_E", sigma_E, "Pa")
    non_negative("tau_E", tau_E, "Pa")
    angle_open("slope", slope)
    return tau_E - sigma_E * math.tan(math.radians(slope))


def warren_spring_tangent_point(sigma_E: float, tau_E: float, C: float, T: float, n: float) -> float:
    """Normal stress sigma_t where the steady-state circle through E touches a Warren Spring locus [Pa].

    silocheck docs/theory/lab_data.md#warren-spring-locus; Nedderman (1992), Eq. (6.5.8).

    A circle tangent to the curve tau(sigma) at sigma_t has its centre at p = sigma_t + tau tau'
    and radius R = tau sqrt(1 + tau'^2); it passes through E when
    g(sigma_t) = (sigma_E - p)^2 + tau_E^2 - R^2 = 0. At sigma_t = sigma_E,
    g = tau_E^2 - tau(sigma_E)^2 <= 0 for E on or below the curve, and g > 0 further left, so
    the root with sigma_t <= sigma_E is bracketed (for n = 1, a straight locus, it is the
    smaller-p root of the linear construction). The circle is then the one of the tangent line
    at sigma_t, c_t = tau(sigma_t) - sigma_t tan(psi_t) with slope psi_t.

    Parameters
    ----------
    sigma_E, tau_E : float
        Preshear point [Pa], sigma_E > 0, on or below the locus.
    C, T, n : float
        Warren Spring parameters [Pa, Pa, -].

    Returns
    -------
    float
        sigma_t [Pa], -T < sigma_t <= sigma_E.

    A straight locus (n = 1: c = C, tan phi = C/T) gives the tangent point of the linear
    construction, p - R sin(phi) of :func:`steady_state_circle`:

    >>> t = math.tan(math.radians(30.0))
    >>> circle = steady_state_circle(5000.0, 3300.0, 500.0, 30.0)
    >>> linear = circle.p - circle.R * math.sin(math.radians(30.0))
    >>> abs(warren_spring_tangent_point(5000.0, 3300.0, 500.0, 500.0 / t, 1.0) - linear) < 1e-6
    True
    """
    from scipy.optimize import brentq

    positive("sigma_E", sigma_E, "Pa")

    def g(sigma_t: float) -> float:
        tau = warren_spring_shear_stress(sigma_t, C, T, n)
        slope = math.tan(math.radians(warren_spring_slope_angle(sigma_t, C, T, n)))
        p = sigma_t + tau * slope
        return (sigma_E - p) ** 2 + tau_E**2 - tau**2 * (1.0 + slope**2)

    high = g(sigma_E)
    if high > DISCRIMINANT_ROUNDING * sigma_E**2:
        excess = tau_E - warren_spring_shear_stress(sigma_E, C, T, n)
        raise PreshearAboveLocus(f"E = ({sigma_E:g}, {tau_E:g}) Pa lies {excess:.4g} Pa above the Warren Spring locus", excess)
    if high >= 0.0:
        return sigma_E  # E on the curve: the circle touches it at E (Jenike's idealisation)
    low = sigma_E
    for _ in range(200):  # step left towards -T until g changes sign
        low = max(low - max(sigma_E, T), -T * (1.0 - 1e-9))
        if g(low) > 0.0:
            return brentq(g, low, sigma_E, xtol=1e-12 * sigma_E, rtol=1e-14)
        if low <= -T * (1.0 - 1e-9):
            break
    raise DomainError(
        f"no steady-state circle through E = ({sigma_E:g}, {tau_E:g}) Pa touches the Warren Spring locus C = {C:g} Pa, T = {T:g} Pa, n = {n:g}"
    )


def warren_spring_fit(sigma: Sequence[float], tau: Sequence[float]) -> WarrenSpringFit:
    """Least-squares Warren Spring locus (tau/C)^n = (sigma + T)/T with 1 <= n <= 2.

    Nedderman (1992), Eq. (6.5.8); fitted with scipy.optimize.least_squares (bounded,
    residuals of tau, several starting values of n).

    Parameters
    ----------
    sigma, tau : sequence of float
        Shear points [Pa], at least 3 (three parameters), tau > 0.

    Returns
    -------
    WarrenSpringFit
        ``(C, T, n, rms, r2)``.

    >>> s = [500.0, 1000.0, 2000.0, 3000.0]
    >>> fit = warren_spring_fit(s, [warren_spring_shear_stress(x, 500.0, 1000.0, 1.5) for x in s])
    >>> round(fit.C, 3), round(fit.T, 3), round(fit.n, 5)
    (500.0, 1000.0, 1.5)
    """
    from scipy.optimize import least_squares

    s, t = _points(sigma, tau, 3, "a Warren Spring fit")
    if not np.all(t > 0.0):
        raise DomainError("a Warren Spring fit needs tau > 0 Pa at every point")
    lin = np.polyfit(s, t, 1)
    scale = float(np.max(t))
    c0 = float(lin[1]) if lin[1] > 0.0 else 0.1 * scale
    t0 = c0 / float(lin[0]) if lin[0] > 0.0 else scale

    def residuals(x: np.ndarray) -> np.ndarray:
        C, T, n = np.exp(x[0]), np.exp(x[1]), x[2]
        return (C * np.clip((s + T) / T, 0.0, None) ** (1.0 / n) - t) / scale

    best = None
    for n0 in (1.0, 1.5, 2.0):
        x0 = np.array([math.log(c0), math.log(t0), min(max(n0, 1.0), 2.0)])
        lower, upper = [-np.inf, math.log(max(-float(s.min()), 0.0) + 1e-9 * scale), 1.0], [np.inf, np.inf, 2.0]
        x0[1] = max(x0[1], lower[1] + 1e-6)
        sol = least_squares(residuals, x0, bounds=(lower, upper), xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=5000)
        if best is None or sol.cost < best.cost:
            best = sol
    C, T, n = math.exp(best.x[0]), math.exp(best.x[1]), float(best.x[2])
    rms, r2 = _quality(t, C * ((s + T) / T) ** (1.0 / n))
    return WarrenSpringFit(C, T, n, rms, r2)


def warren_spring_unconfined_yield_strength(C: float, T: float, n: float) -> float:
    """Unconfined yield strength of a Warren Spring locus: the Mohr circle through the origin tangent to the curve [Pa].

    Nedderman (1992), Eq. (6.5.8) with the construction of section 6.6; solved numerically
    (silocheck docs/theory/lab_data.md#warren-spring-locus).

    A circle with centre (R, 0) touches the curve at sigma_t when the normal there meets the
    sigma axis at R: sigma_t + tau tau' = tau sqrt(1 + tau'^2) = R. f_c = 2R.

    >>> round(warren_spring_unconfined_yield_strength(500.0, 1000.0, 1.0), 3)  # linear: = 2c(1+sin phi)/cos phi
    1618.034
    """
    from scipy.optimize import brentq

    _warren_spring_args(C, T, n)

    def tau_and_slope(x: float) -> tuple[float, float]:
        u = (x + T) / T
        return C * u ** (1.0 / n), C / (n * T) * u ** (1.0 / n - 1.0)

    def gap(x: float) -> float:
        tau, m = tau_and_slope(x)
        return x + tau * m - tau * math.sqrt(1.0 + m * m)

    lo = -T * (1.0 - 1e-12)
    hi = max(T, C)
    while gap(hi) <= 0.0:
        hi *= 2.0
        if hi > 1e12 * max(T, C):
            raise DomainError(f"no tangent circle through the origin was found for C = {C:g} Pa, T = {T:g} Pa, n = {n:g}")
    x = brentq(gap, lo, hi, xtol=1e-12 * hi, rtol=1e-14)
    tau, m = tau_and_slope(x)
    return 2.0 * tau * math.sqrt(1.0 + m * m)


# --- Wall locus and compressibility ---------------------------------------------------------


def wall_yield_locus_fit(sigma_w: Sequence[float], tau_w: Sequence[float]) -> LinearFit:
    """Least-squares wall yield locus tau_w = c_w + sigma_w tan(phi_w') (c_w the adhesion).

    Schulze (2008) (wall friction); Nedderman (1992), section 6.6.

    Returns
    -------
    LinearFit
        ``(c_w [Pa], phi_w' [deg], rms [Pa], r2)``.

    >>> fit = wall_yield_locus_fit([1000.0, 3000.0], [464.0, 1192.0])
    >>> round(fit.c, 3), round(math.tan(math.radians(fit.phi)), 6)
    (100.0, 0.364)
    """
    return linear_yield_locus_fit(sigma_w, tau_w)


def wall_secant_friction_angle(sigma_w: float, c_w: float, phi_w_slope: float) -> float:
    """Secant wall friction angle phi_w(sigma_w) = atan((c_w + sigma_w tan phi_w')/sigma_w) [deg].

    Schulze (2008); Jenike (1964). With c_w > 0 it rises as sigma_w falls.

    Parameters
    ----------
    sigma_w : float
        Wall normal stress [Pa], > 0.
    c_w : float
        Adhesion [Pa] (may be negative from a fit; the result must stay >= 0 deg).
    phi_w_slope : float
        Slope angle phi_w' of the wall locus [deg], 0 <= phi_w' < 90.

    >>> round(wall_secant_friction_angle(1000.0, 100.0, 20.0), 4)
    24.8899
    """
    positive("sigma_w", sigma_w, "Pa")
    if not (math.isfinite(phi_w_slope) and 0.0 <= phi_w_slope < 90.0):
        raise DomainError(f"phi_w_slope = {phi_w_slope:g} deg is out of range: it must lie in [0, 90) deg")
    tau = c_w + sigma_w * math.tan(math.radians(phi_w_slope))
    if tau < 0.0:
        raise DomainError(f"sigma_w = {sigma_w:g} Pa is out of range: the wall locus gives tau_w = {tau:g} Pa < 0 there")
    return math.degrees(math.atan(tau / sigma_w))


def compressibility_fit(sigma_1: Sequence[float], rho_b: Sequence[float]) -> PowerFit:
    """Least-squares compressibility rho_b = rho_1 (sigma_1 / 1 kPa)^beta, fitted in log space.

    Schulze (2008) (bulk density against consolidation stress).

    Parameters
    ----------
    sigma_1 : sequence of float
        Major consolidation stresses [Pa], > 0, at least two different values.
    rho_b : sequence of float
        Bulk densities [kg/m^3], > 0.

    Returns
    -------
    PowerFit
        ``(rho_1 [kg/m^3], beta [-], rms [kg/m^3], r2)``.

    >>> fit = compressibility_fit([1000.0, 8000.0], [700.0, 700.0 * 2.0])
    >>> round(fit.y_1, 6), round(fit.beta, 6)
    (700.0, 0.333333)
    """
    s, r = _points(sigma_1, rho_b, 2, "a compressibility fit")
    for v in s:
        positive("sigma_1", float(v), "Pa")
    for v in r:
        positive("rho_b", float(v), "kg/m^3")
    beta, log_rho1 = np.polyfit(np.log(s / REFERENCE_STRESS), np.log(r), 1)
    rho_1 = math.exp(log_rho1)
    rms, r2 = _quality(r, rho_1 * (s / REFERENCE_STRESS) ** beta)
    return PowerFit(rho_1, float(beta), rms, r2)


def bulk_density_at(sigma_1: float, rho_1: float, beta: float) -> float:
    """Bulk density rho_b = rho_1 (sigma_1 / 1 kPa)^beta [kg/m^3].

    Schulze (2008).

    >>> round(bulk_density_at(8000.0, 700.0, 1.0 / 3.0), 6)
    1400.0
    """
    positive("sigma_1", sigma_1, "Pa")
    positive("rho_1", rho_1, "kg/m^3")
    if not math.isfinite(beta):
        raise DomainError(f"beta = {beta:g} is not a finite number")
    return rho_1 * (sigma_1 / REFERENCE_STRESS) ** beta
