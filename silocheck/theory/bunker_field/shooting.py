"""Shooting on the centreline value P0: one integration, the bracket and Brent, the sampled field.

Nedderman (1992), section 7.3. The wall state (sigma_w, tau_w) is known in advance (tau_w from
vertical equilibrium, sigma_w from the wall yield locus), so the residual of a shot is the wall
normal stress of the integrated field minus sigma_w. Where the wall is (nearly) a
characteristic the integration runs in psi instead of X.
"""

from __future__ import annotations

import math

import numpy as np

from silocheck.errors import DomainError, MethodFailed
from silocheck.theory._domain import angle_open, positive
from silocheck.theory.bunker_field.equations import (
    SHAPES,
    WallState,
    abs_tolerances,
    chi_singular,
    chi_stall,
    cylinder_series,
    kappa_of,
    n_psi_offset,
    psi_deg,
    psi_path_start,
    psi_rhs,
    psi_rhs_cylinder,
    psi_rhs_plane,
    x_rhs_cylinder,
    x_rhs_plane,
)
from silocheck.theory.bunker_field.ode import OdeRun, dop853
from silocheck.theory.bunker_field.results import BunkerFieldResult, CentrelineShot
from silocheck.theory.roots import brent_root

MAX_SCAN = 60


def integration_failure(sol: OdeRun) -> str:
    """Why an integration stopped, in the words of a design report, from its typed ``status``.

    ``status == -1`` is a failed step (the codes of :class:`~silocheck.theory.bunker_field.ode.OdeRun`,
    which are solve_ivp's). The integrations here use DOP853, an explicit Runge-Kutta
    pair (Dormand & Prince (1980); Hairer et al. (1993), section II.5), whose step fails only
    when the step size that would keep the error within the tolerance falls below the spacing
    of floating-point numbers. Any other status stopped early (an event) before the end of
    the range.
    """
    if sol.status == -1:
        return (
            "the integrator could not keep its error within the tolerance: the field changes too fast, far outside the range of the method"
        )
    return "the integrator stopped before the end of the range"


class ShotFailed(Exception):
    """An integration could not be completed (carries the reason)."""



