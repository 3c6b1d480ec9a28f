"""Every validation rule of the models, with the message it gives (field, value, valid range)."""

import math

import pytest

from silocheck.errors import SceneError
from tests.conftest import BUNKER


def _error(make_scene, **changes) -> str:
    with pytest.raises(SceneError) as exc:
        make_scene(**changes)
    return str(exc.value)


@pytest.mark.parametrize(
    "changes, expected",
    [
        pytest.param({"material": {"weight_density": -8}}, "material.weight_density: -8 kN/m^3 is out of range: it must be >= 0.001 kN/m^3 and <= 1000 kN/m^3", id="negative-density"),
        pytest.param({"material": {"weight_density": 0}}, "material.weight_density: 0 kN/m^3 is out of range: it must be >= 0.001 kN/m^3 and <= 1000 kN/m^3", id="zero-density"),
        pytest.param({"material": {"internal_friction_angle": 95}}, "material.internal_friction_angle: 95 deg is out of range: it must be > 0 deg and < 90 deg", id="phi-above-90"),
        pytest.param({"material": {"internal_friction_angle": 0}}, "material.internal_friction_angle: 0 deg is out of range: it must be > 0 deg and < 90 deg", id="phi-zero"),
        pytest.param({"material": {"cohesion": -1}}, "material.cohesion: -1 kPa is out of range: it must be >= 0 kPa", id="negative-cohesion"),
        pytest.param({"material": {"effective_friction_angle": 25}}, "effective_friction_angle delta = 25 deg is below internal_friction_angle phi = 30 deg", id="delta-below-phi"),
        pytest.param({"material": {"flow_function": []}}, "material.flow_function: the flow function is empty", id="empty-flow-function"),
        pytest.param({"material": {"flow_function": [[-1, 0.5]]}}, "material.flow_function[0][0]: -1 kPa is out of range: it must be > 0 kPa", id="negative-sigma1"),
        pytest.param({"material": {"weight_density": "8 kPa"}}, "material.weight_density: value '8 kPa' has unit 'kPa', which is not a weight density unit", id="wrong-unit"),
        pytest.param({"wall": {"friction_angle": 35}}, "wall.friction_angle phi_w = 35 deg exceeds material.internal_friction_angle phi = 30 deg", id="phiw-above-phi"),
        pytest.param({"wall": {"friction_angle": -5}}, "wall.friction_angle: -5 deg is out of range: it must be >= 0 deg and < 90 deg", id="negative-phiw"),
        pytest.param({"wall": {"adhesion": -2}}, "wall.adhesion: -2 kPa is out of range: it must be >= 0 kPa", id="negative-adhesion"),
        pytest.param({"bunker": {"diameter": -2}}, "bunker.diameter: -2 m is out of range: it must be >= 0.001 m and <= 10000 m", id="negative-diameter"),
        pytest.param({"bunker": {"height": 0}}, "bunker.height: 0 m is out of range: it must be >= 0.001 m and <= 10000 m", id="zero-height"),
        pytest.param({"bunker": {"section": "square"}}, "section = 'square' needs bunker.side (missing: side)", id="square-needs-side"),
        pytest.param({"bunker": {"side": 2.0}}, "section = 'circular' takes only diameter; remove side", id="extra-dimension"),
        pytest.param({"bunker": {"section": "round"}}, "bunker.section = 'round' is invalid: input should be 'circular', 'square', 'rectangular', 'slot' or 'general'", id="unknown-section"),
        pytest.param({"bunker": {"diamter": 2.0}}, "bunker.diamter is not a known field; valid fields here: section, diameter, side, width, length, area, perimeter, height", id="typo-field"),
        pytest.param({"bunker": {"section": "general", "diameter": None, "area": 10.0, "perimeter": 5.0}}, "a perimeter of 5 m cannot enclose an area of 10 m^2", id="impossible-general-section"),
        pytest.param({"loads": {"surcharge": -3}}, "loads.surcharge: -3 kPa is out of range: it must be >= 0 kPa", id="negative-surcharge"),
        pytest.param({"loads": {"state": "settled"}}, "loads.state: 'settled' is not a stress state: use 'active' (or 'filling') or 'passive' (or 'discharge', 'emptying')", id="unknown-state"),
        pytest.param({"loads": {"state": "at rest"}}, "loads.state: 'at rest': the at-rest state is not a state of silocheck's methods", id="at-rest-state"),
        pytest.param({"loads": {"surcharge_width": 1.0}}, "loads.surcharge_width (a strip surcharge) applies to retaining walls only", id="strip-in-bunker"),
        pytest.param({"hopper": {"half_angle": 95, "outlet": 0.2}}, "hopper.half_angle: 95 deg is out of range: it must be > 0 deg and < 90 deg", id="hopper-angle"),
        pytest.param({"hopper": {"half_angle": 20, "outlet": 3.0}}, "hopper.outlet = 3 m must be smaller than the bunker span 2 m above it", id="outlet-too-big"),
        pytest.param({"hopper": {"half_angle": 20, "outlet": 0.2, "height": 9.0}}, "hopper.height = 9 m contradicts the bin geometry", id="bin-height-contradiction"),
        pytest.param({"hopper": {"shape": "wedge", "half_angle": 20, "outlet": 0.2}}, "a wedge hopper needs a slot or rectangular bunker above it", id="wedge-under-circle"),
        pytest.param({"bunker": None, "hopper": {"half_angle": 20, "outlet": 0.2}}, "hopper.height is required for a hopper with no bunker above it", id="hopper-needs-height"),
        pytest.param({"bunker": None}, "the scene has no geometry", id="no-geometry"),
        pytest.param({"retaining_wall": {"height": 6.0}}, "a [retaining_wall] scene cannot also have a [bunker] or [hopper]", id="wall-plus-bunker"),
        pytest.param({"bunker": None, "retaining_wall": {"height": 6.0, "top_surface": [[1.0, 0.0], [0.5, 1.0]]}}, "top_surface needs at least two (x, z) points starting at (0, 0)", id="bad-polyline"),
        pytest.param({"bunker": {"section": "rectangular", "diameter": None, "width": 6.0, "length": 2.0}}, "bunker.width = 6 m exceeds bunker.length = 2 m: width is the shorter side", id="rectangle-width-longer"),
        pytest.param({"bunker": None, "retaining_wall": {"height": 6.0, "backfill_slope": 10.0, "top_surface": [[0.0, 0.0], [5.0, 1.0]]}}, "give either retaining_wall.backfill_slope or retaining_wall.top_surface, not both", id="slope-and-polyline"),
        pytest.param({"bunker": None, "retaining_wall": {"height": 6.0, "top_surface": [[0.0, 1.0], [5.0, 1.0]]}}, "starting at (0, 0), the top of the wall", id="polyline-off-wall-top"),
        pytest.param({"colour": "red"}, "colour is not a known field; valid fields here: title, project, material, wall, bunker, hopper, retaining_wall, loads, checks, options, run", id="unknown-table"),
    ],
)
def test_validation_message(make_scene, changes, expected):
    assert expected in _error(make_scene, **changes)


