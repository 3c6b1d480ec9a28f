"""The Python API (``silocheck.run``, ``silocheck.load``) gives what the CLI gives, and plain tables of it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import silocheck
from silocheck.cli import main
from silocheck.errors import SceneError
from silocheck.models.result import RunReport
from tests.unit.test_docs import README, _blocks

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "wheat_bunker.toml"
BUNKER = {"material": {"name": "wheat"}, "wall": {"friction_angle": 20}, "bunker": {"diameter": 4.0, "height": 12.0}}


def test_run_gives_the_results_the_cli_prints(capsys, registry):
    report = silocheck.run(EXAMPLE, registry=registry)
    assert main(["run", str(EXAMPLE), "--json", "--charts", "no"]) == 0
    cli = json.loads(capsys.readouterr().out)
    assert report.hashes["results"] == cli["hashes"]["results"] and report.hashes["scene"] == cli["hashes"]["scene"]
    assert RunReport.model_validate_json(report.to_json()).hashes == report.hashes  # to_json round-trips


def test_a_dict_a_path_and_a_scene_give_the_same_run(registry):
    scene = silocheck.load(BUNKER, registry=registry)
    by_dict = silocheck.run(BUNKER, registry=registry, methods=["janssen", "walker"])
    by_scene = silocheck.run(scene, registry=registry, methods=["janssen", "walker"])
    assert by_dict.hashes["results"] == by_scene.hashes["results"]
    assert by_dict.result("janssen").values["K"] == pytest.approx(1 / 3)  # Rankine K_A for phi = 30 deg (EN wheat, phi_im)


def test_tables_are_plain_rows(registry):
    report = silocheck.run(EXAMPLE, registry=registry)
    rows = report.rows()
    k = next(r for r in rows if r["method"] == "janssen" and r["name"] == "K")
    assert (k["unit"], k["symbol"], k["value"]) == ("-", "K", pytest.approx(1 / 3)) and "ratio" in k["meaning"]
    not_run = [r for r in rows if r["status"] != "ok"]
    assert not_run and all(r["value"] for r in not_run)  # the reason
    profile = report.profile_rows("janssen", "wall_normal_stress")
    assert profile[0] == {"depth": 0.0, "wall_normal_stress": 0.0} and len(profile) == len(report.result("janssen").profiles["wall_normal_stress"].x)
    checks = report.check_rows()
    assert [c["name"] for c in checks] == [c.name for c in report.checks] and {"verdict", "utilisation", "governing_method"} <= set(checks[0])
    with pytest.raises(KeyError, match="no result of method 'nope'"):
        report.result("nope")
    with pytest.raises(KeyError, match="has no profile 'nope'"):
        report.profile_rows("janssen", "nope")


def test_bad_input_raises_the_cli_message(registry):
    with pytest.raises(SceneError, match=r"bunker\.diameter"):
        silocheck.run({**BUNKER, "bunker": {"diameter": -1.0, "height": 12.0}}, registry=registry)
    with pytest.raises(SceneError, match="a scene is a file path, a dict of scene tables or a Scene, not int"):
        silocheck.load(42, registry=registry)


def test_the_readme_example_runs(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    code = _blocks(README, "python")[1]
    assert "silocheck.run(" in code
    exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "max_wall_normal_stress pass" in out and "0.333" in out


def test_run_reads_the_scene_from_standard_input():
    out = subprocess.run(
        [sys.executable, "-m", "silocheck", "run", "-", "--json", "--charts", "no"],
        input=EXAMPLE.read_bytes(),
        capture_output=True,
        cwd=ROOT,
        env={"PATH": "", "SILOCHECK_PLUGINS": "", "SILOCHECK_DB": "/nonexistent-silocheck-test-store/materials.db"},
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["scene_file"] == "(standard input)" and doc["title"].startswith("Wheat bunker")


def test_json_of_plugins_and_materials(capsys):
    assert main(["plugins", "--json"]) == 0
    plugins = json.loads(capsys.readouterr().out)
    assert any(p["name"] == "silocheck_methods.janssen" and "register_methods" in p["hooks"] for p in plugins)
    assert main(["materials", "list", "--json"]) == 0
    sources = json.loads(capsys.readouterr().out)
    assert [s["name"] for s in sources][:2] == ["lab", "en1991-4"] and any(e["id"] == "en1991-4/wheat" for e in sources[1]["entries"])
    assert main(["materials", "show", "wheat", "--json"]) == 0
    wheat = json.loads(capsys.readouterr().out)
    assert wheat["entry"]["id"] == "wheat" and "internal_friction_angle" in wheat["scene_values"]
    assert "en1991-4/wheat" in wheat["scene_values"]["internal_friction_angle"]["provenance"]


def test_json_of_methods(capsys):
    assert main(["methods", "--json", "--scene", str(EXAMPLE), "--outputs"]) == 0
    methods = {m["id"]: m for m in json.loads(capsys.readouterr().out)}
    assert methods["janssen"]["applies"] is True and methods["rankine"]["applies"] is False
    assert "retaining_wall" in methods["rankine"]["why_not"]
    assert any(o["name"] == "K" and o["unit"] == "-" for o in methods["janssen"]["outputs"])
