"""Physics of Walters' switch stress, Enstad's hopper method, Reimbert's pressures and heaped tops.

Nedderman (1992), section 5.9 (switch, (5.9.3)-(5.9.8)) and section 5.7 (inclined top surfaces);
Enstad (1975) as given by Schulze / Leung et al. (2019); Reimbert & Reimbert (1976) in the
ACI 313 commentary form; EN 1991-4:2006 clause 5.3.1.1 (modified Reimbert) for the identity.
Cases TRANS-Enstad-cone and PHYS-EN-squat-equals-Reimbert from tests/data/cases.json.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from silocheck.errors import DomainError, MethodFailed, NotApplicable
from silocheck.theory.enstad import (
    enstad_beta,
    enstad_flow_factor,
    enstad_mean_stress,
    enstad_outlet_major_stress,
    enstad_radial_stress_ratio,
    enstad_wall_normal_stress_factor,
    enstad_x,
    enstad_y,
)
from silocheck.theory.hoppers import walker_hopper_parameters
from silocheck.theory.janssen import janssen_vertical_stress
from silocheck.theory.reimbert import (
    reimbert_characteristic_abscissa,
    reimbert_vertical_pressure,
    reimbert_wall_pressure,
    reimbert_wall_shear,
)
from silocheck.theory.surface import (
    equivalent_surface_height,
    heap_equivalent_surcharge,
    heap_height,
    heap_volume,
    janssen_heaped_vertical_stress,
)
from silocheck.theory.switch import (
    switch_coefficients,
    switch_decay_length,
    switch_envelope,
    switch_peak_wall_stress,
    switch_stress_ratio,
    switch_wall_stress_profile,
)
from silocheck.theory.walker import walker_distribution_factor, walker_wall_stress_ratio
from tests.cases import case

GAMMA = 8000.0

# --- Walters' switch stress ------------------------------------------------------------------


@pytest.mark.parametrize(("phi", "phi_w"), [(30.0, 10.0), (30.0, 20.0), (40.0, 25.0)])
def test_walker_switch_ratio(phi, phi_w):
    # Walker variant [derived]: K_wP D_P/(K_wA D_A).
    expected = (walker_wall_stress_ratio(phi, phi_w, 1) * walker_distribution_factor(phi, phi_w, 1)) / (
        walker_wall_stress_ratio(phi, phi_w, -1) * walker_distribution_factor(phi, phi_w, -1)
    )
    assert switch_stress_ratio(phi, phi_w, "walker") == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("phi", [25.0, 30.0, 45.0])
def test_walker_switch_ratio_smooth_limit_is_janssen(phi):
    # phi_w -> 0: K_w -> K_A, K_P and D -> 1, so the Walker jump -> K_P/K_A = ((1 + s)/(1 - s))^2.
    s = math.sin(math.radians(phi))
    assert switch_stress_ratio(phi, 1e-7, "walker") == pytest.approx(((1 + s) / (1 - s)) ** 2, rel=1e-7)
    assert switch_stress_ratio(phi) == pytest.approx(((1 + s) / (1 - s)) ** 2, rel=1e-14)


@pytest.mark.parametrize("method", ["janssen", "walker"])
@pytest.mark.parametrize("z_s", [0.5, 4.0, 25.0])
def test_switch_profile_jump_continuity_and_decay(method, z_s):
    d, mu_w = 4.0, 0.45
    k_a, k_p = switch_coefficients(30.0, 20.0, method)
    eps = 1e-9
    below, above = switch_wall_stress_profile([z_s, z_s - eps], z_s, GAMMA, d, mu_w, k_a, k_p)
    # sigma_bar continuous across the plane; the wall stress jumps by k_P/k_A (rel 1e-8: eps step)
    assert below / k_p == pytest.approx(above / k_a, rel=1e-8)
    assert below / above == pytest.approx(switch_stress_ratio(30.0, 20.0, method), rel=1e-8)
    # one decay length below, the excess over the passive asymptote has fallen by 1/e (5.9.6)
    length = switch_decay_length(d, mu_w, k_p)
    asym = GAMMA * d / (4 * mu_w * k_p)
    q_s = float(janssen_vertical_stress(z_s, GAMMA, d, mu_w, k_a))
    at_l = switch_wall_stress_profile(z_s + length, z_s, GAMMA, d, mu_w, k_a, k_p) / k_p
    assert (at_l - asym) / (q_s - asym) == pytest.approx(math.exp(-1.0), rel=1e-10)
    # far below, the wall stress returns to the Janssen asymptote gamma D/(4 mu_w) (5.9.4)
    far = switch_wall_stress_profile(z_s + 40 * length, z_s, GAMMA, d, mu_w, k_a, k_p)
    assert far == pytest.approx(GAMMA * d / (4 * mu_w), rel=1e-12)


def test_switch_at_great_depth():
    # (5.9.5): Q_s -> gamma D/(4 mu_w K_A), so the peak is (K_P/K_A) gamma D/(4 mu_w).
    k_a, k_p = switch_coefficients(30.0)
    peak = switch_peak_wall_stress(1e4, GAMMA, 3.0, 0.5, k_a, k_p)
    assert peak == pytest.approx(9.0 * GAMMA * 3.0 / (4 * 0.5), rel=1e-12)


@pytest.mark.parametrize("method", ["janssen", "walker"])
def test_switch_envelope(method):
    d, mu_w, q0 = 3.0, 0.4, 2.0e3
    k_a, k_p = switch_coefficients(35.0, 15.0, method)
    z = np.linspace(0.0, 30.0, 241)
    env = switch_envelope(z, GAMMA, d, mu_w, k_a, k_p, q0)
    # closed form: the maximum over switch depths is attained with the plane at z itself
    np.testing.assert_allclose(env, k_p * janssen_vertical_stress(z, GAMMA, d, mu_w, k_a, q0), rtol=1e-12)
    # brute force over individual switch positions never exceeds the envelope, and reaches it
    loop = np.max([switch_wall_stress_profile(z, zs, GAMMA, d, mu_w, k_a, k_p, q0) for zs in z], axis=0)
    np.testing.assert_allclose(loop, env, rtol=1e-12)
    coarse = switch_envelope(z, GAMMA, d, mu_w, k_a, k_p, q0, switch_depths=[0.0, 10.0, 20.0])
    np.testing.assert_allclose(coarse, env, rtol=1e-12)  # z_s = z is always a candidate
    assert switch_envelope(7.0, GAMMA, d, mu_w, k_a, k_p, q0) == pytest.approx(np.interp(7.0, z, env), rel=1e-12)


def test_switch_domain():
    with pytest.raises(DomainError):
        switch_coefficients(30.0, 35.0, "walker")
    with pytest.raises(DomainError):
        switch_stress_ratio(30.0, method="rankine")
    with pytest.raises(DomainError):
        switch_wall_stress_profile([-1.0], 2.0, GAMMA, 3.0, 0.4, 0.3, 3.0)


# --- Enstad ------------------------------------------------------------------------------------

ENSTAD = case("TRANS-Enstad-cone")


@pytest.mark.parametrize("alpha", ENSTAD["inputs"]["alpha_deg"], ids=lambda a: f"TRANS-Enstad-cone-a{a:g}")
def test_enstad_cone_transcription(alpha):
    # Computed with silocheck's equations to 5-6 significant figures: rel 1e-4 (case tolerance).
    inp, exp = ENSTAD["inputs"], ENSTAD["expected"][f"alpha={alpha:g}"]
    delta, phi_w = inp["delta_deg"], inp["phi_w_deg"]
    assert enstad_beta(delta, phi_w) == pytest.approx(exp["beta_E_deg"], rel=1e-4)
    assert enstad_x(delta, phi_w, alpha) == pytest.approx(exp["X_E"], rel=1e-4)
    assert enstad_y(delta, phi_w, alpha) == pytest.approx(exp["Y_E"], rel=1e-4)
    assert enstad_radial_stress_ratio(delta, phi_w, alpha) == pytest.approx(exp["Y_over_X_minus_1"], rel=1e-4)
    assert enstad_flow_factor(delta, phi_w, alpha, 2.0 + alpha / 60.0) == pytest.approx(exp["ff_E"], rel=1e-4)


def test_enstad_ff_decreases_from_15_to_25_deg():
    ff = [enstad_flow_factor(45.0, 18.0, a, 2.0 + a / 60.0) for a in (15.0, 25.0)]
    assert ff[1] < ff[0]


def test_typographical_variants_would_fail_the_transcription_check():
    # The two circulating misprints (docs/theory/hoppers.md#misprints-in-circulation) change X_E or Y_E by far more than the
    # 1e-4 tolerance, so the check above discriminates them.
    delta, phi_w, alpha = 45.0, 18.0, 15.0
    s, b, t = math.sin(math.radians(delta)), math.radians(enstad_beta(delta, phi_w)), math.radians(alpha)
    x_variant = (2 * s / (1 - s)) * math.sin(2 * b + t) / (math.sin(t) + 1)
    y_variant_den = 1 - s * math.sin(b + t) ** 3
    y_variant = (2 * (1 - math.cos(b + t)) * math.sin(t) + math.sin(b) * math.sin(b + t) ** 2) / y_variant_den
    assert abs(x_variant / enstad_x(delta, phi_w, alpha) - 1) > 1e-2
    assert abs(y_variant / enstad_y(delta, phi_w, alpha) - 1) > 1e-2


def _balance_x(delta: float, phi_w: float, alpha: float, j: int) -> float:
    # Vertical balance of the arched slice: wall stress (1 + s cos 2 beta) sigma_E, arch stress
    # (1 - s) sigma_E, projected arch area ~ r^j: X = j ((1 + s cos 2b)(1 + mu_w cot T)/(1 - s) - 1).
    s = math.sin(math.radians(delta))
    mu_w, t = math.tan(math.radians(phi_w)), math.tan(math.radians(alpha))
    return j * (enstad_wall_normal_stress_factor(delta, phi_w) * (1 + mu_w / t) / (1 - s) - 1)


def _numerical_y(delta: float, phi_w: float, alpha: float, j: int) -> float:
    # Weight term from the slice geometry integrated numerically (r = 1): the region between the
    # hopper wall and the arch (centre on the axis, meeting the wall at beta + Theta to the
    # horizontal), Y = (dV/dr)/(j (1 - s) * projected-area factor).
    s = math.sin(math.radians(delta))
    b, t = math.radians(enstad_beta(delta, phi_w)), math.radians(alpha)
    rho, rc = math.sin(t), math.sin(t) / math.sin(b + t)
    zc = math.cos(t) - rc * math.cos(b + t)

    def height(x):
        return zc + math.sqrt(rc**2 - x**2) - x / math.tan(t)

    if j == 2:
        vol = quad(lambda x: 2 * math.pi * x * height(x), 0.0, rho, epsabs=0, epsrel=1e-13)[0]
        return 3 * vol / ((1 - s) * math.pi * rho**2)
    area = 2 * quad(height, 0.0, rho, epsabs=0, epsrel=1e-13)[0]
    return area / ((1 - s) * rho)


@pytest.mark.parametrize(("delta", "phi_w", "alpha"), [(45.0, 18.0, 15.0), (40.0, 0.0, 10.0), (55.0, 25.0, 30.0), (50.0, 10.0, 5.0)])
def test_enstad_forms_follow_from_the_arched_slice_balance(delta, phi_w, alpha):
    # The published cone X_E and Y_E are exactly this balance (rel 1e-10: quadrature to 1e-13);
    # the same balance for a plane slice gives the derived wedge form.
    assert enstad_x(delta, phi_w, alpha) == pytest.approx(_balance_x(delta, phi_w, alpha, 2), rel=1e-12)
    assert enstad_y(delta, phi_w, alpha) == pytest.approx(_numerical_y(delta, phi_w, alpha, 2), rel=1e-10)
    assert enstad_x(delta, phi_w, alpha, "wedge", "derived") == pytest.approx(_balance_x(delta, phi_w, alpha, 1), rel=1e-12)
    assert enstad_y(delta, phi_w, alpha, "wedge", "derived") == pytest.approx(_numerical_y(delta, phi_w, alpha, 1), rel=1e-10)


@pytest.mark.parametrize("delta", [35.0, 50.0])
def test_derived_plane_enstad_has_the_smooth_narrow_limit(delta):
    # Smooth narrow wedge: uniform stress, sigma_w = (1 + s) gamma r/(3 s - 1), as Walker's wedge
    # (and the plane radial field's q0 bound 1/(3 s - 1)). The literal plane form is off by 1/Theta.
    s = math.sin(math.radians(delta))
    derived = enstad_wall_normal_stress_factor(delta, 0.0) * enstad_radial_stress_ratio(delta, 0.0, 0.01, "wedge", "derived")
    assert derived == pytest.approx((1 + s) / (3 * s - 1), rel=1e-6)
    p = walker_hopper_parameters(delta, 0.0, 0.01, "wedge")
    walker = p.F * math.cos(math.radians(0.01)) / (p.m - 1)
    assert walker == pytest.approx(derived, rel=1e-6)
    t = math.radians(0.01)
    literal_y = t / ((1 - s) * math.sin(t) ** 2)
    assert literal_y / enstad_y(delta, 0.0, 0.01, "wedge", "derived") > 1e3


def test_plane_enstad_not_available_by_default():
    with pytest.raises(NotApplicable, match="not available: plane Enstad unconfirmed"):
        enstad_flow_factor(45.0, 18.0, 15.0, 1.0 + 15.0 / 180.0, "wedge")
    with pytest.raises(DomainError):
        enstad_x(45.0, 18.0, 15.0, "wedge", "literal")


def test_enstad_general_solution():
    delta, phi_w, alpha, r1, s1 = 45.0, 18.0, 20.0, 5.0, 3.0e4
    x, y = enstad_x(delta, phi_w, alpha), enstad_y(delta, phi_w, alpha)
    r, dr = np.linspace(0.5, 4.5, 9), 1e-5
    sig = enstad_mean_stress(r, GAMMA, delta, phi_w, alpha, r1, s1)
    dsig = (
        enstad_mean_stress(r + dr, GAMMA, delta, phi_w, alpha, r1, s1) - enstad_mean_stress(r - dr, GAMMA, delta, phi_w, alpha, r1, s1)
    ) / (2 * dr)
    # r d(sigma_E)/dr = X sigma_E - Y gamma r (central difference, residual ~1e-7 of the terms)
    np.testing.assert_allclose(r * dsig, x * sig - y * GAMMA * r, rtol=1e-6)
    assert enstad_mean_stress(r1, GAMMA, delta, phi_w, alpha, r1, s1) == pytest.approx(s1, rel=1e-14)
    # X = 15-20: the top condition has died out near the outlet, sigma_E -> Y gamma r/(X - 1)
    small = 1e-2
    assert enstad_mean_stress(small, GAMMA, delta, phi_w, alpha, r1, s1) == pytest.approx(y * GAMMA * small / (x - 1), rel=1e-12)


def test_enstad_outlet_stress_and_flow_factor_are_consistent():
    delta, phi_w, alpha, d_o, h = 45.0, 18.0, 25.0, 0.3, 2.0 + 25.0 / 60.0
    sigma_1 = enstad_outlet_major_stress(GAMMA, d_o, delta, phi_w, alpha)
    r_o = d_o / (2 * math.sin(math.radians(alpha)))
    s = math.sin(math.radians(delta))
    assert sigma_1 == pytest.approx((1 + s) * enstad_radial_stress_ratio(delta, phi_w, alpha) * GAMMA * r_o, rel=1e-14)
    assert enstad_flow_factor(delta, phi_w, alpha, h) == pytest.approx(h * sigma_1 / (GAMMA * d_o), rel=1e-14)


def test_enstad_domain():
    with pytest.raises(NotApplicable, match="X_E"):
        enstad_radial_stress_ratio(10.0, 0.0, 10.0)  # X_E = 4 s/(1 - s) = 0.84 < 1
    with pytest.raises(DomainError):
        enstad_x(30.0, 30.0, 10.0)  # phi_w must be below delta
    with pytest.raises(DomainError):
        enstad_mean_stress(6.0, GAMMA, 45.0, 18.0, 20.0, 5.0, 0.0)


# --- Reimbert ----------------------------------------------------------------------------------

REIMBERT = case("PHYS-EN-squat-equals-Reimbert")


def _en_squat(z_en, gamma, r_h, mu, k, h_o):
    """EN 1991-4:2006 clause 5.3.1.1, eqs. (5.71)-(5.76) as printed, with n = -2 imposed."""
    z_o = r_h / (k * mu)
    n = -2.0
    p_ho = gamma * k * z_o
    y_r = 1 - ((z_en - h_o) / (z_o - h_o) + 1) ** n
    z_v = h_o - (z_o - h_o - (z_en + z_o - 2 * h_o) ** (n + 1) / (z_o - h_o) ** n) / (n + 1)
    return p_ho * y_r, gamma * z_v


REIMBERT_ROWS = [
    pytest.param(r_h, mu, k, h_s, id=f"Rh{r_h}-mu{mu}-K{k}-hs{h_s}")
    for r_h in REIMBERT["inputs"]["R_h_m"]
    for mu in REIMBERT["inputs"]["mu_w"]
    for k in REIMBERT["inputs"]["K"]
    for h_s in REIMBERT["inputs"]["h_s_m"]
]


@pytest.mark.parametrize(("r_h", "mu", "k", "h_s"), REIMBERT_ROWS)
def test_reimbert_equals_en_modified_reimbert(r_h, mu, k, h_s):
    # Identity (rel 1e-10): EN with n = -2, h_o = h_s/3, z_EN = z + h_o equals Reimbert p and q.
    gamma = REIMBERT["inputs"]["gamma_kN_per_m3"]
    z = np.array(REIMBERT["inputs"]["z_below_contact_m"])
    p_en, q_en = _en_squat(z + h_s / 3, gamma, r_h, mu, k, h_s / 3)
    np.testing.assert_allclose(reimbert_wall_pressure(z, gamma, r_h, mu, k, h_s), p_en, rtol=1e-10)
    np.testing.assert_allclose(reimbert_vertical_pressure(z, gamma, r_h, mu, k, h_s), q_en, rtol=1e-10)
    # vertical equilibrium dq/dz = gamma - (mu_w/R_h) p (central differences, step 1e-5 m)
    dz = 1e-5
    dq = (reimbert_vertical_pressure(z + dz, gamma, r_h, mu, k, h_s) - reimbert_vertical_pressure(z - dz, gamma, r_h, mu, k, h_s)) / (
        2 * dz
    )
    np.testing.assert_allclose(dq, gamma - mu / r_h * reimbert_wall_pressure(z, gamma, r_h, mu, k, h_s), rtol=1e-7, atol=1e-9 * gamma)


def test_reimbert_against_janssen_d6():
    # expected_computed values (kN/m^3 and kPa), abs 1e-3 as the case says.
    ex = REIMBERT["expected_computed"]["Reimbert_vs_Janssen_D6"]
    inp = ex["inputs"]
    d, gamma, mu, k, h_s = inp["D_m"], inp["gamma_kN_per_m3"], inp["mu_w"], inp["K"], inp["h_s_m"]
    z = np.array(ex["z_m"], dtype=float)
    np.testing.assert_allclose(reimbert_wall_pressure(z, gamma, d / 4, mu, k, h_s), ex["Reimbert_p_kPa"], atol=1e-3)
    np.testing.assert_allclose(reimbert_vertical_pressure(z, gamma, d / 4, mu, k, h_s), ex["Reimbert_q_kPa"], atol=1e-3)
    np.testing.assert_allclose(k * janssen_vertical_stress(z, gamma, d, mu, k), ex["Janssen_p_kPa"], atol=1e-3)


def test_reimbert_limits():
    gamma, r_h, mu, k = 9.0, 1.5, 0.4, 0.5
    # great depth: the Janssen asymptotes gamma R_h/mu_w and gamma R_h/(mu_w K) (error ~ 2 C_R/z)
    assert reimbert_wall_pressure(1e7, gamma, r_h, mu, k) == pytest.approx(gamma * r_h / mu, rel=1e-5)
    assert reimbert_vertical_pressure(1e7, gamma, r_h, mu, k) == pytest.approx(gamma * r_h / (mu * k), rel=1e-5)
    # near the top (h_s = 0) p ~ 2 gamma K z, twice Janssen's slope
    assert reimbert_wall_pressure(1e-6, gamma, r_h, mu, k) / 1e-6 == pytest.approx(2 * gamma * k, rel=1e-5)
    assert reimbert_wall_shear(3.0, gamma, r_h, mu, k) == pytest.approx(mu * reimbert_wall_pressure(3.0, gamma, r_h, mu, k), rel=1e-15)


def test_reimbert_requires_positive_characteristic_abscissa():
    assert reimbert_characteristic_abscissa(1.5, 0.4, 0.5, 3.0) == pytest.approx(6.5, rel=1e-14)
    with pytest.raises(MethodFailed, match="C_R"):
        reimbert_wall_pressure(1.0, 9.0, 1.0, 0.5, 0.5, 12.0)  # R_h/(mu K) = 4 m < h_s/3 = 4 m
    with pytest.raises(DomainError):
        reimbert_wall_pressure(1.0, 9.0, 1.0, 0.0, 0.5)


# --- inclined top surfaces (N92 section 5.7) -----------------------------------------------


@pytest.mark.parametrize("repose", [25.0, 34.0, 45.0])
@pytest.mark.parametrize("shape", ["cone", "ridge"])
def test_equivalent_surface_has_the_same_volume(repose, shape):
    # Direct integration of the heap above the highest wall contact (quad to 1e-12).
    width = 6.0
    h_s = heap_height(width, repose)
    t = math.tan(math.radians(repose))
    if shape == "cone":
        vol = quad(lambda r: 2 * math.pi * r * (h_s - r * t), 0.0, width / 2, epsrel=1e-13)[0]
        area = math.pi * width**2 / 4
    else:
        vol = 2 * quad(lambda x: h_s - x * t, 0.0, width / 2, epsrel=1e-13)[0]
        area = width
    assert heap_volume(width, h_s, shape) == pytest.approx(vol, rel=1e-12)
    h_eq = equivalent_surface_height(h_s, shape)
    assert h_eq * area == pytest.approx(vol, rel=1e-12)  # the level surface stores the same volume
    assert equivalent_surface_height(h_s, shape, inverted=True) == -h_eq


def test_cone_equivalent_surface_is_en_h_o():
    # EN 1991-4: the contact lies h_o = r tan(phi_r)/3 below the equivalent surface (circular).
    r, phi_r = 5.0, 34.0
    assert equivalent_surface_height(heap_height(2 * r, phi_r), "cone") == pytest.approx(r * math.tan(math.radians(phi_r)) / 3, rel=1e-14)
    # and 2 h_s/3 below the apex
    h_s = heap_height(2 * r, phi_r)
    assert h_s - equivalent_surface_height(h_s) == pytest.approx(2 * h_s / 3, rel=1e-14)


@pytest.mark.parametrize("shape", ["cone", "ridge"])
def test_heap_surcharge_rule_matches_direct_slice_integration(shape):
    # Direct: the heap load q(x) = gamma (h_s - x tan(theta)) averaged over the section by
    # quadrature, then Janssen's slice ODE (5.2.1) integrated numerically (rtol 1e-11).
    width, repose, mu_w, k = 4.0, 36.0, 0.45, 0.5
    d_h = width if shape == "cone" else 2 * width
    h_s = heap_height(width, repose)
    t = math.tan(math.radians(repose))
    if shape == "cone":
        q_mean = quad(lambda r: GAMMA * (h_s - r * t) * 2 * r, 0.0, width / 2)[0] / (width / 2) ** 2
    else:
        q_mean = quad(lambda x: GAMMA * (h_s - x * t), 0.0, width / 2)[0] / (width / 2)
    assert heap_equivalent_surcharge(GAMMA, h_s, shape) == pytest.approx(q_mean, rel=1e-12)
    z = np.linspace(0.0, 20.0, 11)
    sol = solve_ivp(lambda _z, s: GAMMA - 4 * mu_w * k / d_h * s, (0.0, 20.0), [q_mean], t_eval=z, rtol=1e-11, atol=1e-8)
    direct = sol.y[0]
    np.testing.assert_allclose(janssen_heaped_vertical_stress(z, GAMMA, d_h, mu_w, k, h_s, shape, "surcharge"), direct, rtol=1e-8)
    # The equivalent-surface rule lets friction act over h_eq without a wall: it is lower by
    # (gamma h_eq - gamma L (1 - exp(-h_eq/L))) exp(-z/L) <= gamma h_eq^2/(2 L), L = D_H/(4 mu_w K).
    eq = janssen_heaped_vertical_stress(z, GAMMA, d_h, mu_w, k, h_s, shape, "equivalent_surface")
    length = d_h / (4 * mu_w * k)
    h_eq = equivalent_surface_height(h_s, shape)
    gap = GAMMA * (h_eq - length * (1 - math.exp(-h_eq / length))) * np.exp(-z / length)
    np.testing.assert_allclose(direct - eq, gap, rtol=1e-6, atol=1e-6 * GAMMA)
    assert np.all(eq <= direct) and gap[0] <= GAMMA * h_eq**2 / (2 * length)
    assert eq[-1] == pytest.approx(direct[-1], rel=1e-3)  # both reach the same asymptote


def test_surface_domain():
    with pytest.raises(DomainError):
        heap_volume(4.0, 1.0, "pyramid")
    with pytest.raises(DomainError):
        janssen_heaped_vertical_stress(1.0, GAMMA, 4.0, 0.4, 0.5, 1.0, "cone", "average")
    with pytest.raises(DomainError):
        heap_height(4.0, 90.0)


def test_reimbert_does_not_apply_to_the_discharge_state(make_scene, registry):
    """Reimbert's pressures are for the filled state: in a passive (discharge) scene it is not applicable, so it cannot govern."""
    from silocheck.runner import run_scene

    report = run_scene(make_scene(loads={"state": "discharge"}, checks={"max_wall_normal_stress": 40.0}), registry)
    reimbert = report.result("reimbert")
    assert reimbert.status == "not_applicable" and "filled (active) state only" in reimbert.reason
    assert report.checks[0].governing_method != "reimbert"
    assert run_scene(make_scene(), registry, methods=["reimbert"]).result("reimbert").status == "ok"
