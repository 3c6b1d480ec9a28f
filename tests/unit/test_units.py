"""Unit parsing at the boundary: bare numbers in display units, strings with units."""

import math

import pytest

from silocheck.errors import SceneError
from silocheck.units import G_STANDARD, parse_quantity


@pytest.mark.parametrize(
    "raw, kind, si",
    [
        (8.0, "weight_density", 8000.0),
        ("8 kN/m^3", "weight_density", 8000.0),
        ("8 kN/m3", "weight_density", 8000.0),
        ("816 kg/m^3", "weight_density", 816 * G_STANDARD),
        (40, "stress", 40e3),
        ("0.04 MPa", "stress", 40e3),
        ("200 mm", "length", 0.2),
        (2, "length", 2.0),
        ("0.5 rad", "angle", math.degrees(0.5)),
        ("30", "angle", 30.0),
    ],
)
def test_parse_quantity_to_si(raw, kind, si):
    assert parse_quantity(raw, kind, "f") == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize(
    "raw, kind, fragment",
    [
        ("3 kPa", "length", "'kPa', which is not a length unit: accepted units are m, mm"),
        ("lots", "stress", "is not a number with a unit"),
        (True, "stress", "is not a number"),
        (float("nan"), "stress", "is not a finite number"),
        ([1, 2], "length", "is not a number"),
    ],
)
def test_parse_quantity_errors_name_field_and_units(raw, kind, fragment):
    with pytest.raises(SceneError) as exc:
        parse_quantity(raw, kind, "hopper.outlet")
    assert str(exc.value).startswith("hopper.outlet = ")
    assert fragment in str(exc.value)


@pytest.mark.parametrize(
    "raw,kind,si",
    [
        pytest.param("0.05 N/mm2", "stress", 5e4, id="N/mm2"),
        pytest.param("0.05 N/mm²", "stress", 5e4, id="N/mm-superscript"),
        pytest.param("1 ksf", "stress", 47880.25898, id="ksf"),
        pytest.param("2 ksi", "stress", 2 * 6894757.293168, id="ksi"),
        # 1 lbf/ft^3 = 4.4482216152605 N / (0.3048 m)^3 = 157.0874638 N/m^3 (exact definitions of lbf and ft)
        pytest.param("50 pcf", "weight_density", 50 * 157.08746384625, id="pcf"),
        pytest.param("50 lbf/ft3", "weight_density", 50 * 157.08746384625, id="lbf/ft3"),
        pytest.param("2 klf", "force_per_length", 2 * 14593.902937206, id="klf"),
    ],
)
def test_office_units(raw, kind, si):
    from silocheck.units import parse_quantity

    assert parse_quantity(raw, kind, "x") == pytest.approx(si, rel=1e-10)
