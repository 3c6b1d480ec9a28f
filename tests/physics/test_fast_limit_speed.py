"""The fast single-limit path of the conical mass-flow limit: accuracy and shot counts (no timings).

silocheck/theory/radial/limits.py, :func:`_fast_limit` (Newton in alpha, successive parabolas in
ln q0, trajectories continued from a base stop); reference: the family search
(:func:`_family_limit_values`) at a much finer rtol
(silocheck docs/theory/exact_fields.md#conical-existence-limit).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from silocheck.theory.radial import equations as eq
from silocheck.theory.radial import limits as lim
from silocheck.theory.radial import shooting as sh

#: (delta, walls) of the accuracy grid [deg]: delta 30-89, phi_w from 0 to delta - 1
GRID = {
    30.0: (0.0, 12.0, 24.0),
    42.0: (0.0, 17.6, 35.0),
    55.0: (7.7, 23.1, 38.6),
    70.0: (0.0, 20.0, 35.0),
    89.0: (0.0, 25.0, 40.0),
}
#: the cases of benchmarks/issue14_targets.py --only limit
BENCH = ((30.0, 15.0), (45.0, 20.0), (60.0, 30.0))


def _reference(delta: float, phi_w: tuple[float, ...]) -> lim.LimitValues:
    prob = sh.Problem(delta, "conical", 1)
    pw = np.array(phi_w)
    psi_w = np.radians([eq.wall_psi(delta, float(v), 1) for v in pw])
    return lim._family_limit_values(prob, pw, psi_w, 1e-9, None)


@pytest.mark.parametrize("delta", sorted(GRID))
@pytest.mark.parametrize("rtol", [1e-7, 1e-5])
def test_fast_limit_agrees_with_the_family_search(delta, rtol):
    """Within the caller's rtol [rad] of the family search at rtol 1e-9, wherever that finds a limit."""
    ref = _reference(delta, GRID[delta])
    for j, phi_w in enumerate(GRID[delta]):
        if ref.status[j] != "ok":
            continue
        got = lim.hopper_mass_flow_limit(delta, phi_w, "conical", rtol)
        assert got.ok, (delta, phi_w, got.reason)
        assert abs(math.radians(got.alpha_c - ref.alpha_c[j])) <= rtol, (delta, phi_w, got.alpha_c, ref.alpha_c[j])


@pytest.mark.parametrize(("delta", "phi_w"), BENCH)
def test_fast_path_answers_the_benchmark_cases(delta, phi_w):
    """The fast path itself (not the family fallback) answers, in well under the old 20-29 shots."""
    prob = sh.Problem(delta, "conical", 1)
    psi_w = math.radians(eq.wall_psi(delta, phi_w, 1))
    theta_c = lim.mass_flow_limit_closed_form(delta, phi_w)
    for rtol in (1e-7, 1e-6):
        one = lim._fast_limit(prob, psi_w, theta_c, rtol, None)
        assert one is not None
        alpha_c, q0, accuracy, shots = one
        assert shots <= 18
        assert theta_c <= alpha_c <= theta_c + 2.5
        assert 0.0 < accuracy < 2.0 * math.degrees(rtol)  # the estimate includes the ODE error, 10 ODE_FRACTION rtol
        assert prob.q0_range()[0] <= q0 <= prob.q0_range()[1]


@pytest.mark.parametrize(("delta", "phi_w"), BENCH)
def test_coarser_rtol_uses_no_more_shots(delta, phi_w):
    shots = [lim.hopper_mass_flow_limit(delta, phi_w, "conical", r).n_shots for r in (1e-8, 1e-7, 1e-6, 1e-5, 1e-4)]
    assert all(b <= a for a, b in zip(shots, shots[1:])), shots


def test_continued_trajectory_matches_a_direct_shot():
    """psi at alpha from a trajectory continued from the base stop agrees with a shot straight to alpha."""
    prob = sh.Problem(45.0, "conical", 1)
    model = sh.scalar_model(prob)
    a_lo, alpha, tol = math.radians(26.0), math.radians(26.6), 1e-9
    smp = lim._fast_shoot(prob, [math.log(0.016)], a_lo, tol, None)[0]
    psi, dpsi = lim._fast_psi(model, smp, alpha, None)
    direct = sh.shoot(prob, np.array([0.016]), np.array([[alpha]]), np.array([tol]), None)
    assert abs(psi - float(direct.y_out[0, 0, 1])) < 1e-8
    # the slope from the field equations at the stop against a difference of two continuations
    step = 1e-5
    up = lim._fast_psi(model, smp, alpha + step, None)[0]
    down = lim._fast_psi(model, smp, alpha - step, None)[0]
    assert dpsi == pytest.approx((up - down) / (2.0 * step), rel=1e-4)


