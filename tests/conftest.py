"""Shared fixtures: an isolated plugin registry and scene builders."""

from __future__ import annotations

import copy
import importlib.util

import pytest

from silocheck.plugins import load_registry
from silocheck.scene_io import scene_from_dict

#: A bunker scene in scene-file (display) units; tests copy and modify it.
BUNKER = {
    "title": "test bunker",
    "material": {"weight_density": 8.0, "internal_friction_angle": 30.0},
    "wall": {"friction_angle": 20.0},
    "bunker": {"section": "circular", "diameter": 2.0, "height": 5.0},
}


#: What the test extras add that the tests import (pyproject.toml [project.optional-dependencies] test).
TEST_EXTRAS = ("pypdf", "hypothesis")


def pytest_configure(config):
    """One clear message, not a collection error per module, when the test extras are not installed."""
    missing = [name for name in TEST_EXTRAS if importlib.util.find_spec(name) is None]
    if missing:
        raise pytest.UsageError(
            f"the tests need silocheck's test extras (not installed: {', '.join(missing)}): "
            "pip install -e '.[test]' -e ./plugins/silocheck-en1991-4 (the README's second command)"
        )


@pytest.fixture(autouse=True)
def _no_external_plugins(monkeypatch):
    """Tests see the built-ins only, whatever is installed in the environment."""
    monkeypatch.setenv("SILOCHECK_PLUGINS", "")


@pytest.fixture(autouse=True)
def _no_user_store(monkeypatch):
    """Tests never read or write the user's store of imported materials: a test that needs one passes its own."""
    monkeypatch.setenv("SILOCHECK_DB", "/nonexistent-silocheck-test-store/materials.db")


@pytest.fixture(scope="session")
def registry():
    """Built-in plugins only."""
    return load_registry(environ={"SILOCHECK_PLUGINS": ""})


@pytest.fixture
def make_scene(registry):
    """make_scene(**tables) -> Scene built from BUNKER with tables replaced or merged."""

    def build(base=BUNKER, **changes):
        data = copy.deepcopy(base)
        for key, value in changes.items():
            if value is None:
                data.pop(key, None)
            elif isinstance(value, dict) and isinstance(data.get(key), dict):
                merged = {**data[key], **value}
                data[key] = {k: v for k, v in merged.items() if v is not None}
            else:
                data[key] = value
        return scene_from_dict(data, registry.materials)

    return build
