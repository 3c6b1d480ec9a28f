"""Chart data for Jenike-style design charts and the flow-function plot.

These builders return plain data (dataclasses with ``to_dict``); drawing lives in
:mod:`silocheck.charts.svg`, so reports can draw the same data their own way.

- :func:`jenike_chart`: for one delta, the mass-flow boundary (phi_w against alpha) and the flow
  factor ff(phi_w, alpha) over the mass-flow region, from the radial stress field, with ff
  contour lines traced by :func:`contour_lines` (marching squares);
- :func:`flow_function_chart`: the flow function with its model curve, the line sigma_1/ff and
  the critical point.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from silocheck.errors import DomainError
from silocheck.theory.flow_function import FlowFunction
from silocheck.theory.jenike import arch_factor, critical_arching_point, jenike_flow_factor
from silocheck.theory.radial import solve_radial_fields
from silocheck.theory.radial.equations import gravity_free_floor
from silocheck.units import to_display

DEFAULT_FF_LEVELS = (1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.8, 2.0, 2.5)
ARCH_FORM = {"conical": "cone", "wedge": "slot"}


@dataclass
class JenikeChart:
    """A Jenike design chart for one delta: angles in deg, ff dimensionless.

    ``ff[i][j]`` is the flow factor at ``phi_w[i]``, ``alpha[j]`` (None where no radial field
    exists); ``mass_flow_limit[i]`` the limiting half-angle for ``phi_w[i]`` (None where mass flow
    is impossible); ``contours`` maps each ff level (``f"{level:g}"``) to its contour lines, each an
    ordered polyline of (alpha, phi_w) points inside the mass-flow region (a closed line repeats its
    first point). ``alpha_range`` is the range of alpha [deg] that holds both the ff grid and the
    whole mass-flow boundary (the boundary can lie beyond the largest alpha of the grid).
    """

    delta: float
    shape: str
    arch_factor: str
    phi_w: list[float]
    alpha: list[float]
    mass_flow_limit: list[float | None]
    ff: list[list[float | None]]
    contours: dict[str, list[list[tuple[float, float]]]]
    mass_flow_tag: str
    seconds: float
    notes: list[str] = field(default_factory=list)
    unavailable: dict[str, str] = field(default_factory=dict)  #: "phi_w,alpha" -> why there is no ff there
    alpha_range: tuple[float, float] | None = None  #: (0, largest alpha of the grid or the boundary) [deg]
    no_mass_flow: str = ""  #: why some phi_w have no mass-flow limit ("" when every phi_w has one)

    def boundary(self) -> list[tuple[float, float]]:
        """The mass-flow boundary as (alpha_c, phi_w) points, in increasing phi_w."""
        return [(float(lim), float(pw)) for pw, lim in zip(self.phi_w, self.mass_flow_limit) if lim is not None]

    def empty_reason(self) -> str | None:
        """None when the chart has a mass-flow boundary point or a contour line; otherwise why it has neither."""
        if self.boundary() or any(lines for lines in self.contours.values()):
            return None
        return self.no_mass_flow or _shorten("; ".join(sorted(set(self.unavailable.values()))), 300) or "no mass-flow limit and no ff contour on the grid"

    def to_dict(self) -> dict:
        """JSON-ready data (None for missing entries, never NaN)."""
        return asdict(self)

    def to_csv(self) -> str:
        """One row per (phi_w, alpha): phi_w_deg, alpha_deg, ff, mass_flow_limit_deg."""
        rows = ["phi_w_deg,alpha_deg,ff,mass_flow_limit_deg"]
        for i, pw in enumerate(self.phi_w):
            lim = self.mass_flow_limit[i]
            for j, a in enumerate(self.alpha):
                f = self.ff[i][j]
                rows.append(f"{pw:g},{a:g},{'' if f is None else f'{f:.6g}'},{'' if lim is None else f'{lim:.6g}'}")
        return "\n".join(rows) + "\n"


def _grid(start: float, stop: float, step: float, name: str) -> np.ndarray:
    """start, start + step, ... up to stop (never beyond it)."""
    if not (step > 0 and stop >= start):
        raise DomainError(f"{name}: the range {start:g}..{stop:g} deg with step {step:g} deg is empty")
    values = np.round(start + step * np.arange(int(np.floor((stop - start) / step + 1e-9)) + 1), 10)
    return values[values <= stop + 1e-9]


#: Why a chart for 5 sin(delta) <= 1 has no mass-flow boundary.
SMALL_DELTA_NOTE = (
    "delta <= 11.54 deg (5 sin delta <= 1): the radial field's existence bound grows with wall friction and is no "
    "mass-flow limit, so no boundary is drawn (silocheck docs/theory/exact_fields.md#small-delta); ff is shown where a field exists"
)


def jenike_chart(
    delta: float,
    shape: str = "conical",
    phi_w_max: float = 40.0,
    alpha_max: float = 50.0,
    step: float = 1.0,
    levels: tuple[float, ...] = DEFAULT_FF_LEVELS,
    rtol: float = 1e-6,
) -> JenikeChart:
    """Mass-flow boundary and ff contours for one delta [deg], from the radial stress field.

    Jenike (1964); docs/theory/flow_design.md#flow-factor: ff = H(alpha)(1 + sin delta) q_w/(2 sin alpha) with
    H for cones (2 + alpha/60) or slots (1 + alpha/180). phi_w runs 0..min(phi_w_max, delta) and
    alpha from ``step`` to ``alpha_max`` (alpha = 0 is the degenerate vertical channel).
    """
    if not 0.0 < delta < 90.0:
        raise DomainError(f"delta = {delta:g} deg is out of range: it must lie strictly between 0 and 90 deg")
    if not 0.0 < alpha_max < 90.0:
        raise DomainError(f"alpha_max = {alpha_max:g} deg is out of range: it must lie strictly between 0 and 90 deg")
    phi_w = _grid(0.0, min(phi_w_max, delta), step, "phi_w")
    phi_w = phi_w[phi_w < delta]  # phi_w = delta is a fully rough wall: no radial field
    alpha = _grid(step, alpha_max, step, "alpha")
    chart = solve_radial_fields(delta, phi_w, alpha, shape, "passive", rtol, mass_flow=True)
    form = ARCH_FORM[shape]
    h = np.array([arch_factor(float(a), form).value for a in alpha])
    ff = jenike_flow_factor(chart.q_wall, delta, alpha[None, :], h[None, :])
    ff_mask = np.broadcast_to(np.ma.getmaskarray(ff), (phi_w.size, alpha.size)).tolist()
    ff_data = np.broadcast_to(np.ma.getdata(ff), (phi_w.size, alpha.size)).astype(float).tolist()
    ff_list = [[None if m else v for m, v in zip(mrow, vrow)] for mrow, vrow in zip(ff_mask, ff_data)]
    limit = [None if np.ma.is_masked(v) else float(v) for v in chart.mass_flow_limit]
    notes = [f"ff with H = {form} form; radial field rtol {rtol:g}; {chart.n_shots} trajectories in {chart.seconds:.2f} s"]
    no_mass_flow = ""
    if gravity_free_floor(math.sin(math.radians(delta)), 1, "conical"):
        # the radial field's existence bound is no mass-flow limit here (hopper_mass_flow_limit)
        limit = [None] * len(limit)
        z = np.array([[np.nan if v is None else v for v in row] for row in ff_list], dtype=float).reshape(phi_w.size, alpha.size)
        no_mass_flow = SMALL_DELTA_NOTE
        notes.append(SMALL_DELTA_NOTE)
    else:
        z = _mass_flow_ff(alpha, ff_list, limit)
    contours = {f"{lv:g}": contour_lines(alpha, phi_w, z, lv, partial_cells=True) for lv in levels}
    missing = sorted({r for st, r in zip(chart.mass_flow_status, chart.mass_flow_reason) if st != "ok"})
    if missing and not no_mass_flow:
        no_mass_flow = _shorten(f"no mass-flow limit for {sum(st != 'ok' for st in chart.mass_flow_status)} phi_w: " + "; ".join(missing), 300)
        notes.append(no_mass_flow)
    reach = max([float(alpha[-1])] + [v for v in limit if v is not None])
    if reach > alpha[-1] + step:  # beyond the last grid cell: the contours cannot reach the boundary there
        notes.append(f"ff is computed for alpha <= {alpha[-1]:g} deg; the mass-flow boundary reaches alpha = {reach:.1f} deg")
    if shape == "wedge":
        notes.append("plane-flow mass-flow limit: conical limit + 10 deg rule [uncertain]; read Jenike's plane-flow chart for design")
    unavailable = {f"{phi_w[i]:g},{alpha[j]:g}": reason for (i, j), reason in chart.reasons.items()}
    return JenikeChart(
        float(delta),
        shape,
        form,
        phi_w.tolist(),
        alpha.tolist(),
        limit,
        ff_list,
        contours,
        chart.mass_flow_tag,
        chart.seconds,
        notes,
        unavailable,
        (0.0, reach),
        no_mass_flow,
    )


def _shorten(text: str, n: int) -> str:
    """``text`` cut to at most about n characters at a word boundary, with an ellipsis when cut."""
    if len(text) <= n:
        return text
    cut = text.rfind(" ", 0, n)
    return text[: cut if cut > n // 2 else n].rstrip(" ;,") + " ..."


def _mass_flow_ff(alpha, ff, limit) -> np.ndarray:
    """ff as a 2-D array (rows phi_w, columns alpha), NaN where it is missing or alpha > the row's mass-flow limit."""
    z = np.array([[np.nan if v is None else v for v in row] for row in ff], dtype=float).reshape(len(ff), len(alpha))
    for i, lim in enumerate(limit):
        z[i, np.asarray(alpha, dtype=float) > (-np.inf if lim is None else lim)] = np.nan
    return z


