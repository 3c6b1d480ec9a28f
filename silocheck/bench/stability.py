"""Stability maps: where each method gives an answer, where it does not apply (and why), and where it fails.

Built on the sweep engine (:mod:`silocheck.sweep`): each map is a sweep over two inputs of a
base scene, every method runs on every point, and every point of every method is classified
as ok, not applicable (by reason) or failed (by reason). A point whose scene is itself invalid
(a wall rougher than the solid allows, say) is a clean input error row, drawn as such.

What must never happen, and what the CI test asserts on the coarse grid: a NaN anywhere (the
runner refuses non-finite numbers, so a NaN would show as a failure naming it) and an
exception (a reason with "internal error", or a scene whose run raised).

The grids walk into the hard places on purpose: phi_w up to and beyond phi (a fully rough
wall, phi_w = phi, is on every wall-friction axis), half-angles up to 60 deg (past the
mass-flow limit, where Walker's m <= 0 for steep friction), delta from 20 deg (below 30 deg
the conical mass-flow limit is not determined, and two roots of the radial field lie close
together), cohesion and surcharge.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from silocheck.charts.draw import Mark, Series
from silocheck.plugins import Registry, load_registry
from silocheck.sweep import run_sweep, spec_from_dict
from silocheck.sweep.engine import default_workers, local_pool
from silocheck.sweep.table import SweepTable, short_reason, status_map

#: Fractions of phi for the wall friction axis: smooth, rough, fully rough (phi_w = phi) and beyond it.
PHI_W_FRACTIONS = (0.0, 0.25, 0.5, 0.75, 0.9, 1.0, 1.1)
PHI_W_FRACTIONS_COARSE = (0.0, 0.5, 1.0, 1.1)

_HOPPER_MATERIAL = {"weight_density": 9.0, "internal_friction_angle": 45.0, "cohesion": 0.8, "particle_diameter": 0.003, "flow_function": [[1.0, 1.0], [2.0, 1.4], [4.0, 2.0], [8.0, 2.9]]}
BASES: dict[str, dict[str, Any]] = {
    "bunker": {"material": {"weight_density": 9.0, "internal_friction_angle": 30.0}, "wall": {"friction_angle": 20.0}, "bunker": {"section": "circular", "diameter": 4.0, "height": 12.0}},
    "wall": {"material": {"weight_density": 16.0, "internal_friction_angle": 36.0}, "wall": {"friction_angle": 20.0}, "retaining_wall": {"height": 4.0}, "loads": {"surcharge": 10.0}},
    "cone": {"material": dict(_HOPPER_MATERIAL), "wall": {"friction_angle": 20.0}, "hopper": {"shape": "conical", "half_angle": 20.0, "outlet": 0.4, "height": 3.0}},
    "wedge": {"material": dict(_HOPPER_MATERIAL), "wall": {"friction_angle": 20.0}, "hopper": {"shape": "wedge", "half_angle": 20.0, "outlet": 0.4, "height": 3.0, "length": 3.0}},
    "bin": {
        "material": dict(_HOPPER_MATERIAL),
        "wall": {"friction_angle": 20.0},
        "bunker": {"section": "circular", "diameter": 4.0, "height": 8.0},
        "hopper": {"shape": "conical", "half_angle": 20.0, "outlet": 0.6},
    },
}


@dataclass(frozen=True)
class MapSpec:
    """One stability map: a base scene and two axes (zip of explicit points, or a product)."""

    name: str
    base: str  #: key of :data:`BASES`
    x: str
    y: str
    points: tuple[tuple[float, float], ...]


def _phi_phiw(fractions, phis) -> tuple[tuple[float, float], ...]:
    return tuple((phi, round(f * phi, 6)) for phi in phis for f in fractions)


def maps(coarse: bool = False) -> list[MapSpec]:
    """The maps: (phi or delta, phi_w), (half-angle, phi_w) for hoppers and bins, (cohesion, surcharge)."""
    phis = (20.0, 35.0, 50.0, 65.0) if coarse else (20.0, 25.0, 30.0, 35.0, 40.0, 50.0, 60.0, 70.0)
    fractions = PHI_W_FRACTIONS_COARSE if coarse else PHI_W_FRACTIONS
    alphas = (1.0, 20.0, 40.0, 60.0) if coarse else (1.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0)
    phi_ws = (0.0, 20.0, 45.0, 50.0) if coarse else (0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0)
    cohesions = (0.0, 10.0) if coarse else (0.0, 2.0, 5.0, 10.0, 20.0)
    surcharges = (0.0, 50.0) if coarse else (0.0, 10.0, 50.0, 100.0)
    phi_key = "material.internal_friction_angle"
    out = []
    for base in ("bunker", "wall", "cone", "wedge", "bin"):
        out.append(MapSpec(f"{base}-phi-phiw", base, phi_key, "wall.friction_angle", _phi_phiw(fractions, phis)))
        if base in ("cone", "wedge", "bin"):
            out.append(MapSpec(f"{base}-alpha-phiw", base, "hopper.half_angle", "wall.friction_angle", tuple((a, p) for a in alphas for p in phi_ws)))
        out.append(MapSpec(f"{base}-cohesion-surcharge", base, "material.cohesion", "loads.surcharge", tuple((c, q) for c in cohesions for q in surcharges)))
    return out


def sweep_of(m: MapSpec) -> dict[str, Any]:
    """The sweep spec (as a dict) of a map: zip of its points, every method, each method's peak wall stress collected."""
    xs, ys = zip(*m.points, strict=True)
    return {
        "title": f"stability: {m.name}",
        "scene": BASES[m.base],
        "mode": "zip",
        "axes": [{"field": m.x, "values": list(xs)}, {"field": m.y, "values": list(ys)}],
        "collect": ["walker_hopper.values.m", "jenike.values.mass_flow_limit"] if m.base in ("cone", "wedge", "bin") else [],
    }


