"""Running the scenes of a sweep: chunks, the worker, and the executors (serial, a local process pool, Dask).

The scenes are cut into chunks that depend only on the spec (never on the executor or the
number of workers), and a chunk always runs the same way: its hopper mass-flow limits are
solved first as one family (:mod:`silocheck.sweep.family`), then its scenes one by one, every
method guarded by the runner (:func:`silocheck.runner.run_method`). So the serial run, the
local pool and a Dask cluster give the same table, row for row.

A scene never stops the sweep: whatever happens to it becomes its row (a method's status and
reason; a scene whose run raised is ``scene.status = "error"`` with the reason).
"""

from __future__ import annotations

import math
import os
import signal
import time
from collections.abc import Iterator, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

from silocheck.context import SharedSolves
from silocheck.errors import MethodFailed, SceneError
from silocheck.labdata.store import using_store
from silocheck.plugins import Registry, load_registry
from silocheck.runner import evaluate_checks, method_options, run_method, select_methods
from silocheck.scene_io import scene_from_dict
from silocheck.sweep.family import FAMILY_METHODS, family_key, seed_fields, seed_limits

EXECUTORS = ("local", "serial", "dask")

#: Scenes per chunk: n/64, between 4 and 40 (so the limits of neighbouring phi_w share a family, and a pool has work to spread).
CHUNK_MIN, CHUNK_MAX, CHUNK_PARTS = 4, 40, 64


@dataclass(frozen=True)
class Job:
    """One chunk of scenes and how to run them (plain data: it travels to a worker process or a Dask worker)."""

    scenes: tuple[tuple[int, dict], ...]  #: (scene number, scene tables in scene-file units)
    source: str  #: the base scene file (for the scenes' source_path)
    methods: tuple[str, ...]
    collect: tuple[str, ...]
    time_limit: float | None = None
    plugins_dir: tuple[str, ...] = ()
    db: str | None = None
    share: bool = True  #: solve the chunk's mass-flow limits as one family and share solves between its scenes


@dataclass
class ChunkResult:
    """The rows of one chunk (by scene number), the units of the collected values, and what was shared."""

    rows: dict[int, dict[str, Any]]
    units: dict[str, str] = field(default_factory=dict)
    seeded: int = 0
    seconds: float = 0.0


def chunks(entries: Sequence, size: int | None = None) -> list[list]:
    """Cut the runnable entries into chunks, hopper scenes of one (delta, shape) together, sorted by phi_w then the rest.

    The chunking depends only on the entries, so every executor runs the same chunks.
    """
    size = size or max(CHUNK_MIN, min(CHUNK_MAX, math.ceil(len(entries) / CHUNK_PARTS)))

    def order(e):
        key = family_key(e.scene)
        return (0, key[1], key[0], key[2], e.index) if key is not None else (1, "", 0.0, 0.0, e.index)

    ordered = sorted(entries, key=order)
    return [ordered[i : i + size] for i in range(0, len(ordered), size)]


# ------------------------------------------------------------------------------------------------
# The worker
# ------------------------------------------------------------------------------------------------

_REGISTRIES: dict[tuple[str, ...], Registry] = {}


def _registry(plugins_dir: tuple[str, ...]) -> Registry:
    """The registry of this worker process (loaded once per set of plugin folders)."""
    if plugins_dir not in _REGISTRIES:
        _REGISTRIES[plugins_dir] = load_registry(list(plugins_dir))
    return _REGISTRIES[plugins_dir]


def collect_value(name: str, results: dict, checks: list) -> tuple[Any, str | None]:
    """(value, unit) of a collected name from one scene's results; (None, None) where there is none."""
    parts = name.split(".")
    if parts[0] == "checks":
        found = next((c for c in checks if c.name == parts[1]), None)
        return (found.verdict if found is not None else None), None
    r = results.get(parts[0])
    if r is None:
        return None, None
    if parts[1] == "status":
        return r.status, None
    if parts[1] == "reason":
        return r.reason, None
    if r.status != "ok":
        return None, None
    if parts[1] == "values":
        return r.values.get(parts[2]), (r.units.get(parts[2]) or None)
    prof = r.profiles.get(parts[2])
    if prof is None or not prof.y:
        return None, None
    return float(max(prof.y)), (prof.unit or None)


