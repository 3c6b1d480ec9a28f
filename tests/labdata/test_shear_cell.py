"""Shear-cell equations: the steady-state circle against Jenike's closed forms, and the limits.

Sources: Nedderman (1992), section 6.5, Eq. (6.5.8), and section 6.6, Eqs. (6.6.5)-(6.6.8);
Jenike (1964); Schulze (2008); the root choice and the rounding rule:
docs/theory/lab_data.md#steady-state-circle; cases TRANS-shear-cell-circle and
PHYS-shear-cell-limits in tests/data/cases.json.

Synthetic loci are built from known (c, phi, E), so the exact answers follow from the
formulas; they are matched to 1e-6 relative (the equations are evaluated in double precision,
and 1e-6 leaves room only for the least-squares and root-finding round-off, not for a wrong
formula).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from silocheck.errors import DomainError
from silocheck.theory import shear_cell as sc
from tests.cases import case

CIRCLE = case("TRANS-shear-cell-circle")
LIMITS = case("PHYS-shear-cell-limits")
REL = 1e-6  # synthetic data: exact up to double-precision round-off


def _tan(phi: float) -> float:
    return math.tan(math.radians(phi))


def _on_locus(sigma_E: float, c: float, phi: float) -> float:
    return c + sigma_E * _tan(phi)


def test_case_circle_quadratic_gives_the_printed_values():
    i, e = CIRCLE["inputs"], CIRCLE["expected"]
    # the case's tolerance (1e-4 relative) matches the 5-6 digits printed in its expected values
    rel = CIRCLE["tolerance"]["value"]
    sigma_E, tau_E, phi = i["sigma_E_kPa"] * 1e3, i["tau_E_kPa"] * 1e3, i["phi_lin_deg"]
    c = tau_E - sigma_E * _tan(phi)  # E on the fitted locus, as the case says
    assert c == pytest.approx(e["c_kPa"] * 1e3, rel=rel)
    circle = sc.steady_state_circle(sigma_E, tau_E, c, phi)
    assert sc.major_principal_stress(circle) == pytest.approx(e["sigma_1_kPa"] * 1e3, rel=rel)
    assert sc.minor_principal_stress(circle) == pytest.approx(e["sigma_3_kPa"] * 1e3, rel=rel)
    assert sc.effective_friction_angle(circle) == pytest.approx(e["delta_deg"], rel=rel)
    f_c = sc.unconfined_yield_strength(c, phi)
    assert f_c == pytest.approx(e["f_c_kPa"] * 1e3, rel=rel)
    assert sc.flowability(sc.major_principal_stress(circle), f_c) == pytest.approx(e["ff_c"], rel=rel)


def test_case_circle_closed_forms_give_the_printed_values():
    i, e = CIRCLE["inputs"], CIRCLE["expected"]
    rel = CIRCLE["tolerance"]["value"]  # printed digits, as above
    args = (i["sigma_E_kPa"] * 1e3, i["tau_E_kPa"] * 1e3, i["phi_lin_deg"])
    assert sc.jenike_major_consolidation_stress(*args) == pytest.approx(e["sigma_1_kPa"] * 1e3, rel=rel)
    assert sc.jenike_minor_consolidation_stress(*args) == pytest.approx(e["sigma_3_kPa"] * 1e3, rel=rel)
    assert sc.jenike_effective_friction_angle(*args) == pytest.approx(e["delta_deg"], rel=rel)


@pytest.mark.parametrize("phi", [10.0, 25.0, 30.0, 35.0, 47.3, 60.0])
@pytest.mark.parametrize("c", [0.0, 1.0, 500.0, 613.2487, 2000.0, 7000.0])
@pytest.mark.parametrize("sigma_E", [300.0, 5000.0, 123456.0])
def test_quadratic_equals_the_closed_forms_when_E_is_on_the_locus(sigma_E, c, phi):
    # computing tau_E from the locus leaves a tiny negative discriminant in many of these
    # cases: the rounding rule must absorb it (no exception) and give the double root
    tau_E = _on_locus(sigma_E, c, phi)
    circle = sc.steady_state_circle(sigma_E, tau_E, c, phi)
    assert sc.major_principal_stress(circle) == pytest.approx(sc.jenike_major_consolidation_stress(sigma_E, tau_E, phi), rel=REL)
    assert sc.minor_principal_stress(circle) == pytest.approx(
        sc.jenike_minor_consolidation_stress(sigma_E, tau_E, phi), rel=REL, abs=1e-9 * sigma_E
    )
    if sc.minor_principal_stress(circle) >= 0.0:
        assert sc.effective_friction_angle(circle) == pytest.approx(sc.jenike_effective_friction_angle(sigma_E, tau_E, phi), rel=REL)
    # E on the locus: the circle touches it at E
    assert sc.tangent_point_stress(circle, phi) == pytest.approx(sigma_E, rel=1e-6)


def _both_roots(sigma_E, tau_E, c, phi):
    r = math.radians(phi)
    a = math.cos(r) ** 2
    b = -2.0 * (sigma_E + c * math.sin(r) * math.cos(r))
    k = sigma_E**2 + tau_E**2 - (c * math.cos(r)) ** 2
    d = math.sqrt(b * b - 4 * a * k)
    return [(-b + s * d) / (2 * a) for s in (-1.0, 1.0)]


@pytest.mark.parametrize("phi", LIMITS["inputs"]["phi_lin_deg"])
@pytest.mark.parametrize("c_kpa", [0.5, 2.0])
def test_E_below_the_locus_keeps_the_smaller_root_with_tangent_point_below_E(phi, c_kpa):
    sigma_E, c = LIMITS["inputs"]["sigma_E_kPa"] * 1e3, c_kpa * 1e3
    tau_E = _on_locus(sigma_E, c, phi) - 100.0  # 0.1 kPa below the locus
    circle = sc.steady_state_circle(sigma_E, tau_E, c, phi)
    s = math.sin(math.radians(phi))
    # the circle passes through E and touches the locus (both defining equations hold)
    assert (sigma_E - circle.p) ** 2 + tau_E**2 == pytest.approx(circle.R**2, rel=1e-12)
    assert circle.R == pytest.approx(c * math.cos(math.radians(phi)) + circle.p * s, rel=1e-12)
    assert sc.tangent_point_stress(circle, phi) <= sigma_E
    small, large = _both_roots(sigma_E, tau_E, c, phi)
    assert circle.p == pytest.approx(small, rel=1e-9)
    # the other root is the wrong one: its tangent point lies beyond E, where the locus has ended
    r_large = c * math.cos(math.radians(phi)) + large * s
    assert large - r_large * s > sigma_E


@pytest.mark.parametrize("phi", LIMITS["inputs"]["phi_lin_deg"])
@pytest.mark.parametrize("below", [0.0, 100.0, 1000.0])
def test_cohesionless_locus_gives_no_strength_and_delta_equal_to_phi(phi, below):
    tol = LIMITS["tolerance"]["value"]  # identities: exact up to round-off
    sigma_E = LIMITS["inputs"]["sigma_E_kPa"] * 1e3
    circle = sc.steady_state_circle(sigma_E, _on_locus(sigma_E, 0.0, phi) - below, 0.0, phi)
    assert sc.unconfined_yield_strength(0.0, phi) == 0.0
    assert sc.effective_friction_angle(circle) == pytest.approx(phi, abs=tol)


@pytest.mark.parametrize("phi", LIMITS["inputs"]["phi_lin_deg"])
@pytest.mark.parametrize("c_kpa", [c for c in LIMITS["inputs"]["c_kPa"] if c > 0.0])
@pytest.mark.parametrize("below", [0.0, 100.0])
def test_cohesion_raises_delta_above_phi(phi, c_kpa, below):
    sigma_E = LIMITS["inputs"]["sigma_E_kPa"] * 1e3
    c = c_kpa * 1e3
    circle = sc.steady_state_circle(sigma_E, _on_locus(sigma_E, c, phi) - below, c, phi)
    assert sc.effective_friction_angle(circle) > phi + LIMITS["tolerance"]["value"]
    assert sc.unconfined_yield_strength(c, phi) > 0.0


@pytest.mark.parametrize("phi", LIMITS["inputs"]["phi_lin_deg"])
@pytest.mark.parametrize("c_kpa", LIMITS["inputs"]["c_kPa"])
def test_E_above_the_locus_raises_with_the_excess(phi, c_kpa):
    sigma_E, c = LIMITS["inputs"]["sigma_E_kPa"] * 1e3, c_kpa * 1e3
    with pytest.raises(sc.PreshearAboveLocus, match=r"tau_E = .* lies 100 Pa above the yield locus") as info:
        sc.steady_state_circle(sigma_E, _on_locus(sigma_E, c, phi) + 100.0, c, phi)
    assert info.value.excess == pytest.approx(100.0, abs=1e-9)
    assert isinstance(info.value, DomainError)
    assert sc.preshear_excess(sigma_E, _on_locus(sigma_E, c, phi) + 100.0, c, phi) == pytest.approx(100.0, abs=1e-9)


def test_unconfined_yield_strength_is_the_circle_through_the_origin_tangent_to_the_locus():
    c, phi = 800.0, 32.0
    f_c = sc.unconfined_yield_strength(c, phi)
    r = math.radians(phi)
    # centre f_c/2, radius f_c/2: the distance from the centre to the locus equals the radius
    assert (f_c / 2 * math.sin(r) + c * math.cos(r)) == pytest.approx(f_c / 2, rel=1e-12)
    assert f_c == pytest.approx(2 * c * math.cos(r) / (1 - math.sin(r)), rel=1e-12)


def test_linear_fit_recovers_a_known_locus():
    c, phi = 640.0, 33.0
    sigma = np.array([800.0, 1600.0, 2400.0, 3200.0])
    fit = sc.linear_yield_locus_fit(sigma, c + sigma * _tan(phi))
    assert fit.c == pytest.approx(c, rel=REL)
    assert fit.phi == pytest.approx(phi, rel=REL)
    assert fit.rms == pytest.approx(0.0, abs=1e-9)
    assert fit.r2 == pytest.approx(1.0, abs=1e-12)


def test_linear_fit_reports_the_scatter():
    sigma = [1000.0, 2000.0, 3000.0]
    fit = sc.linear_yield_locus_fit(sigma, [1000.0, 1600.0, 2000.0])
    # least squares by hand: slope 0.5, intercept 533.33, residuals -33.33, 66.67, -33.33
    assert fit.c == pytest.approx(1600.0 / 3.0, rel=1e-12)
    assert _tan(fit.phi) == pytest.approx(0.5, rel=1e-12)
    assert fit.rms == pytest.approx(math.sqrt((2 * (100 / 3) ** 2 + (200 / 3) ** 2) / 3), rel=1e-12)


def test_fit_through_origin_is_least_squares_with_c_zero():
    sigma, tau = [1000.0, 2000.0, 3000.0], [480.0, 1010.0, 1490.0]
    fit = sc.linear_yield_locus_fit_through_origin(sigma, tau)
    assert fit.c == 0.0
    assert _tan(fit.phi) == pytest.approx(sum(s * t for s, t in zip(sigma, tau)) / sum(s * s for s in sigma), rel=1e-12)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: sc.linear_yield_locus_fit([1000.0], [500.0]), "at least 2 points"),
        (lambda: sc.linear_yield_locus_fit([1000.0, 1000.0], [500.0, 600.0]), "sigma = 1000 Pa at every point"),
        (lambda: sc.unconfined_yield_strength(-1.0, 30.0), "c = -1 Pa"),
        (lambda: sc.unconfined_yield_strength(100.0, 90.0), "phi = 90 deg"),
        (lambda: sc.steady_state_circle(0.0, 100.0, 0.0, 30.0), "sigma_E = 0 Pa"),
        (lambda: sc.steady_state_circle(1000.0, -5.0, 0.0, 30.0), "tau_E = -5 Pa"),
        (lambda: sc.steady_state_circle(1000.0, 600.0, -5.0, 30.0), "c = -5 Pa"),
        (lambda: sc.effective_friction_angle(sc.MohrCircle(1000.0, 2000.0)), "R = 2000 Pa exceeds p = 1000 Pa"),
        (lambda: sc.flowability_class(0.0), "ff_c = 0"),
        (lambda: sc.flowability_class(float("nan")), "ff_c = nan"),
        (lambda: sc.warren_spring_shear_stress(0.0, 500.0, 1000.0, 2.5), "n = 2.5"),
        (lambda: sc.warren_spring_shear_stress(-2000.0, 500.0, 1000.0, 1.5), "sigma = -2000 Pa"),
        (lambda: sc.wall_secant_friction_angle(0.0, 100.0, 20.0), "sigma_w = 0 Pa"),
        (lambda: sc.compressibility_fit([1000.0, 2000.0], [700.0, -1.0]), "rho_b = -1 kg/m^3"),
        (lambda: sc.warren_spring_fit([1000.0, 2000.0], [500.0, 700.0]), "at least 3 points"),
    ],
)
def test_out_of_domain_raises_naming_the_argument_and_value(call, name):
    with pytest.raises(DomainError, match=re.escape(name)):
        call()


@pytest.mark.parametrize(
    "ff_c, label",
    [
        (0.5, "not flowing"),
        (1.0, "very cohesive"),
        (1.99, "very cohesive"),
        (2.0, "cohesive"),
        (3.9, "cohesive"),
        (4.0, "easy flowing"),
        (9.99, "easy flowing"),
        (10.0, "free flowing"),
        (math.inf, "free flowing"),
    ],
)
def test_jenike_flowability_classes(ff_c, label):
    assert sc.flowability_class(ff_c) == label


def test_flowability_of_a_cohesionless_solid_is_infinite():
    assert sc.flowability(5000.0, 0.0) == math.inf


def test_warren_spring_with_n_1_is_the_linear_locus():
    c, phi = 700.0, 31.0
    T = c / _tan(phi)
    assert sc.warren_spring_shear_stress(2500.0, c, T, 1.0) == pytest.approx(c + 2500.0 * _tan(phi), rel=1e-12)
    assert sc.warren_spring_slope_angle(2500.0, c, T, 1.0) == pytest.approx(phi, rel=1e-12)
    assert sc.warren_spring_unconfined_yield_strength(c, T, 1.0) == pytest.approx(sc.unconfined_yield_strength(c, phi), rel=REL)


@pytest.mark.parametrize("n", [1.0, 1.3, 1.7, 2.0])
def test_warren_spring_fit_recovers_a_known_curve(n):
    C, T = 450.0, 900.0
    sigma = [400.0, 900.0, 1600.0, 2500.0, 3600.0]
    fit = sc.warren_spring_fit(sigma, [sc.warren_spring_shear_stress(s, C, T, n) for s in sigma])
    assert (fit.C, fit.T, fit.n) == pytest.approx((C, T, n), rel=REL)


def test_warren_spring_slope_is_the_derivative():
    C, T, n, s, h = 450.0, 900.0, 1.6, 2000.0, 1e-3
    numeric = (sc.warren_spring_shear_stress(s + h, C, T, n) - sc.warren_spring_shear_stress(s - h, C, T, n)) / (2 * h)
    assert _tan(sc.warren_spring_slope_angle(s, C, T, n)) == pytest.approx(numeric, rel=1e-7)


@pytest.mark.parametrize("n", [1.2, 1.6, 2.0])
def test_warren_spring_f_c_circle_touches_the_curve_and_passes_through_the_origin(n):
    C, T = 450.0, 900.0
    f_c = sc.warren_spring_unconfined_yield_strength(C, T, n)
    R = f_c / 2.0
    xs = np.linspace(-T, 20 * T, 200001)
    dist = np.sqrt((xs - R) ** 2 + (C * ((xs + T) / T) ** (1 / n)) ** 2)
    # the circle (centre R, radius R) touches the curve: its least distance from the centre is R
    assert dist.min() == pytest.approx(R, rel=1e-6)
    # a curved locus lies below the tangent at sigma = 0, so f_c is below that line's f_c
    assert f_c < sc.unconfined_yield_strength(C, sc.warren_spring_slope_angle(0.0, C, T, n))


def test_curved_locus_cohesion_makes_E_lie_on_the_line():
    slope = 12.0
    c_e = sc.curved_locus_effective_cohesion(3000.0, 1100.0, slope)
    assert c_e + 3000.0 * _tan(slope) == pytest.approx(1100.0, rel=1e-12)


@pytest.mark.parametrize("c_w, phi_w", [(150.0, 18.0), (40.0, 25.0)])
def test_wall_secant_angle_rises_as_sigma_w_falls_with_adhesion(c_w, phi_w):
    sigma_w = [8000.0, 4000.0, 2000.0, 1000.0, 500.0]
    angles = [sc.wall_secant_friction_angle(s, c_w, phi_w) for s in sigma_w]
    assert all(b > a for a, b in zip(angles, angles[1:], strict=False))
    assert all(a > phi_w for a in angles)
    assert sc.wall_secant_friction_angle(1000.0, 0.0, phi_w) == pytest.approx(phi_w, rel=1e-12)


def test_wall_fit_recovers_a_known_wall_locus():
    sigma = [1000.0, 2000.0, 4000.0]
    fit = sc.wall_yield_locus_fit(sigma, [120.0 + s * _tan(19.0) for s in sigma])
    assert (fit.c, fit.phi) == pytest.approx((120.0, 19.0), rel=REL)


def test_compressibility_fit_recovers_a_known_law():
    rho_1, beta = 720.0, 0.06
    sigma = [500.0, 1000.0, 4000.0, 16000.0]
    fit = sc.compressibility_fit(sigma, [rho_1 * (s / 1000.0) ** beta for s in sigma])
    assert (fit.y_1, fit.beta) == pytest.approx((rho_1, beta), rel=REL)
    assert sc.bulk_density_at(16000.0, fit.y_1, fit.beta) == pytest.approx(rho_1 * 16.0**beta, rel=REL)
