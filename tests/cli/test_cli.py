"""The command line: run (table and JSON), methods, materials, plugins, --version, --help,
exit codes and one-sentence errors without tracebacks."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from silocheck import __version__
from silocheck.cli import main

EXAMPLE = "examples/wheat_bunker.toml"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def write_scene(tmp_path, text, name="scene.toml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


SCENE = """
title = "cli test"
[material]
weight_density = 8.0
internal_friction_angle = 30
[wall]
friction_angle = 20
[bunker]
diameter = 2.0
height = 5.0
"""


def test_run_prints_a_comparison_table(capsys):
    code, out, err = run(capsys, "run", EXAMPLE)
    assert code == 0
    header = next(line for line in out.splitlines() if line.startswith("key results"))
    assert "janssen" in header and "walker" in header
    assert "peak wall normal stress" in out and "kPa" in out
    assert "PASS  max_wall_normal_stress" in out
    assert "distribution_factor_difference" not in out  # an internal value: only with --detail
    code, detail, _ = run(capsys, "run", EXAMPLE, "--detail")
    header = next(line for line in detail.splitlines() if line.startswith("quantity"))
    assert "janssen" in header and "distribution_factor_difference" in detail and "basis:" in detail
    assert "rankine: not applicable" not in detail and "rankine:" in detail  # the reason of each method that does not apply


def test_summary_comes_first_and_fits_a_100_column_terminal(capsys, monkeypatch):
    """Issue 13: scene, material, verdict, then the key results; no line wider than the terminal (COLUMNS = 100)."""
    monkeypatch.setenv("COLUMNS", "100")
    for example in ("wheat_bunker.toml", "coal_bin.toml", "retaining_wall.toml", "coal_hopper.toml"):
        code, out, _ = run(capsys, "run", str(EXAMPLES / example))
        lines = out.splitlines()
        assert max(len(line) for line in lines) <= 100, (example, max(lines, key=len))
        starts = [next(i for i, line in enumerate(lines) if line.startswith(word)) for word in ("scene", "material", "verdict", "key results")]
        assert starts == sorted(starts), example


def test_the_verdict_names_what_governs_and_what_is_left_out(capsys):
    """wheat_bunker: reimbert governs the filling check and is tagged uncertain; walters_switch's 166.6 kPa is named although it is not in the envelope."""
    code, out, _ = run(capsys, "run", str(EXAMPLES / "wheat_bunker.toml"))
    verdict = " ".join(out[out.index("verdict:"):out.index("key results")].split())
    assert "governed by reimbert [uncertain], filling, at depth 12 m" in verdict
    assert "above the limit but not in the envelope: walters_switch gives 166.6 kPa at depth 12 m" in verdict


def test_warnings_are_shown_once_and_wrapped(capsys, monkeypatch):
    """A sentence several methods give (the heaped-top note of coal_bin) is printed once, naming them all."""
    from silocheck.cli.text import warning_groups
    from silocheck.plugins import load_registry
    from silocheck.runner import run_scene
    from silocheck.scene_io import load_scene

    monkeypatch.setenv("COLUMNS", "80")
    registry = load_registry()
    report = run_scene(load_scene(EXAMPLES / "coal_bin.toml", registry.materials), registry)
    every = [w for r in report.results for w in r.warnings] + list(report.warnings)
    groups = warning_groups(report)
    assert len(groups) == len(set(every)) < len(every)  # coal_bin repeats sentences across methods
    repeated = next(t for t in set(every) if every.count(t) > 1)
    who = next(w for w, t in groups if t == repeated)
    assert "," in who  # every method that gives it is named
    code, out, _ = run(capsys, "run", str(EXAMPLES / "coal_bin.toml"))
    assert max(len(line) for line in out.splitlines()) <= 80
    assert " ".join(out.split()).count(" ".join(repeated.split())) == 1


def test_display_units(capsys, tmp_path):
    """--units imperial shows psf and ft; a scene written in US units gets them without asking (--units auto)."""
    code, out, _ = run(capsys, "run", str(EXAMPLES / "wheat_bunker.toml"), "--units", "imperial")
    assert "psf" in out and "kPa" not in out.split("warnings")[0]
    assert "40 kPa" not in out and "835.4 psf" in out  # the 40 kPa limit of wheat_bunker: 40 000/47.880 = 835.4 psf
    text = (EXAMPLES / "wheat_bunker.toml").read_text().replace("height = 12.0 ", 'height = "39.37 ft"')
    assert 'height = "39.37 ft"' in text
    path = tmp_path / "us.toml"
    path.write_text(text)
    code, out, _ = run(capsys, "run", str(path))
    assert "psf" in out
    code, out, _ = run(capsys, "run", str(path), "--units", "kpa")
    assert "psf" not in out