def test_cohesive_solid_may_have_phiw_above_phi(make_scene):
    # The phi_w <= phi rule is for cohesionless solids only (docs/theory/bunkers.md#wall-rougher-than-the-solid).
    scene = make_scene(material={"cohesion": 2.0}, wall={"friction_angle": 32.0})
    assert scene.wall.friction_angle == 32.0


def test_missing_material_table(registry):
    from silocheck.scene_io import scene_from_dict

    with pytest.raises(SceneError, match="the scene has no \\[material\\] table"):
        scene_from_dict({"bunker": BUNKER["bunker"]}, registry.materials)


def test_missing_required_field(make_scene):
    assert "material.internal_friction_angle is required" in _error(make_scene, material={"weight_density": 8.0, "internal_friction_angle": None})


def test_quantities_round_trip_through_dump(make_scene):
    scene = make_scene(material={"weight_density": "816 kg/m^3"}, bunker={"diameter": "2000 mm"})
    assert scene.material.weight_density == pytest.approx(816 * 9.81)  # SI inside
    assert scene.bunker.diameter == 2.0
    dumped = scene.model_dump(mode="json")
    assert dumped["material"]["weight_density"] == pytest.approx(8.00496)  # display unit outside
    again = type(scene).model_validate(dumped)
    assert again.material.weight_density == pytest.approx(scene.material.weight_density, rel=1e-14)
    assert again.bunker == scene.bunker and again.wall == scene.wall


@pytest.mark.parametrize(
    "section, dims, d_h",
    [
        ("circular", {"diameter": 3.0}, 3.0),
        ("square", {"side": 3.0}, 3.0),
        ("rectangular", {"width": 2.0, "length": 6.0}, 3.0),  # 2ab/(a + b)
        ("slot", {"width": 1.5}, 3.0),  # 2b
        ("general", {"area": 9.0, "perimeter": 12.0}, 3.0),
    ],
)
def test_hydraulic_diameter_of_each_section(make_scene, section, dims, d_h):
    # Nedderman (1992) eq. (5.5.6): D_H = 4A/U, which gives D (circle), the side (square), 2ab/(a + b) (rectangle), twice the width (slot).
    scene = make_scene(bunker={"section": section, "diameter": None, **dims, "height": 5.0} if section != "circular" else {"diameter": 3.0})
    assert scene.bunker.hydraulic_diameter == pytest.approx(d_h, rel=1e-12)


def test_bin_hopper_height_follows_geometry(make_scene):
    scene = make_scene(hopper={"half_angle": 30.0, "outlet": 0.2})
    assert scene.kind == "bin"
    assert scene.hopper_height == pytest.approx((2.0 - 0.2) / (2 * 0.5773502691896257), rel=1e-12)