#: (delta, phi_w) whose maximiser in q0 lies below the bottom of the coarse scan (at q0 ~ 1e-6 or
#: at q0 -> 0, where alpha_c is the closed form's theta_c): the scan extends downwards [deg]
EDGE = ((50.0, 40.0), (55.0, 35.0), (65.0, 30.0), (75.0, 30.0), (80.0, 40.0), (89.0, 40.0))


@pytest.mark.parametrize(("delta", "phi_w"), EDGE)
def test_fast_path_answers_below_the_scan(delta, phi_w):
    """The fast path itself answers where the maximiser lies below the scan, within the caller's
    rtol [rad] of the family search at rtol 1e-9."""
    prob = sh.Problem(delta, "conical", 1)
    psi_w = math.radians(eq.wall_psi(delta, phi_w, 1))
    theta_c = lim.mass_flow_limit_closed_form(delta, phi_w)
    ref = _reference(delta, (phi_w,))
    assert ref.status[0] == "ok"
    for rtol in (1e-7, 1e-6):
        one = lim._fast_limit(prob, psi_w, theta_c, rtol, None)
        assert one is not None, (delta, phi_w, rtol)
        alpha_c, q0, accuracy, shots = one
        assert shots <= 24
        assert abs(math.radians(alpha_c - ref.alpha_c[0])) <= rtol, (delta, phi_w, rtol, alpha_c, ref.alpha_c[0])
        assert 0.0 < accuracy < 2.0 * math.degrees(rtol)
        assert q0 < prob.q0_range()[0] * 10.0
        got = lim.hopper_mass_flow_limit(delta, phi_w, "conical", rtol)
        assert got.ok and got.n_shots == shots


def test_edge_rest_of_a_quadratic():
    """_fast_edge bounds what psi = P0 - k q0^p (p = 1, 2) still gains below the lowest sample:
    exactly for p = 1, within the secant's factor 1 + q0 ratio for p = 2."""
    us = [math.log(1e-5), math.log(1e-5) + 1.3, math.log(1e-5) + 2.6]
    for power in (1, 2):
        tri = [(u, 2.0 - 14.0 * math.exp(u) ** power, -1.0) for u in us]
        rest = lim._fast_edge(tri)
        assert rest >= 14.0 * 1e-5**power * (1.0 - 1e-6)
        assert rest <= 14.0 * 1e-5**power * (1.0 + math.exp(1.3)) ** (power - 1) * (1.0 + 1e-6)


#: walls without a closed form (theta_c <= 0), and one whose limit lies below 0.1 deg [deg]
IMPOSSIBLE = ((35.0, 34.5), (45.0, 40.0), (70.0, 45.0), (89.0, 45.0), (89.0, 88.5), (89.0, 44.9))


@pytest.mark.parametrize(("delta", "phi_w"), IMPOSSIBLE)
def test_impossible_without_the_family(delta, phi_w):
    """"impossible" as the family search says (its reason too), from a few shots at 0.1 deg."""
    ref = _reference(delta, (phi_w,))
    assert ref.kind(0) == "impossible"
    for rtol in (1e-7, 1e-6):
        got = lim.hopper_mass_flow_limit(delta, phi_w, "conical", rtol)
        assert got.kind == "impossible" and got.status == "not_applicable"
        assert got.reason == ref.reason[0]
        assert got.n_shots <= 16


def test_impossible_check_leaves_a_reachable_wall_to_the_family():
    """Where a field reaches psi_w at 0.1 deg the check gives no answer."""
    prob = sh.Problem(35.0, "conical", 1)
    psi_w = math.radians(eq.wall_psi(35.0, 33.9, 1))  # alpha_c = 0.71 deg
    assert lim._fast_impossible(prob, psi_w, 1e-7, None) is None
