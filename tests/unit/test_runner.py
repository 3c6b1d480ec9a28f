"""The runner: statuses, shared solves counted, time limits, what plugins print, and the exit code of an empty run."""

import json
import time

import pytest

from silocheck import hookimpl
from silocheck.cli import main
from silocheck.errors import SceneError
from silocheck.methods import Applicability, Method, value
from silocheck.plugins import load_registry
from silocheck.runner import run_scene, select_methods
from silocheck.scene_io import scene_from_dict

BIN = {
    "title": "bin",
    "material": {"weight_density": 9.0, "internal_friction_angle": 30.0, "effective_friction_angle": 40.0, "flow_function": [[1.0, 0.9], [2.0, 1.3], [4.0, 1.9]]},
    "wall": {"friction_angle": 20.0},
    "bunker": {"diameter": 4.0, "height": 10.0},
    "hopper": {"half_angle": 20.0, "outlet": 0.3},
}


def test_a_bin_run_solves_the_radial_field_and_the_mass_flow_limit_once(registry):
    """radial_field and jenike ask for the same field and limit; the per-scene store computes each once."""
    scene = scene_from_dict(BIN, registry.materials)
    report = run_scene(scene, registry)
    solves = report.shared_solves
    field = solves["silocheck.theory.radial.solver.solve_radial_field"]
    limit = solves["silocheck.theory.radial.limits.hopper_mass_flow_limit"]
    assert (field["requests"], field["solves"]) == (2, 1)
    assert (limit["requests"], limit["solves"]) == (2, 1)
    results = {r.method: r for r in report.results}
    assert results["radial_field"].values["q_wall"] == results["jenike"].values["q_wall"]  # one field, seen by both


def test_shared_solves_give_the_same_numbers_as_separate_runs(registry):
    scene = scene_from_dict(BIN, registry.materials)
    together = {r.method: r.values for r in run_scene(scene, registry, methods=["radial_field", "jenike"]).results}
    alone = {m: run_scene(scene, registry, methods=[m]).results[0].values for m in ("radial_field", "jenike")}
    assert together == alone


def test_scene_accuracy_reaches_every_rtol_option(registry):
    scene = scene_from_dict({**BIN, "run": {"accuracy": 1e-4}, "options": {"jenike": {"rtol": 1e-7}}}, registry.materials)
    results = {r.method: r for r in run_scene(scene, registry, methods=["radial_field", "jenike", "exact_bunker"]).results}
    assert results["radial_field"].options["rtol"] == 1e-4 and results["exact_bunker"].options["rtol"] == 1e-4
    assert results["jenike"].options["rtol"] == 1e-7  # the method's own option wins


def _plugin(*methods):
    class P:
        @hookimpl
        def register_methods(self, register):
            for m in methods:
                register(m)

    return P()


class _Base(Method):
    title = "test method"
    references = ("Nedderman (1992) eq. (5.2.10)",)
    applicability = Applicability(scenes=("bunker", "bin"))
    outputs = (value("K", "dimensionless", "K", "a ratio"),)


class Slow(_Base):
    id = "slow"

    def compute(self, ctx):
        for _ in range(200):
            time.sleep(0.05)
            ctx.out.warn("still working")  # an abandoned method stops at its next write
        ctx.out.value("K", 1.0)


class Crashing(_Base):
    id = "crashing"

    def compute(self, ctx):
        raise KeyError("boom")


def test_a_method_past_its_time_limit_fails_and_the_run_goes_on(registry, make_scene):
    reg = load_registry(environ={"SILOCHECK_PLUGINS": ""}, extra_plugins=[_plugin(Slow())])
    scene = make_scene(run={"time_limits": {"slow": 0.3}})
    start = time.perf_counter()
    report = run_scene(scene, reg, methods=["slow", "janssen"])
    assert time.perf_counter() - start < 5.0
    slow, janssen = report.results
    assert slow.status == "failed" and "did not finish within its time limit of 0.3 s" in slow.reason
    assert janssen.status == "ok"


def test_time_limit_of_an_unknown_method_is_an_error(registry, make_scene):
    with pytest.raises(SceneError, match=r"\[run.time_limits.nosuch\] names no loaded method"):
        run_scene(make_scene(run={"time_limits": {"nosuch": 1.0}}), registry)


def test_statuses_from_exceptions(make_scene):
    reg = load_registry(environ={"SILOCHECK_PLUGINS": ""}, extra_plugins=[_plugin(Crashing())])
    r = run_scene(make_scene(), reg, methods=["crashing"]).results[0]
    assert r.status == "failed" and r.reason == "internal error in method crashing: KeyError: 'boom'"


@pytest.mark.parametrize(("raw", "expected"), [(None, None), ("janssen,janssen, walker", ["janssen", "walker"])])
def test_method_selection_runs_each_method_once(registry, raw, expected):
    chosen = select_methods(registry, raw.split(",") if raw else None)
    assert chosen == (expected or list(registry.methods))


@pytest.mark.parametrize("raw", ["", ",,,", " , "])
def test_an_empty_method_selection_is_an_error(registry, raw):
    with pytest.raises(SceneError, match="--methods names no method"):
        select_methods(registry, raw.split(","))


