"""Plain tables of a run: profiles read at round depths, for the terminal, CSV files and notebooks.

A bin's profiles jump at the transition (the vertical part above, the hopper below), so a
depth table has two rows there, "above" and "below". :func:`value_at` reads a profile at a
depth on the side asked for; the reports use it for their key-depth tables too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from silocheck.models.result import Profile, RunReport

#: The profiles of a depth table, in this order.
DEPTH_PROFILES = ("wall_normal_stress", "wall_shear_stress", "vertical_stress")


def profile_pieces(profile: Profile) -> list[tuple[np.ndarray, np.ndarray]]:
    """Pieces of a profile between repeated abscissae (a bin's profile jumps at the transition)."""
    x, y = np.asarray(profile.x), np.asarray(profile.y)
    cuts = [i + 1 for i in range(len(x) - 1) if x[i + 1] <= x[i]]
    return [(x[a:b], y[a:b]) for a, b in zip([0, *cuts], [*cuts, len(x)], strict=True) if b - a >= 1]


def value_at(profile: Profile, depth: float, side: str = "below", span: tuple[float, float] | None = None) -> float | None:
    """The profile at a depth (linear between points); at a jump, the value just above or just below.

    "above" needs a piece reaching down to the depth from above, "below" one going on below it,
    so that a profile of the hopper alone gives nothing just above the transition and one of
    the vertical part alone nothing just below it. Only at the ends of the whole scene
    (``span``: the top of the fill and the outlet or base) does either side do.
    """
    pieces = [(x, y) for x, y in profile_pieces(profile) if x[0] - 1e-9 <= depth <= x[-1] + 1e-9]
    top, bottom = span if span is not None else (profile.x[0], profile.x[-1])
    if side == "above":
        pieces = [(x, y) for x, y in pieces if x[0] < depth - 1e-9 or abs(depth - top) <= 1e-9]
    else:
        pieces = [(x, y) for x, y in pieces if x[-1] > depth + 1e-9 or abs(depth - bottom) <= 1e-9]
    if not pieces:
        return None
    x, y = pieces[-1] if side == "below" else pieces[0]
    return float(np.interp(depth, x, y))


def transition_of(report: RunReport) -> float | None:
    """The depth of a bin's transition [m] (the vertical part's height), None for other scenes."""
    bunker = report.scene.get("bunker")
    return float(bunker["height"]) if bunker and report.scene.get("hopper") else None


def depth_rows(report: RunReport, step: float, names: Sequence[str] = DEPTH_PROFILES) -> list[dict[str, Any]]:
    """Every method's depth profiles at round depths: rows of depth [m], side, method, quantity, value, unit.

    Depths are 0, step, 2 step, ... down to the deepest point of any profile, plus that point
    and, in a bin, the transition read from above and from below. A method whose profile does
    not reach a depth (the vertical part's methods below the transition) gives no row there.
    """
    if not (math.isfinite(step) and step > 0.0):
        raise ValueError(f"step = {step!r} m must be > 0")
    found = [
        (r.method, name, r.profiles[name])
        for name in names
        for r in report.results
        if r.status == "ok" and name in r.profiles and r.profiles[name].x_name == "depth" and r.profiles[name].x
    ]
    if not found:
        return []
    bottom = max(p.x[-1] for _, _, p in found)
    n = int(math.floor(bottom / step + 1e-9))
    if n > 100_000:
        raise ValueError(f"step = {step:g} m gives {n:,} depths down to {bottom:g} m: choose a larger step")
    depths = [(round(k * step, 9), "") for k in range(n + 1)]
    if depths[-1][0] < bottom - 1e-9:
        depths.append((bottom, ""))
    t = transition_of(report)
    if t is not None and 0.0 < t < bottom:
        depths = [d for d in depths if abs(d[0] - t) > 1e-9] + [(t, "above"), (t, "below")]
        depths.sort(key=lambda d: (d[0], d[1] != "above"))
    span = (0.0, bottom)
    rows = []
    for z, side in depths:
        for method, name, p in found:
            v = value_at(p, z, side or "below", span)
            if v is not None:
                rows.append({"depth": z, "side": side, "method": method, "quantity": name, "value": v, "unit": p.unit})
    return rows
