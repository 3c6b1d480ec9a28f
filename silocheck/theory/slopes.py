"""Stability of free slopes: angle of repose and the planar-slip height of a cohesive slope.

Nedderman (1992), sections 3.5-3.6; silocheck docs/theory/walls.md#slopes-and-cuts.

Planar slip is an upper estimate for cohesive materials (the real slip surface is curved,
compare (4.6.8)); report the heights as upper estimates. Circular-slip methods are not covered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from silocheck.theory._domain import angle_open, non_negative, positive
from silocheck.theory.roots import brent_root


def cohesionless_max_slope_angle(phi: float) -> float:
    """Steepest stable slope of a cohesionless material, theta_max = phi, at any height.

    Nedderman (1992), Eqs. (3.5.5)-(3.5.7) (also piles and core-flow craters).

    Parameters
    ----------
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.

    Returns
    -------
    float
        theta_max [deg] above the horizontal.

    >>> cohesionless_max_slope_angle(30.0)
    30.0
    """
    return angle_open("phi", phi)


def cohesive_slope_critical_plane(theta: float, phi: float) -> float:
    """Angle of the critical planar slip surface through the toe, alpha = (theta + phi)/2.

    Nedderman (1992), Eq. (3.6.8) [reconstructed; re-derived, see :func:`cohesive_slope_height_ratio`].

    Parameters
    ----------
    theta : float
        Face angle above the horizontal [deg], phi < theta <= 90.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.

    Returns
    -------
    float
        alpha [deg] above the horizontal.

    >>> cohesive_slope_critical_plane(90.0, 30.0)  # N92 (3.6.12): 45 + phi/2 for a vertical cut
    60.0
    """
    angle_open("phi", phi)
    angle_open("theta", theta, phi, 90.0 + 1e-9)
    return (theta + phi) / 2.0


def cohesive_slope_height_ratio(theta: float, phi: float) -> float:
    """Dimensionless critical height gamma h_max/(2 c) of a cohesive slope (planar slip).

    Nedderman (1992), Eq. (3.6.10) [reconstructed; re-derived here].

    Derivation: a wedge above a plane through the toe at alpha (phi < alpha < theta) has weight
    W = gamma h^2 sin(theta - alpha)/(2 sin(alpha) sin(theta)) and slip length L = h/sin(alpha).
    Limiting equilibrium along the plane, W sin(alpha) = c L + W cos(alpha) tan(phi), gives
    c = gamma h sin(theta - alpha) sin(alpha - phi)/(2 sin(theta) cos(phi)). The product
    sin(theta - alpha) sin(alpha - phi) = (cos(theta + phi - 2 alpha) - cos(theta - phi))/2 is
    largest at alpha = (theta + phi)/2 (3.6.8), where it is (1 - cos(theta - phi))/2, so

        gamma h_max/(2 c) = 2 sin(theta) cos(phi)/(1 - cos(theta - phi)).

    Parameters
    ----------
    theta : float
        Face angle above the horizontal [deg], phi < theta <= 90.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.

    Returns
    -------
    float
        gamma h_max/(2 c) [-]; grows without bound as theta -> phi (3.6.11).

    >>> round(2 * cohesive_slope_height_ratio(90.0, 30.0), 9)  # N92 (3.6.13): gamma h_max/c = 4 sqrt(3)
    6.92820323
    """
    angle_open("phi", phi)
    angle_open("theta", theta, phi, 90.0 + 1e-9)
    t, p = math.radians(theta), math.radians(phi)
    # 1 - cos(theta - phi) = 2 sin^2((theta - phi)/2), which does not cancel as theta -> phi
    return math.sin(t) * math.cos(p) / math.sin(0.5 * (t - p)) ** 2


def vertical_cut_height(c: float, phi: float, gamma: float) -> float:
    """Greatest height of an unsupported vertical cut, h_max = 4 c cos(phi)/(gamma (1 - sin phi)).

    Nedderman (1992), Eqs. (3.6.12)-(3.6.13): h_max = 2 h_c, twice the tension-crack depth (3.4.13).

    Parameters
    ----------
    c : float
        Cohesion [Pa], >= 0.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    gamma : float
        Weight density [N/m^3], > 0.

    Returns
    -------
    float
        h_max [m] (0 for c = 0: a cohesionless vertical face does not stand). Upper estimate.

    >>> round(vertical_cut_height(1000.0, 30.0, 1000.0), 9)  # N92 (3.6.13): 4 sqrt(3) c/gamma
    6.92820323
    """
    non_negative("c", c, "Pa")
    positive("gamma", gamma, "N/m^3")
    r = math.radians(angle_open("phi", phi))
    return 4.0 * c * math.cos(r) / (gamma * (1.0 - math.sin(r)))


def vertical_cut_slip_angle(phi: float) -> float:
    """Slip-plane angle of a failing vertical cut, alpha = 45 + phi/2.

    Nedderman (1992), Eq. (3.6.12).

    Parameters
    ----------
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.

    Returns
    -------
    float
        alpha [deg] above the horizontal.

    >>> vertical_cut_slip_angle(30.0)
    60.0
    """
    return 45.0 + angle_open("phi", phi) / 2.0


def cohesion_from_vertical_cut(h_max: float, phi: float, gamma: float) -> float:
    """Cohesion estimated from a measured vertical-cut height, c = gamma h_max (1 - sin phi)/(4 cos phi).

    Nedderman (1992), Eq. (3.6.13) inverted (the book rounds it to c ~ gamma h_max/7 at phi = 30 deg).

    Parameters
    ----------
    h_max : float
        Height at which a vertical cut failed [m], > 0.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    gamma : float
        Weight density [N/m^3], > 0.

    Returns
    -------
    float
        c [Pa] (a lower estimate, since planar slip overestimates h_max).

    >>> round(cohesion_from_vertical_cut(4 * math.sqrt(3), 30.0, 1.0), 12)
    1.0
    """
    positive("h_max", h_max, "m")
    positive("gamma", gamma, "N/m^3")
    r = math.radians(angle_open("phi", phi))
    return gamma * h_max * (1.0 - math.sin(r)) / (4.0 * math.cos(r))


@dataclass(frozen=True)
class SlopeResult:
    """Verdict of :func:`slope_critical_height` (it always gives one; invalid inputs raise DomainError).

    Attributes
    ----------
    explanation : str
        A sentence explaining the verdict.
    verdict : str
        "stable" (stands at any height: h_max = math.inf), "unstable" (stands at no height:
        h_max = 0.0) or "limited" (stands up to the finite h_max).
    h_max : float
        Greatest stable height [m] under planar slip; math.inf means "stable at any height",
        never a numerical overflow. An upper estimate for cohesive materials.
    alpha_deg : float or None
        Critical slip-plane angle [deg] for a "limited" slope, else None.
    """

    explanation: str
    verdict: str
    h_max: float
    alpha_deg: float | None = None


def slope_critical_height(theta: float, phi: float, c: float, gamma: float) -> SlopeResult:
    """Greatest height of a slope of face angle theta under planar slip through the toe.

    Nedderman (1992), Eqs. (3.5.5)-(3.5.7) and (3.6.8)-(3.6.13).

    Parameters
    ----------
    theta : float
        Face angle above the horizontal [deg], 0 < theta <= 90.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    c : float
        Cohesion [Pa], >= 0.
    gamma : float
        Weight density [N/m^3], > 0.

    Returns
    -------
    SlopeResult
        theta <= phi: "stable" at any height (h_max = math.inf), with or without cohesion.
        theta > phi with c = 0: "unstable" (h_max = 0.0). theta > phi with c > 0: "limited",
        h_max from (3.6.10) and alpha = (theta + phi)/2.

    >>> slope_critical_height(35.0, 30.0, 0.0, 15e3).verdict
    'unstable'
    >>> r = slope_critical_height(90.0, 30.0, 1e3, 1e3)
    >>> r.verdict, round(r.h_max, 9)  # N92 (3.6.13)
    ('limited', 6.92820323)
    """
    angle_open("phi", phi)
    angle_open("theta", theta, 0.0, 90.0 + 1e-9)
    non_negative("c", c, "Pa")
    positive("gamma", gamma, "N/m^3")
    if theta <= phi:
        return SlopeResult(
            f"the face angle theta = {theta:g} deg does not exceed phi = {phi:g} deg, so no plane through the toe "
            f"can slip: the slope is stable at any height (h_max = inf)",
            "stable",
            math.inf,
        )
    if c == 0.0:
        return SlopeResult(
            f"a cohesionless slope cannot stand steeper than phi = {phi:g} deg (theta = {theta:g} deg): it is unstable at any height",
            "unstable",
            0.0,
        )
    h_max = 2.0 * c / gamma * cohesive_slope_height_ratio(theta, phi)
    return SlopeResult(
        "planar slip through the toe (an upper estimate: the real slip surface of a cohesive material is curved)",
        "limited",
        h_max,
        cohesive_slope_critical_plane(theta, phi),
    )


def cohesive_slope_max_angle(h: float, c: float, phi: float, gamma: float) -> float:
    """Steepest stable face angle of a slope of height h, (3.6.10) solved for theta.

    Nedderman (1992), Eqs. (3.6.10)-(3.6.11); c -> 0 gives theta -> phi for any finite h.

    Parameters
    ----------
    h : float
        Height of the slope [m], > 0.
    c : float
        Cohesion [Pa], >= 0.
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    gamma : float
        Weight density [N/m^3], > 0.

    Returns
    -------
    float
        theta_max [deg]: phi for c = 0; 90 if even a vertical cut of height h stands.

    >>> cohesive_slope_max_angle(10.0, 0.0, 30.0, 15e3)
    30.0
    """
    positive("h", h, "m")
    non_negative("c", c, "Pa")
    angle_open("phi", phi)
    positive("gamma", gamma, "N/m^3")
    if c == 0.0:
        return phi
    target = gamma * h / (2.0 * c)
    if cohesive_slope_height_ratio(90.0, phi) >= target:
        return 90.0

    def excess(theta: float) -> float:
        return cohesive_slope_height_ratio(theta, phi) - target

    # d(ratio)/d(theta) has the sign of cos(theta) - cos(phi) < 0: it falls monotonically from
    # +inf at theta -> phi to its value at 90 deg, so the root is unique
    low = phi + 1e-10
    if excess(low) <= 0.0:
        return low  # theta_max lies within 1e-10 deg of phi (c/(gamma h) below about 1e-24)
    return float(brent_root(excess, low, 90.0, xtol=1e-12))