def classify(table: SweepTable) -> dict[str, dict[str, Any]]:
    """Per method: counts of ok / not applicable / failed / input error, the reasons, NaNs and internal errors."""
    out = {}
    for method in table.methods:
        counts: Counter = Counter()
        reasons: Counter = Counter()
        internal = []
        for r in table.rows:
            if r.get("scene.status") == "invalid":
                counts["input error"] += 1
                continue
            if r.get("scene.status") == "error":
                counts["exception"] += 1
                internal.append(r.get("scene.reason"))
                continue
            status, reason = r.get(f"{method}.status"), r.get(f"{method}.reason") or ""
            counts[status] += 1
            if status != "ok":
                reasons[f"{status}: {short_reason(reason)}"] += 1
            if "internal error" in reason:
                internal.append(reason)
        nan = sum(1 for r in table.rows for v in r.values() if isinstance(v, float) and not math.isfinite(v))
        nan += sum(1 for r in table.rows if "not a finite number" in (r.get(f"{method}.reason") or "") or "non-finite" in (r.get(f"{method}.reason") or ""))
        applicable = counts["ok"] + counts["failed"] > 0
        out[method] = {"counts": dict(counts), "reasons": dict(reasons.most_common()), "nan": nan, "internal_errors": internal, "applicable": applicable}
    return out


def eta_equals_phi_line(m: MapSpec, phi_ws: list[float]) -> list[tuple[float, float]]:
    """(alpha, phi_w) where Walters' effective wall angle eta reaches delta: zeta = omega + phi_w + 2 alpha = 90 deg + delta.

    Nedderman (1992), eqs. (5.8.22)-(5.8.23): there c' = tan^2 eta/tan^2 delta = 1 and the
    distribution factor D has an infinite slope (the passive hopper state walker_hopper uses).
    """
    from silocheck.theory.walker import wall_angle_omega

    material = BASES[m.base]["material"]
    delta = float(material.get("delta", material["internal_friction_angle"]))
    out = []
    for phi_w in phi_ws:
        if 0.0 <= phi_w < delta:
            alpha = (90.0 + delta - wall_angle_omega(phi_w, delta) - phi_w) / 2.0
            if 0.0 < alpha < 90.0:
                out.append((alpha, phi_w))
    return out