def _scene_row(job: Job, registry: Registry, scene, shared: SharedSolves) -> tuple[dict[str, Any], dict[str, str]]:
    results = {}
    for method_id in job.methods:
        method = registry.methods[method_id]
        results[method_id] = run_method(
            method,
            scene,
            registry.method_plugins.get(method_id),
            shared=shared if job.share else SharedSolves(),
            time_limit=job.time_limit,
            materials=registry.materials,
        )
    checks = evaluate_checks(scene, registry, list(results.values())) if any(c.startswith("checks.") for c in job.collect) else []
    row: dict[str, Any] = {"scene.status": "ok", "scene.reason": None}
    units: dict[str, str] = {}
    for name in job.collect:
        value, unit = collect_value(name, results, checks)
        row[name] = value
        if unit:
            units[name] = unit
    for method_id, r in results.items():
        row[f"{method_id}.status"] = r.status
        row[f"{method_id}.reason"] = r.reason
    return row, units


def _field_rtols(registry: Registry, methods: Sequence[str], scenes) -> set[float]:
    """The rtol each family method asks its passive radial field for on these scenes (its option, or the scene's accuracy)."""
    out = set()
    for scene in scenes:
        for method_id in FAMILY_METHODS:
            if method_id in methods:
                try:
                    options = method_options(registry.methods[method_id], scene)
                except (SceneError, MethodFailed):
                    continue
                if getattr(options, "state", "passive") == "passive" and hasattr(options, "rtol"):
                    out.add(float(options.rtol))
    return out


def run_chunk(job: Job) -> ChunkResult:
    """Run one chunk (in whichever process it lands): its family of limits, then its scenes.

    Never raises for a scene: a scene that cannot be run is a row with ``scene.status = "error"``.
    """
    t0 = time.perf_counter()
    registry = _registry(job.plugins_dir)
    out = ChunkResult(rows={})
    with using_store(job.db):
        scenes = {}
        for index, data in job.scenes:
            try:
                scenes[index] = scene_from_dict(data, registry.materials, job.source)
            except SceneError as exc:  # validated before the run; a changed material store could still do it
                out.rows[index] = {"scene.status": "invalid", "scene.reason": str(exc)}
        shared = SharedSolves()
        if job.share and any(m in FAMILY_METHODS for m in job.methods):
            try:
                rtols = _field_rtols(registry, job.methods, scenes.values())  # the methods pass their rtol to the limit: seed under the same keys
                out.seeded = seed_limits(shared, scenes.values(), rtols)
                out.seeded += seed_fields(shared, scenes.values(), rtols)
            except Exception:  # noqa: BLE001 - a family that fails leaves every scene to solve its own limit and field
                shared = SharedSolves()
        for index, scene in scenes.items():
            try:
                row, units = _scene_row(job, registry, scene, shared)
            except Exception as exc:  # noqa: BLE001 - one scene never stops the sweep
                row, units = {"scene.status": "error", "scene.reason": f"internal error: {type(exc).__name__}: {exc}"}, {}
            out.rows[index] = row
            out.units.update(units)
    out.seconds = time.perf_counter() - t0
    return out


# ------------------------------------------------------------------------------------------------
# Executors
# ------------------------------------------------------------------------------------------------


