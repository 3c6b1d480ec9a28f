"""A sweep gives the same table serially, on the local pool and on Dask; failures are rows; Ctrl-C keeps finished rows."""

from __future__ import annotations

import csv
import io
import json

import pytest

from silocheck.cli import main
from silocheck.sweep import engine, read_spec, run_sweep, sweep_plot
from silocheck.sweep.engine import dask_available


def test_serial_local_pool_and_dask_give_the_same_table(spec_file):
    spec = read_spec(spec_file())
    serial = run_sweep(spec, executor="serial")
    pool = run_sweep(spec, executor="local", workers=2)
    assert serial.records() == pool.records()
    assert [r["scene"] for r in serial.rows] == [1, 2, 3, 4, 5, 6]
    assert {r["jenike.status"] for r in serial.rows} == {"ok"}
    assert serial.units["radial_field.peak.wall_normal_stress"] == "kPa"
    # the 30 deg wall with the 20 deg cone is beyond the mass-flow limit: a row with the reason, not a crash
    beyond = next(r for r in serial.rows if r["hopper.half_angle"] == 20 and r["wall.friction_angle"] == 30.0)
    assert beyond["radial_field.status"] == "not_applicable" and "mass-flow limit" in beyond["radial_field.reason"]
    assert beyond["radial_field.peak.wall_normal_stress"] is None
    missing = dask_available()
    if missing:  # the test extra installs it; only a bare environment lacks it
        pytest.skip(missing)
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None) as cluster:
        on_dask = run_sweep(spec, executor="dask", scheduler=cluster.scheduler_address)
    assert on_dask.records() == serial.records()


def test_sharing_solves_changes_no_status_and_the_numbers_only_within_the_solver_accuracy(spec_file):
    spec = read_spec(spec_file())
    shared = run_sweep(spec, executor="serial")
    alone = run_sweep(spec, executor="serial", share=False)
    assert shared.seeded == 4 and alone.seeded == 0  # 3 limits in one family, and the field beyond the mass-flow limit
    for a, b in zip(shared.records(), alone.records(), strict=True):
        for key, value in a.items():
            if isinstance(value, float):
                assert value == pytest.approx(b[key], rel=1e-6), key  # the limits are solved to 1e-7 rad
            else:
                assert value == b[key], key


FAULTY = '''
from silocheck import hookimpl
from silocheck.methods import Applicability, Method, NoOptions, value


class Boom(Method):
    id = "boom"
    title = "raises for steep walls"
    references = ("none",)
    applicability = Applicability(scenes=("hopper",))
    confidence = "uncertain"
    Options = NoOptions
    outputs = (value("x", "dimensionless", "x", "a number"),)

    def compute(self, ctx):
        if ctx.scene.hopper.half_angle > 15:
            raise RuntimeError("kaboom")
        ctx.out.value("x", 1.0)


@hookimpl
def register_methods(register):
    register(Boom())
'''


def test_a_failing_scene_is_a_row_with_its_status_and_reason(spec_file, tmp_path):
    plugins = tmp_path / "plugins"
    plugins.mkdir()
    (plugins / "boom.py").write_text(FAULTY, encoding="utf-8")
    path = spec_file()
    path.write_text(path.read_text().replace('methods = ["jenike",', 'methods = ["boom", "jenike",'), encoding="utf-8")
    table = run_sweep(read_spec(path), executor="local", workers=2, plugins_dir=[str(plugins)])
    assert len(table.rows) == 6
    for r in table.rows:
        if r["hopper.half_angle"] > 15:
            assert r["boom.status"] == "failed" and "kaboom" in r["boom.reason"]
        else:
            assert r["boom.status"] == "ok"
        assert r["jenike.status"] == "ok" and r["scene.status"] == "ok"


def test_ctrl_c_stops_and_keeps_the_finished_rows(spec_file, monkeypatch, tmp_path, capsys):
    real = engine.run_chunk
    spec = spec_file()

    def first_then_interrupt(jobs, *args, **kwargs):
        yield real(jobs[0])
        raise KeyboardInterrupt

    import silocheck.sweep as sweep

    monkeypatch.setattr(sweep, "execute", first_then_interrupt)
    monkeypatch.setattr(engine, "CHUNK_MIN", 2)
    monkeypatch.setattr(engine, "CHUNK_MAX", 2)
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--executor", "serial"]) == 130
    assert "interrupted: 2 of 6 scenes finished" in capsys.readouterr().err
    rows = list(csv.DictReader(io.StringIO((out / "sweep.csv").read_text())))
    assert len(rows) == 2 and {r["scene.status"] for r in rows} == {"ok"}