def shoot_from_centreline(
    phi: float,
    P0: float,
    shape: str = "plane",
    state: str = "active",
    rtol: float = 1e-10,
    n_points: int = 51,
    *,
    beyond: float = 0.0,
    r0: float = 1e-5,
) -> CentrelineShot:
    """Integrate a cohesionless field from the centreline with psi as the independent variable.

    Nedderman (1992), section 7.3 (fully rough walls); silocheck docs/theory/exact_fields.md#fully-rough-walls-psi-integration.

    X(psi) rises from 0 on the centreline to X_max at 2 psi = 90 + phi. If X_max >= 1 the field
    reaches the wall and the wall friction it represents follows from (7.3.20) at the psi where
    X = 1 first; if X_max < 1 that P0 is unrealisable. The passive cylinder with phi > 30 deg
    has no maximum (psi stalls, R grows without bound), so every P0 reaches the wall.

    Parameters
    ----------
    phi : float
        Angle of internal friction [deg], 0 < phi < 90.
    P0 : float
        Centreline p/(gamma*a) [-], > 0.
    shape, state : str
        As in :func:`solve_bunker_field`.
    rtol : float
        Integration tolerance [-], 1e-13..1e-3.
    n_points : int
        Number of samples of (psi, X, P) on the first branch, 2..10001 (as many again beyond
        the maximum when ``beyond`` > 0).
    beyond : float
        Continue this far past the maximum [deg of psi], plane case only, 0 <= beyond < 45 - phi/2
        (shows that X falls again).
    r0 : float
        Cylinder series start, as in :func:`solve_bunker_field`.

    Returns
    -------
    CentrelineShot
        Raises :class:`silocheck.errors.MethodFailed` if the integration itself fails.

    >>> shot = shoot_from_centreline(30.0, 2.0 * math.sqrt(3.0))  # cot(phi)/(1 - s)
    >>> round(shot.X_max, 8), round(shot.implied_phi_w, 6)  # the fully rough P0: touches X = 1
    (1.0, 30.0)
    """
    angle_open("phi", phi)
    positive("P0", P0, "(gamma*a units)")
    kappa = kappa_of(state)
    if shape not in SHAPES:
        raise DomainError(f"shape = {shape!r} is invalid: use 'plane' or 'cylindrical'")
    if not (math.isfinite(rtol) and 1e-13 <= rtol <= 1e-3):
        raise DomainError(f"rtol = {rtol!r} is out of range: it must lie between 1e-13 and 1e-3")
    if not (isinstance(n_points, (int, np.integer)) and 2 <= n_points <= 10001):
        raise DomainError(f"n_points = {n_points!r} is out of range: it must be an integer from 2 to 10001")
    if not (math.isfinite(r0) and 0.0 < r0 <= 1e-3):
        raise DomainError(f"r0 = {r0!r} is out of range: it must lie in (0, 1e-3]")
    limit = 45.0 - phi / 2.0
    if not (math.isfinite(beyond) and 0.0 <= beyond < limit):
        raise DomainError(f"beyond = {beyond!r} deg is out of range: it must lie in [0, {limit:g}) deg")
    if beyond > 0.0 and shape != "plane":
        raise DomainError("beyond > 0 is only available for shape = 'plane' (the cylinder ODE has further singular points)")
    s = math.sin(math.radians(phi))
    chi_s = chi_singular(s, kappa)
    stall = shape == "cylindrical" and kappa == 1 and s > 0.5
    # the first branch ends at the singular set, or (passive cylinder, s > 1/2) near the stall
    chi_end = chi_stall(s) * (1.0 - 1e-9) if stall else chi_s
    chi_stop = chi_end + kappa * math.radians(beyond)
    t0, y0 = psi_path_start(P0, s, kappa, shape, r0)

    def reach_wall(t, y, *_):
        return y[0] - 1.0

    reach_wall.terminal = stall  # the stall branch is unbounded: stop at the wall
    sol = dop853(
        psi_rhs(shape),
        (t0, chi_stop),
        y0,
        rtol=rtol,
        atol=abs_tolerances(rtol, 1.0, P0),
        args=(s, kappa),
        dense_output=True,
        events=reach_wall,
    )
    if sol.status == -1:
        raise MethodFailed(f"the psi-integration from the centreline failed for P0 = {P0:g} ({integration_failure(sol)})")
    # n_points samples on the first branch (ending exactly on its end), then n_points more beyond
    chis = np.linspace(t0, min(sol.t[-1], chi_end, key=abs), n_points)
    if beyond > 0.0:
        chis = np.concatenate([chis, np.linspace(chi_end, chi_stop, n_points + 1)[1:]])
    Y = sol.sol(chis)
    X_max = psi_max = None
    if not stall:
        X_max = float(sol.sol(chi_s)[0])
        psi_max = psi_deg(chi_s, kappa)
    hits = sol.t_events[0]
    on_branch = [h for h in hits if abs(h) <= abs(chi_end) + 1e-15]
    psi_w = phi_w = None
    if on_branch:
        chi_w = float(on_branch[0])
        psi_w = psi_deg(chi_w, kappa)
        c2, s2 = kappa * math.cos(2 * chi_w), kappa * math.sin(2 * chi_w)
        phi_w = math.degrees(math.atan(s * s2 / (1.0 + s * c2)))
    elif X_max is not None and X_max >= 1.0 - 10 * rtol:  # touches the wall at the maximum: fully rough
        psi_w, phi_w = psi_max, float(phi)
    realisable = psi_w is not None
    if realisable:
        reason = ""
    elif X_max is None:
        reason = f"unrealisable: the field with P0 = {P0:g} did not reach R = 1 before psi stalls"
    else:
        reason = (
            f"unrealisable: X_max = {X_max:.6g} < 1, so the field with P0 = {P0:g} ends on the singular set "
            f"2psi = 90 + phi before reaching the wall and satisfies no wall condition"
        )
    return CentrelineShot(
        status="ok" if realisable else "not_applicable",
        reason=reason,
        realisable=realisable,
        P0=float(P0),
        X_max=X_max,
        psi_at_max=psi_max,
        psi_at_wall=psi_w,
        implied_phi_w=phi_w,
        psi=np.array([psi_deg(x, kappa) for x in chis]),
        X=Y[0],
        P=Y[1],
    )



