"""``silocheck bench --quick`` writes its files with the documented structure; the coarse stability maps have no NaN and no exception.

The tests check structure, not timings: a shared machine's timings vary by a factor of 2.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import pytest

from silocheck.bench import CSV_COLUMNS, write_bench
from silocheck.bench.stability import run_stability, write_stability
from silocheck.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def quick_bench(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    assert main(["bench", "--quick", "--out", str(out)]) == 0
    return out


def test_quick_bench_writes_json_csv_and_the_chart(quick_bench):
    doc = json.loads((quick_bench / "bench.json").read_text())
    assert doc["quick"] is True and doc["machine"]["cores"] >= 1 and doc["machine"]["python"]
    assert {s["group"] for s in doc["scenes"]} == {"wall", "bunker", "hopper", "bin"}
    for s in doc["scenes"]:
        assert s["all_methods_ms"] > 0 and s["methods_ok"], s["name"]
        assert bool(s["reference"]) == (s["group"] != "bin"), s["name"]  # every scene but a bin has a reference
    methods = {r["method"] for r in doc["runs"]}
    assert {"radial_field", "jenike", "exact_bunker", "coulomb_wedge", "janssen", "walker_hopper"} <= methods
    for r in doc["runs"]:
        assert r["runtime_ms"] > 0 and len(r["runs_ms"]) >= 1
        assert r["error"] is None or (math.isfinite(r["error"]) and r["error"] >= 0.0)
    # a curve through several accuracy settings for each numerical method, coarse to fine
    curves = {c["method"]: c["points"] for c in doc["curves"]}
    for m in ("radial_field", "jenike", "exact_bunker"):
        accs = [p["accuracy"] for p in curves[m]]
        assert len(accs) >= 3 and accs == sorted(accs, reverse=True), m
    assert {m["method"] for m in doc["markers"]} == methods
    assert doc["approximate_references"] and "hopper" in doc["references"]
    rows = list(csv.reader(io.StringIO((quick_bench / "bench.csv").read_text())))
    assert tuple(rows[0]) == CSV_COLUMNS and len(rows) == len(doc["runs"]) + 1
    svg = (quick_bench / "bench.svg").read_text()
    assert svg.startswith("<?xml") and "error against runtime" in svg and "itself approximate" in svg


def test_the_bench_pdf_holds_the_chart_and_a_row_per_method(quick_bench):
    """The benchmark through the report layer (issue 14: the report can include the chart)."""
    from pypdf import PdfReader

    doc = json.loads((quick_bench / "bench.json").read_text())
    text = " ".join(" ".join(page.extract_text() for page in PdfReader(quick_bench / "bench.pdf").pages).split())
    assert "speed against accuracy" in text and "Median runtime and error of each method" in text
    for m in doc["markers"]:
        assert m["method"] in text


def test_the_design_report_includes_the_chart_with_the_methods_of_its_run(quick_bench, tmp_path, capsys):
    """``silocheck run SCENE --pdf --xlsx --bench bench.json``: a section with the chart, the notes and a row per method that ran."""
    from openpyxl import load_workbook
    from pypdf import PdfReader

    pdf, xlsx = tmp_path / "r.pdf", tmp_path / "r.xlsx"
    bench = quick_bench / "bench.json"
    assert main(["run", str(EXAMPLES / "retaining_wall.toml"), "--pdf", str(pdf), "--xlsx", str(xlsx), "--bench", str(bench)]) in (0, 1)
    text = " ".join(" ".join(page.extract_text() for page in PdfReader(pdf).pages).split())
    assert "Speed against accuracy of the methods" in text and "Median runtime and error, the methods of this run" in text
    assert "Measured by 'silocheck bench --quick'" in text
    start = text.index("Median runtime and error, the methods of this run")
    section = text[start : text.index("Published sources", start)]  # up to the references section
    assert "coulomb_wedge" in section and "walker_hopper" not in section  # a wall runs no hopper method
    rows = list(load_workbook(xlsx)["benchmark"].iter_rows(values_only=True))
    header = rows.index(("method", "runtime [ms]", "error [-]", "scenes", "scenes with an exact reference"))
    assert "coulomb_wedge" in [r[0] for r in rows[header + 1 :]] and isinstance(rows[header + 1][1], float)
    # the same section in the report of a saved run
    capsys.readouterr()
    main(["run", str(EXAMPLES / "retaining_wall.toml"), "--json"])
    (tmp_path / "run.json").write_text(capsys.readouterr().out, encoding="utf-8")
    assert main(["report", str(tmp_path / "run.json"), "--pdf", str(tmp_path / "again.pdf"), "--bench", str(bench)]) in (0, 1)
    again = " ".join(" ".join(page.extract_text() for page in PdfReader(tmp_path / "again.pdf").pages).split())
    assert "Median runtime and error, the methods of this run" in again
    # --bench without a report, or a file that is no benchmark, is a clear error
    capsys.readouterr()
    assert main(["run", str(EXAMPLES / "retaining_wall.toml"), "--bench", str(bench)]) == 2
    assert "give --pdf FILE and/or --xlsx FILE with it" in capsys.readouterr().err
    (tmp_path / "x.json").write_text('{"runs": []}', encoding="utf-8")
    assert main(["run", str(EXAMPLES / "retaining_wall.toml"), "--pdf", str(pdf), "--bench", str(tmp_path / "x.json")]) == 2
    assert "not a benchmark of 'silocheck bench' (no silocheck_version" in capsys.readouterr().err
    assert main(["run", str(EXAMPLES / "retaining_wall.toml"), "--pdf", str(pdf), "--bench", str(tmp_path / "none.json")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_the_chart_is_the_same_from_the_saved_document(quick_bench, tmp_path):
    doc = json.loads((quick_bench / "bench.json").read_text())
    write_bench(doc, tmp_path)
    assert (tmp_path / "bench.svg").read_text() == (quick_bench / "bench.svg").read_text()


def test_coarse_stability_maps_have_no_nan_and_no_exception_for_any_method(registry, tmp_path):
    summary, tables = run_stability(coarse=True, registry=registry, workers=2)
    covered = set()
    for name, m in summary["maps"].items():
        for method, info in m["methods"].items():
            assert info["nan"] == 0, (name, method)
            assert info["internal_errors"] == [], (name, method, info["internal_errors"][:1])
            assert info["counts"].get("exception", 0) == 0, (name, method)
            if info["applicable"]:
                covered.add(method)
    # every loaded method is exercised somewhere (an ok or a failed point), so every method is covered
    assert covered == set(registry.methods), set(registry.methods) - covered
    # the hard places are on the grid: a wall rougher than the solid is a clean input error row (cohesionless bunker),
    # a fully rough wall fails the radial field with its reason, the mass-flow limit stops it
    bunker = summary["maps"]["bunker-phi-phiw"]["methods"]["janssen"]["counts"]
    assert bunker.get("input error", 0) > 0
    radial = summary["maps"]["cone-alpha-phiw"]["methods"]["radial_field"]["reasons"]
    assert any("wall is a characteristic" in r for r in radial) and any("mass-flow limit" in r for r in radial)
    paths = write_stability(summary, tables, tmp_path)
    assert (tmp_path / "stability.json").exists() and any(p.name == "stability-cone-alpha-phiw-radial_field.svg" for p in paths)


def test_the_eta_line_of_the_hopper_maps_is_where_walters_eta_reaches_delta():
    """The overlay drawn on the (alpha, phi_w) maps: at each of its points walker_hopper's eta (Nedderman (1992) eq. 5.8.22) equals delta."""
    from silocheck.bench.stability import BASES, eta_equals_phi_line, maps
    from silocheck.theory.hoppers import walker_hopper_parameters

    cone = next(m for m in maps(coarse=True) if m.name == "cone-alpha-phiw")
    delta = BASES["cone"]["material"]["internal_friction_angle"]
    line = eta_equals_phi_line(cone, [0.0, 10.0, 20.0, 30.0, 40.0, 45.0, 50.0])
    assert [p for _, p in line] == [0.0, 10.0, 20.0, 30.0, 40.0]  # none for a fully rough wall or beyond it
    for alpha, phi_w in line:
        params = walker_hopper_parameters(delta, phi_w, alpha, "conical", 1)
        assert params.eta == pytest.approx(delta, abs=1e-9) and params.zeta == pytest.approx(90.0 + delta, abs=1e-9)
        off = walker_hopper_parameters(delta, phi_w, alpha - 2.0, "conical", 1)
        assert off.eta < delta - 1e-3  # below the line eta is short of delta