@pytest.mark.parametrize("value", [1e-310, 5e-324, 1e-9])
def test_an_angle_too_small_to_mean_anything_is_refused(make_scene, value):
    """A subnormal wall friction angle overflowed the bunker methods (1/tan phi_w); 0 is a smooth wall."""
    with pytest.raises(SceneError, match=r"wall.friction_angle: .* is too small to mean anything: it must be at least 1e-06 deg \(give 0 for none\)"):
        make_scene(wall={"friction_angle": value})
    assert make_scene(wall={"friction_angle": 0.0}).wall.friction_angle == 0.0


def test_an_empty_time_flow_function_is_refused_like_an_empty_flow_function(make_scene):
    with pytest.raises(SceneError, match=r"the time flow function '24 h' is empty"):
        make_scene(material={"time_flow_functions": {"24 h": []}})


@pytest.mark.parametrize("word,state", [("filling", "active"), ("Discharge", "passive"), ("emptying", "passive"), ("passive", "passive")])
def test_offices_words_for_the_stress_state(make_scene, word, state):
    assert make_scene(loads={"state": word}).loads.state == state


def test_a_wall_table_without_friction_angle_says_what_to_give(make_scene):
    with pytest.raises(SceneError) as info:
        make_scene(wall={"friction_angle": None, "name": "steel"})
    assert "a [wall] table needs friction_angle" in str(info.value) and "leave the table out for a smooth wall" in str(info.value)


def test_no_wall_table_is_a_smooth_wall_with_a_warning(make_scene, registry):
    from silocheck.runner import scene_warnings

    scene = make_scene(wall=None)
    assert scene.wall.friction_angle == 0.0
    assert any(w.startswith("no [wall] table: the wall is taken as smooth") for w in scene_warnings(scene, registry))
    assert not any("no [wall] table" in w for w in scene_warnings(make_scene(), registry))


# ---- material.lateral_pressure_ratio and wall.friction_coefficient (EN 1991-4 inputs the core methods read too) ----


def test_wall_friction_coefficient_sets_the_angle(make_scene):
    scene = make_scene(wall={"friction_angle": None, "friction_coefficient": 0.4})
    assert scene.wall.friction_angle == pytest.approx(math.degrees(math.atan(0.4)), rel=1e-12)
    assert scene.wall.mu_w == 0.4


def test_wall_friction_coefficient_and_angle_must_agree(make_scene):
    ok = make_scene(wall={"friction_angle": 21.8, "friction_coefficient": 0.40})  # tan 21.8 deg = 0.39997
    assert ok.wall.friction_angle == 21.8
    with pytest.raises(SceneError) as err:
        make_scene(wall={"friction_angle": 25.0, "friction_coefficient": 0.40})
    text = str(err.value)
    assert "wall.friction_coefficient" in text and "wall.friction_angle" in text and "0.4663" in text and "0.005" in text


@pytest.mark.parametrize("mu", [-0.1, 5.5])
def test_wall_friction_coefficient_out_of_range_names_the_field(make_scene, mu):
    with pytest.raises(SceneError) as err:
        make_scene(wall={"friction_angle": None, "friction_coefficient": mu})
    assert "friction_coefficient" in str(err.value)


def test_wall_friction_coefficient_above_phi_is_refused(make_scene):
    with pytest.raises(SceneError, match="exceeds material.internal_friction_angle"):
        make_scene(wall={"friction_angle": None, "friction_coefficient": 0.9})  # atan 0.9 = 42 deg > phi of the base scene


@pytest.mark.parametrize("k", [0.0, -0.2, 1.2])
def test_lateral_pressure_ratio_outside_zero_one_names_the_field(make_scene, k):
    with pytest.raises(SceneError) as err:
        make_scene(material={"lateral_pressure_ratio": k})
    assert "lateral_pressure_ratio" in str(err.value)


def test_janssen_takes_the_material_lateral_pressure_ratio(make_scene, registry):
    from silocheck.runner import run_scene

    scene = make_scene(material={"lateral_pressure_ratio": 0.6})
    result = run_scene(scene, registry, methods=["janssen"]).results[0]
    assert result.values["K"] == 0.6 and result.values["K_source"] == "material.lateral_pressure_ratio"
    given = make_scene(material={"lateral_pressure_ratio": 0.6}, options={"janssen": {"K": 0.5}})
    assert run_scene(given, registry, methods=["janssen"]).results[0].values["K"] == 0.5  # the option wins


def test_options_accuracy_is_the_scene_wide_accuracy(make_scene):
    """``[options] accuracy = 1e-4`` (the issue's spelling) is ``[run] accuracy``; both at once must agree; out of range is refused."""
    scene = make_scene(options={"accuracy": 1e-4, "janssen": {}})
    assert scene.run.accuracy == 1e-4 and "accuracy" not in scene.options and "janssen" in scene.options
    assert make_scene(options={"accuracy": 1e-5}, run={"accuracy": 1e-5}).run.accuracy == 1e-5
    assert "options.accuracy = 0.0001 and run.accuracy = 1e-05 disagree" in _error(make_scene, options={"accuracy": 1e-4}, run={"accuracy": 1e-5})
    assert "run.accuracy = 0.1 is out of range: it must be <= 0.001" in _error(make_scene, options={"accuracy": 0.1})