def test_run_json_has_the_documented_shape(capsys):
    code, out, _ = run(capsys, "run", EXAMPLE, "--json")
    data = json.loads(out)
    assert code == 0
    assert data["title"] and data["silocheck_version"] == __version__
    walker = next(r for r in data["results"] if r["method"] == "walker")
    assert walker["status"] == "ok" and walker["reason"] is None
    assert set(walker) >= {"method", "title", "status", "reason", "values", "profiles", "checks", "warnings", "references", "elapsed_ms"}
    profile = walker["profiles"]["wall_normal_stress"]
    assert profile["x_name"] == "depth" and profile["x_unit"] == "m" and profile["unit"] == "kPa"
    assert len(profile["x"]) == len(profile["y"])
    assert walker["references"] and all("Nedderman" in r or "docs/theory/" in r for r in walker["references"])


def test_failed_check_gives_exit_code_1(capsys, tmp_path):
    path = write_scene(tmp_path, SCENE + "[checks]\nmax_wall_normal_stress = 5\n")
    code, out, _ = run(capsys, "run", path)
    assert code == 1
    assert "FAIL  max_wall_normal_stress" in out and "margin -" in out


def test_governing_method_is_used(capsys, tmp_path):
    path = write_scene(tmp_path, SCENE + "[checks]\nmax_wall_normal_stress = 40\ngoverning = 'janssen'\n")
    code, out, _ = run(capsys, "run", path, "--json")
    check = json.loads(out)["checks"][0]
    assert code == 0 and check["governing_method"] == "janssen" and check["basis"] == "method"


def test_unevaluable_check_is_not_a_pass(capsys, tmp_path):
    path = write_scene(tmp_path, SCENE + "[checks]\nrequire_mass_flow = true\n")
    code, out, _ = run(capsys, "run", path)
    assert code == 1 and "not evaluated" in out


@pytest.mark.parametrize(
    "text, message",
    [
        (SCENE.replace("friction_angle = 20", "friction_angle = 35"), "wall.friction_angle phi_w = 35 deg exceeds"),
        (SCENE.replace("diameter = 2.0", "diameter = -2.0"), "bunker.diameter: -2 m is out of range: it must be >= 0.001 m and <= 10000 m"),
        (SCENE + "[checks]\nmax_wal_stress = 4\n", "checks.max_wal_stress is not a known criterion"),
        (SCENE + "[checks]\nmax_wall_normal_stress = 'forty'\n", "checks.max_wall_normal_stress = 'forty' is not a number with a unit"),
        (SCENE + "[options.walker]\ndistribution_factor = 'square'\n", "options.walker.distribution_factor = 'square' is invalid"),
        (SCENE + "[options.janssen]\nK = -1\n", "options.janssen.K = -1 is out of range: it must be > 0"),
        (SCENE + "[options.nosuch]\nx = 1\n", "[options.nosuch] names no loaded method"),
        (SCENE.replace("weight_density = 8.0", "name = 'wheet'"), "material.name = 'wheet' is not in the material library; did you mean 'wheat'"),
        ("title = 'x'\n[material\n", "is not valid TOML"),
    ],
)
def test_bad_input_is_one_sentence_on_stderr_with_exit_2(capsys, tmp_path, text, message):
    code, out, err = run(capsys, "run", write_scene(tmp_path, text))
    assert code == 2
    assert out == ""
    assert message in err
    assert err.startswith("silocheck: error: ") and "Traceback" not in err and err.count("\n") == 1


def test_missing_scene_file(capsys):
    code, _, err = run(capsys, "run", "no/such/scene.toml")
    assert code == 2 and "cannot read scene file no/such/scene.toml" in err


def test_unknown_method_in_methods_option(capsys):
    code, _, err = run(capsys, "run", EXAMPLE, "--methods", "walker,nope")
    assert code == 2 and "--methods names 'nope'" in err


def test_methods_lists_applicability_and_reasons(capsys, tmp_path):
    code, out, _ = run(capsys, "methods")
    assert code == 0 and "janssen" in out and "applies to: bunker, bin" in out
    wall = write_scene(tmp_path, "[material]\nweight_density = 18\ninternal_friction_angle = 30\n[retaining_wall]\nheight = 4\n")
    code, out, _ = run(capsys, "methods", "--scene", wall)
    assert "does not apply: needs a scene with [bunker] only or [bunker] over a [hopper]; this scene is a retaining wall" in out


def test_materials_list_and_show(capsys):
    code, out, _ = run(capsys, "materials", "list")
    assert code == 0 and "en1991-4/wheat" in out and "nedderman-1992/wheat" in out
    code, out, _ = run(capsys, "materials", "show", "wheat")
    assert code == 0 and "EN 1991-4:2006, Annex E, Table E.1" in out
    assert "the name also matches (lower priority): nedderman-1992/wheat" in out
    code, _, err = run(capsys, "materials", "show", "unobtainium")
    assert code == 2 and "is not in the material library" in err