def contour_lines(x, y, z, level: float, partial_cells: bool = False) -> list[list[tuple[float, float]]]:
    """The contour ``z = level`` of a gridded field, traced by marching squares into ordered polylines.

    ``z[i][j]`` is the value at (``x[j]``, ``y[i]``) (x and y increasing, not necessarily evenly
    spaced); NaN marks a missing value, and a cell with a missing corner is skipped, so a line
    ends where the data end (with ``partial_cells``, a cell with exactly one missing corner is traced
    as the triangle of its other three, so a line follows a staircase-shaped border of the data
    instead of breaking at each step). A corner counts as above the level when ``z >= level``; each cell
    edge whose corners lie on either side of the level holds one crossing, interpolated linearly.
    A saddle cell (diagonal corners alike, four crossings) is decided by the mean of its corners:
    corners on the side of the mean are connected through the cell. Segments sharing an edge
    crossing are joined, so each returned polyline is a list of (x, y) points in order along the
    line: an open line runs between two ends at the border of the data, a closed line repeats its
    first point at its end. A level may be crossed many times along a grid row (ff has an interior
    minimum in alpha), so a line can turn back.

    >>> contour_lines([0.0, 1.0, 2.0], [0.0, 1.0], [[0.0, 1.0, 0.0], [0.0, 1.0, 0.0]], 0.5)
    [[(0.5, 0.0), (0.5, 1.0)], [(1.5, 0.0), (1.5, 1.0)]]
    >>> contour_lines([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], [[0, 0, 0], [0, 2, 0], [0, 0, 0]], 1.0)
    [[(1.0, 0.5), (0.5, 1.0), (1.0, 1.5), (1.5, 1.0), (1.0, 0.5)]]
    """
    xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    zz = np.asarray(z, dtype=float)
    if zz.shape != (ys.size, xs.size):
        raise ValueError(f"z has shape {zz.shape}; expected (len(y), len(x)) = {(ys.size, xs.size)}")
    level = float(level)
    above = zz >= level
    points: dict[tuple, tuple[float, float]] = {}

    def crossing(edge: tuple) -> tuple:
        # edge ("h", i, j): from (i, j) to (i, j+1); ("v", i, j): from (i, j) to (i+1, j);
        # ("d", i, j, i2, j2): a cell diagonal from (i, j) to (i2, j2)
        if edge not in points:
            kind, i, j = edge[:3]
            i2, j2 = (i, j + 1) if kind == "h" else (i + 1, j) if kind == "v" else edge[3:]
            a, b = zz[i, j], zz[i2, j2]
            t = (level - a) / (b - a)
            points[edge] = (float(xs[j] + t * (xs[j2] - xs[j])), float(ys[i] + t * (ys[i2] - ys[i])))
        return edge

    segments: list[tuple[tuple, tuple]] = []
    # only cells the level crosses hold a segment: find them at once, then trace them in the
    # row-major order of a plain loop over every cell (so the lines come out in the same order)
    nan = np.isnan(zz)
    n_up = above[:-1, :-1].astype(int) + above[:-1, 1:] + above[1:, 1:] + above[1:, :-1]
    n_nan = nan[:-1, :-1].astype(int) + nan[:-1, 1:] + nan[1:, 1:] + nan[1:, :-1]
    cells = (n_nan == 0) & (n_up > 0) & (n_up < 4)  # a NaN corner is never above the level
    if partial_cells:
        cells |= (n_nan == 1) & (n_up > 0) & (n_up < 3)
    for i, j in np.argwhere(cells).tolist():
        corners = (zz[i, j], zz[i, j + 1], zz[i + 1, j + 1], zz[i + 1, j])  # counter-clockwise from (x_j, y_i)
        up = (above[i, j], above[i, j + 1], above[i + 1, j + 1], above[i + 1, j])
        edges = (("h", i, j), ("v", i, j + 1), ("h", i + 1, j), ("v", i, j))  # bottom, right, top, left: edge k joins corners k, k+1
        missing = [k for k in range(4) if math.isnan(corners[k])]
        if missing:
            if partial_cells and len(missing) == 1:  # the triangle of the other three corners
                m = missing[0]
                nodes = ((i, j), (i, j + 1), (i + 1, j + 1), (i + 1, j))
                k1, k3 = (m + 1) % 4, (m + 3) % 4
                tri = [(edges[k1], up[k1] != up[(k1 + 1) % 4]), (edges[(m + 2) % 4], up[(m + 2) % 4] != up[k3]), (("d", *nodes[k3], *nodes[k1]), up[k3] != up[k1])]
                cut_edges = [e for e, crossed in tri if crossed]
                if len(cut_edges) == 2:
                    segments.append((crossing(cut_edges[0]), crossing(cut_edges[1])))
            continue
        cut = [k for k in range(4) if up[k] != up[(k + 1) % 4]]
        if len(cut) == 2:
            segments.append((crossing(edges[cut[0]]), crossing(edges[cut[1]])))
        elif len(cut) == 4:
            centre_up = sum(corners) / 4.0 >= level
            if centre_up == up[0]:  # corners 0 and 2 connected: cut off corners 1 and 3
                pairs = ((0, 1), (2, 3))
            else:  # corners 1 and 3 connected: cut off corners 0 and 2
                pairs = ((3, 0), (1, 2))
            segments += [(crossing(edges[p]), crossing(edges[q])) for p, q in pairs]
    return [_dedupe([points[e] for e in line]) for line in _join(segments)]


