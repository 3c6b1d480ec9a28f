"""The Python API: what ``silocheck run`` does, for notebooks and scripts.

>>> import silocheck
>>> report = silocheck.run("examples/wheat_bunker.toml")          # doctest: +SKIP
>>> report.failed_checks, report.rows()[:2]                        # doctest: +SKIP

A scene is a scene file's path, a dict in scene-file units (kN/m^3, kPa, m, deg, or strings
with their unit, as in TOML), or a :class:`silocheck.models.scene.Scene`. The result is the
same :class:`silocheck.models.result.RunReport` the CLI prints with ``--json``: ``to_json()``
gives that document, and ``rows()``, ``profile_rows()`` and ``check_rows()`` give plain tables
(lists of dicts), with no pandas needed. Bad input raises :class:`silocheck.errors.SceneError`
(or another :class:`silocheck.errors.SilocheckError`) with the same one-sentence message as
the CLI; a method that fails is a result with status "failed", not an exception.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from os import PathLike
from pathlib import Path
from typing import Any

from silocheck.errors import SceneError
from silocheck.labdata.store import using_store
from silocheck.models.result import RunReport
from silocheck.models.scene import Scene
from silocheck.plugins import Registry, load_registry
from silocheck.runner import run_scene
from silocheck.scene_io import load_scene, scene_from_dict

SceneLike = str | PathLike[str] | Mapping[str, Any] | Scene


def _registry(registry: Registry | None, plugins_dir: Iterable[str | PathLike[str]]) -> Registry:
    return registry if registry is not None else load_registry(list(plugins_dir))


def load(scene: SceneLike, *, db: str | PathLike[str] | None = None, plugins_dir: Iterable[str | PathLike[str]] = (), registry: Registry | None = None) -> Scene:
    """The validated scene (material names resolved against the library and the user store ``db``).

    Parameters
    ----------
    scene : path, dict or Scene
        A scene file (TOML), a dict in scene-file units, or a Scene (returned as it is).
    db : path, optional
        The user store of imported materials (default: ``SILOCHECK_DB``, else the user's data folder).
    plugins_dir : paths, optional
        Folders of office plugins (``*.py``), as ``--plugins-dir``.
    registry : Registry, optional
        A registry already loaded (``silocheck.plugins.load_registry()``), to load plugins once
        for many scenes.
    """
    if isinstance(scene, Scene):
        return scene
    reg = _registry(registry, plugins_dir)
    with using_store(db):
        if isinstance(scene, Mapping):
            return scene_from_dict(dict(scene), reg.materials)
        if isinstance(scene, str | PathLike):
            return load_scene(Path(scene), reg.materials)
    raise SceneError(f"a scene is a file path, a dict of scene tables or a Scene, not {type(scene).__name__}")


def run(
    scene: SceneLike,
    *,
    methods: Sequence[str] | None = None,
    db: str | PathLike[str] | None = None,
    plugins_dir: Iterable[str | PathLike[str]] = (),
    registry: Registry | None = None,
    charts: bool = False,
    time_limit: float | None = None,
) -> RunReport:
    """Run every applicable method (or only ``methods``) on a scene: ``silocheck run`` as a function.

    Parameters
    ----------
    scene : path, dict or Scene
        As for :func:`load`.
    methods : sequence of str, optional
        Method ids to run (``--methods``); the report then says it cannot be signed on them.
    db, plugins_dir, registry
        As for :func:`load`.
    charts : bool
        Keep the chart data the reports draw (``--charts yes``).
    time_limit : float, optional
        Time limit of each method [s] (``--time-limit``).

    Returns
    -------
    RunReport
        Results of every method, the checks, warnings, the resolved scene and its hashes.
    """
    reg = _registry(registry, plugins_dir)
    with using_store(db):
        resolved = load(scene, registry=reg)
        return run_scene(resolved, reg, methods=methods, charts=charts, time_limit=time_limit)