def test_no_result_gives_exit_code_4(capsys, tmp_path):
    scene = tmp_path / "wall.toml"
    scene.write_text("[material]\nweight_density = 18\ninternal_friction_angle = 30\n[retaining_wall]\nheight = 5\n")
    plugins = tmp_path / "plugins"
    plugins.mkdir()
    (plugins / "always_fails.py").write_text(
        "from silocheck import hookimpl\n"
        "from silocheck.errors import MethodFailed\n"
        "from silocheck.methods import Applicability, Method\n"
        "class AlwaysFails(Method):\n"
        "    id = 'always_fails'\n"
        "    title = 'A method that fails'\n"
        "    references = ('test',)\n"
        "    applicability = Applicability(scenes=('retaining_wall',))\n"
        "    def compute(self, ctx):\n"
        "        raise MethodFailed('on purpose')\n"
        "@hookimpl\n"
        "def register_methods(register):\n"
        "    register(AlwaysFails())\n"
    )
    assert main(["run", str(scene), "--plugins-dir", str(plugins), "--methods", "always_fails"]) == 4  # it ran, and failed
    assert "no method produced a result" in capsys.readouterr().out
    assert main(["run", str(scene), "--methods", "rankine", "--json"]) == 0


def test_a_method_asked_for_that_does_not_apply_is_bad_input(capsys, tmp_path):
    scene = tmp_path / "wall.toml"
    scene.write_text("[material]\nweight_density = 18\ninternal_friction_angle = 30\n[retaining_wall]\nheight = 5\n")
    assert main(["run", str(scene), "--methods", "rankine,janssen"]) == 2
    err = capsys.readouterr().err
    assert "--methods janssen: janssen does not apply to this scene: needs a scene with [bunker]" in err


def test_hashes_identify_the_inputs_and_the_results(registry, make_scene):
    a = run_scene(make_scene(), registry, methods=["janssen"])
    b = run_scene(make_scene(), registry, methods=["janssen"])
    c = run_scene(make_scene(material={"weight_density": 8.5}), registry, methods=["janssen"])
    assert a.hashes == b.hashes and len(a.hashes["scene"]) == 64
    assert c.hashes["scene"] != a.hashes["scene"] and c.hashes["results"] != a.hashes["results"]


def test_the_run_report_carries_the_resolved_scene(registry):
    scene = scene_from_dict({**BIN, "material": {"name": "wheat"}}, registry.materials)
    report = run_scene(scene, registry, methods=["walker"])
    data = json.loads(report.model_dump_json())
    assert data["schema_version"] == 2 and data["scene"]["bunker"]["diameter"] == 4.0
    assert data["scene"]["material"]["weight_density"] == 9.0  # display units (kN/m^3)
    assert "en1991-4/wheat" in data["scene"]["material"]["provenance"]["weight_density"]
    walker = data["results"][0]
    assert walker["outputs"]["K_w"]["reference"] == "Nedderman (1992) eq. (5.3.4)" and walker["outputs"]["K_w"]["symbol"] == "K_w"


def test_charts_are_made_when_asked(registry):
    scene = scene_from_dict(BIN, registry.materials)
    without = run_scene(scene, registry, methods=["jenike"]).results[0]
    with_charts = run_scene(scene, registry, methods=["jenike"], charts=True).results[0]
    assert without.charts == {}
    assert set(with_charts.charts) == {"jenike_chart", "flow_function"}
    assert with_charts.charts["jenike_chart"]["delta"] == 40.0 and with_charts.charts["flow_function"]["ff"] == with_charts.values["flow_factor"]


def test_the_report_chart_is_solved_no_finer_than_it_is_read(registry):
    """The Jenike chart of a run is solved at rtol 1e-4 unless the scene asks for coarser; its boundary stays within 1e-3 deg of the method's limit."""
    scene = scene_from_dict(BIN, registry.materials)
    result = run_scene(scene, registry, methods=["jenike"], charts=True).results[0]
    chart = result.charts["jenike_chart"]
    assert any("radial field rtol 0.0001" in n for n in chart["notes"])
    limits = dict(zip(chart["phi_w"], chart["mass_flow_limit"], strict=True))
    phi_w = scene.hopper_wall_friction_angle
    assert abs(limits[phi_w] - result.values["mass_flow_limit"]) < 1e-3
    coarse = scene_from_dict({**BIN, "run": {"accuracy": 1e-3}}, registry.materials)
    notes = run_scene(coarse, registry, methods=["jenike"], charts=True).results[0].charts["jenike_chart"]["notes"]
    assert any("radial field rtol 0.001" in n for n in notes)


def test_results_hash_is_reproducible_with_chart_data(registry):
    """Chart data (which carries solver timings) is not part of the results hash."""
    scene = scene_from_dict(BIN, registry.materials)
    a = run_scene(scene, registry, methods=["jenike"], charts=True)
    b = run_scene(scene, registry, methods=["jenike"], charts=True)
    assert a.results[0].charts and a.hashes == b.hashes