def test_plugins_lists_versions_and_hooks(capsys):
    code, out, _ = run(capsys, "plugins")
    assert code == 0 and "silocheck_methods.walker" in out and __version__ in out and "register_methods" in out


def test_version_and_help():
    version = subprocess.run([sys.executable, "-m", "silocheck", "--version"], capture_output=True, text=True)
    assert version.stdout.strip() == f"silocheck {__version__}"
    helptext = subprocess.run([sys.executable, "-m", "silocheck", "--help"], capture_output=True, text=True).stdout
    for teaches in ("examples:", "units:", "exit codes:", "SILOCHECK_PLUGINS", "--json"):
        assert teaches in helptext


def test_no_command_prints_help_and_exits_2(capsys):
    code, out, _ = run(capsys)
    assert code == 2 and "usage: silocheck" in out


def test_every_example_scene_runs():
    for path in sorted(Path("examples").glob("*.toml")):
        proc = subprocess.run([sys.executable, "-m", "silocheck", "run", str(path), "--json"], capture_output=True, text=True)
        assert proc.returncode in (0, 1), (path, proc.stderr)
        data = json.loads(proc.stdout)
        assert all(r["status"] in ("ok", "not_applicable", "failed") for r in data["results"])
        assert any(r["status"] == "ok" for r in data["results"]), path
        assert "NaN" not in proc.stdout and "Infinity" not in proc.stdout


@pytest.mark.parametrize("delta, shape", [("45", "conical"), ("30.7", "conical"), ("50", "wedge")])
def test_chart_jenike_writes_svg_json_and_csv(tmp_path, capsys, delta, shape):
    for suffix in ("svg", "json", "csv"):
        out = tmp_path / f"chart.{suffix}"
        code, _, err = run(capsys, "chart", "jenike", "--delta", delta, "--shape", shape, "--phi-w-max", "40", "--alpha-max", "29.5", "--step", "5", "-o", str(out))
        assert code == 0, err
        text = out.read_text()
        assert {"svg": "<svg", "json": '"mass_flow_limit"', "csv": "phi_w_deg,alpha_deg,ff"}[suffix] in text
        assert "NaN" not in text and "Infinity" not in text
        if suffix == "svg":
            assert "hopper half-angle α [deg]" in text and "wall friction angle φw [deg]" in text and "mass-flow boundary" in text
        if suffix == "json":
            data = json.loads(text)
            assert max(data["alpha"]) <= 29.5 and max(data["phi_w"]) < float(delta)  # never beyond the requested range
            assert max(data["alpha_range"]) >= max(v for v in data["mass_flow_limit"] if v is not None)  # axes that hold the boundary
            assert all(len(line) >= 2 and all(len(p) == 2 for p in line) for lines in data["contours"].values() for line in lines)  # polylines
            missing = [(i, j) for i, row in enumerate(data["ff"]) for j, f in enumerate(row) if f is None]
            assert all(f"{data['phi_w'][i]:g},{data['alpha'][j]:g}" in data["unavailable"] for i, j in missing)  # each with its reason


def test_chart_jenike_with_nothing_to_draw_writes_no_file(tmp_path, capsys):
    out = tmp_path / "chart.svg"
    code, stdout, err = run(capsys, "chart", "jenike", "--delta", "20", "--step", "5", "-o", str(out))
    assert code == 4 and not out.exists() and "wrote" not in stdout
    assert "silocheck: no mass-flow boundary and no ff contour, nothing to draw: no mass-flow limit" in err


def test_chart_flow_function(tmp_path, capsys):
    out = tmp_path / "ff.svg"
    code, _, err = run(capsys, "chart", "flow-function", "examples/coal_hopper.toml", "-o", str(out))
    assert code == 0, err
    text = out.read_text()
    assert "critical point" in text and "major consolidation stress σ1 [kPa]" in text
    assert "f_crit = 2.47 kPa" in text and "B_min = 0.652 m" in text  # the result printed on the chart
    code, _, err = run(capsys, "chart", "flow-function", "examples/coal_hopper.toml", "--flow-factor", "1.5", "-o", str(out))
    assert code == 0, err
    assert "ff = 1.5" in out.read_text() and "B_min" not in out.read_text()  # no method result: no B_min to print
    code, _, err = run(capsys, "chart", "flow-function", EXAMPLE, "-o", str(out))
    assert code == 2 and "has no material.flow_function" in err
    code, _, err = run(capsys, "chart", "jenike", "--delta", "45", "-o", str(tmp_path / "x.png"))
    assert code == 2 and "must end in .svg, .json or .csv" in err
    code, _, err = run(capsys, "chart", "jenike", "--delta", "45", "--levels", "a,b", "-o", str(tmp_path / "x.svg"))
    assert code == 2 and "--levels 'a,b' must be comma-separated numbers" in err
    code, _, err = run(capsys, "chart", "jenike", "--delta", "0", "-o", str(tmp_path / "x.svg"))
    assert code == 2 and "--delta 0 is out of range" in err


