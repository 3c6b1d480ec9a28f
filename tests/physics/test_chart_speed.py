"""The fast chart paths agree with the paths they replace.

- The conical mass-flow limits of a chart, started from the chart's own family
  (silocheck/theory/radial/chart_limits.py), against the family search of
  limits.conical_limit_values at a fine tolerance: the same statuses and reasons, alpha_c within
  the chart's rtol [rad].
- The chart's fields with and without that path: the same statuses and the same q_w; for
  28 <= delta < 30 deg (where it hands the walls at the edge of the valid fields on) also the
  same mass-flow reasons.
- The check of the edge of the valid fields below 30 deg, whose single solves refine their
  root only loosely, against the same check with the root refined to the chart's rtol.
- contour_lines, which traces only the cells the level crosses, against the plain loop over
  every cell it replaced (the same lines, in the same order).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from silocheck.charts.data import contour_lines
from silocheck.theory.radial import chart_limits, limits, solve_radial_field, solve_radial_fields

ALPHA = np.arange(1.0, 51.0, 1.0)


def _phi(delta: float) -> np.ndarray:
    return np.arange(0.0, min(40.0, delta - 1e-9) + 0.5, 1.0)


@pytest.mark.parametrize("delta", [31.0, 45.0, 60.0, 89.0])
def test_chart_limits_match_the_family_search(delta):
    pw = _phi(delta)
    chart = solve_radial_fields(delta, pw, ALPHA, "conical", rtol=1e-6)
    fine = limits.conical_limit_values(delta, pw, rtol=1e-9)
    assert chart.mass_flow_status == tuple(fine.status)
    assert chart.mass_flow_reason == tuple(fine.reason)
    ok = np.array([s == "ok" for s in fine.status])
    assert ok.sum() >= pw.size - 2
    err = np.abs(np.ma.getdata(chart.mass_flow_limit)[ok] - fine.alpha_c[ok])
    assert np.max(err) < math.degrees(1e-6)


@pytest.mark.parametrize("delta", [28.0, 28.5, 29.0, 29.5])
def test_chart_limits_below_30_match_the_family_search(delta):
    # below 30 deg the chart limits keep only the walls whose limit the family search finds in
    # the same grid interval, and check the edge of the valid fields on its family
    pw = _phi(delta)
    chart = solve_radial_fields(delta, pw, ALPHA, "conical", rtol=1e-6)
    fine = limits.conical_limit_values(delta, pw, rtol=1e-9)
    assert chart.mass_flow_status == tuple(fine.status)
    assert chart.mass_flow_reason == tuple(fine.reason)
    ok = np.array([s == "ok" for s in fine.status])
    assert ok.sum() >= pw.size - 3
    err = np.abs(np.ma.getdata(chart.mass_flow_limit)[ok] - fine.alpha_c[ok])
    assert np.max(err) < math.degrees(1e-6)


@pytest.mark.parametrize("delta", [28.0, 29.5])
def test_chart_limits_below_30_same_as_without_them(delta, monkeypatch):
    pw = _phi(delta)
    new = solve_radial_fields(delta, pw, ALPHA, "conical", rtol=1e-6)
    monkeypatch.setattr(chart_limits, "applies", lambda prob: False)
    old = solve_radial_fields(delta, pw, ALPHA, "conical", rtol=1e-6)
    np.testing.assert_array_equal(new.status_code, old.status_code)
    assert new.mass_flow_status == old.mass_flow_status
    assert new.mass_flow_reason == old.mass_flow_reason
    assert new.reasons == old.reasons
    ok = new.status_code == 0
    np.testing.assert_allclose(np.ma.getdata(new.q_wall)[ok], np.ma.getdata(old.q_wall)[ok], rtol=1e-6)
    lim = ~np.ma.getmaskarray(new.mass_flow_limit)
    assert np.array_equal(lim, ~np.ma.getmaskarray(old.mass_flow_limit))
    assert np.max(np.abs(new.mass_flow_limit[lim] - old.mass_flow_limit[lim])) < math.degrees(1e-6)


@pytest.mark.parametrize("delta", [22.0, 24.0])
def test_edge_check_same_with_a_loose_root(delta, monkeypatch):
    # the single solves of limits._check_edge decide only whether a root exists
    pw = _phi(delta)
    loose = limits.conical_limit_values(delta, pw, rtol=1e-6)
    monkeypatch.setattr(limits, "_EDGE_ROOT_RTOL", 1e-6)
    tight = limits.conical_limit_values(delta, pw, rtol=1e-6)
    assert loose.status == tight.status
    assert loose.reason == tight.reason
    assert loose.undetermined == tight.undetermined
    assert len(loose.undetermined) >= pw.size - 3
    np.testing.assert_array_equal(loose.alpha_c, tight.alpha_c)


@pytest.mark.parametrize("delta", [35.0, 60.0])
def test_chart_fields_same_with_and_without_the_chart_limits(delta, monkeypatch):
    pw = _phi(delta)
    new = solve_radial_fields(delta, pw, ALPHA, "conical", rtol=1e-6)
    monkeypatch.setattr(chart_limits, "applies", lambda prob: False)
    old = solve_radial_fields(delta, pw, ALPHA, "conical", rtol=1e-6)
    np.testing.assert_array_equal(new.status_code, old.status_code)
    assert new.mass_flow_status == old.mass_flow_status
    ok = new.status_code == 0
    np.testing.assert_allclose(np.ma.getdata(new.q_wall)[ok], np.ma.getdata(old.q_wall)[ok], rtol=1e-6)
    lim = ~np.ma.getmaskarray(new.mass_flow_limit)
    assert np.max(np.abs(new.mass_flow_limit[lim] - old.mass_flow_limit[lim])) < math.degrees(1e-6)
    assert new.reasons == old.reasons


def test_chart_q_wall_against_fine_single_solves():
    delta = 50.0
    chart = solve_radial_fields(delta, [10.0, 25.0], [5.0, 20.0, 30.0], "conical", rtol=1e-6)
    for i, pw in enumerate([10.0, 25.0]):
        for j, a in enumerate([5.0, 20.0, 30.0]):
            ref = solve_radial_field(delta, pw, a, "conical", rtol=1e-10)
            assert (chart.status_code[i, j] == 0) == ref.ok
            if ref.ok:
                assert abs(chart.q_wall[i, j] / ref.q_wall - 1.0) < 1e-6


def _contour_loop(x, y, z, level, partial_cells=False):
    """The segments of contour_lines as the plain loop over every cell traced them (the old code)."""
    xs, ys, zz = np.asarray(x, float), np.asarray(y, float), np.asarray(z, float)
    above = zz >= level
    segments = []
    for i in range(ys.size - 1):
        for j in range(xs.size - 1):
            corners = (zz[i, j], zz[i, j + 1], zz[i + 1, j + 1], zz[i + 1, j])
            up = (above[i, j], above[i, j + 1], above[i + 1, j + 1], above[i + 1, j])
            edges = (("h", i, j), ("v", i, j + 1), ("h", i + 1, j), ("v", i, j))
            missing = [k for k in range(4) if math.isnan(corners[k])]
            if missing:
                if partial_cells and len(missing) == 1:
                    m = missing[0]
                    nodes = ((i, j), (i, j + 1), (i + 1, j + 1), (i + 1, j))
                    k1, k3 = (m + 1) % 4, (m + 3) % 4
                    tri = [(edges[k1], up[k1] != up[(k1 + 1) % 4]), (edges[(m + 2) % 4], up[(m + 2) % 4] != up[k3]), (("d", *nodes[k3], *nodes[k1]), up[k3] != up[k1])]
                    cut = [e for e, c in tri if c]
                    if len(cut) == 2:
                        segments.append((cut[0], cut[1]))
                continue
            cut = [k for k in range(4) if up[k] != up[(k + 1) % 4]]
            if len(cut) == 2:
                segments.append((edges[cut[0]], edges[cut[1]]))
            elif len(cut) == 4:
                pairs = ((0, 1), (2, 3)) if (sum(corners) / 4.0 >= level) == up[0] else ((3, 0), (1, 2))
                segments += [(edges[p], edges[q]) for p, q in pairs]
    return segments


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("partial", [False, True])
def test_contour_lines_same_as_the_loop_over_every_cell(seed, partial, monkeypatch):
    from silocheck.charts import data

    rng = np.random.default_rng(seed)
    x, y = np.cumsum(rng.uniform(0.5, 1.5, 30)), np.cumsum(rng.uniform(0.5, 1.5, 20))
    z = np.sin(x[None, :] / 3.0) * np.cos(y[:, None] / 4.0) + 0.2 * rng.standard_normal((20, 30))
    z[rng.uniform(size=z.shape) < 0.1] = np.nan
    for level in (-0.3, 0.0, 0.4):
        got = contour_lines(x, y, z, level, partial_cells=partial)
        seen = []
        monkeypatch.setattr(data, "_join", lambda segs, seen=seen: seen.append(list(segs)) or [])
        contour_lines(x, y, z, level, partial_cells=partial)
        monkeypatch.undo()
        assert seen[0] == _contour_loop(x, y, z, level, partial)
        assert sum(len(line) for line in got) >= len(seen[0])
