"""silocheck: design checks for silos, bunkers, hoppers and retaining walls holding bulk solids."""

from silocheck.hookspecs import hookimpl

__version__ = "0.2.0"

__all__ = ["__version__", "hookimpl", "load", "run"]


def __getattr__(name: str):
    """``silocheck.run`` and ``silocheck.load`` (the Python API, :mod:`silocheck.api`), imported when first used."""
    if name in ("run", "load"):
        from silocheck import api

        return getattr(api, name)
    raise AttributeError(f"module 'silocheck' has no attribute {name!r}")