def test_exact_verdict_of_a_discharge_case(capsys, tmp_path):
    """wheat_bunker in discharge: reimbert does not apply (filling only); janssen's passive K_P reaches the asymptote gamma D/(4 mu) = 23.69 kPa first."""
    text = (EXAMPLES / "wheat_bunker.toml").read_text()
    assert 'state = "active"' in text
    path = tmp_path / "discharge.toml"
    path.write_text(text.replace('state = "active"', 'state = "discharge"'))
    code, out, _ = run(capsys, "run", str(path))
    verdict = " ".join(out[out.index("verdict:"):out.index("key results")].split())
    assert verdict.startswith("verdict: PASS: 1 of 1 design checks pass PASS max_wall_normal_stress: ")
    assert "max_wall_normal_stress: 23.69 kPa against 40 kPa (59%, margin 16.31 kPa), governed by janssen [confirmed], discharge, at depth 12 m" in verdict
    assert "above the limit but not in the envelope: walters_switch gives 166.6 kPa at depth 12 m" in verdict
    assert "loads     discharge (passive state)" in out


def test_imperial_results_convert_back_exactly(capsys, tmp_path):
    """A scene in ft and pcf: its depth table in psf at 5 ft steps is the kPa table converted (1 psf = 0.04788025898 kPa, 1 ft = 0.3048 m)."""
    scene = tmp_path / "us.toml"
    scene.write_text(
        'title = "US bunker"\n[material]\nweight_density = "53 pcf"\ninternal_friction_angle = 30\n[wall]\nfriction_angle = 20\n'
        '[bunker]\ndiameter = "13 ft"\nheight = "40 ft"\n'
    )
    us, si = tmp_path / "us.csv", tmp_path / "si.csv"
    assert run(capsys, "run", str(scene), "--csv", str(us))[0] == 0  # --units auto: imperial, 5 ft steps
    assert run(capsys, "run", str(scene), "--csv", str(si), "--units", "kpa", "--step", "5 ft")[0] == 0
    import csv

    rows_us, rows_si = list(csv.DictReader(us.open())), list(csv.DictReader(si.open()))
    assert len(rows_us) == len(rows_si) > 0
    for a, b in zip(rows_us, rows_si):
        assert (a["depth_unit"], b["depth_unit"], a["method"], a["quantity"]) == ("ft", "m", b["method"], b["quantity"])
        assert float(a["depth"]) * 0.3048 == pytest.approx(float(b["depth"]), rel=1e-5)  # six significant figures in the file
        assert a["unit"] == "psf" and b["unit"] == "kPa"
        assert float(a["value"]) * 0.04788025898 == pytest.approx(float(b["value"]), rel=1e-5, abs=1e-9)
    assert {a["depth"] for a in rows_us} >= {"0", "5", "10", "40"}


def test_starting_the_cli_and_loading_the_plugins_does_not_import_scipy():
    """scipy takes about 1 s to import on the benchmark machine: the CLI, the registry and a retaining-wall run do without it,
    and the methods that need it import it when they run (docs/performance.md#the-cli-end-to-end)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "import silocheck.cli, silocheck.cli.run, silocheck.cli.text\n"
        "from silocheck.plugins import load_registry\n"
        "load_registry()\n"
        "print(sorted(m for m in sys.modules if m == 'scipy' or m.startswith('scipy.')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip() == "[]", out.stdout


def test_a_bin_run_does_not_import_scipy():
    """coal_bin runs the bin, hopper and bunker methods (exact_bunker, radial_field, jenike, ...) on the plain-float
    DOP853 and Brent of silocheck, so a bin run does not pay scipy's 1 s import (docs/performance.md#the-cli-end-to-end)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "import silocheck\n"
        "from silocheck.plugins import load_registry\n"
        "from silocheck.runner import run_scene\n"
        "reg = load_registry([])\n"
        f"scene = silocheck.load({str(EXAMPLES / 'coal_bin.toml')!r}, registry=reg)\n"
        "report = run_scene(scene, reg)\n"
        "print(sum(r.status == 'ok' for r in report.results))\n"
        "print(sorted(m for m in sys.modules if m == 'scipy' or m.startswith('scipy.')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    n_ok, imported = out.stdout.strip().splitlines()
    assert int(n_ok) >= 10 and imported == "[]", out.stdout
