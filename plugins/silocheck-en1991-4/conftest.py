"""How the package's doctests and tests find it: always this folder's source.

pytest collects the doctests of ``silocheck_en1991_4/*.py`` from this folder. If the package is
installed from a copy (``pip install ./plugins/silocheck-en1991-4``, the README's first command,
rather than ``-e``), ``import silocheck_en1991_4`` would find the installed copy, and every
doctest module would be an "import file mismatch" at collection. So this folder goes first on
``sys.path``, and a copy imported from elsewhere earlier in the run is dropped; the entry point,
which names the module, then loads this source too.

Installed (with or without ``-e``), the tests use the package as silocheck does, through its
entry point. Not installed (a checkout where only the core was installed),
``SILOCHECK_PLUGINS`` names the module, so ``silocheck.run`` loads it as a plugin by its module
path (docs/plugins.md, "How plugins are found").

This is the package's only conftest.py: a second one (in tests/) would be a second top-level
module named ``conftest`` and clash with this one.
"""

import sys
from importlib.metadata import entry_points
from pathlib import Path

import pytest

PACKAGE_ROOT = Path(__file__).resolve().parent
MODULE = "silocheck_en1991_4"

if str(PACKAGE_ROOT) not in sys.path:
    sys.path.insert(0, str(PACKAGE_ROOT))
_loaded = sys.modules.get(MODULE)
if _loaded is not None and Path(_loaded.__file__).resolve().parent != PACKAGE_ROOT / MODULE:
    for _name in [n for n in sys.modules if n == MODULE or n.startswith(MODULE + ".")]:
        del sys.modules[_name]

#: True when the distribution is installed with its entry point in the group "silocheck".
INSTALLED = any(ep.value.split(":")[0] == MODULE for ep in entry_points(group="silocheck"))


@pytest.fixture(autouse=True)
def _plugin_found(monkeypatch):
    """Without an installed entry point, load the package by its module path."""
    if not INSTALLED:
        monkeypatch.setenv("SILOCHECK_PLUGINS", MODULE)


@pytest.fixture(scope="session")
def registry():
    """The registry as `silocheck run` loads it, with en1991_4 registered."""
    from silocheck.plugins import load_registry

    reg = load_registry(environ=None if INSTALLED else {"SILOCHECK_PLUGINS": MODULE})
    if "en1991_4" not in reg.methods:
        pytest.fail(f"the method en1991_4 is not registered (loaded: {', '.join(reg.methods)})")
    return reg