def test_the_cli_writes_csv_xlsx_svg_and_prints_json(spec_file, tmp_path, capsys):
    from openpyxl import load_workbook

    out = tmp_path / "out"
    spec = spec_file()
    code = main(["sweep", str(spec), "--out", str(out), "--executor", "serial", "--json", "--chart", "jenike.values.flow_factor"])
    assert code == 0
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    assert doc["complete"] is True and doc["n_scenes"] == 6 and len(doc["rows"]) == 6
    assert doc["columns"][:3] == ["scene", "hopper.half_angle", "wall.friction_angle"]
    assert doc["units"]["jenike.values.mass_flow_limit"] == "deg"
    assert "wrote" in captured.err  # stdout carries only the JSON
    header = (out / "sweep.csv").read_text().splitlines()[0].split(",")
    assert "jenike.values.mass_flow_limit [deg]" in header and header[-2:] == ["scene.status", "scene.reason"]
    ws = load_workbook(out / "sweep.xlsx")["sweep"]
    assert ws.max_row == 7 and isinstance(ws.cell(2, 2).value, int | float)
    svg = (out / "sweep.svg").read_text()
    assert svg.startswith("<?xml") and "jenike.values.flow_factor" in svg


def test_one_axis_draws_lines_and_a_status_draws_a_map_of_classes(spec_file):
    table = run_sweep(read_spec(spec_file()), executor="serial")
    lines = sweep_plot(table, "jenike.values.flow_factor", series="lines")
    assert [s.label for s in lines.series] == ["wall.friction_angle = 10", "wall.friction_angle = 20", "wall.friction_angle = 30"]
    classes = sweep_plot(table, "radial_field.status")
    labels = [s.label for s in classes.series]
    assert labels[0] == "ok (5)" and labels[1].startswith("not applicable")


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_the_cli_runs_a_sweep_on_a_separately_started_dask_scheduler_and_worker(spec_file, tmp_path, capsys):
    """``--executor dask --scheduler ADDRESS``: a scheduler and a worker started as their own processes (``dask scheduler``,
    ``dask worker``), as on a cluster, give the table of the serial run; an unreachable address is a clear error."""
    import os
    import subprocess
    import sys
    import time

    missing = dask_available()
    if missing:
        pytest.skip(missing)
    spec = spec_file()
    serial = run_sweep(read_spec(spec), executor="serial")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = [sys.executable, "-c", "import sys; from dask.__main__ import main; sys.argv[0] = 'dask'; main()"]  # the `dask` command
    logs = tmp_path / "dask.log"
    with open(logs, "w", encoding="utf-8") as log:
        env = dict(os.environ)
        procs = [subprocess.Popen([*dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"], stdout=log, stderr=log, env=env)]
        try:
            procs.append(
                subprocess.Popen(
                    [*dask, "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1"],
                    stdout=log,
                    stderr=log,
                    env=env,
                    cwd=tmp_path,
                )
            )
            from dask.distributed import Client

            deadline = time.monotonic() + 120
            while True:  # wait until the worker has joined the scheduler
                try:
                    with Client(address, timeout="5s") as client:
                        if client.scheduler_info()["workers"]:
                            break
                except OSError:
                    pass
                assert time.monotonic() < deadline, logs.read_text()
                time.sleep(0.5)
            out = tmp_path / "out"
            code = main(["sweep", str(spec), "--out", str(out), "--executor", "dask", "--scheduler", address, "--json"])
            assert code == 0, logs.read_text()
            doc = json.loads(capsys.readouterr().out)
            assert doc["complete"] is True and len(doc["rows"]) == 6
            assert [{k: r[k] for k in doc["columns"]} for r in doc["rows"]] == json.loads(json.dumps(serial.records()))
        finally:
            for p in reversed(procs):
                p.terminate()
            for p in procs:
                try:
                    p.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    p.kill()
    # the scheduler is gone: the same command is a clear error naming the address, not a traceback
    import dask

    with dask.config.set({"distributed.comm.timeouts.connect": "2s"}):  # what DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT=2s sets
        code = main(["sweep", str(spec), "--out", str(tmp_path / "out2"), "--executor", "dask", "--scheduler", address])
    assert code != 0
    err = capsys.readouterr().err
    assert f"--scheduler {address}: cannot reach the Dask scheduler" in err