class Shooter:
    """Shooting on P0 for one (shape, state, wall) problem; counts integrations."""

    def __init__(self, s, kappa, shape, wall: WallState, c, rtol, r0, path):
        self.s, self.kappa, self.shape, self.wall, self.rtol, self.r0, self.path = s, kappa, shape, wall, rtol, r0, path
        self.c_cot = c * math.sqrt(1.0 - s * s) / s
        self.sig_star = wall.sigma + self.c_cot  # target sigma*_w = p*(1 + s cos 2psi) at the wall
        self.shots = 0

    # -- one integration ------------------------------------------------------------------
    def _x_run(self, P0, dense=False, t_eval=None):
        s, kappa = self.s, self.kappa
        chi_scale = abs(self.wall.chi) * min(1.0, self.est / P0) or 1.0
        if self.shape == "plane":
            t0, y0, rhs = 0.0, [0.0, P0, 0.0], x_rhs_plane
        else:
            R0 = self.r0 * min(1.0, 2.0 * s * P0)
            P, chi = cylinder_series(R0, P0, s, kappa)
            t0, y0, rhs = R0, [chi, P, P0 * (1.0 - kappa * s) * R0 * R0], x_rhs_cylinder
        thr = 0.5 * self.wall.dist

        def singular(t, y, *_):
            return math.cos(2.0 * y[0]) + kappa * s - thr

        singular.terminal = True
        self.shots += 1
        sol = dop853(
            rhs,
            (t0, 1.0),
            y0,
            rtol=self.rtol,
            atol=abs_tolerances(self.rtol, chi_scale, P0),
            args=(s, kappa),
            events=singular,
            dense_output=dense,
            t_eval=t_eval,
        )
        if sol.status == -1:
            raise ShotFailed(f"integration in X failed at P0 = {P0:.10g} ({integration_failure(sol)})")
        return sol

    def _psi_run(self, P0, dense=False):
        s, kappa = self.s, self.kappa
        t0, y0 = psi_path_start(P0, s, kappa, self.shape, self.r0)
        self.shots += 1
        sol = dop853(
            psi_rhs(self.shape),
            (t0, self.wall.chi),
            y0,
            rtol=self.rtol,
            atol=abs_tolerances(self.rtol, 1.0, P0),
            args=(s, kappa),
            dense_output=dense,
        )
        if sol.status == -1:
            raise ShotFailed(f"integration in psi failed at P0 = {P0:.10g} ({integration_failure(sol)})")
        return sol

    def residual(self, P0):
        """Relative miss of the wall condition; negative means P0 is too small."""
        if P0 in self._cache:
            return self._cache[P0]
        if self.path == "psi":
            f = float(self._psi_run(P0).y[0, -1]) - 1.0  # X (or R) at psi_w, minus the wall
        else:
            sol = self._x_run(P0)
            if sol.status == 1:  # reached the singular set before the wall: P0 too small
                f = -1.0
            else:
                chi, P = sol.y[0, -1], sol.y[1, -1]
                f = (P * (1.0 + self.s * self.kappa * math.cos(2.0 * chi)) - self.sig_star) / self.sig_star
        self._cache[P0] = f
        return f

    # -- bracket and Brent ----------------------------------------------------------------
    def find_P0(self):
        """Scan for a bracket of the wall condition, then Brent.

        The scan starts from the uniform-horizontal-stress estimate (exact for a slot). Its
        first step uses the scaling of the equations (P -> lambda P, X -> lambda X), under which
        both residuals are close to proportional to P0/P0_root - 1, so P0/(1 + f) is the root of
        that model; later steps are secant steps (limited to a factor 4). A bracket a little
        wider than the last step is then widened geometrically until the residual changes sign,
        and Brent's method finishes.
        """
        self._cache = {}
        self.est = x = self.sig_star / (1.0 + self.kappa * self.s)
        valid: list[tuple[float, float]] = []
        delta = 1.0
        for _ in range(12):
            f = self.residual(x)
            if f == 0.0:
                return x
            if f <= -1.0 + 1e-12:  # the run stopped on the singular set: P0 far too small
                x_new = 4.0 * x
            else:
                valid.append((x, f))
                x_new = x / (1.0 + f)
                if len(valid) >= 2:
                    (x1, f1), (x2, f2) = valid[-2], valid[-1]
                    if f2 != f1:
                        sec = x2 - f2 * (x2 - x1) / (f2 - f1)
                        if math.isfinite(sec) and x2 / 4.0 <= sec <= 4.0 * x2:
                            x_new = sec
            if not (1e-250 < x_new < 1e250):
                break
            delta = abs(x_new / x - 1.0)
            x = x_new
            if delta < 1e-6:
                break
        width = min(max(4.0 * delta, 10.0 * self.rtol), 0.5)
        for _ in range(MAX_SCAN):
            lo, hi = x / (1.0 + width), x * (1.0 + width)
            f_lo, f_hi = self.residual(lo), self.residual(hi)
            if f_lo <= 0.0 <= f_hi:
                break
            x = hi if f_hi < 0.0 else lo  # move towards the root and widen
            width = min(3.0 * width, 1e3)
            if not (1e-250 < x < 1e250):
                break
        if not (f_lo <= 0.0 <= f_hi):
            raise ShotFailed(
                f"no P0 found that meets the wall condition: scanned P0 up to {lo:.4g}..{hi:.4g} "
                f"(relative residuals {f_lo:.3g}, {f_hi:.3g})"
            )
        if f_lo == 0.0:
            return lo
        if f_hi == 0.0:
            return hi
        return brent_root(self.residual, lo, hi, xtol=1e-3 * self.rtol * lo, rtol=max(1e-3 * self.rtol, 1e-15), maxiter=200)

    # -- the final field ------------------------------------------------------------------
    def _invert(self, sol, target, t0):
        """chi at which X(chi) (monotone on the branch) equals each target: safeguarded Newton."""
        s, kappa, end = self.s, self.kappa, self.wall.chi
        lo, hi = np.full(target.size, t0), np.full(target.size, end)
        at_wall = (target >= sol.y[0, -1]) | (target == 1.0)  # the wall is chi_w by definition
        x = t0 + (end - t0) * target  # X is roughly linear in chi
        for _ in range(80):
            Y = sol.sol(x)
            g = Y[0] - target
            below = g < 0.0
            lo, hi = np.where(below, x, lo), np.where(below, hi, x)
            c2 = kappa * np.cos(2.0 * x)
            if self.shape == "plane":
                d = 2.0 * Y[1] * s * (s + c2) / (1.0 + s * c2)
            else:
                e = n_psi_offset(s, kappa)
                d = 2.0 * Y[1] if e == 0.0 else 4.0 * s * Y[1] * (s + c2) / (2.0 * s * (s + c2) + e)
            with np.errstate(divide="ignore", invalid="ignore"):
                xn = x - g / d
            outside = ~np.isfinite(xn) | ((xn - lo) * (xn - hi) > 0.0)
            xn = np.where(outside, 0.5 * (lo + hi), xn)
            moved = np.max(np.abs(xn - x)) if x.size else 0.0
            x = np.where(at_wall, end, xn)
            g = np.where(at_wall, 0.0, g)
            if not x.size or np.max(np.abs(g)) <= 1e-14 or moved <= 1e-15:
                break
        return x

    def field(self, P0, n_points, base) -> BunkerFieldResult:
        """Integrate once more at the converged P0 and sample the profiles on 0..1."""
        s, kappa, cyl = self.s, self.kappa, self.shape == "cylindrical"
        grid = np.linspace(0.0, 1.0, n_points)
        chi = np.zeros(n_points)
        P = np.full(n_points, float(P0))
        if self.path == "x":
            sol = self._x_run(P0, dense=True)
            if sol.status != 0:
                raise ShotFailed(f"the converged P0 = {P0:.10g} does not reach the wall")
            inside = grid >= sol.t[0]
            Y = sol.sol(grid[inside])
            chi[inside], P[inside] = Y[0], Y[1]
            M_end = sol.y[2, -1]
            dpsi0 = x_rhs_cylinder(sol.t[0], sol.y[:, 0], s, kappa)[0] if cyl else x_rhs_plane(0.0, [0.0, P0, 0.0], s, kappa)[0]
            chi[-1], P[-1] = sol.y[0, -1], sol.y[1, -1]
        else:
            sol = self._psi_run(P0, dense=True)
            M_end = sol.y[2, -1]
            t0 = sol.t[0]
            inside = grid >= sol.y[0, 0]
            chis = self._invert(sol, grid[inside], t0)
            chi[inside] = chis
            P[inside] = sol.sol(chis)[1]
            P[-1] = sol.y[1, -1]
            y0 = sol.y[:, 0]
            if cyl:
                dpsi0 = 1.0 / psi_rhs_cylinder(t0, y0, s, kappa)[0]
            else:
                dpsi0 = 1.0 / psi_rhs_plane(0.0, y0, s, kappa)[0]
        if cyl:  # points inside the series start
            for i in np.nonzero(~inside)[0]:
                P[i], chi[i] = cylinder_series(grid[i], P0, s, kappa)
        c2, s2 = kappa * np.cos(2.0 * chi), kappa * np.sin(2.0 * chi)
        radial = P * (1.0 + s * c2) - self.c_cot
        vertical = P * (1.0 - s * c2) - self.c_cot
        shear = P * s * s2
        hoop = P * (1.0 + kappa * s) - self.c_cot if cyl else np.empty(0)
        mean = M_end - self.c_cot
        psi = (90.0 if kappa == -1 else 0.0) + np.degrees(chi)
        wall_err = abs(radial[-1] - self.wall.sigma) / self.sig_star
        arrays = (radial, vertical, shear, hoop, psi)
        if not (all(np.all(np.isfinite(a)) for a in arrays) and math.isfinite(mean)):
            raise ShotFailed("the integrated field is not finite")
        if wall_err > max(1e3 * self.rtol, 1e-9):
            raise ShotFailed(f"the converged field misses the wall condition by {wall_err:.3g} (relative)")
        warn = []
        low = min(float(radial.min()), float(vertical.min()), float(hoop.min()) if cyl else math.inf)
        if low < 0.0:
            warn.append(f"tensile stress {low:.4g} gamma*a inside the field (cohesion): granular solids may crack there")
        df = float(vertical[-1] / mean) if mean > 0.0 else None
        if df is None:
            warn.append(f"mean vertical stress {mean:.4g} gamma*a is not positive: the distribution factor is undefined")
        return BunkerFieldResult(
            status="ok",
            reason="",
            P0=float(P0),
            psi_wall=float(psi[-1]),
            R=grid,
            psi=psi,
            radial_stress=radial,
            vertical_stress=vertical,
            shear_stress=shear,
            hoop_stress=hoop,
            centreline_vertical_stress=float(P0 * (1.0 - kappa * s) - self.c_cot),
            wall_normal_stress=float(radial[-1]),
            wall_shear_stress=float(shear[-1]),
            wall_vertical_stress=float(vertical[-1]),
            mean_vertical_stress=float(mean),
            distribution_factor=df,
            centreline_dpsi_dR=math.degrees(dpsi0),
            integration=self.path,
            shots=self.shots,
            warnings=tuple(warn),
            **base,
        )

