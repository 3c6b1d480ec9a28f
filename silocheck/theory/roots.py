"""Brent's root finder and Brent's bounded minimiser in plain Python floats.

Brent (1973), chapter 4 (zeroin: a bracketed root by bisection, secant and inverse quadratic
interpolation) and chapter 5 (fmin: a bounded minimum by golden-section search and successive
parabolic interpolation). The methods of silocheck used scipy.optimize's ``brentq`` and
``minimize_scalar(method="bounded")`` for these; both are the same two algorithms, and the
step logic here follows theirs step by step, so the iterates agree to the last bit. They are
written out here because importing scipy.optimize takes about 1 s
(docs/performance.md#the-cli-end-to-end), longer than a whole bin run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

_EPS = 2.220446049250313e-16  # spacing of doubles at 1.0


class RootNotBracketed(ValueError):
    """f(a) and f(b) have the same sign: the interval holds no root Brent's method can find."""


class NoConvergence(RuntimeError):
    """The iteration limit was reached before the tolerance was met."""


def brent_root(
    f: Callable[[float], float],
    a: float,
    b: float,
    xtol: float = 2e-12,
    rtol: float = 4 * _EPS,
    maxiter: int = 100,
) -> float:
    """A root of f in [a, b], where f(a) and f(b) differ in sign: Brent's zeroin.

    Brent (1973), chapter 4. Each step keeps a bracket [x_cur, x_blk] with a sign change and
    tries, in order, inverse quadratic interpolation through the last three points (or the
    secant through two), accepting the trial only if it is less than half the step before
    last and lies well inside the bracket; otherwise it bisects. The answer is returned when
    half the bracket is below (xtol + rtol |x|)/2 or f is exactly zero, so it lies within
    xtol + rtol |x| of a sign change of f.

    Parameters
    ----------
    f : callable
        f(x) -> float, continuous on [a, b].
    a, b : float
        The ends of the bracket.
    xtol, rtol : float
        Absolute and relative tolerance on x; xtol > 0, rtol >= 4 eps (as scipy's brentq).
    maxiter : int
        Largest number of iterations (each one evaluation of f).

    Returns
    -------
    float
        The root. Raises :class:`RootNotBracketed` if f(a) and f(b) have the same sign and
        :class:`NoConvergence` if maxiter iterations do not meet the tolerance.

    >>> round(brent_root(lambda x: x * x - 2.0, 0.0, 2.0), 12)
    1.414213562373
    """
    if not xtol > 0.0:
        raise ValueError(f"xtol = {xtol!r} must be positive")
    if not rtol >= 4 * _EPS:
        raise ValueError(f"rtol = {rtol!r} is too small: it must be at least 4 eps = {4 * _EPS:.3g}")
    if maxiter < 0:
        raise ValueError(f"maxiter = {maxiter!r} must be non-negative")
    xpre, xcur = float(a), float(b)
    fpre, fcur = float(f(xpre)), float(f(xcur))
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    if math.copysign(1.0, fpre) == math.copysign(1.0, fcur):
        raise RootNotBracketed(f"f(a) = {fpre:.6g} and f(b) = {fcur:.6g} at a = {a!r}, b = {b!r} have the same sign: no root is bracketed")
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0.0 and fcur != 0.0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2.0
        sbis = (xblk - xcur) / 2.0
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # secant
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # inverse quadratic interpolation
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):  # a good short step
                spre, scur = scur, stry
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0.0 else -delta)
        fcur = float(f(xcur))
    raise NoConvergence(f"Brent's root finder did not converge in {maxiter} iterations (last x = {xcur!r}, f = {fcur!r})")


@dataclass(frozen=True)
class Minimum:
    """Outcome of :func:`brent_minimize`: the minimiser, the value there and the work done."""

    x: float
    fun: float
    nfev: int
    converged: bool  #: False if maxfun evaluations ran out or f gave NaN