def test_an_abandoned_method_does_not_poison_a_later_one(registry, make_scene):
    """Abandonment belongs to the method's context, not to its thread id (which Python reuses)."""

    class Slow(Method):
        id, title, applicability = "slow", "slow", Applicability(scenes=("bunker",))

        def compute(self, ctx):
            time.sleep(0.3)

    class Quick(Method):
        id, title, applicability = "quick", "quick", Applicability(scenes=("bunker",))

        def compute(self, ctx):
            time.sleep(0.05)

    class Shared(Method):
        id, title, applicability = "shared", "shared", Applicability(scenes=("bunker",))
        outputs = (value("K", "dimensionless", "K", "a ratio"),)

        def compute(self, ctx):
            ctx.out.value("K", ctx.shared.solve(pow, 2.0, -1))

    class Plugin:
        @hookimpl
        def register_methods(self, register):
            for m in (Slow, Quick, Shared):
                register(m())

    reg = load_registry(environ={"SILOCHECK_PLUGINS": ""}, extra_plugins=[Plugin()])
    scene = make_scene(run={"time_limits": {"slow": 0.1}})
    for _ in range(8):  # thread ids are reused at random: try several times
        results = {r.method: r for r in run_scene(scene, reg, methods=["slow", "quick", "shared"]).results}
        assert results["slow"].status == "failed" and results["shared"].status == "ok", results["shared"].reason
        time.sleep(0.3)  # let the abandoned thread end, so that its id is free for reuse


def test_small_delta_existence_bound_decides_no_regime(registry):
    """delta = 10 deg (5 sin delta < 1): the existence bound is no mass-flow limit; require_mass_flow is not evaluated."""
    data = {
        "material": {"weight_density": 8.0, "internal_friction_angle": 10.0, "effective_friction_angle": 10.0, "flow_function": [[1.0, 0.5], [5.0, 1.0]]},
        "wall": {"friction_angle": 8.0},
        "hopper": {"shape": "conical", "half_angle": 60.0, "outlet": 0.3, "height": 2.0},
        "checks": {"require_mass_flow": True},
    }
    report = run_scene(scene_from_dict(data, registry.materials), registry, methods=["radial_field", "jenike"])
    results = {r.method: r for r in report.results}
    assert results["jenike"].values["flow_regime"] == "not decided" and "mass_flow_limit" not in results["jenike"].values
    assert "mass_flow_limit" not in results["radial_field"].values
    assert results["jenike"].confidence == "uncertain" and results["radial_field"].confidence == "uncertain"
    (check,) = [c for c in report.checks if c.name == "require_mass_flow"]
    assert check.verdict == "not_evaluated" and "could not decide the flow regime" in check.reason


def test_a_low_delta_limit_makes_the_result_uncertain_with_the_reason(registry):
    data = {**BIN, "material": {**BIN["material"], "effective_friction_angle": 25.0, "internal_friction_angle": 25.0}, "wall": {"friction_angle": 10.0}}
    results = {r.method: r for r in run_scene(scene_from_dict(data, registry.materials), registry, methods=["jenike"]).results}
    assert results["jenike"].confidence == "uncertain"
    assert any("delta = 25 < 30 deg" in why for why in results["jenike"].confidence_reasons)


def test_text_output_survives_a_console_that_cannot_show_greek(tmp_path):
    import os
    import subprocess
    import sys

    scene = tmp_path / "s.toml"
    scene.write_text('title = "Silo \u03c3 \u2264 5"\n[material]\nweight_density = 8\ninternal_friction_angle = 30\n[wall]\nfriction_angle = 20\n[bunker]\ndiameter = 2\nheight = 5\n', encoding="utf-8")
    env = {**os.environ, "PYTHONIOENCODING": "cp1252"}
    out = subprocess.run([sys.executable, "-m", "silocheck", "run", str(scene), "--methods", "janssen"], capture_output=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    assert b"Silo ? ? 5" in out.stdout


@pytest.mark.parametrize(
    "changes,expected",
    [
        pytest.param({"material": {"weight_density": 816.0}}, 'write it with its unit, e.g. weight_density = "816 kg/m^3"', id="kg-as-kN"),
        pytest.param({"wall": {"friction_angle": 0.4}}, "if it is a friction coefficient mu_w, the angle is atan(0.4) = 21.8 deg", id="mu-as-angle"),
    ],
)
def test_typing_mistakes_are_warned(make_scene, registry, changes, expected):
    from silocheck.runner import scene_warnings

    assert any(expected in w for w in scene_warnings(make_scene(**changes), registry))
    assert not any("typing" in w or "kg/m^3" in w or "mu_w" in w for w in scene_warnings(make_scene(), registry))


def test_a_hopper_angle_from_the_horizontal_is_warned(make_scene, registry):
    from silocheck.runner import scene_warnings

    scene = make_scene(bunker=None, hopper={"shape": "conical", "half_angle": 85.0, "outlet": 0.3, "height": 1.0})
    assert any("if 85 deg is the wall's angle from the horizontal, the half-angle is 5 deg" in w for w in scene_warnings(scene, registry))
