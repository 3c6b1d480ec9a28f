"""Jenike's flow design: flow factor, arch factor, critical outlet, mass-flow margin.

Jenike (1964), Bulletin 123; Nedderman (1992), section 10.8; silocheck docs/theory/flow_design.md.

One equation or one decision per public name:

- arch factor H(alpha): :func:`arch_factor_cone`, :func:`arch_factor_slot`,
  :func:`arch_factor_cone_alternative`, chosen by name from :data:`ARCH_FACTOR_FORMS` through
  :func:`arch_factor` (which returns the value with its source, tag and range warnings);
- :func:`jenike_flow_factor` from the wall value q_w of the radial stress field (silocheck docs/theory/exact_fields.md#radial-stress-field);
- :func:`critical_arching_point` (FF meets sigma_1/ff), :func:`critical_outlet_width`
  (B_min = H f_crit/(rho_b g)), :func:`size_outlet_for_arching` (both in one result) and
  :func:`size_outlet_for_storage_times` (time flow functions, governing storage time);
- :func:`mass_flow_regime`: the design-margin decision against the mass-flow limit.

The flow function FF is a :class:`~silocheck.theory.flow_function.FlowFunction`
(:mod:`silocheck.theory.flow_function`); the rathole criterion is in
:mod:`silocheck.theory.rathole`.

How a method uses the flow factor. The flow factor ff reaches :func:`critical_arching_point`
as a plain number, either computed as ``jenike_flow_factor(q_w, delta, alpha, H)`` from the
radial field or given by the user as an override (for example a reading of Jenike's charts).
The sizing never looks at where ff came from, so an override equal to a chart reading gives
exactly the chart-based outlet. The method records the origin of ff in its result.

Outcomes of an arching result: ``arching`` names the case (:data:`ARCHING_STATUSES`), and
``status`` is the generic status it maps to:

==========================  =================  ==============================================
arching                     status             meaning
==========================  =================  ==============================================
``arching_limited``         ok                 FF meets sigma_1/ff; B_min is a number
``no_cohesive_arching``     ok                 FF < sigma_1/ff over the whole search range,
                                               and the model extrapolated below it does not
                                               cross either (no positive intercept)
``below_test_data``        ok                 FF < sigma_1/ff over the data, but the model
                                               extrapolated below the first test point
                                               crosses: B_min lies below the outlet of the
                                               first test point and is not determined by the
                                               data (the extrapolated value is reported,
                                               flagged)
``always_arches``           failed             FF >= sigma_1/ff over the whole search range
``arches_at_range_top``     failed             FF crosses but is back above the line at the
                                               top of the range: the governing crossing is
                                               beyond the data
``not_applicable``          not_applicable     no usable flow function (missing data, one
                                               point, fit impossible)
==========================  =================  ==============================================
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from silocheck.errors import DomainError
from silocheck.theory._domain import angle_open, positive
from silocheck.theory.flow_function import FlowFunction
from silocheck.theory.outcome import Outcome
from silocheck.theory.roots import brent_root
from silocheck.units import G_STANDARD

# ----------------------------------------------------------------------------------------------
# Arch factor H(alpha)
# ----------------------------------------------------------------------------------------------

#: Range of alpha [deg] over which the linear H(alpha) fits represent Jenike's chart (silocheck docs/theory/flow_design.md#arch-factor).
ARCH_FACTOR_CHECKED_RANGE = (0.0, 60.0)


def arch_factor_cone(alpha: float) -> float:
    """Jenike's arch factor for a conical hopper (circular outlet), H = 2 + alpha/60.

    Jenike (1964), H(alpha) chart, linear fit [confirmed] (silocheck docs/theory/flow_design.md#arch-factor).

    Parameters
    ----------
    alpha : float
        Hopper half-angle from the vertical [deg], 0 <= alpha < 90 (fit checked to 60).

    Returns
    -------
    float
        H [-].

    >>> round(arch_factor_cone(27.5), 5)  # Rhodes' worked example: H = 2.45833
    2.45833
    """
    return 2.0 + _alpha(alpha) / 60.0


def arch_factor_slot(alpha: float) -> float:
    """Jenike's arch factor for a wedge hopper with a slot outlet (L > 3 D_o), H = 1 + alpha/180.

    Jenike (1964), H(alpha) chart, linear fit [confirmed] (silocheck docs/theory/flow_design.md#arch-factor).

    Parameters
    ----------
    alpha : float
        Hopper half-angle from the vertical [deg], 0 <= alpha < 90 (fit checked to 60).

    Returns
    -------
    float
        H [-].

    >>> round(arch_factor_slot(30.0), 5)  # cases.json PHYS-arch-factor-forms
    1.16667
    """
    return 1.0 + _alpha(alpha) / 180.0


def arch_factor_cone_alternative(alpha: float) -> float:
    """Alternative conical arch factor H = (130 + alpha)/65 [uncertain].

    Leung et al. (2019), J. Pharm. Sci. 108; one source only (silocheck docs/theory/flow_design.md#arch-factor).

    Parameters
    ----------
    alpha : float
        Hopper half-angle from the vertical [deg], 0 <= alpha < 90 (fit checked to 60).

    Returns
    -------
    float
        H [-]; within 2 % of :func:`arch_factor_cone` for alpha <= 40 deg.

    >>> arch_factor_cone_alternative(0.0)
    2.0
    """
    return (130.0 + _alpha(alpha)) / 65.0


def _alpha(alpha: float) -> float:
    """H(alpha) accepts 0 <= alpha < 90 deg (alpha = 0 is a vertical-sided outlet channel)."""
    if not (math.isfinite(alpha) and 0.0 <= alpha < 90.0):
        raise DomainError(f"alpha = {alpha:g} deg is out of range: the hopper half-angle must lie in [0, 90) deg")
    return alpha


class ArchFactorForm(NamedTuple):
    """One entry of :data:`ARCH_FACTOR_FORMS`: the function, its source and its confidence tag."""

    function: Callable[[float], float]
    source: str
    confidence: str


#: The H(alpha) forms selectable by name. Add a form by adding a row.
ARCH_FACTOR_FORMS: dict[str, ArchFactorForm] = {
    "cone": ArchFactorForm(arch_factor_cone, "Jenike (1964) H(alpha) chart, linear fit 2 + alpha/60", "confirmed"),
    "slot": ArchFactorForm(arch_factor_slot, "Jenike (1964) H(alpha) chart, linear fit 1 + alpha/180", "confirmed"),
    "cone_alternative": ArchFactorForm(arch_factor_cone_alternative, "Leung et al. (2019), (130 + alpha)/65", "uncertain"),
}


@dataclass(frozen=True)
class ArchFactor:
    """An arch factor value with where it came from.

    Attributes: ``value`` H [-]; ``form`` (a key of :data:`ARCH_FACTOR_FORMS`, or ``"given"``
    for a number supplied directly); ``alpha`` [deg] (None when given); ``source``;
    ``confidence`` tag; ``warnings``.
    """

    value: float
    form: str
    alpha: float | None
    source: str
    confidence: str
    warnings: tuple[str, ...] = ()


def arch_factor(alpha: float, form: str = "cone") -> ArchFactor:
    """Jenike's arch factor H(alpha) for the named form, with its source and range warnings.

    Jenike (1964), H(alpha) chart (silocheck docs/theory/flow_design.md#arch-factor).

    Parameters
    ----------
    alpha : float
        Hopper half-angle from the vertical [deg], 0 <= alpha < 90.
    form : str
        A key of :data:`ARCH_FACTOR_FORMS`: ``"cone"`` (default), ``"slot"`` or
        ``"cone_alternative"`` [uncertain].

    Returns
    -------
    ArchFactor
        H [-] with a warning when alpha lies outside the checked range 0-60 deg.

    >>> arch_factor(30.0, "cone").value
    2.5
    """
    try:
        entry = ARCH_FACTOR_FORMS[form]
    except KeyError:
        raise DomainError(f"form = {form!r} is not an arch-factor form: use one of {sorted(ARCH_FACTOR_FORMS)}") from None
    value = entry.function(alpha)
    low, high = ARCH_FACTOR_CHECKED_RANGE
    warnings: tuple[str, ...] = ()
    if not (low <= alpha <= high):
        warnings = (
            f"alpha = {alpha:g} deg lies outside {low:g}-{high:g} deg, where the linear H(alpha) fit "
            f"({form}) was checked against Jenike's chart; H = {value:.4g} is extrapolated",
        )
    if entry.confidence == "uncertain":
        warnings += (f"arch factor form {form!r} is [uncertain]: one source only ({entry.source})",)
    return ArchFactor(value, form, float(alpha), entry.source, entry.confidence, warnings)


def _as_arch_factor(h: ArchFactor | float) -> ArchFactor:
    if isinstance(h, ArchFactor):
        return h
    positive("arch_factor", h, "-")
    return ArchFactor(float(h), "given", None, "given directly", "given")


# ----------------------------------------------------------------------------------------------
# Flow factor
# ----------------------------------------------------------------------------------------------


def jenike_flow_factor(q_w, delta: float, alpha, arch_factor):
    """Jenike's flow factor ff = sigma_1/sigma_1' from the wall value of the radial stress field.

    Nedderman (1992), cf. Eq. (10.8.6); Jenike (1964) (silocheck docs/theory/flow_design.md#flow-factor).

    ff = H(alpha) (1 + sin delta) q_w / (2 sin alpha). The outlet size cancels, so ff depends
    only on delta, phi_w (through q_w), alpha and the geometry (through H and q_w).

    Parameters
    ----------
    q_w : float or array
        Dimensionless radial-field stress p/(gamma r) at the wall, theta = alpha [-], > 0
        (not the axis value q0, which gives ff far below Jenike's charts). A masked array
        (a chart, masked where no field exists) gives a masked array with the same mask.
    delta : float
        Effective angle of internal friction [deg], 0 < delta < 90.
    alpha : float or array
        Hopper half-angle [deg], 0 < alpha < 90; the radial field must exist there (for a cone
        alpha below the mass-flow limit). Broadcast against q_w.
    arch_factor : float or array
        H(alpha) [-], > 0 (see :func:`arch_factor`), broadcast like alpha.

    Returns
    -------
    float or array
        ff [-]: a float for scalar inputs.

    >>> round(jenike_flow_factor(1.0, 30.0, 30.0, 2.5), 12)  # 2.5*1.5*1/(2*0.5), arithmetic check
    3.75
    >>> [round(float(v), 12) for v in jenike_flow_factor(np.array([1.0, 2.0]), 30.0, 30.0, 2.5)]
    [3.75, 7.5]
    """
    angle_open("delta", delta)
    mask = np.ma.getmaskarray(q_w) if np.ma.isMaskedArray(q_w) else None
    q = np.ma.filled(q_w, 1.0) if mask is not None else np.asarray(q_w, dtype=float)
    a = np.asarray(alpha, dtype=float)
    h = np.asarray(arch_factor, dtype=float)
    if not np.all(np.isfinite(q) & (q > 0.0)):
        raise DomainError("q_w is out of range: every wall value of the radial field must be finite and > 0")
    if not np.all(np.isfinite(a) & (a > 0.0) & (a < 90.0)):
        raise DomainError("alpha is out of range: every half-angle must lie strictly between 0 and 90 deg")
    if not np.all(np.isfinite(h) & (h > 0.0)):
        raise DomainError("arch_factor is out of range: every H must be finite and > 0")
    s = math.sin(math.radians(delta))
    if mask is None and q.ndim == a.ndim == h.ndim == 0:
        return float(h) * (1.0 + s) * float(q) / (2.0 * math.sin(math.radians(float(a))))
    ff = h * (1.0 + s) * q / (2.0 * np.sin(np.radians(a)))
    if mask is not None:
        return np.ma.masked_array(ff, mask=np.broadcast_to(mask, ff.shape))
    return ff


# ----------------------------------------------------------------------------------------------
# Critical point and outlet
# ----------------------------------------------------------------------------------------------

#: Status of an arching result -> (generic result status, meaning).
ARCHING_STATUSES: dict[str, tuple[str, str]] = {
    "arching_limited": ("ok", "FF meets sigma_1/ff; outlets wider than B_min do not arch"),
    "no_cohesive_arching": ("ok", "FF < sigma_1/ff over the whole search range, and its extrapolation below does not cross: no cohesive arch forms"),
    "below_test_data": (
        "ok",
        "FF < sigma_1/ff over the data, but FF extrapolated below the first test point crosses: B_min lies below the outlet "
        "of the first test point and cannot be determined from these data",
    ),
    "always_arches": ("failed", "FF >= sigma_1/ff over the whole search range: no outlet there prevents arching"),
    "arches_at_range_top": ("failed", "FF is above sigma_1/ff at the top of the search range: the governing crossing is beyond it"),
    "not_applicable": ("not_applicable", "no usable flow function"),
}


@dataclass(frozen=True)
class CriticalPoint(Outcome):
    """Where the flow function meets the line f = sigma_1/ff.

    Attributes: ``arching`` (a key of :data:`ARCHING_STATUSES`; ``status`` is its generic
    status); ``reason``; ``ff`` [-];
    ``sigma_1_crit`` and ``f_crit`` [Pa] (None unless arching-limited); ``extrapolated`` (the
    critical point lies outside the measured sigma_1 range); ``search_range`` [Pa];
    ``crossings`` (every sigma_1 [Pa] where FF = sigma_1/ff in the range, ascending);
    ``sigma_1_extrapolated`` and ``f_crit_extrapolated`` [Pa] (``below_test_data`` only: where
    the model extrapolated below the first test point meets sigma_1/ff; not a design value);
    ``warnings`` (the flow function's warnings first).
    """

    arching: str
    ff: float
    sigma_1_crit: float | None = None
    f_crit: float | None = None
    extrapolated: bool = False
    search_range: tuple[float, float] | None = None
    crossings: tuple[float, ...] = ()
    sigma_1_extrapolated: float | None = None
    f_crit_extrapolated: float | None = None


def wall_normal_stress_ratio(delta: float, phi_w: float) -> float:
    """sigma_w/sigma_1 at the wall of a hopper in converging (passive) flow.

    Nedderman (1992) section 7.4; silocheck docs/theory/flow_design.md#wall-friction-at-the-outlet.

    At the wall the Mohr circle of the flowing solid (radius p sin(delta)) meets the wall yield
    locus at the point W' of the passive branch (silocheck docs/theory/exact_fields.md#wall-branch):
    sigma_w = p (1 + sin(delta) cos(omega + phi_w)) with sin(omega) = sin(phi_w)/sin(delta),
    and sigma_1 = p (1 + sin(delta)). This is the wall normal stress at the outlet of a
    mass-flow hopper whose consolidation stress there is sigma_1 = ff sigma_1'.

    Parameters
    ----------
    delta : float
        Effective angle of internal friction [deg], 0 < delta < 90.
    phi_w : float
        Wall friction angle [deg], 0 <= phi_w <= delta.

    Returns
    -------
    float
        sigma_w/sigma_1 [-], in (0, 1]; 1 for a smooth wall.

    >>> round(wall_normal_stress_ratio(30.0, 20.0), 4)  # omega = 43.16 deg
    0.8172
    >>> wall_normal_stress_ratio(40.0, 0.0)
    1.0
    """
    angle_open("delta", delta, 0.0, 90.0)
    if not 0.0 <= phi_w <= delta:
        raise DomainError(f"phi_w = {phi_w!r} deg must lie in [0, delta = {delta:g}] deg")
    s = math.sin(math.radians(delta))
    omega = math.asin(min(math.sin(math.radians(phi_w)) / s, 1.0))
    return (1.0 + s * math.cos(omega + math.radians(phi_w))) / (1.0 + s)


def _point(arching: str, reason: str, ff: float, **fields) -> CriticalPoint:
    return CriticalPoint(arching, ff, status=ARCHING_STATUSES[arching][0], reason=reason, **fields)


def critical_arching_point(
    flow_function: FlowFunction,
    ff: float,
    *,
    sigma_1_range: tuple[float, float] | None = None,
    grid_points: int = 200,
) -> CriticalPoint:
    """The critical point of Jenike's arching criterion: FF(sigma_1) = sigma_1/ff.

    Jenike (1964); silocheck docs/theory/flow_design.md#critical-outlet.

    sigma_1_crit is the largest sigma_1 in the search range at which FF meets sigma_1/ff, so
    that FF < sigma_1/ff above it (arches fail); f_crit = sigma_1_crit/ff. The crossings are
    bracketed on a grid (which includes the test points, where an interpolated FF has kinks) and
    refined with Brent's method. A tangency that touches the line between grid nodes without
    crossing it is not detected.

    ``ff`` is a number: the radial-field value of :func:`jenike_flow_factor` or a user override
    (e.g. a chart reading); both give the same result for the same number.

    Parameters
    ----------
    flow_function : FlowFunction
        The (instantaneous or time) flow function.
    ff : float
        Flow factor [-], > 0.
    sigma_1_range : (float, float), optional
        Search range [Pa]. Default: the measured range. A wider range extrapolates the flow
        function; a critical point found there is flagged with its distance beyond the data.
    grid_points : int
        Bracketing grid size, >= 2.

    Returns
    -------
    CriticalPoint
        See :data:`ARCHING_STATUSES` for the statuses.

    >>> pts = [(1300.0, 780.0), (1600.0, 850.0), (2000.0, 910.0), (2400.0, 970.0)]
    >>> cp = critical_arching_point(FlowFunction.from_points(pts), 1.8)  # Rhodes' example
    >>> cp.arching, round(cp.f_crit)  # Rhodes reads 0.83 kPa from his graph
    ('arching_limited', 822)
    """
    positive("ff", ff, "-")
    if not (isinstance(grid_points, int) and grid_points >= 2):
        raise DomainError(f"grid_points = {grid_points!r} is out of range: it must be an integer >= 2")
    ff = float(ff)
    base_warnings = flow_function.warnings
    if ff < 1.0:
        base_warnings += (f"ff = {ff:g} < 1: a flow factor below 1 is not physical for a hopper; check it",)
    if not flow_function.ok:
        return _point("not_applicable", flow_function.reason + _single_point_verdict(flow_function, ff), ff, warnings=base_warnings)
    lo, hi = _search_range(flow_function, sigma_1_range)
    s_lo, s_hi = flow_function.sigma_1_range
    warnings = list(base_warnings)
    if lo < s_lo or hi > s_hi:
        warnings.append(
            f"search range [{lo:g}, {hi:g}] Pa extends beyond the test points [{s_lo:g}, {s_hi:g}] Pa: "
            "the flow function is extrapolated there"
        )
    inside = [s for s in flow_function.sigma_1 if lo < s < hi]
    grid = np.union1d(np.linspace(lo, hi, grid_points), inside)
    h = flow_function._values(grid) - grid / ff
    roots = _crossings(lambda x: float(flow_function._values(np.array([x]))[0]) - x / ff, grid, h)
    common = {"ff": ff, "search_range": (lo, hi), "crossings": roots}
    if len(roots) > 1:
        warnings.append(
            f"FF crosses sigma_1/ff {len(roots)} times (at sigma_1 = {', '.join(f'{r:.4g}' for r in roots)} Pa): "
            "the largest governs; noisy or non-monotonic data, check them"
        )
    if not roots:
        if h[-1] < 0.0:
            below = _crossing_below(flow_function, ff, lo) if lo <= s_lo else None
            if below is not None:
                reason = (
                    f"FF < sigma_1/ff (ff = {ff:g}) over the whole search range [{lo:g}, {hi:g}] Pa, but the {flow_function.model} "
                    f"flow function extrapolated below sigma_1 = {lo:g} Pa crosses sigma_1/ff at {below:.4g} Pa: the critical point "
                    "lies below the first test point and cannot be determined from these data (test at lower consolidation stresses)"
                )
                return _point(
                    "below_test_data",
                    reason,
                    sigma_1_extrapolated=below,
                    f_crit_extrapolated=below / ff,
                    warnings=tuple(warnings),
                    **common,
                )
            reason = (
                f"no cohesive arching: FF < sigma_1/ff (ff = {ff:g}) over the whole search range [{lo:g}, {hi:g}] Pa, and the "
                f"{flow_function.model} flow function extrapolated below it has no positive intercept; the outlet is limited only "
                "by mechanical interlocking (about D_o >= 6-10 particle diameters [uncertain]) and by the required discharge rate; "
                f"below sigma_1 = {lo:g} Pa the flow function is not known"
            )
            return _point("no_cohesive_arching", reason, warnings=tuple(warnings), **common)
        reason = (
            f"always arches: FF >= sigma_1/ff (ff = {ff:g}) over the whole search range [{lo:g}, {hi:g}] Pa, so no "
            "outlet whose consolidation stress lies in that range prevents a cohesive arch; the critical point, if "
            "any, lies above it (test at higher sigma_1, or widen sigma_1_range to extrapolate, flagged)"
        )
        return _point("always_arches", reason, warnings=tuple(warnings), **common)
    if h[-1] > 0.0:
        reason = (
            f"FF is above sigma_1/ff (ff = {ff:g}) at the top of the search range ({hi:g} Pa) although it crosses "
            f"lower down (at {', '.join(f'{r:.4g}' for r in roots)} Pa): the governing critical point lies beyond "
            "the range, so no B_min is given"
        )
        return _point("arches_at_range_top", reason, warnings=tuple(warnings), **common)
    crit = roots[-1]
    extrapolated = not (s_lo <= crit <= s_hi)
    if extrapolated:
        end, side, dist = (s_hi, "above the last", crit - s_hi) if crit > s_hi else (s_lo, "below the first", s_lo - crit)
        warnings.append(
            f"the critical point sigma_1 = {crit:.4g} Pa lies {dist:.4g} Pa ({100.0 * dist / end:.0f} %) {side} "
            f"test point ({end:g} Pa): it is extrapolated"
        )
    return _point(
        "arching_limited", "", sigma_1_crit=crit, f_crit=crit / ff, extrapolated=extrapolated, warnings=tuple(warnings), **common
    )


#: Lowest sigma_1, as a fraction of the lower end of the search range, where an extrapolated crossing is looked for [-].
_BELOW_DATA_FLOOR = 1e-9


def _crossing_below(flow_function: FlowFunction, ff: float, lo: float) -> float | None:
    """Where the model extrapolated below ``lo`` meets sigma_1/ff [Pa], or None when it does not (f_c(0+) <= 0).

    FF is below the line at ``lo``; a flow function with a positive intercept (or a power law
    with b < 1) is above it as sigma_1 -> 0, so it crosses in between.
    """

    def gap(x: float) -> float:
        return float(flow_function._values(np.array([x]))[0]) - x / ff

    floor = _BELOW_DATA_FLOOR * lo
    if not gap(floor) > 0.0:
        return None
    return float(brent_root(gap, floor, lo, xtol=1e-12 * lo))


def _search_range(flow_function: FlowFunction, sigma_1_range) -> tuple[float, float]:
    if sigma_1_range is None:
        return flow_function.sigma_1_range
    lo, hi = (float(v) for v in sigma_1_range)
    positive("sigma_1_range[0]", lo, "Pa")
    positive("sigma_1_range[1]", hi, "Pa")
    if not lo < hi:
        raise DomainError(f"sigma_1_range = ({lo:g}, {hi:g}) Pa is invalid: the lower end must be below the upper end")
    return lo, hi


def _crossings(fun: Callable[[float], float], grid: np.ndarray, h: np.ndarray) -> tuple[float, ...]:
    """All sign changes and exact zeros of h on the grid, refined with Brent's method."""
    roots: list[float] = [float(x) for x, v in zip(grid, h, strict=True) if v == 0.0]
    xtol = 1e-12 * float(grid[-1])
    for i in np.nonzero((np.signbit(h[:-1]) != np.signbit(h[1:])) & (h[:-1] != 0.0) & (h[1:] != 0.0))[0]:  # no product: it could overflow
        roots.append(float(brent_root(fun, grid[i], grid[i + 1], xtol=xtol)))
    return tuple(sorted(set(roots)))


def _single_point_verdict(flow_function: FlowFunction, ff: float) -> str:
    if len(flow_function.sigma_1) != 1:
        return ""
    s, f = flow_function.sigma_1[0], flow_function.f_c[0]
    line = s / ff
    verdict = "an arch is stable at that consolidation" if f >= line else "no cohesive arch forms at that consolidation"
    relation = ">=" if f >= line else "<"
    return (
        f"; at the one point f_c = {f:g} Pa {relation} sigma_1/ff = {line:g} Pa ({verdict}), but the critical point "
        "cannot be located from one point"
    )


def critical_outlet_width(f_crit: float, arch_factor: float, rho_b: float, g: float = G_STANDARD) -> float:
    """Jenike's minimum outlet to prevent cohesive arching, B_min = H(alpha) f_crit/(rho_b g).

    Jenike (1964); silocheck docs/theory/flow_design.md#critical-outlet.

    Parameters
    ----------
    f_crit : float
        Critical unconfined yield strength [Pa], > 0.
    arch_factor : float
        H(alpha) [-], > 0.
    rho_b : float
        Bulk density at the outlet [kg/m^3], > 0.
    g : float
        Gravitational acceleration [m/s^2], > 0.

    Returns
    -------
    float
        B_min [m]: outlet diameter of a cone, slot width of a wedge.

    >>> round(critical_outlet_width(830.0, 2.0 + 27.5 / 60.0, 1300.0), 2)  # Rhodes: 0.16 m
    0.16
    """
    positive("f_crit", f_crit, "Pa")
    positive("arch_factor", arch_factor, "-")
    positive("rho_b", rho_b, "kg/m^3")
    positive("g", g, "m/s^2")
    return arch_factor * f_crit / (rho_b * g)


def outlet_for_consolidation_stress(sigma_1: float, ff: float, arch_factor: float, rho_b: float, g: float = G_STANDARD) -> float:
    """The outlet width whose own consolidation stress is sigma_1: B = H sigma_1/(ff rho_b g).

    Jenike (1964): at the outlet of a mass-flow hopper the major consolidation stress is
    sigma_1 = ff sigma_1' with the arch stress sigma_1' = rho_b g B/H, so sigma_1 = ff rho_b g B/H.
    Used to say which outlets a flow function's measured sigma_1 range covers.

    Parameters
    ----------
    sigma_1 : float
        Major consolidation stress [Pa], > 0.
    ff : float
        Flow factor [-], > 0.
    arch_factor : float
        H(alpha) [-], > 0.
    rho_b : float
        Bulk density [kg/m^3], > 0.
    g : float
        Gravitational acceleration [m/s^2], > 0.

    Returns
    -------
    float
        B [m].

    >>> round(outlet_for_consolidation_stress(1300.0, 1.8, 2.0 + 27.5 / 60.0, 1300.0), 4)
    0.1392
    """
    positive("sigma_1", sigma_1, "Pa")
    positive("ff", ff, "-")
    positive("arch_factor", arch_factor, "-")
    positive("rho_b", rho_b, "kg/m^3")
    positive("g", g, "m/s^2")
    return arch_factor * sigma_1 / (ff * rho_b * g)


@dataclass(frozen=True)
class OutletSizing(Outcome):
    """The arching check: the critical point and the minimum outlet.

    Attributes: ``arching``, ``status``, ``reason`` and ``warnings`` (as the critical point, with the arch
    factor's warnings and bounds on the outlet added to the reason); ``B_min`` [m] (None unless
    arching-limited); ``point`` (:class:`CriticalPoint`); ``arch_factor`` (:class:`ArchFactor`);
    ``rho_b`` [kg/m^3]; ``g`` [m/s^2]; ``label`` (the flow function's label); for
    ``below_test_data`` only: ``B_bound`` [m] (B_min lies below it: the outlet whose own
    consolidation stress is the first test point) and ``B_min_extrapolated`` [m] (from the
    extrapolated crossing; flagged, not a design value).
    """

    arching: str
    B_min: float | None
    point: CriticalPoint
    arch_factor: ArchFactor
    rho_b: float
    g: float
    label: str = ""
    B_bound: float | None = None
    B_min_extrapolated: float | None = None


def size_outlet_for_arching(
    flow_function: FlowFunction,
    ff: float,
    arch_factor: ArchFactor | float,
    rho_b: float,
    g: float = G_STANDARD,
    *,
    sigma_1_range: tuple[float, float] | None = None,
) -> OutletSizing:
    """Critical point and minimum outlet B_min of Jenike's arching criterion in one result.

    Jenike (1964); silocheck docs/theory/flow_design.md#critical-outlet.

    Parameters
    ----------
    flow_function : FlowFunction
        The (instantaneous or time) flow function.
    ff : float
        Flow factor [-] (radial field or override; see the module docstring).
    arch_factor : ArchFactor or float
        H(alpha) from :func:`arch_factor`, or a number [-] given directly.
    rho_b : float
        Bulk density at the outlet [kg/m^3], > 0.
    g : float
        Gravitational acceleration [m/s^2], > 0.
    sigma_1_range : (float, float), optional
        Search range [Pa]; see :func:`critical_arching_point`.

    Returns
    -------
    OutletSizing
        B_min [m] when arching-limited. For no cohesive arching the reason states the outlet
        widths the data show free of arching, H sigma_1/(ff rho_b g) over the search range;
        when the solid arches at the top of the range, the width B_min must exceed,
        H sigma_1_high/(ff rho_b g).

    >>> pts = [(1300.0, 780.0), (1600.0, 850.0), (2000.0, 910.0), (2400.0, 970.0)]
    >>> res = size_outlet_for_arching(FlowFunction.from_points(pts), 1.8, arch_factor(27.5), 1300.0)
    >>> round(res.B_min, 4)  # Rhodes: 0.16 m (graphical); linear interpolation 0.1584 m
    0.1584
    """
    h = _as_arch_factor(arch_factor)
    positive("rho_b", rho_b, "kg/m^3")
    positive("g", g, "m/s^2")
    point = critical_arching_point(flow_function, ff, sigma_1_range=sigma_1_range)
    warnings = point.warnings + h.warnings
    reason = point.reason
    b_min = bound = extrapolated = None
    if point.arching == "arching_limited":
        b_min = critical_outlet_width(point.f_crit, h.value, rho_b, g)
    elif point.arching == "below_test_data":
        bound = outlet_for_consolidation_stress(point.search_range[0], point.ff, h.value, rho_b, g)
        extrapolated = critical_outlet_width(point.f_crit_extrapolated, h.value, rho_b, g)
        reason += (
            f"; B_min is below B = {bound:.4g} m (the outlet consolidated to the first test point) and cannot be determined "
            f"from these data; the extrapolated flow function gives {extrapolated:.4g} m [extrapolated]"
        )
    elif point.arching in _GOVERNING_RANK:
        low, high = (outlet_for_consolidation_stress(s, point.ff, h.value, rho_b, g) for s in point.search_range)
        if point.arching == "no_cohesive_arching":
            reason += f"; outlets from B = {low:.4g} m to {high:.4g} m (consolidation within the search range) do not arch"
        else:
            reason += f"; B_min, if it exists, exceeds {high:.4g} m (the outlet consolidated to the top of the search range)"
    return OutletSizing(
        point.arching,
        b_min,
        point,
        h,
        float(rho_b),
        float(g),
        flow_function.label,
        bound,
        extrapolated,
        status=point.status,
        reason=reason,
        warnings=warnings,
    )


@dataclass(frozen=True)
class StorageTimeSizing(Outcome):
    """Outlet sizing for several storage times (time flow functions).

    Attributes: ``arching`` and ``status`` (of the governing result, or "not_applicable" when
    none could be sized); ``reason``; ``governing`` (the storage-time label that governs, or None);
    ``B_min`` [m] (the governing number, None unless arching-limited); ``results``
    ({label: :class:`OutletSizing`}); ``warnings``.
    """

    arching: str
    governing: str | None
    B_min: float | None
    results: dict[str, OutletSizing]


#: Which outcome governs across storage times: higher rank governs; among arching-limited
#: results the largest B_min governs, among results below the test data the largest
#: extrapolated B_min, and then the strongest flow function (the largest f_c at a common sigma_1).
_GOVERNING_RANK = {"always_arches": 3, "arches_at_range_top": 3, "arching_limited": 2, "below_test_data": 1.5, "no_cohesive_arching": 1}


def size_outlet_for_storage_times(
    flow_functions: Mapping[str, FlowFunction],
    ff: float,
    arch_factor: ArchFactor | float,
    rho_b: float,
    g: float = G_STANDARD,
) -> StorageTimeSizing:
    """Minimum outlet for each storage time, and the storage time that governs.

    Jenike (1964), time flow functions; silocheck docs/theory/flow_design.md#critical-outlet.

    Each time flow function is sized on its own with :func:`size_outlet_for_arching` and the
    same ff and H (ff comes from the flowing-solid properties). The governing storage time is
    one that always arches within its data (the worst case), else the largest B_min, else (every
    one below its test data) the largest extrapolated B_min; ties go to the strongest flow
    function, the one with the largest f_c at the lowest first test point. Flow
    functions that are not applicable (missing data) are left out with a warning: the
    governing result then covers only the others.

    Parameters
    ----------
    flow_functions : mapping of str to FlowFunction
        {storage-time label: flow function}, e.g. {"0 h": ..., "24 h": ...}.
    ff, arch_factor, rho_b, g
        As for :func:`size_outlet_for_arching`.

    Returns
    -------
    StorageTimeSizing
    """
    if not flow_functions:
        raise DomainError("flow_functions is empty: give at least one {storage_time_label: FlowFunction}")
    results = {label: size_outlet_for_arching(fun, ff, arch_factor, rho_b, g) for label, fun in flow_functions.items()}
    usable = {k: r for k, r in results.items() if r.arching in _GOVERNING_RANK}
    skipped = [k for k in results if k not in usable]
    warnings: tuple[str, ...] = ()
    if skipped:
        warnings += (
            "storage time(s) " + ", ".join(repr(k) for k in skipped) + " not sized (no usable flow function); "
            "the governing result does not cover them",
        )
    if not usable:
        return StorageTimeSizing(
            "not_applicable", None, None, results, status="not_applicable", reason="no storage time has a usable flow function", warnings=warnings
        )
    # the strongest flow function breaks ties (e.g. every one below its data): f_c at the lowest first test point
    reference = min(flow_functions[k].sigma_1_range[0] for k in usable)

    def strength(k: str) -> float:
        return float(flow_functions[k]._values(np.array([reference]))[0])

    governing = max(
        usable, key=lambda k: (_GOVERNING_RANK[usable[k].arching], usable[k].B_min or usable[k].B_min_extrapolated or 0.0, strength(k))
    )
    gov = usable[governing]
    if gov.arching == "arching_limited":
        above = [k for k, r in usable.items() if r.arching == "below_test_data" and r.B_bound > gov.B_min]
        if above:
            warnings += (
                "storage time(s) " + ", ".join(repr(k) for k in above) + " lie below their test data, with a bound on B_min above "
                f"the governing {gov.B_min:.4g} m: their B_min is not determined and could exceed it",
            )
    reason = f"storage time {governing!r} governs" + (f": {gov.reason}" if gov.reason else "")
    return StorageTimeSizing(gov.arching, governing, gov.B_min, results, status=gov.status, reason=reason, warnings=warnings)


# ----------------------------------------------------------------------------------------------
# Mass-flow design margin
# ----------------------------------------------------------------------------------------------

#: Default margin [deg] between the design half-angle and the mass-flow limit (silocheck docs/theory/flow_design.md#design-margin).
MASS_FLOW_MARGIN_DEFAULT = 3.0

#: Rounding allowance [deg] when comparing the available margin with the required one.
_ANGLE_TOL = 1e-9


@dataclass(frozen=True)
class MassFlowDecision:
    """Mass flow or core flow for a design half-angle.

    Attributes: ``regime`` ("mass" | "core"); ``alpha_design`` and ``alpha_limit`` [deg];
    ``margin_required`` [deg]; ``margin`` = alpha_limit - alpha_design [deg] (negative beyond
    the limit); ``reason``; ``warnings``.
    """

    regime: str
    alpha_design: float
    alpha_limit: float
    margin_required: float
    margin: float
    reason: str
    warnings: tuple[str, ...] = ()


def mass_flow_regime(alpha_design: float, alpha_limit: float, margin: float = MASS_FLOW_MARGIN_DEFAULT) -> MassFlowDecision:
    """Design decision: mass flow only if the half-angle is at least ``margin`` below the limit.

    Jenike (1964) (his charts show an uncertain band between mass flow and funnel flow); margin
    rule: silocheck docs/theory/flow_design.md#design-margin.

    Rule: regime = "mass" when alpha_design <= alpha_limit - margin (to 1e-9 deg, so that
    rounding of the subtraction does not decide), otherwise "core". A design
    inside the band (alpha_limit - margin, alpha_limit] is classed "core" (the band is treated
    as funnel flow, the conservative side for flow and for the flow-factor method, which needs
    mass flow), with a warning that it lies in the uncertain band. alpha_limit <= 0 means mass
    flow is impossible with that wall.

    Parameters
    ----------
    alpha_design : float
        Design hopper half-angle from the vertical [deg], 0 < alpha_design < 90.
    alpha_limit : float
        Mass-flow limit [deg], < 90 (radial-field alpha_c, or the closed-form theta_c as a
        sanity band); may be <= 0.
    margin : float
        Required margin [deg], 0 <= margin < 90 (default 3).

    Returns
    -------
    MassFlowDecision

    >>> mass_flow_regime(30.0, 36.427).regime  # TRANS-mass-flow-closed-form, delta 45, phi_w 12
    'mass'
    >>> mass_flow_regime(35.0, 36.427).regime  # inside the 3 deg band
    'core'
    """
    angle_open("alpha_design", alpha_design)
    if not (math.isfinite(alpha_limit) and alpha_limit < 90.0):
        raise DomainError(f"alpha_limit = {alpha_limit:g} deg is out of range: it must be finite and below 90 deg")
    if not (math.isfinite(margin) and 0.0 <= margin < 90.0):
        raise DomainError(f"margin = {margin:g} deg is out of range: it must lie in [0, 90) deg")
    available = alpha_limit - alpha_design
    warnings: tuple[str, ...] = ()
    if alpha_limit <= 0.0:
        regime = "core"
        reason = f"mass-flow limit {alpha_limit:g} deg <= 0: mass flow is impossible with this wall"
    elif available >= margin - _ANGLE_TOL:
        regime = "mass"
        reason = (
            f"alpha = {alpha_design:g} deg is {available:.3g} deg below the mass-flow limit {alpha_limit:g} deg (margin {margin:g} deg)"
        )
    elif available >= 0.0:
        regime = "core"
        reason = (
            f"alpha = {alpha_design:g} deg is only {available:.3g} deg below the mass-flow limit {alpha_limit:g} deg, "
            f"less than the margin {margin:g} deg: treated as core flow"
        )
        warnings += ("the design lies in the uncertain band between mass flow and funnel flow",)
    else:
        regime = "core"
        reason = f"alpha = {alpha_design:g} deg exceeds the mass-flow limit {alpha_limit:g} deg by {-available:.3g} deg"
    return MassFlowDecision(regime, float(alpha_design), float(alpha_limit), float(margin), float(available), reason, warnings)