def _marks_and_overlays(m: MapSpec, table: SweepTable) -> tuple[list[Series], list[Mark]]:
    """The hard places drawn on a map: phi_w = phi, delta = 30 deg, the mass-flow limit, eta -> delta, Walker's m <= 0."""
    series, marks = [], []
    if m.x == "material.internal_friction_angle":
        phis = sorted({r[m.x] for r in table.rows})
        series.append(Series([(p, p) for p in phis], "φw = φ (fully rough wall)", colour="#333333", dash=(4.0, 2.0), width=0.8))
        if m.base in ("cone", "wedge", "bin"):
            marks.append(Mark("vline", 30.0, "δ = 30°: below it the conical mass-flow limit is not determined"))
    if m.x == "hopper.half_angle":
        limit = sorted({(r["jenike.values.mass_flow_limit"], r[m.y]) for r in table.rows if isinstance(r.get("jenike.values.mass_flow_limit"), float)}, key=lambda p: p[1])
        if limit:
            series.append(Series(limit, "mass-flow limit αc(φw) (jenike)", colour="#1f4e79", width=1.2, dash=()))
        top = max(r[m.x] for r in table.rows)
        fine = [0.5 * k for k in range(int(2 * max(r[m.y] for r in table.rows)) + 1)]  # a smooth curve, whatever the map's grid
        eta = [(a, p) for a, p in eta_equals_phi_line(m, fine) if a <= top]
        if eta:
            series.append(Series(eta, "η → φ (ζ = 90° + φ): Walters' D has an infinite slope", colour="#b9770e", width=1.0, dash=(2.0, 2.0)))
    m_le_0 = [(r[m.x], r[m.y]) for r in table.rows if isinstance(r.get("walker_hopper.values.m"), float) and r["walker_hopper.values.m"] <= 0.0]
    if m_le_0:
        series.append(Series(m_le_0, "Walker's m ≤ 0", mode="markers", colour="#7d3c98", marker="diamond", marker_size=5.0))
    return series, marks


def run_stability(
    *, coarse: bool = False, registry: Registry | None = None, executor: str = "local", workers: int | None = None, progress=None
) -> tuple[dict[str, Any], dict[str, SweepTable]]:
    """Run every map; the summary (per map and method: counts, reasons, NaNs, internal errors) and the tables."""
    registry = registry if registry is not None else load_registry([])
    summary: dict[str, Any] = {"coarse": coarse, "maps": {}}
    tables = {}
    pool = local_pool(workers) if executor == "local" and (workers or default_workers()) > 1 else None
    try:
        for m in maps(coarse):
            if progress is not None:
                progress(f"stability map {m.name} ({len(m.points)} points)")
            table = run_sweep(spec_from_dict(sweep_of(m)), registry=registry, executor=executor if pool else "serial", pool=pool, invalid="row")
            tables[m.name] = table
            summary["maps"][m.name] = {"x": m.x, "y": m.y, "points": len(m.points), "seconds": table.seconds, "methods": classify(table)}
    finally:
        if pool is not None:
            pool.shutdown()
    return summary, tables


def write_stability(summary: dict[str, Any], tables: dict[str, SweepTable], out: Path) -> list[Path]:
    """stability.json, a CSV per map, and an SVG per map and applicable method (stability-MAP-METHOD.svg)."""
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "stability.json"]
    paths[0].write_text(json.dumps(summary, indent=1, allow_nan=False), encoding="utf-8")
    specs = {m.name: m for m in maps(summary["coarse"])}
    for name, table in tables.items():
        csv_path = out / f"stability-{name}.csv"
        csv_path.write_text(table.to_csv(), encoding="utf-8")
        paths.append(csv_path)
        m = specs[name]
        overlays, marks = _marks_and_overlays(m, table)
        for method, info in summary["maps"][name]["methods"].items():
            if not info["applicable"]:
                continue
            plot = status_map(table, f"{method}.status", m.x, m.y, f"{method}: {name}", [], tuple(marks))
            plot.series.extend(overlays)
            c = info["counts"]
            plot.notes = [
                f"{c.get('ok', 0)} ok, {c.get('not_applicable', 0)} not applicable, {c.get('failed', 0)} failed, {c.get('input error', 0)} input errors "
                f"(scene rejected), {info['nan']} NaN, {len(info['internal_errors'])} internal errors"
            ]
            svg = out / f"stability-{name}-{method}.svg"
            svg.write_text(plot.to_svg(), encoding="utf-8")
            paths.append(svg)
    return paths