def brent_minimize(f: Callable[[float], float], lower: float, upper: float, xatol: float = 1e-5, maxfun: int = 500) -> Minimum:
    """A local minimum of f on [lower, upper]: Brent's fmin (golden section plus parabolas).

    Brent (1973), chapter 5. The first point is the golden-section point of the interval; each
    step tries the parabola through the three best points and falls back on a golden-section
    step when the parabola's minimum is outside the interval or the step would be more than
    half the one before last. f is never evaluated closer than tol1 = sqrt(eps)|x| + xatol/3
    to a point already taken, and the search stops when the interval around the best point
    is within 2 tol1 of it. As scipy's ``minimize_scalar(method="bounded")`` (which is this
    algorithm), the ends themselves are never evaluated.

    Parameters
    ----------
    f : callable
        f(x) -> float.
    lower, upper : float
        Finite bounds, lower <= upper.
    xatol : float
        Absolute tolerance on x.
    maxfun : int
        Largest number of evaluations of f.

    Returns
    -------
    Minimum
        ``x`` (the best point), ``fun`` (f there), ``nfev`` and ``converged``.

    >>> m = brent_minimize(lambda x: (x - 1.0) ** 2, 0.0, 3.0)
    >>> round(m.x, 5), m.converged
    (1.0, True)
    """
    if not (math.isfinite(lower) and math.isfinite(upper)):
        raise ValueError(f"the bounds ({lower!r}, {upper!r}) must be finite")
    if lower > upper:
        raise ValueError(f"the lower bound {lower!r} exceeds the upper bound {upper!r}")
    sqrt_eps = math.sqrt(2.2e-16)
    golden_mean = 0.5 * (3.0 - math.sqrt(5.0))
    a, b = float(lower), float(upper)
    fulc = a + golden_mean * (b - a)
    nfc = xf = fulc
    rat = e = 0.0
    fx = float(f(xf))
    num = 1
    fu = math.inf
    ffulc = fnfc = fx
    xm = 0.5 * (a + b)
    tol1 = sqrt_eps * abs(xf) + xatol / 3.0
    tol2 = 2.0 * tol1
    converged = True
    while abs(xf - xm) > tol2 - 0.5 * (b - a):
        golden = True
        if abs(e) > tol1:  # try a parabola through the three best points
            golden = False
            r = (xf - nfc) * (fx - ffulc)
            q = (xf - fulc) * (fx - fnfc)
            p = (xf - fulc) * q - (xf - nfc) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r, e = e, rat
            if abs(p) < abs(0.5 * q * r) and p > q * (a - xf) and p < q * (b - xf):
                rat = (p + 0.0) / q
                x = xf + rat
                if (x - a) < tol2 or (b - x) < tol2:  # too close to an end: step tol1 towards the middle
                    rat = tol1 * (1.0 if xm - xf >= 0.0 else -1.0)
            else:
                golden = True
        if golden:
            e = (a - xf) if xf >= xm else (b - xf)
            rat = golden_mean * e
        step = max(abs(rat), tol1)
        x = xf + (step if rat >= 0.0 else -step)
        fu = float(f(x))
        num += 1
        if fu <= fx:
            if x >= xf:
                a = xf
            else:
                b = xf
            fulc, ffulc = nfc, fnfc
            nfc, fnfc = xf, fx
            xf, fx = x, fu
        else:
            if x < xf:
                a = x
            else:
                b = x
            if fu <= fnfc or nfc == xf:
                fulc, ffulc = nfc, fnfc
                nfc, fnfc = x, fu
            elif fu <= ffulc or fulc == xf or fulc == nfc:
                fulc, ffulc = x, fu
        xm = 0.5 * (a + b)
        tol1 = sqrt_eps * abs(xf) + xatol / 3.0
        tol2 = 2.0 * tol1
        if num >= maxfun:
            converged = False
            break
    if math.isnan(xf) or math.isnan(fx) or math.isnan(fu):
        converged = False
    return Minimum(x=xf, fun=fx, nfev=num, converged=converged)
