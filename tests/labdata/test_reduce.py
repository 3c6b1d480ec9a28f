"""Reduction of a lab workbook: per-locus results and flags, flow functions, walls, density, design values.

Sources: Nedderman (1992), sections 6.5-6.6, Eqs. (6.6.5)-(6.6.8); Jenike (1964); Schulze
(2008); the flags, thresholds and the design rule: docs/theory/lab_data.md#flags-and-thresholds
and docs/theory/lab_data.md#design-values; case TRANS-shear-cell-circle in tests/data/cases.json.

Workbooks are built in Python from known (c, phi, E), so the exact answers follow from the
formulas and are matched to 1e-6 relative (double-precision round-off of the fits only).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from silocheck.labdata import reduce as rd
from silocheck.labdata.model import CellRef, DensityPoint, FlowFunctionRow, LabWorkbook, ShearPoint, WallTest, YieldLocusTest
from silocheck.theory import shear_cell as sc
from tests.cases import case

REL = 1e-6
CIRCLE = case("TRANS-shear-cell-circle")


def _tan(phi: float) -> float:
    return math.tan(math.radians(phi))


def locus(name, sigma_E, c, phi, *, below=0.0, sigmas=None, hours=0.0, row=10, sheet="Shear", tau_shift=None):
    """A yield-locus test whose shear points lie exactly on tau = c + sigma tan(phi); E lies ``below`` the locus [Pa]."""
    sigmas = sigmas if sigmas is not None else (0.2 * sigma_E, 0.4 * sigma_E, 0.6 * sigma_E, 0.8 * sigma_E)
    shift = tau_shift or {}
    pre = ShearPoint(sigma_E, c + sigma_E * _tan(phi) - below, CellRef(sheet, row))
    pts = tuple(ShearPoint(s, c + s * _tan(phi) + shift.get(k, 0.0), CellRef(sheet, row + 1 + k)) for k, s in enumerate(sigmas))
    return YieldLocusTest(name, pre, pts, hours)


def workbook(**kw):
    return LabWorkbook("test solid", {"name": "test solid", **kw.pop("properties", {})}, **kw)


def test_a_locus_on_its_line_gives_the_case_values_and_the_closed_forms():
    i, e = CIRCLE["inputs"], CIRCLE["expected"]
    sigma_E, phi = i["sigma_E_kPa"] * 1e3, i["phi_lin_deg"]
    c = i["tau_E_kPa"] * 1e3 - sigma_E * _tan(phi)
    r = rd.reduce_locus(locus("L1", sigma_E, c, phi))
    assert r.status == "ok" and r.flags == ()
    rel = CIRCLE["tolerance"]["value"]  # the case's printed digits
    assert (r.sigma_1, r.sigma_2, r.delta, r.f_c, r.ff_c) == pytest.approx(
        (e["sigma_1_kPa"] * 1e3, e["sigma_3_kPa"] * 1e3, e["delta_deg"], e["f_c_kPa"] * 1e3, e["ff_c"]), rel=rel
    )
    tau_E = r.phi_sf and math.tan(math.radians(r.phi_sf)) * sigma_E
    assert r.sigma_1 == pytest.approx(sc.jenike_major_consolidation_stress(sigma_E, tau_E, phi), rel=REL)
    assert r.delta == pytest.approx(sc.jenike_effective_friction_angle(sigma_E, tau_E, phi), rel=REL)
    assert (r.cohesion, r.phi_lin) == pytest.approx((c, phi), rel=REL)
    assert r.refs[0] == CellRef("Shear", 10) and len(r.refs) == 5


def test_E_below_the_locus_gives_the_circle_of_the_quadratic():
    r = rd.reduce_locus(locus("L1", 5000.0, 800.0, 32.0, below=100.0))
    circle = sc.steady_state_circle(5000.0, 800.0 + 5000.0 * _tan(32.0) - 100.0, 800.0, 32.0)
    assert r.status == "ok"
    assert r.sigma_1 == pytest.approx(circle.p + circle.R, rel=REL)
    assert r.delta > r.phi_lin
    assert sc.tangent_point_stress(circle, 32.0) <= 5000.0


def test_E_above_the_locus_fails_with_the_excess():
    r = rd.reduce_locus(locus("L1", 5000.0, 800.0, 32.0, below=-100.0))
    assert r.status == "failed"
    assert "E above the locus" in r.reason and "0.1 kPa above" in r.reason and "row 10" in r.reason
    assert r.sigma_1 is None and r.f_c is None


def test_two_points_are_flagged_one_point_fails():
    two = rd.reduce_locus(locus("L2", 5000.0, 800.0, 32.0, sigmas=(1000.0, 3000.0)))
    assert two.status == "ok" and any("2 points: a line with no residual" in f for f in two.flags)
    one = rd.reduce_locus(locus("L1", 5000.0, 800.0, 32.0, sigmas=(1000.0,)))
    assert one.status == "failed" and "1 shear point" in one.reason and "at least 2" in one.reason
    four = rd.reduce_locus(locus("L4", 5000.0, 800.0, 32.0))
    assert not any("no residual" in f for f in four.flags)


def test_falling_locus_fails():
    pts = (
        ShearPoint(1000.0, 900.0, CellRef("Shear", 11)),
        ShearPoint(2000.0, 800.0, CellRef("Shear", 12)),
        ShearPoint(3000.0, 700.0, CellRef("Shear", 13)),
    )
    r = rd.reduce_locus(YieldLocusTest("bad", ShearPoint(4000.0, 600.0, CellRef("Shear", 10)), pts))
    assert r.status == "failed" and "tan(phi)" in r.reason and "<= 0" in r.reason


def test_negative_cohesion_beyond_scatter_fails():
    r = rd.reduce_locus(locus("neg", 5000.0, -500.0, 35.0, below=0.0))
    assert r.status == "failed" and "negative cohesion beyond scatter" in r.reason


def test_negative_cohesion_within_scatter_refits_through_the_origin():
    # c = -10 Pa (the shifts change neither slope nor intercept) with 20 Pa scatter: 2 standard errors of the intercept (69 Pa) exceed 10 Pa
    r = rd.reduce_locus(locus("neg", 5000.0, -10.0, 30.0, below=50.0, tau_shift={0: -20.0, 1: 20.0, 2: 20.0, 3: -20.0}))
    assert r.status == "ok"
    assert r.cohesion == 0.0 and r.f_c == 0.0 and r.ff_c is None
    assert any("negative cohesion within scatter" in f and "refitted through the origin" in f for f in r.flags)
    assert r.delta == pytest.approx(r.phi_lin, abs=1e-9)  # c = 0: delta = phi


def test_a_point_off_the_locus_is_flagged_with_its_row():
    # one point 400 Pa above the line: more than 5 % of tau_E (about 3.9 kPa) after the refit
    r = rd.reduce_locus(locus("off", 5000.0, 800.0, 32.0, below=500.0, tau_shift={1: 400.0}))
    assert r.status == "ok"
    off = [f for f in r.flags if "off the locus" in f]
    assert off and "row 12" in off[0] and "row 11" not in off[0]
    clean = rd.reduce_locus(locus("clean", 5000.0, 800.0, 32.0, below=500.0, tau_shift={1: 50.0}))
    assert not any("off the locus" in f for f in clean.flags)


def test_tension_in_the_steady_state_circle_is_flagged():
    # large cohesion at a small preshear stress: sigma_3 of Jenike's circle is negative
    r = rd.reduce_locus(locus("t", 1000.0, 2000.0, 30.0))
    assert sc.jenike_minor_consolidation_stress(1000.0, 2000.0 + 1000.0 * _tan(30.0), 30.0) < 0.0
    assert r.status == "ok" and r.sigma_2 < 0.0 and r.delta is None
    assert any("sigma_2" in f and "< 0" in f for f in r.flags)
    wb = rd.reduce_workbook(workbook(loci=(locus("t", 1000.0, 2000.0, 30.0),)))
    assert "effective_friction_angle" not in wb.design and any("no instantaneous locus gives delta" in f for f in wb.flags)


def test_unknown_locus_model_is_refused_naming_the_valid_ones():
    with pytest.raises(ValueError, match="'linear', 'warren_spring'"):
        rd.reduce_workbook(workbook(), locus_model="power")


def test_warren_spring_locus_reduces_with_the_local_slope_at_E():
    C, T, n = 450.0, 900.0, 1.5
    sigmas = (800.0, 1600.0, 2400.0, 3200.0)
    pre = ShearPoint(4000.0, sc.warren_spring_shear_stress(4000.0, C, T, n), CellRef("Shear", 10))
    pts = tuple(ShearPoint(s, sc.warren_spring_shear_stress(s, C, T, n), CellRef("Shear", 11 + k)) for k, s in enumerate(sigmas))
    r = rd.reduce_workbook(workbook(loci=(YieldLocusTest("ws", pre, pts),)), locus_model="warren_spring").loci[0]
    assert r.status == "ok" and r.model == "warren_spring"
    slope = sc.warren_spring_slope_angle(4000.0, C, T, n)
    assert r.phi_lin == pytest.approx(slope, rel=REL)
    assert r.cohesion == pytest.approx(C, rel=REL)  # the curve at sigma = 0
    assert r.f_c == pytest.approx(sc.warren_spring_unconfined_yield_strength(C, T, n), rel=REL)
    # E lies on the line with the local slope: Jenike's closed form
    assert r.sigma_1 == pytest.approx(sc.jenike_major_consolidation_stress(4000.0, pre.tau, slope), rel=REL)
    assert r.delta > r.phi_lin


@pytest.mark.parametrize("below", [0.0, 150.0, 600.0], ids=["E-on", "E-150Pa-below", "E-600Pa-below"])
def test_warren_spring_with_a_straight_locus_agrees_with_the_linear_reduction(below):
    wb = workbook(loci=(locus("L", 5000.0, 700.0, 31.0, below=below),))
    lin = rd.reduce_workbook(wb).loci[0]
    ws = rd.reduce_workbook(wb, locus_model="warren_spring").loci[0]
    assert ws.status == "ok"
    assert (ws.sigma_1, ws.f_c, ws.delta, ws.phi_lin, ws.cohesion) == pytest.approx(
        (lin.sigma_1, lin.f_c, lin.delta, lin.phi_lin, lin.cohesion), rel=1e-5
    )


def test_warren_spring_circle_through_E_touches_the_curve_when_E_lies_below_it():
    """Independent check: the circle passes through E and its distance to the curve (dense sampling) is its radius."""
    C, T, n = 450.0, 900.0, 1.5
    sigma_E = 4000.0
    pre = ShearPoint(sigma_E, sc.warren_spring_shear_stress(sigma_E, C, T, n) - 120.0, CellRef("Shear", 10))
    pts = tuple(ShearPoint(s, sc.warren_spring_shear_stress(s, C, T, n), CellRef("Shear", 11 + k)) for k, s in enumerate((800.0, 1600.0, 2400.0, 3200.0)))
    r = rd.reduce_locus(YieldLocusTest("ws", pre, pts), "warren_spring")
    assert r.status == "ok", r.reason
    p, R = (r.sigma_1 + r.sigma_2) / 2.0, (r.sigma_1 - r.sigma_2) / 2.0
    assert math.hypot(sigma_E - p, pre.tau) == pytest.approx(R, rel=1e-9)
    grid = np.linspace(-T * 0.999, sigma_E, 200_001)
    curve = C * ((grid + T) / T) ** (1.0 / n)
    assert np.min(np.hypot(grid - p, curve)) == pytest.approx(R, rel=1e-6)  # tangent: touches, never crosses
    assert r.cohesion == pytest.approx(C, rel=1e-6) and r.delta > r.phi_lin


def test_warren_spring_E_above_the_curve_fails():
    C, T, n = 450.0, 900.0, 1.5
    pre = ShearPoint(4000.0, sc.warren_spring_shear_stress(4000.0, C, T, n) + 80.0, CellRef("Shear", 10))
    pts = tuple(
        ShearPoint(s, sc.warren_spring_shear_stress(s, C, T, n), CellRef("Shear", 11 + k)) for k, s in enumerate((800.0, 1600.0, 2400.0))
    )
    r = rd.reduce_locus(YieldLocusTest("ws", pre, pts), "warren_spring")
    assert r.status == "failed" and "E above the locus" in r.reason and "0.08 kPa above" in r.reason


def _instantaneous_set():
    return (
        locus("L3", 9000.0, 900.0, 30.0, row=30),
        locus("L1", 3000.0, 500.0, 34.0, row=10),
        locus("L2", 6000.0, 700.0, 32.0, row=20),
    )


def test_design_values_come_from_the_instantaneous_locus_with_the_lowest_sigma_1():
    r = rd.reduce_workbook(workbook(loci=_instantaneous_set()))
    gov = next(lr for lr in r.loci if lr.test == "L1")
    assert min(lr.sigma_1 for lr in r.loci) == gov.sigma_1
    assert r.design["internal_friction_angle"] == pytest.approx(34.0, rel=REL)
    assert r.design["effective_friction_angle"] == gov.delta
    assert r.design["cohesion"] == pytest.approx(500.0, rel=REL)
    assert "'L1'" in r.design_basis["cohesion"] and "sheet 'Shear', rows 10-14" in r.design_basis["cohesion"]
    ff = r.design["flow_function"]
    assert [s for s, _ in ff] == sorted(s for s, _ in ff) and len(ff) == 3
    assert set(r.design) == {"internal_friction_angle", "effective_friction_angle", "cohesion", "flow_function"}
    assert "no instantaneous locus reduced" not in r.flags


def test_a_failed_low_locus_does_not_govern():
    loci = (*_instantaneous_set(), locus("L0", 1500.0, 400.0, 33.0, below=-50.0, row=40))
    r = rd.reduce_workbook(workbook(loci=loci))
    assert next(lr for lr in r.loci if lr.test == "L0").status == "failed"
    assert "'L1'" in r.design_basis["internal_friction_angle"]
    assert any("'L0'" in f and "failed" in f for f in r.flags)


def test_time_loci_make_time_flow_functions_and_no_instantaneous_locus_is_flagged():
    loci = tuple(
        locus(f"T{k}", s, c, 33.0, hours=24.0, row=10 * k)
        for k, (s, c) in enumerate([(3000.0, 800.0), (6000.0, 1100.0), (9000.0, 1300.0)], 1)
    )
    r = rd.reduce_workbook(workbook(loci=loci))
    assert "no instantaneous locus reduced" in r.flags
    assert "cohesion" not in r.design and "flow_function" not in r.design
    assert list(r.design["time_flow_functions"]) == ["24 h"]
    assert len(r.design["time_flow_functions"]["24 h"]) == 3
    (ff,) = r.flow_functions
    assert ff.storage_time_h == 24.0 and ff.linear is not None and ff.power is not None


def test_flow_function_rows_are_fitted_linear_and_power():
    a, b = 0.2, 300.0  # f_c = a sigma_1 + b, exact
    rows = tuple(
        FlowFunctionRow(s, a * s + b, CellRef("FlowFunction", 5 + k), bulk_density=700.0 + k, delta=40.0 + k, phi_lin=35.0 + k)
        for k, s in enumerate([2000.0, 5000.0, 10000.0, 20000.0])
    )
    r = rd.reduce_workbook(workbook(flow_function=rows))
    (ff,) = r.flow_functions
    assert ff.linear == pytest.approx((a, b), rel=REL) and ff.linear_fit.rms == pytest.approx(0.0, abs=1e-6)
    assert ff.power is not None and ff.power_fit.n_points == 4
    assert "tester-reduced" in r.design_basis["flow_function"] and "rows 5-8" in r.design_basis["flow_function"]
    assert r.design["effective_friction_angle"] == 40.0 and r.design["internal_friction_angle"] == 35.0
    assert "FlowFunction" in r.design_basis["effective_friction_angle"]
    assert r.design["bulk_density"] == 700.0


def test_power_flow_function_parameters_are_per_1_kPa():
    k, n = 900.0, 0.45
    rows = tuple(FlowFunctionRow(s, k * (s / 1000.0) ** n, CellRef("FlowFunction", 5 + i)) for i, s in enumerate([1000.0, 4000.0, 16000.0]))
    (ff,) = rd.reduce_workbook(workbook(flow_function=rows)).flow_functions
    assert ff.power == pytest.approx((k, n), rel=REL)


def test_raw_loci_are_preferred_to_rows_of_the_same_storage_time():
    rows = (FlowFunctionRow(3000.0, 999.0, CellRef("FlowFunction", 5)), FlowFunctionRow(6000.0, 1999.0, CellRef("FlowFunction", 6)))
    timed = (
        FlowFunctionRow(3000.0, 1500.0, CellRef("FlowFunction", 8), storage_time_h=48.0),
        FlowFunctionRow(6000.0, 2500.0, CellRef("FlowFunction", 9), storage_time_h=48.0),
    )
    r = rd.reduce_workbook(workbook(loci=_instantaneous_set(), flow_function=rows + timed))
    assert all(f != 999.0 for _, f in r.design["flow_function"])
    assert any("raw reduction is used" in f for f in r.flags)
    assert "reduced from the yield loci" in r.design_basis["flow_function"]
    assert r.design["time_flow_functions"] == {"48 h": ((3000.0, 1500.0), (6000.0, 2500.0))}
    assert "48 h" in r.design_basis["time_flow_functions"] and "tester-reduced" in r.design_basis["time_flow_functions"]


def test_walls_are_fitted_and_short_ones_skipped():
    good = WallTest(
        "steel", tuple(ShearPoint(s, 150.0 + s * _tan(18.0), CellRef("Wall", 5 + k)) for k, s in enumerate([1000.0, 3000.0, 6000.0]))
    )
    short = WallTest("concrete", (ShearPoint(2000.0, 900.0, CellRef("Wall", 12)),))
    r = rd.reduce_workbook(workbook(walls=(good, short)))
    (w,) = r.walls
    assert (w.adhesion, w.slope_angle) == pytest.approx((150.0, 18.0), rel=REL)
    assert w.sigma_range == (1000.0, 6000.0)
    assert w.phi_w_at(1000.0) > w.phi_w_at(6000.0) > 18.0
    assert any("'concrete'" in f and "skipped" in f for f in r.flags)


def test_compressibility_and_the_bulk_density_rule():
    pts = tuple(DensityPoint(s, 700.0 * (s / 1000.0) ** 0.05, CellRef("Density", 5 + k)) for k, s in enumerate([4000.0, 1000.0, 16000.0]))
    r = rd.reduce_workbook(workbook(density=pts))
    assert (r.compressibility.rho_1, r.compressibility.beta) == pytest.approx((700.0, 0.05), rel=REL)
    assert r.compressibility.sigma_range == (1000.0, 16000.0)
    assert r.design["bulk_density"] == pytest.approx(700.0, rel=REL) and "row 6" in r.design_basis["bulk_density"]
    given = rd.reduce_workbook(workbook(density=pts, properties={"bulk_density": 812.0}))
    assert given.design["bulk_density"] == 812.0 and "Material" in given.design_basis["bulk_density"]
    one = rd.reduce_workbook(workbook(density=pts[:1]))
    assert one.compressibility is None and one.design["bulk_density"] == pts[0].bulk_density


def test_an_empty_workbook_determines_nothing():
    r = rd.reduce_workbook(workbook())
    assert r.design == {} and r.design_basis == {} and r.compressibility is None
    assert r.flags == ("no instantaneous locus reduced",)


def test_json_view_is_in_display_units_and_round_trips():
    wall = WallTest("steel", tuple(ShearPoint(s, 150.0 + s * _tan(18.0), CellRef("Wall", 5 + k)) for k, s in enumerate([1000.0, 3000.0])))
    pts = tuple(DensityPoint(s, 700.0 * (s / 1000.0) ** 0.05, CellRef("Density", 5 + k)) for k, s in enumerate([1000.0, 4000.0]))
    r = rd.reduce_workbook(workbook(loci=_instantaneous_set(), walls=(wall,), density=pts))
    d = json.loads(json.dumps(rd.reduced_to_dict(r)))
    assert d["units"]["sigma_1"] == "kPa" and d["units"]["bulk_density"] == "kg/m^3" and d["units"]["wall_friction_angle"] == "deg"
    l1 = next(x for x in d["loci"] if x["test"] == "L1")
    raw = next(x for x in r.loci if x.test == "L1")
    assert l1["sigma_1"] == pytest.approx(raw.sigma_1 / 1000.0, rel=1e-12)
    assert l1["cohesion"] == pytest.approx(0.5, rel=REL) and l1["internal_friction_angle"] == pytest.approx(34.0, rel=REL)
    assert l1["effective_friction_angle"] == raw.delta and l1["flowability"] == sc.flowability_class(raw.ff_c)
    assert d["walls"][0]["wall_friction_angle"] == pytest.approx(sc.wall_secant_friction_angle(1000.0, 150.0, 18.0), rel=REL)
    assert d["design"]["cohesion"] == pytest.approx(0.5, rel=REL)
    assert d["design"]["flow_function"][0][0] == pytest.approx(r.design["flow_function"][0][0] / 1000.0, rel=1e-12)
    assert d["design"]["bulk_density"] == pytest.approx(700.0, rel=REL)


def test_a_reduction_survives_the_store_round_trip():
    from silocheck.labdata.store import reduced_from_json, to_jsonable

    rows = (
        FlowFunctionRow(3000.0, 1500.0, CellRef("FlowFunction", 8), storage_time_h=48.0),
        FlowFunctionRow(6000.0, 2500.0, CellRef("FlowFunction", 9), storage_time_h=48.0),
    )
    wall = WallTest("steel", tuple(ShearPoint(s, 150.0 + s * _tan(18.0), CellRef("Wall", 5 + k)) for k, s in enumerate([1000.0, 3000.0])))
    r = rd.reduce_workbook(workbook(loci=_instantaneous_set(), flow_function=rows, walls=(wall,)))
    assert reduced_from_json(json.loads(json.dumps(to_jsonable(r)))) == r