def _ignore_sigint() -> None:  # pragma: no cover - runs in the pool's worker processes
    """Worker processes leave Ctrl-C to the parent, which stops the pool."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def default_workers() -> int:
    """The number of local worker processes by default: the core count."""
    return os.cpu_count() or 1


def execute(
    jobs: Sequence[Job], executor: str = "local", workers: int | None = None, scheduler: str | None = None, pool: Executor | None = None
) -> Iterator[ChunkResult]:
    """Run the jobs and yield each chunk's result as it finishes (in any order).

    Parameters
    ----------
    executor : str
        "serial" (this process), "local" (a pool of ``workers`` processes, default the core
        count) or "dask" (Dask distributed: the scheduler at ``scheduler``, e.g.
        "tcp://10.0.0.5:8786", or a LocalCluster of ``workers`` processes when it is None).
    pool : concurrent.futures.Executor, optional
        A local pool to use (and leave open) instead of starting one (:func:`local_pool`), for
        many sweeps in a row.

    A KeyboardInterrupt while waiting stops the workers (the pool's processes are ended, Dask
    futures are cancelled) and propagates; the chunks yielded before it are kept by the caller.
    """
    if executor not in EXECUTORS:
        raise SceneError(f"--executor {executor!r} is not one of {', '.join(EXECUTORS)}")
    if executor == "serial" or (executor == "local" and pool is None and (workers == 1 or len(jobs) <= 1)):
        for job in jobs:
            yield run_chunk(job)
        return
    if executor == "local":
        if pool is not None:
            yield from _on_pool(pool, jobs)
            return
        own = local_pool(min(workers or default_workers(), len(jobs)))
        try:
            yield from _on_pool(own, jobs)
        finally:
            own.shutdown(wait=False, cancel_futures=True)
        return
    yield from _dask(jobs, workers, scheduler)


def local_pool(workers: int | None = None) -> ProcessPoolExecutor:
    """A pool of worker processes (spawned: the runner uses threads, and a forked child of a threaded parent may deadlock)."""
    import multiprocessing

    return ProcessPoolExecutor(workers or default_workers(), mp_context=multiprocessing.get_context("spawn"), initializer=_ignore_sigint)


def _on_pool(pool: Executor, jobs: Sequence[Job]) -> Iterator[ChunkResult]:
    futures = [pool.submit(run_chunk, job) for job in jobs]
    try:
        for future in as_completed(futures):
            yield future.result()
    except BrokenProcessPool as exc:
        raise SceneError(
            f"the worker processes of the local pool stopped ({exc}): run with --executor serial, or from a script file "
            "(a pool cannot start from code read from standard input)"
        ) from None
    except BaseException:
        for f in futures:
            f.cancel()
        for process in list((getattr(pool, "_processes", None) or {}).values()):  # end the chunks still running
            process.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise


def dask_available() -> str | None:
    """None if Dask distributed can be imported, else why not (with the install command)."""
    try:
        import dask.distributed  # noqa: F401
    except ImportError as exc:
        return f"Dask distributed is not installed ({exc}): pip install 'silocheck[dask]'"
    return None


def _dask(jobs: Sequence[Job], workers: int | None, scheduler: str | None) -> Iterator[ChunkResult]:
    missing = dask_available()
    if missing:
        raise SceneError(f"--executor dask: {missing}")
    from dask.distributed import Client, LocalCluster
    from dask.distributed import as_completed as dask_completed

    cluster = None
    try:
        if scheduler:
            client = Client(scheduler)  # Dask's own connect timeout (distributed.comm.timeouts.connect, 30 s by default)
        else:
            cluster = LocalCluster(n_workers=workers or default_workers(), threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
    except OSError as exc:
        raise SceneError(f"--scheduler {scheduler}: cannot reach the Dask scheduler ({exc})") from None
    futures = []
    try:
        futures = client.map(run_chunk, list(jobs), pure=False)
        for future in dask_completed(futures):
            yield future.result()
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def progress_line(done: int, total: int, started: float) -> str:
    """'[done/total scenes] rate, time left' for stderr."""
    elapsed = max(time.perf_counter() - started, 1e-9)
    rate = done / elapsed
    left = (total - done) / rate if rate > 0 else math.inf
    eta = "?" if not math.isfinite(left) else f"{int(left // 60)}:{int(left % 60):02d}"
    return f"[{done}/{total} scenes] {rate:.3g} scenes/s, {eta} left"



def method_ids(registry: Registry, methods: Sequence[str] | None) -> tuple[str, ...]:
    """The methods a sweep runs, in registry order."""
    return tuple(select_methods(registry, methods))
