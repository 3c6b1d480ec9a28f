"""Jenike flow design on a wall yield locus with adhesion: the secant wall friction angle at the outlet.

Sources: Jenike (1964), Bulletin 123 (the wall yield locus and its secant angle); the passive
wall point W' of the radial field (Nedderman (1992) section 7.4); the project's rule in
docs/theory/flow_design.md#wall-friction-at-the-outlet.
"""

from __future__ import annotations

import math

import pytest

from silocheck.runner import run_scene
from silocheck.theory.jenike import wall_normal_stress_ratio

HOPPER = {
    "title": "cohesive coal on a wall with adhesion",
    "material": {
        "weight_density": "900 kg/m^3",
        "internal_friction_angle": 38.0,
        "effective_friction_angle": 48.0,
        "cohesion": 0.8,
        "flow_function": [[1.0, 1.0], [2.0, 1.4], [4.0, 2.0], [8.0, 2.9]],
    },
    "wall": {"friction_angle": 22.0, "adhesion": 0.1},
    "hopper": {"shape": "conical", "half_angle": 8.0, "outlet": 0.4, "height": 3.0},
}


def _jenike(make_scene, registry, wall):
    scene = make_scene(base=HOPPER, wall=wall)
    report = run_scene(scene, registry, methods=["jenike"])
    (result,) = report.results
    assert result.status == "ok", result.reason
    return result


def test_secant_angle_is_taken_at_the_reported_outlet_wall_stress(make_scene, registry):
    r = _jenike(make_scene, registry, {"friction_angle": 22.0, "adhesion": 0.1})
    phi_w, sigma_w = r.values["wall_friction_angle_used"], r.values["outlet_wall_normal_stress"]
    # phi_w = atan(c_w/sigma_w + tan phi_w') with both in kPa, to the fixed-point tolerance of 0.01 deg
    assert phi_w == pytest.approx(math.degrees(math.atan(0.1 / sigma_w + math.tan(math.radians(22.0)))), abs=0.01)
    assert phi_w > 22.0  # adhesion raises the wall friction at the low outlet stress
    # sigma_w is the wall stress at the critical outlet: sigma_1,crit times sigma_w/sigma_1 of the passive wall point
    assert r.values["arching"] == "arching_limited"
    expected = r.values["critical_consolidation_stress"] * wall_normal_stress_ratio(48.0, phi_w)
    assert sigma_w == pytest.approx(expected, rel=2e-3)  # phi_w of the last step differs by < 0.01 deg
    assert "secant angle" in r.values["wall_friction_basis"]


def test_fixed_point_equals_a_plain_wall_at_the_converged_angle(make_scene, registry):
    """The converged angle, given as a plain wall friction angle without adhesion, reproduces ff and B_min."""
    r = _jenike(make_scene, registry, {"friction_angle": 22.0, "adhesion": 0.1})
    plain = _jenike(make_scene, registry, {"friction_angle": r.values["wall_friction_angle_used"], "adhesion": 0.0})
    assert plain.values["flow_factor"] == pytest.approx(r.values["flow_factor"], rel=1e-9)
    assert plain.values["critical_outlet"] == pytest.approx(r.values["critical_outlet"], rel=1e-9)
    assert "outlet_wall_normal_stress" not in plain.values  # no adhesion: phi_w is used as given


def test_vanishing_adhesion_gives_the_slope_angle(make_scene, registry):
    small = _jenike(make_scene, registry, {"friction_angle": 22.0, "adhesion": 1e-6})
    none = _jenike(make_scene, registry, {"friction_angle": 22.0, "adhesion": 0.0})
    assert small.values["wall_friction_angle_used"] == pytest.approx(22.0, abs=1e-3)
    assert small.values["critical_outlet"] == pytest.approx(none.values["critical_outlet"], rel=1e-3)


def test_more_adhesion_means_more_wall_friction_at_a_lower_outlet_stress(make_scene, registry):
    low = _jenike(make_scene, registry, {"friction_angle": 22.0, "adhesion": 0.1})
    high = _jenike(make_scene, registry, {"friction_angle": 22.0, "adhesion": 0.2})
    assert high.values["wall_friction_angle_used"] > low.values["wall_friction_angle_used"]
    # (ff itself is not monotone in phi_w in a steep cone, so neither is B_min: only phi_w is asserted)


def test_adhesion_can_turn_mass_flow_into_core_flow(make_scene, registry):
    """At 12 deg the slope angle 22 deg gives mass flow; 0.2 kPa of adhesion raises phi_w at the outlet past the limit."""
    hopper = {**HOPPER["hopper"], "half_angle": 12.0}
    plain = run_scene(make_scene(base=HOPPER, hopper=hopper, wall={"friction_angle": 22.0, "adhesion": 0.0}), registry, methods=["jenike"]).results[0]
    sticky = run_scene(make_scene(base=HOPPER, hopper=hopper, wall={"friction_angle": 22.0, "adhesion": 0.2}), registry, methods=["jenike"]).results[0]
    assert plain.values["flow_regime"] == "mass" and sticky.values["flow_regime"] == "core"


@pytest.mark.parametrize("delta,phi_w", [(30.0, 20.0), (48.0, 28.0), (60.0, 5.0)])
def test_wall_stress_ratio_is_the_far_intersection_of_circle_and_wall_locus(delta, phi_w):
    """sigma_w/sigma_1 from the Mohr circle (centre p = 1, radius sin delta) meeting tau = sigma tan phi_w."""
    s, t = math.sin(math.radians(delta)), math.tan(math.radians(phi_w))
    # (sigma - 1)^2 + (sigma t)^2 = s^2: the larger root is the passive wall point
    a, b, c = 1 + t * t, -2.0, 1 - s * s
    sigma = (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
    assert wall_normal_stress_ratio(delta, phi_w) == pytest.approx(sigma / (1 + s), rel=1e-12)


def test_a_secant_angle_that_reaches_delta_decides_core_flow(make_scene, registry):
    """With c_w large the secant angle at the outlet reaches delta: the closed form says no cone gives mass flow."""
    r = _jenike(make_scene, registry, {"friction_angle": 22.0, "adhesion": 3.0})
    assert r.values["wall_friction_angle_used"] == pytest.approx(48.0)
    assert r.values["flow_regime"] == "core"
    assert any("the wall is as rough as the flowing solid" in w for w in r.warnings)
