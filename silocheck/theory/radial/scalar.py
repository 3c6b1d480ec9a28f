"""One radial-field trajectory in plain Python floats, with steps in psi next to the fold.

Hairer, Norsett & Wanner (1993), sections II.4-II.5 (the pair of
:mod:`~silocheck.theory.radial.dopri`); the psi steps are the same pair applied to the
field equations written with psi as the independent variable.

For one or a few trajectories numpy's per-call overhead on tiny arrays dominates; the same
algorithm on floats is several times faster (:func:`integrate_one`, 15-20 us a step on the
machine of docs/performance.md, of which the six right-hand sides take about half).

**Steps in psi next to the fold.** A trajectory that runs into the singular set has a
square-root end point in x = ln(theta) (psi' ~ 1/sqrt(x* - x)): x-steps must shrink
geometrically and the controller rejects about every other one, so such a trajectory needs
100-200 steps instead of about 60. Seen from psi the same curve x(psi) is smooth up to the set
(dx/dpsi vanishes there linearly). Once a trajectory heads into it (:class:`Fold`), a short
*excursion* takes Dormand-Prince steps in psi, with the same error control, the same leave
test and the same stops (a stop inside a step is landed on exactly), and usually reaches the
set in a few steps. The excursion ends, and the trajectory goes on in x, when psi turns
inside a step (the field only grazes the set and turns back; N, the numerator of psi',
changes sign, or the error estimate refuses the step) or the fold recedes.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from silocheck.theory.radial.dopri import (
    A21,
    A31,
    A32,
    A41,
    A42,
    A43,
    A51,
    A52,
    A53,
    A54,
    A61,
    A62,
    A63,
    A64,
    A65,
    B1,
    B3,
    B4,
    B5,
    B6,
    BUDGET,
    C2,
    C3,
    C4,
    C5,
    DONE,
    E1,
    E3,
    E4,
    E5,
    E6,
    E7,
    GROW_MAX,
    H_FLOOR,
    RUNNING,
    SAFETY,
    SHRINK_MIN,
    STALLED,
)


@dataclass(frozen=True)
class Fold:
    """The set where dpsi/dx blows up (the singular set), for steps in psi next to it.

    ``rhs_psi(psi, x, q)`` returns (dx/dpsi, dq/dpsi, N), N the numerator of dpsi/dx (its sign
    changes where psi turns); ``gap(psi)`` returns the distance to the set (> 0 on the side the
    trajectory comes from) and its derivative d/dpsi; ``psi_s`` is psi on the set [rad].
    """

    rhs_psi: Callable[[float, float, float], tuple[float, float, float]]
    gap: Callable[[float], tuple[float, float]]
    psi_s: float


#: an excursion starts once the gap to the fold is below FOLD_GAP and the square-root model
#: gap**2 ~ (x* - x) puts the fold within FOLD_REACH in x (measured on runs into the set:
#: 0.015-0.03 at the switch; fields that slide past a singular point of the set, which x
#: follows better, show 0.05-0.15)
FOLD_GAP = 0.1
FOLD_REACH = 0.05
#: attempts (accepted or rejected) of one excursion; after one that did not end the
#: trajectory, the next waits until the gap has halved
FOLD_TRIES = 16
#: a psi step covers at most this fraction of the distance left to the fold, so that a field
#: that turns short of it (psi has a maximum there) is seen to turn, as it is in x
FOLD_STEP = 0.9


@dataclass
class RowState:
    """Where a trajectory stands between two steps: enough to go on with the same steps."""

    x: float  #: ln(theta)
    q: float
    psi: float  #: [rad]
    h: float  #: next x-step
    dq: float  #: dq/dx at the point (first stage of the next step)
    dpsi: float  #: dpsi/dx at the point
    pmax: float  #: running max of psi [rad]
    pmin: float
    n_acc: int = 0  #: accepted steps so far
    n_rej: int = 0
    block: float = FOLD_GAP  #: the next excursion waits until the gap is below this


@dataclass(frozen=True)
class ScalarRun:
    """Outcome of :func:`integrate_one` (one trajectory)."""

    status: int  #: DONE, SINGULAR, ...
    y_out: list  #: [(q, psi, running max psi, running min psi), ...] at the stops reached
    psi_max: float  #: largest psi over the trajectory [rad]
    psi_min: float  #: smallest psi [rad]
    x_end: float  #: last accepted x
    n_steps: int  #: accepted steps
    n_rejected: int
    deadline_hit: bool = False  #: stopped by the wall-clock deadline
    n_fold_steps: int = 0  #: accepted steps taken in psi (next to the fold)


def integrate_one(
    rhs: Callable[[float, float, float], tuple[float, float]],
    leave: Callable[[float, float], int],
    x0: float,
    q: float,
    psi: float,
    x_stops,
    rtol: float,
    atol: float,
    *,
    h0: float = 0.25,
    h_max: float = 0.5,
    max_steps: int = 4000,
    deadline: float | None = None,
    fold: Fold | None = None,
    resume: RowState | None = None,
) -> ScalarRun:
    """Integrate one trajectory with the Dormand-Prince 5(4) pair in plain Python floats.

    The step-size control, stops, leave test and Hermite extrema are those of
    :func:`integrator.integrate_rows`, so the two agree to rounding. With ``fold``, excursions
    in psi next to the fold (module docstring). ``resume`` continues a trajectory from a
    :class:`RowState` (``x0``, ``q``, ``psi`` are then ignored and ``x_stops`` holds the stops
    still ahead); without it the trajectory starts at (x0, q, psi) with step h0.

    The step loop is written for speed (it is the hot loop of every single-trajectory solve):
    the tableau, the fold test (:func:`heads_into_fold`) and the Hermite extrema
    (:func:`_hermite_extrema_scalar`) are bound or written out in place, and min/max of two
    floats are comparisons; every operation is the one of those functions, in the same order,
    so the results are the same to the last bit.
    """
    stops = list(x_stops)
    n_stops = len(stops)
    out: list = []
    timed_out = False
    if resume is None:
        x, h = x0, h0
        k1q, k1p = rhs(x, q, psi)
        pmax = pmin = psi
        n_acc = n_rej = 0
        block = FOLD_GAP
    else:
        r = resume
        x, q, psi, h, k1q, k1p, pmax, pmin, n_acc, n_rej, block = (
            r.x,
            r.q,
            r.psi,
            r.h,
            r.dq,
            r.dpsi,
            r.pmax,
            r.pmin,
            r.n_acc,
            r.n_rej,
            r.block,
        )
    fold_gap = fold.gap if fold is not None else None
    reach = -2.0 * FOLD_REACH
    a21, a31, a32, a41, a42, a43 = A21, A31, A32, A41, A42, A43
    a51, a52, a53, a54, a61, a62, a63, a64, a65 = A51, A52, A53, A54, A61, A62, A63, A64, A65
    b1, b3, b4, b5, b6 = B1, B3, B4, B5, B6
    c2, c3, c4, c5 = C2, C3, C4, C5
    e1, e3, e4, e5, e6, e7 = E1, E3, E4, E5, E6, E7
    grow, shrink, safety, h_floor, inf = GROW_MAX, SHRINK_MIN, SAFETY, H_FLOOR, math.inf
    sqrt, copysign, perf_counter = math.sqrt, math.copysign, time.perf_counter
    n_fold = 0
    status = RUNNING
    k = 0
    check_fold = resume is not None  # a trajectory handed over may stand right before the fold
    while True:
        if check_fold and fold_gap is not None:
            g, dg = fold_gap(psi)  # heads_into_fold, written out
            rate = dg * k1p
            if g < block and rate < 0.0 and g < reach * rate:
                st = RowState(x, q, psi, h, k1q, k1p, pmax, pmin, n_acc, n_rej, block)
                exc = excursion(fold, rhs, leave, st, stops[k:], rtol, atol, h_max, max_steps, deadline)
                out.extend(exc.out)
                k += len(exc.out)
                x, q, psi, h, k1q, k1p, pmax, pmin, n_acc, n_rej, block = (
                    st.x,
                    st.q,
                    st.psi,
                    st.h,
                    st.dq,
                    st.dpsi,
                    st.pmax,
                    st.pmin,
                    st.n_acc,
                    st.n_rej,
                    st.block,
                )
                n_fold += exc.n_fold
                if exc.code != RUNNING:
                    status, timed_out = exc.code, exc.timed_out
                    break
        check_fold = False
        if n_acc + n_rej >= max_steps or (deadline is not None and (n_acc + n_rej) % 32 == 0 and perf_counter() > deadline):
            status = BUDGET
            timed_out = deadline is not None and perf_counter() > deadline
            break
        target = stops[k]
        gap = target - x
        clipped = h >= gap
        hh = gap if clipped else h
        ha = hh * a21
        k2q, k2p = rhs(x + c2 * hh, q + ha * k1q, psi + ha * k1p)
        k3q, k3p = rhs(x + c3 * hh, q + hh * (a31 * k1q + a32 * k2q), psi + hh * (a31 * k1p + a32 * k2p))
        k4q, k4p = rhs(x + c4 * hh, q + hh * (a41 * k1q + a42 * k2q + a43 * k3q), psi + hh * (a41 * k1p + a42 * k2p + a43 * k3p))
        k5q, k5p = rhs(
            x + c5 * hh,
            q + hh * (a51 * k1q + a52 * k2q + a53 * k3q + a54 * k4q),
            psi + hh * (a51 * k1p + a52 * k2p + a53 * k3p + a54 * k4p),
        )
        k6q, k6p = rhs(
            x + hh,
            q + hh * (a61 * k1q + a62 * k2q + a63 * k3q + a64 * k4q + a65 * k5q),
            psi + hh * (a61 * k1p + a62 * k2p + a63 * k3p + a64 * k4p + a65 * k5p),
        )
        qn = q + hh * (b1 * k1q + b3 * k3q + b4 * k4q + b5 * k5q + b6 * k6q)
        pn = psi + hh * (b1 * k1p + b3 * k3p + b4 * k4p + b5 * k5p + b6 * k6p)
        xn = target if clipped else x + hh
        k7q, k7p = rhs(xn, qn, pn)
        eq_ = hh * (e1 * k1q + e3 * k3q + e4 * k4q + e5 * k5q + e6 * k6q + e7 * k7q)
        ep_ = hh * (e1 * k1p + e3 * k3p + e4 * k4p + e5 * k5p + e6 * k6p + e7 * k7p)
        # max(a, b) is a unless b > a, min(a, b) is a unless b < a (also with NaN)
        aq, aqn = abs(q), abs(qn)
        sq = atol + rtol * (aqn if aqn > aq else aq)
        ap, apn = abs(psi), abs(pn)
        m = ap if ap > 1.0 else 1.0
        sp = rtol * (apn if apn > m else m)
        err = abs(eq_) / sq
        ep_ = abs(ep_) / sp
        if ep_ > err:
            err = ep_
        if not (err == err and err < inf and qn == qn and pn == pn):  # NaN or inf
            err = inf
        if err == 0.0:
            fac = grow
        else:
            fac = safety * err**-0.2
            if shrink > fac:
                fac = shrink
            if fac > grow:
                fac = grow
        if err <= 1.0:
            # _hermite_extrema_scalar(psi, pn, hh * k1p, hh * k7p), written out
            d0, d1 = hh * k1p, hh * k7p
            dy = pn - psi
            h2 = 3.0 * dy - 2.0 * d0 - d1
            h3 = d0 + d1 - 2.0 * dy
            lo_s = pn if pn < psi else psi
            hi_s = pn if pn > psi else psi
            qa, qb = 3.0 * h3, 2.0 * h2
            disc = qb * qb - 4.0 * qa * d0
            if not disc < 0.0:
                if abs(qa) < 1e-14 * (abs(qb) + abs(d0) + 1e-300):
                    roots = (-d0 / qb,) if qb != 0.0 else ()
                else:
                    qq = -0.5 * (qb + copysign(sqrt(disc), qb))
                    roots = (qq / qa, d0 / qq) if qq != 0.0 else (qq / qa,)
                for t in roots:
                    if 0.0 < t < 1.0:
                        v = psi + t * (d0 + t * (h2 + t * h3))
                        if v < lo_s:
                            lo_s = v
                        if v > hi_s:
                            hi_s = v
            if hi_s > pmax:
                pmax = hi_s
            if lo_s < pmin:
                pmin = lo_s
            x, q, psi, k1q, k1p = xn, qn, pn, k7q, k7p
            n_acc += 1
            hf = hh * fac
            if not clipped or hf > h:  # min(max(h, hf) if clipped else hf, h_max)
                h = hf
            if h > h_max:
                h = h_max
            code = leave(q, psi)
            if code != RUNNING:
                status = code
                break
            if clipped:
                out.append((q, psi, pmax, pmin))
                k += 1
                if k == n_stops:
                    status = DONE
                    break
            check_fold = True
        else:
            n_rej += 1
            h = hh * fac
            if h > h_max:
                h = h_max
            if h < h_floor:
                status = STALLED
                break
    return ScalarRun(status, out, pmax, pmin, x, n_acc, n_rej, timed_out, n_fold)


def heads_into_fold(fold: Fold, psi: float, dpsi: float, block: float = FOLD_GAP) -> bool:
    """Gap below ``block`` (<= FOLD_GAP) and, by gap**2 ~ (x* - x), the fold within FOLD_REACH."""
    g, dg = fold.gap(psi)
    if g >= block:
        return False
    rate = dg * dpsi  # d(gap)/dx
    return rate < 0.0 and g < -2.0 * FOLD_REACH * rate


@dataclass
class Excursion:
    """Outcome of :func:`excursion`."""

    code: int = RUNNING  #: RUNNING (go on in x), or how the trajectory ended
    out: list = field(default_factory=list)  #: stops landed on, as in :class:`ScalarRun`
    n_fold: int = 0  #: accepted psi steps
    timed_out: bool = False


def excursion(
    fold: Fold, rhs, leave, st: RowState, stops: list, rtol: float, atol: float, h_max: float, max_steps: int, deadline
) -> Excursion:
    """Dormand-Prince steps in psi (state x, q) next to the fold; ``st`` is updated in place.

    x(psi) is smooth up to the fold psi_s, so the steps are limited only by the error control
    and by FOLD_STEP times the distance left to psi_s: a trajectory that reaches the set gets
    within SINGULAR_EPS of it in a few steps, where the leave test ends it as it would in x.
    A trajectory that turns short of the set (psi has a maximum, N changes sign) makes x(psi)
    singular there: the step is refused (a sign change of N at a stage, or the error estimate)
    and the excursion ends, since x is the right variable there; so it does when the fold
    recedes (|dx/dpsi| has doubled, or the gap is over 2 FOLD_GAP) or after FOLD_TRIES
    attempts. A stop crossed inside a step is landed on exactly (regula falsi on the step
    length). The state then holds the point reached, with dq/dx, dpsi/dx there and an x-step
    equivalent to the last psi step, and ``block`` = half the gap there.
    """
    f = fold.rhs_psi
    res = Excursion()
    x, q, psi, pmax, pmin, n_acc, n_rej = st.x, st.q, st.psi, st.pmax, st.pmin, st.n_acc, st.n_rej
    st.block = 0.5 * fold.gap(psi)[0]
    sig = 1.0 if fold.psi_s > psi else -1.0
    k1x, k1q, n1 = f(psi, x, q)
    if not (sig * k1x > 0.0 and math.isfinite(k1x) and math.isfinite(k1q) and n1 != 0.0):
        return res  # x does not advance towards the fold in psi: nothing to gain
    dx_entry = abs(k1x)
    hp = abs(fold.psi_s - psi)
    for _ in range(FOLD_TRIES):
        if n_acc + n_rej >= max_steps or (deadline is not None and time.perf_counter() > deadline):
            res.code = BUDGET
            res.timed_out = deadline is not None and time.perf_counter() > deadline
            break
        cap = FOLD_STEP * abs(fold.psi_s - psi)
        clipped = hp >= cap
        hh = cap if clipped else hp
        hs = sig * hh
        xn, qn, k7x, k7q, n7, err, turned = _psi_step(f, psi, x, q, k1x, k1q, n1, hs, rtol, atol)
        if turned:  # psi turns inside the step: the field grazes the set
            n_rej += 1
            break
        fac = GROW_MAX if err == 0.0 else min(GROW_MAX, max(SHRINK_MIN, SAFETY * err**-0.2))
        if err > 1.0:
            n_rej += 1
            hp = hh * fac
            continue
        n_acc += 1
        res.n_fold += 1
        landed = xn >= stops[0]
        if landed:  # the next stop lies inside this step: end the step on it
            t, qn = _land(f, psi, x, q, k1x, k1q, n1, hs, xn, stops[0], rtol, atol)
            xn, pn = stops[0], psi + t
            clipped = False
        else:
            pn = psi + hs
        x, q, psi = xn, qn, pn
        pmax, pmin = max(pmax, psi), min(pmin, psi)
        hp = max(hp, hh * fac) if clipped else hh * fac
        res.code = leave(q, psi)
        if res.code != RUNNING:
            break
        if landed:
            res.out.append((q, psi, pmax, pmin))
            stops = stops[1:]
            if not stops:
                res.code = DONE
                break
            k1x, k1q, n1 = f(psi, x, q)
        else:
            k1x, k1q, n1 = k7x, k7q, n7
        if not (math.isfinite(k1x) and abs(k1x) <= 2.0 * dx_entry and fold.gap(psi)[0] < 2.0 * FOLD_GAP):
            break  # psi is turning or the fold recedes: back to steps in x
    st.x, st.q, st.psi, st.pmax, st.pmin, st.n_acc, st.n_rej = x, q, psi, pmax, pmin, n_acc, n_rej
    if res.n_fold and res.code == RUNNING:
        st.dq, st.dpsi = rhs(x, q, psi)
        st.h = min(hp * abs(k1x) if math.isfinite(k1x) else hp, h_max)
        st.block = min(FOLD_GAP, 0.5 * fold.gap(psi)[0])
    return res


def _psi_step(f, psi, x, q, k1x, k1q, n1, hs, rtol, atol):
    """One step of signed length hs in psi: (x, q, dx/dpsi, dq/dpsi, N at the end, error ratio, turned)."""
    k2x, k2q, n2 = f(psi + C2 * hs, x + hs * A21 * k1x, q + hs * A21 * k1q)
    k3x, k3q, n3 = f(psi + C3 * hs, x + hs * (A31 * k1x + A32 * k2x), q + hs * (A31 * k1q + A32 * k2q))
    k4x, k4q, n4 = f(psi + C4 * hs, x + hs * (A41 * k1x + A42 * k2x + A43 * k3x), q + hs * (A41 * k1q + A42 * k2q + A43 * k3q))
    k5x, k5q, n5 = f(
        psi + C5 * hs,
        x + hs * (A51 * k1x + A52 * k2x + A53 * k3x + A54 * k4x),
        q + hs * (A51 * k1q + A52 * k2q + A53 * k3q + A54 * k4q),
    )
    k6x, k6q, n6 = f(
        psi + hs,
        x + hs * (A61 * k1x + A62 * k2x + A63 * k3x + A64 * k4x + A65 * k5x),
        q + hs * (A61 * k1q + A62 * k2q + A63 * k3q + A64 * k4q + A65 * k5q),
    )
    xn = x + hs * (B1 * k1x + B3 * k3x + B4 * k4x + B5 * k5x + B6 * k6x)
    qn = q + hs * (B1 * k1q + B3 * k3q + B4 * k4q + B5 * k5q + B6 * k6q)
    k7x, k7q, n7 = f(psi + hs, xn, qn)
    turned = not (n1 * n2 > 0.0 and n1 * n3 > 0.0 and n1 * n4 > 0.0 and n1 * n5 > 0.0 and n1 * n6 > 0.0 and n1 * n7 > 0.0)
    ex = hs * (E1 * k1x + E3 * k3x + E4 * k4x + E5 * k5x + E6 * k6x + E7 * k7x)
    eq_ = hs * (E1 * k1q + E3 * k3q + E4 * k4q + E5 * k5q + E6 * k6q + E7 * k7q)
    sx = rtol * max(1.0, abs(x), abs(xn))  # x plays the part psi plays in x-steps
    sq = atol + rtol * max(abs(q), abs(qn))
    err = max(abs(ex) / sx, abs(eq_) / sq)
    if not (err == err and err < math.inf and xn == xn and qn == qn):
        err = math.inf
    return xn, qn, k7x, k7q, n7, err, turned


def _land(f, psi, x, q, k1x, k1q, n1, hs, xn, x_stop, rtol, atol):
    """(psi step ending on x_stop, q there) for x < x_stop <= xn at the ends of the step hs."""
    a, fa, b, fb = 0.0, x - x_stop, hs, xn - x_stop
    t = hs
    for _ in range(16):
        if fb == 0.0:
            t = b
            break
        t = a - fa * (b - a) / (fb - fa)
        ft = _psi_step(f, psi, x, q, k1x, k1q, n1, t, rtol, atol)[0] - x_stop
        if abs(ft) <= 4e-16 * max(1.0, abs(x_stop)):
            break
        if (ft < 0.0) == (fa < 0.0):
            a, fa = t, ft
            fb *= 0.5  # Illinois
        else:
            b, fb = t, ft
            fa *= 0.5
    return t, _psi_step(f, psi, x, q, k1x, k1q, n1, t, rtol, atol)[1]


def _hermite_extrema_scalar(y0: float, y1: float, d0: float, d1: float) -> tuple[float, float]:
    """Scalar version of :func:`_hermite_extrema`."""
    dy = y1 - y0
    c2 = 3.0 * dy - 2.0 * d0 - d1
    c3 = d0 + d1 - 2.0 * dy
    lo, hi = min(y0, y1), max(y0, y1)
    a, b, c = 3.0 * c3, 2.0 * c2, d0
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return lo, hi
    if abs(a) < 1e-14 * (abs(b) + abs(c) + 1e-300):
        roots = (-c / b,) if b != 0.0 else ()
    else:
        sq = math.sqrt(disc)
        qq = -0.5 * (b + math.copysign(sq, b))
        roots = (qq / a, c / qq) if qq != 0.0 else (qq / a,)
    for t in roots:
        if 0.0 < t < 1.0:
            v = y0 + t * (d0 + t * (c2 + t * c3))
            lo, hi = min(lo, v), max(hi, v)
    return lo, hi