def _join(segments: list[tuple[tuple, tuple]]) -> list[list[tuple]]:
    """Chain segments (pairs of edge keys) that share an edge into ordered lists of edge keys: open chains first, then loops."""
    at: dict[tuple, list[int]] = {}
    for k, (a, b) in enumerate(segments):
        at.setdefault(a, []).append(k)
        at.setdefault(b, []).append(k)
    used = [False] * len(segments)

    def walk(k: int, start: tuple) -> list[tuple]:
        line, edge = [start], start
        while True:
            used[k] = True
            a, b = segments[k]
            edge = b if a == edge else a
            line.append(edge)
            nxt = [m for m in at[edge] if not used[m]]
            if not nxt:
                return line
            k = nxt[0]

    lines = []
    for edge, ks in at.items():  # open chains start at an edge crossing that only one segment uses
        if len(ks) == 1 and not used[ks[0]]:
            lines.append(walk(ks[0], edge))
    for k, (a, _) in enumerate(segments):
        if not used[k]:
            lines.append(walk(k, a))
    return lines


def _dedupe(line: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Drop consecutive repeated points (crossings at a grid node where z == level exactly)."""
    out = [line[0]]
    for p in line[1:]:
        if p != out[-1]:
            out.append(p)
    return out


@dataclass
class FlowFunctionChart:
    """Flow functions (kPa), their model curves, the line sigma_1/ff and the critical points.

    ``series`` maps each flow-function label (instantaneous, storage times) to its points,
    curve, status and critical point; ``governing`` names the one that governs the outlet.
    """

    ff: float
    model: str
    ff_line: list[tuple[float, float]]
    series: dict[str, dict]
    governing: str | None
    data_range_kpa: tuple[float, float]
    warnings: list[str]

    def to_dict(self) -> dict:
        """JSON-ready data."""
        return asdict(self)


def kpa(stress_pa: float) -> float:
    """A stress [Pa] in the charts' unit, kPa."""
    return to_display(stress_pa, "stress")


_GOVERNING_RANK = {"always_arches": 3, "arches_at_range_top": 3, "arching_limited": 2, "no_cohesive_arching": 1}


def flow_function_chart(flow_functions_pa: dict, ff: float, model: str = "interpolated") -> FlowFunctionChart:
    """Data of the flow-function plot for {label: (sigma_1, f_c) points in Pa}; curves stop at the data (no extrapolation)."""
    series, warnings, lo, hi = {}, [], math.inf, 0.0
    for label, points in flow_functions_pa.items():
        fun = FlowFunction.from_points(points, model, label=label)
        point = critical_arching_point(fun, ff)
        sig = np.asarray(fun.sigma_1, dtype=float)
        curve = []
        if fun.status == "ok" and sig.size:
            lo, hi = min(lo, float(sig.min())), max(hi, float(sig.max()))
            xs = np.linspace(float(sig.min()), float(sig.max()), 60)
            curve = [(kpa(float(x)), kpa(float(fun.evaluate(x).f_c))) for x in xs]
        series[label] = {
            "points": [(kpa(a), kpa(b)) for a, b in zip(fun.sigma_1, fun.f_c)],
            "curve": curve,
            "status": point.arching,
            "critical_point": (kpa(point.sigma_1_crit), kpa(point.f_crit)) if point.sigma_1_crit is not None else None,
            "reason": point.reason,
        }
        warnings += [f"{label}: {w}" for w in point.warnings]
    usable = {k: v for k, v in series.items() if v["status"] in _GOVERNING_RANK}
    governing = max(usable, key=lambda k: (_GOVERNING_RANK[usable[k]["status"]], (usable[k]["critical_point"] or (0, 0))[1])) if usable else None
    top = (hi if hi > 0 else 1.0) * 1.1
    return FlowFunctionChart(
        ff=float(ff),
        model=model,
        ff_line=[(0.0, 0.0), (kpa(top), kpa(top) / ff)],
        series=series,
        governing=governing,
        data_range_kpa=(kpa(lo if math.isfinite(lo) else 0.0), kpa(hi)),
        warnings=warnings,
    )
