"""A coarser accuracy uses fewer solver steps and stays within its tolerance of the fine solution (issue 14).

For each numerical solver behind a method with an ``rtol`` option (so under ``[run] accuracy``):
the radial stress field (radial_field, jenike), the exact bunker field (exact_bunker) and the
net of characteristics (characteristics). The work is counted in solver steps, right-hand-side
evaluations or nets, never in seconds.
"""

from __future__ import annotations

import pytest

from silocheck.theory.bunker_field import shooting as bunker_shooting
from silocheck.theory.bunker_field import solve_bunker_field
from silocheck.theory.characteristics.solution import converged_wall_field
from silocheck.theory.radial import solve_radial_field

COARSE = (1e-3, 1e-4)


@pytest.mark.parametrize(("delta", "phi_w", "alpha", "shape"), [(45.0, 20.0, 20.0, "conical"), (35.0, 15.0, 10.0, "wedge"), (60.0, 30.0, 8.0, "conical")])
def test_radial_field_coarser_rtol_takes_fewer_steps_and_stays_within_it(delta, phi_w, alpha, shape):
    fine = solve_radial_field(delta, phi_w, alpha, shape, "passive", 1e-11)
    assert fine.status == "ok"
    steps = {}
    for rtol in (*COARSE, 1e-8):
        r = solve_radial_field(delta, phi_w, alpha, shape, "passive", rtol)
        assert r.status == "ok"
        assert abs(r.q_wall / fine.q_wall - 1.0) <= rtol, rtol
        steps[rtol] = r.n_steps
    assert steps[1e-3] <= steps[1e-4] < steps[1e-8], steps


def _counted_bunker_field(monkeypatch, rtol: float, **kw):
    """solve_bunker_field with every right-hand-side evaluation of the shooting counted."""
    calls = {"n": 0}
    for name in ("x_rhs_cylinder", "x_rhs_plane"):
        real = getattr(bunker_shooting, name)

        def counted(*args, _real=real):
            calls["n"] += 1
            return _real(*args)

        monkeypatch.setattr(bunker_shooting, name, counted)
    result = solve_bunker_field(rtol=rtol, **kw)
    monkeypatch.undo()
    return result, calls["n"]


@pytest.mark.parametrize(("phi", "phi_w", "shape", "state"), [(30.0, 20.0, "cylindrical", "active"), (35.0, 25.0, "plane", "active"), (30.0, 15.0, "cylindrical", "passive")])
def test_exact_bunker_field_coarser_rtol_evaluates_less_and_stays_within_it(monkeypatch, phi, phi_w, shape, state):
    fine, n_fine = _counted_bunker_field(monkeypatch, 1e-11, phi=phi, phi_w=phi_w, shape=shape, state=state)
    assert fine.status == "ok" and n_fine > 0
    counts = {}
    for rtol in (*COARSE, 1e-6, 1e-10):
        r, counts[rtol] = _counted_bunker_field(monkeypatch, rtol, phi=phi, phi_w=phi_w, shape=shape, state=state)
        assert r.status == "ok"
        assert abs(r.distribution_factor / fine.distribution_factor - 1.0) <= rtol, rtol
        assert abs(float(r.wall_normal_stress) / float(fine.wall_normal_stress) - 1.0) <= rtol, rtol
    # DOP853 needs few steps on these smooth fields: from about 1e-6 down the count is the floor of
    # the shots of the P0 search (one shot more or less at 1e-3), so the saving shows against the fine settings
    assert max(counts[1e-3], counts[1e-4], counts[1e-6]) < counts[1e-10] < n_fine, counts


def test_characteristics_coarser_rtol_builds_fewer_nets_and_stays_within_it():
    """A passive wall with a sloping top and a leaning wall, where the net must be refined (docs/theory/characteristics.md#convergence-control)."""
    case = {"phi": 30.0, "delta": 30.0, "kappa": 1, "height": 5.0, "gamma": 18e3, "eta": 0.3, "beta": 10.0}
    fine = converged_wall_field(rtol=1e-5, **case)
    assert fine.status == "ok" and fine.converged
    nets = {}
    for rtol in (1e-2, 1e-3, 1e-4):
        r = converged_wall_field(rtol=rtol, **case)
        assert r.converged
        assert abs(r.force_normal / fine.force_normal - 1.0) <= rtol, rtol
        nets[rtol] = r.history[-1][0]  # the finest resolution it needed
    assert nets[1e-2] < nets[1e-3] < nets[1e-4] < fine.history[-1][0], nets
