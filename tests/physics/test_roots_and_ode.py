"""Brent's root finder and minimiser (silocheck.theory.roots) and the plain-float DOP853 (bunker_field.ode).

R. P. Brent, Algorithms for Minimization without Derivatives (Prentice-Hall, 1973), chapters 4-5; Hairer, Norsett & Wanner (1993), sections II.4-II.5. Checked
against closed forms, and against scipy (the implementations they replace) where installed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from silocheck.theory.bunker_field.equations import abs_tolerances, psi_path_start, psi_rhs, x_rhs_plane
from silocheck.theory.bunker_field.ode import EVENT, FAILED, FINISHED, dop853
from silocheck.theory.roots import NoConvergence, RootNotBracketed, brent_minimize, brent_root

ROOT_CASES = [
    (lambda x: x * x - 2.0, 0.0, 2.0, math.sqrt(2.0)),
    (lambda x: math.cos(x) - x, 0.0, 1.0, 0.7390851332151607),  # the Dottie number
    (lambda x: math.exp(x) - 10.0, -5.0, 5.0, math.log(10.0)),
    (lambda x: x**3 - x - 2.0, 1.0, 2.0, 1.5213797068045676),
    (lambda x: math.tan(x) - 1.0, 0.0, 1.5, math.pi / 4.0),
]


@pytest.mark.parametrize(("f", "a", "b", "root"), ROOT_CASES)
def test_brent_root_finds_known_roots_to_the_tolerance(f, a, b, root):
    assert brent_root(f, a, b, xtol=1e-14) == pytest.approx(root, abs=1e-13)
    assert brent_root(f, b, a, xtol=1e-14) == pytest.approx(root, abs=1e-13)  # either order of the ends


@pytest.mark.parametrize(("f", "a", "b", "root"), ROOT_CASES)
def test_brent_root_takes_the_steps_of_scipys_brentq(f, a, b, root):
    optimize = pytest.importorskip("scipy.optimize")
    for xtol, rtol in ((2e-12, 4 * np.finfo(float).eps), (1e-6, 1e-10), (1e-3, 1e-3)):
        assert brent_root(f, a, b, xtol=xtol, rtol=rtol) == optimize.brentq(f, a, b, xtol=xtol, rtol=rtol)


def test_brent_root_errors_are_clear():
    assert brent_root(lambda x: x, 0.0, 1.0) == 0.0  # a root at an end is returned as it is
    with pytest.raises(RootNotBracketed, match="same sign"):
        brent_root(lambda x: x * x + 1.0, -1.0, 1.0)
    with pytest.raises(NoConvergence, match="did not converge in 3 iterations"):
        brent_root(lambda x: math.cos(x) - x, 0.0, 1.0, xtol=1e-15, maxiter=3)
    with pytest.raises(ValueError, match="rtol"):
        brent_root(lambda x: x, -1.0, 1.0, rtol=1e-17)


MIN_CASES = [
    (lambda x: (x - 1.0) ** 2, 0.0, 3.0, 1.0),
    (lambda x: -math.sin(x), 0.0, 3.0, math.pi / 2.0),
    (lambda x: x * math.log(x), 0.05, 2.0, math.exp(-1.0)),
    (lambda x: x, 1.0, 2.0, 1.0),  # the minimum at an end: approached, never evaluated
    (lambda x: abs(x - 0.3), -1.0, 1.0, 0.3),  # no derivative at the minimum
]


@pytest.mark.parametrize(("f", "lo", "hi", "x_min"), MIN_CASES)
def test_brent_minimize_finds_known_minima(f, lo, hi, x_min):
    m = brent_minimize(f, lo, hi, xatol=1e-8)
    assert m.converged and m.x == pytest.approx(x_min, abs=1e-6) and m.fun == f(m.x)
    assert lo < m.x < hi


@pytest.mark.parametrize(("f", "lo", "hi", "x_min"), MIN_CASES)
def test_brent_minimize_takes_the_steps_of_scipys_bounded_minimize_scalar(f, lo, hi, x_min):
    optimize = pytest.importorskip("scipy.optimize")
    for xatol in (1e-5, 1e-4, 1e-9):
        ref = optimize.minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": xatol})
        m = brent_minimize(f, lo, hi, xatol=xatol)
        assert (m.x, m.fun, m.nfev) == (ref.x, ref.fun, ref.nfev)


def test_brent_minimize_reports_running_out_of_evaluations_and_bad_bounds():
    m = brent_minimize(lambda x: -math.sin(x), 0.0, 3.0, xatol=1e-12, maxfun=4)
    assert not m.converged and m.nfev == 4
    with pytest.raises(ValueError, match="exceeds"):
        brent_minimize(lambda x: x, 2.0, 1.0)
    with pytest.raises(ValueError, match="finite"):
        brent_minimize(lambda x: x, 0.0, math.inf)


def _oscillator(t, y):
    return [y[1], -y[0]]


@pytest.mark.parametrize("rtol", [1e-4, 1e-8, 1e-12])
def test_dop853_meets_closed_form_solutions(rtol):
    run = dop853(_oscillator, (0.0, 10.0), [1.0, 0.0], rtol=rtol, atol=1e-3 * rtol, dense_output=True)
    assert run.status == FINISHED and run.success and run.t[-1] == 10.0
    assert np.max(np.abs(run.y[0] - np.cos(run.t))) < 100 * rtol
    t = np.linspace(0.0, 10.0, 333)  # dense output, between the steps
    assert np.max(np.abs(run.sol(t)[0] - np.cos(t))) < 100 * rtol
    assert float(run.sol(2.5)[1]) == pytest.approx(-math.sin(2.5), abs=100 * rtol)
    # backwards, and a growing solution: y = exp(-t) from t = 0 to -5
    back = dop853(lambda t, y: [-y[0]], (0.0, -5.0), [1.0], rtol=rtol, atol=1e-14)
    assert back.status == FINISHED and back.y[0, -1] == pytest.approx(math.exp(5.0), rel=50 * rtol)


def test_dop853_locates_a_terminal_event_on_the_dense_output():
    def crosses(t, y):
        return y[0]

    crosses.terminal = True
    run = dop853(_oscillator, (0.0, 10.0), [1.0, 0.0], rtol=1e-10, atol=1e-13, events=crosses, dense_output=True)
    assert run.status == EVENT
    # the root of the interpolant to 4 eps; the interpolant itself is accurate to about rtol
    assert run.t_events[0][0] == pytest.approx(math.pi / 2.0, abs=1e-9) and run.t[-1] == run.t_events[0][0]
    assert abs(run.y[0, -1]) < 1e-15 and run.y_events[0].shape == (1, 2)
    integrate = pytest.importorskip("scipy.integrate")
    ref = integrate.solve_ivp(_oscillator, (0.0, 10.0), [1.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-13, events=crosses)
    assert run.t_events[0][0] == pytest.approx(ref.t_events[0][0], abs=1e-12)
    # non-terminal: every zero of cos t on (0, 10), the integration runs to the end
    every = dop853(_oscillator, (0.0, 10.0), [1.0, 0.0], rtol=1e-10, atol=1e-13, events=lambda t, y: y[0])
    assert every.status == FINISHED
    np.testing.assert_allclose(every.t_events[0], [math.pi / 2.0, 1.5 * math.pi, 2.5 * math.pi], atol=1e-10)


def test_dop853_reports_t_eval_points_and_a_failed_step():
    t_eval = np.linspace(0.0, 3.0, 7)
    run = dop853(_oscillator, (0.0, 3.0), [1.0, 0.0], rtol=1e-10, atol=1e-13, t_eval=t_eval)
    np.testing.assert_array_equal(run.t, t_eval)
    np.testing.assert_allclose(run.y[0], np.cos(t_eval), atol=1e-9)
    blow_up = dop853(lambda t, y: [y[0] ** 2], (0.0, 2.0), [1.0], rtol=1e-10, atol=1e-12)  # y = 1/(1 - t)
    assert blow_up.status == FAILED and not blow_up.success and blow_up.t[-1] == pytest.approx(1.0, abs=1e-3)


def _bunker_runs():
    s, kappa, P0 = math.sin(math.radians(30.0)), -1, 2.0 * math.sqrt(3.0)
    yield x_rhs_plane, (0.0, 0.8), [0.0, P0, 0.0], (s, kappa), P0
    for shape in ("plane", "cylindrical"):
        t0, y0 = psi_path_start(P0, s, kappa, shape, 1e-5)
        yield psi_rhs(shape), (t0, -0.4), y0, (s, kappa), P0


@pytest.mark.parametrize("rtol", [1e-4, 1e-8, 1e-12])
def test_dop853_agrees_with_solve_ivp_on_the_bunker_equations(rtol):
    integrate = pytest.importorskip("scipy.integrate")
    for rhs, span, y0, args, P0 in _bunker_runs():
        atol = abs_tolerances(rtol, 1.0, P0)
        ref = integrate.solve_ivp(rhs, span, y0, method="DOP853", rtol=rtol, atol=atol, args=args, dense_output=True)
        run = dop853(rhs, span, y0, rtol=rtol, atol=atol, args=args, dense_output=True)
        assert run.status == ref.status == FINISHED
        assert abs(run.t.size - ref.t.size) <= 2  # the same controller: rounding may move a step
        np.testing.assert_allclose(run.y[:, -1], ref.y[:, -1], rtol=10 * rtol, atol=10 * rtol * P0)
        t = np.linspace(*span, 41)
        np.testing.assert_allclose(run.sol(t), ref.sol(t), rtol=10 * rtol, atol=10 * rtol * P0)
