"""Jenike flow design from the radial stress field: regime, flow factor, cohesive arching and ratholes.

Everything is computed for the actual delta, phi_w and alpha instead of read from Jenike's charts.
The discharge rate is the ``discharge`` method.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from silocheck import hookimpl
from silocheck.charts.data import flow_function_chart, jenike_chart
from silocheck.context import MethodContext, MethodOutput
from silocheck.errors import DomainError, MethodFailed, NotApplicable
from silocheck.methodkit import HopperGeometry, effective_wall_friction, flag_limit, vertical_part
from silocheck.methods import Applicability, Method, value
from silocheck.models.quantities import PositiveStress, quantity
from silocheck.models.result import CheckResult
from silocheck.models.scene import Scene
from silocheck.theory.flow_function import FlowFunction
from silocheck.theory.jenike import (
    MASS_FLOW_MARGIN_DEFAULT,
    ArchFactor,
    arch_factor,
    jenike_flow_factor,
    mass_flow_regime,
    outlet_for_consolidation_stress,
    size_outlet_for_storage_times,
    wall_normal_stress_ratio,
)
from silocheck.theory.radial import hopper_mass_flow_limit, mass_flow_limit_closed_form, solve_radial_field
from silocheck.theory.rathole import rathole_diameter_from_flow_function
from silocheck.units import G_STANDARD, to_display

DEFAULT_ARCH_FACTOR = {"conical": "cone", "wedge": "slot"}
#: Fixed-point iterations and tolerance [deg] of the secant wall friction angle at the outlet.
OUTLET_FRICTION_ITERATIONS, OUTLET_FRICTION_TOL = 25, 0.01
#: Largest half-angle of the Jenike chart a run keeps for reports [deg].
CHART_ALPHA_MAX = {"conical": 50.0, "wedge": 65.0}


class JenikeOptions(BaseModel):
    """Options of the jenike method."""

    model_config = ConfigDict(extra="forbid")

    flow_factor: float | None = Field(
        None, gt=1.0, le=10.0, description="Override the computed flow factor ff [-], e.g. to check a chart-based design."
    )
    arch_factor: Literal["cone", "slot", "cone_alternative"] | None = Field(
        None,
        description="Form of H(alpha): cone (2 + alpha/60) | slot (1 + alpha/180) | cone_alternative ((130 + alpha)/65, uncertain); default by hopper shape.",
    )
    flow_function_model: Literal["interpolated", "linear", "power"] = Field(
        "interpolated", description="How f_c(sigma_1) is read between test points: interpolated (piecewise linear) | linear | power (fits)."
    )
    mass_flow_margin: quantity("angle", ge=0.0, le=15.0) = Field(
        MASS_FLOW_MARGIN_DEFAULT, description="Required margin of the half-angle below the mass-flow limit [deg]."
    )
    rtol: float = Field(1e-6, ge=1e-10, le=1e-3, description="Requested relative accuracy of the radial field [-].")
    rathole_stress: PositiveStress | None = Field(
        None,
        description="Major consolidation stress sigma_1 for the rathole check [kPa]; default: the largest mean vertical stress above the outlet.",
    )
    mass_flow_limit: quantity("angle", gt=0.0, lt=90.0) | None = Field(
        None,
        description="Mass-flow limit read from Jenike's charts [deg]; overrides the computed one (e.g. for plane flow, where it is uncertain).",
    )
    rathole_friction_angle: quantity("angle", gt=0.0, lt=90.0) | None = Field(
        None,
        description="phi_t of the linearised time yield locus for the rathole factor G [deg]; default material.internal_friction_angle.",
    )


class Jenike(Method):
    """Mass or core flow, ff from q_w of the radial field, the critical outlet and the rathole."""

    id = "jenike"
    title = "Jenike flow design (radial stress field)"
    references = (
        "Jenike (1961), Bulletin 108; Jenike (1964), Bulletin 123",
        "Nedderman (1992) section 7.4 (radial stress field); silocheck docs/theory/exact_fields.md#radial-stress-field",
        "ff from the wall value q_w, arch factor H, critical outlet and ratholes: silocheck docs/theory/flow_design.md#flow-factor",
    )
    applicability = Applicability(scenes=("hopper", "bin"))
    confidence = "reconstructed"
    Options = JenikeOptions
    charts = ("jenike_chart", "flow_function")
    moved_options = {
        "discharge_C": "[options.discharge] C",
        "discharge_k": "[options.discharge] k",
        "discharge_C_slot": "[options.discharge] C_slot",
        "stagnant_zone_angle": "[options.discharge] stagnant_zone_angle",
    }
    outputs = (
        value("mass_flow_limit", "angle", "alpha_c", "largest half-angle for mass flow used for the regime"),
        value(
            "mass_flow_limit_source",
            "text",
            "",
            "radial field, closed form (delta < 30 deg, where the field limit is not determined) or given in [options.jenike]",
        ),
        value(
            "mass_flow_limit_closed_form",
            "angle",
            "theta_c",
            "the closed-form approximation of the conical limit",
            "Leung et al. (2019), eqs. (5)-(6)",
        ),
        value(
            "flow_regime",
            "text",
            "",
            "mass, core, or 'not decided': mass only when the half-angle is at least mass_flow_margin below the limit",
        ),
        value("mass_flow_margin", "angle", "alpha_c - alpha", "mass-flow limit minus the half-angle (negative beyond the limit)"),
        value(
            "recommended_half_angle",
            "angle",
            "alpha_max",
            "the largest (least steep) half-angle that still gives mass flow with the required margin: mass_flow_limit - mass_flow_margin",
        ),
        value("arch_factor_H", "dimensionless", "H", "Jenike's arch factor H(alpha)", "Jenike (1964), Bulletin 123"),
        value("q_axis", "dimensionless", "q_0", "q = p/(gamma r) of the radial field on the axis"),
        value("q_wall", "dimensionless", "q_w", "q = p/(gamma r) of the radial field at the wall"),
        value(
            "flow_factor_radial_field",
            "dimensionless",
            "ff",
            "ff = H (1 + sin delta) q_w/(2 sin alpha) from the radial field (also when overridden, for comparison)",
        ),
        value(
            "flow_factor",
            "dimensionless",
            "ff",
            "Jenike's flow factor used for the outlet (radial field, or the override)",
            "Jenike (1964), Bulletin 123",
        ),
        value("flow_factor_source", "text", "", "radial field or override"),
        value("arching", "text", "", "arching_limited, no_cohesive_arching, always_arches, arches_at_range_top or not_applicable"),
        value(
            "critical_outlet_by_flow_function", "text", "", "with time flow functions: B_min (or the arching case) for each storage time"
        ),
        value("governing_flow_function", "text", "", "the (time) flow function that governs the outlet"),
        value("critical_stress", "stress", "f_crit", "unconfined yield strength at the critical point FF = sigma_1/ff"),
        value("critical_consolidation_stress", "stress", "sigma_1,crit", "major consolidation stress at the critical point"),
        value(
            "critical_outlet",
            "length",
            "B_min",
            "H f_crit/(rho_b g): smallest outlet that prevents a cohesive arch",
            "Jenike (1964), Bulletin 123",
        ),
        value(
            "rathole_diameter", "length", "D_f", "critical rathole diameter G(phi_t) f_c(sigma_1)/(rho_b g)", "Jenike (1964), Bulletin 123"
        ),
        value("rathole_consolidation_stress", "stress", "sigma_1", "the consolidation stress used for the rathole"),
        value(
            "wall_friction_angle_used",
            "angle",
            "phi_w",
            "wall friction angle of the hopper used throughout: with wall adhesion, the secant angle at the outlet wall normal stress",
        ),
        value("wall_friction_basis", "text", "", "with wall adhesion: the wall locus and the stress where the secant angle is taken"),
        value(
            "outlet_wall_normal_stress",
            "stress",
            "sigma_w",
            "wall normal stress at the outlet where the secant wall friction angle is taken (wall adhesion only)",
        ),
        value("rathole_flow_function", "text", "", "the flow function whose rathole diameter governs (the largest)"),
    )

    def compute(self, ctx: MethodContext) -> None:
        """Regime, ff, arching and rathole; a sub-step that cannot be done is a warning or a check not evaluated, never a lost result."""
        scene, options, out = ctx.scene, ctx.options, ctx.out
        geo = HopperGeometry.from_scene(scene)
        m = scene.material
        delta, alpha = m.delta, geo.alpha
        if m.effective_friction_angle is None:
            out.warn(f"material.effective_friction_angle (delta) not given: delta = phi = {m.phi:g} deg is used for the flowing solid")
        rho_b = m.bulk_density
        functions = flow_functions(scene, options.flow_function_model)
        form = options.arch_factor or DEFAULT_ARCH_FACTOR[geo.shape]
        h = arch_factor(alpha, form)
        if scene.wall.adhesion > 0.0 and scene.hopper.wall_friction_angle is None:
            phi_w = self._outlet_wall_friction(ctx, geo, functions, h, delta, rho_b)
        else:
            phi_w = effective_wall_friction(scene.hopper_wall_friction_angle, delta, out, "delta")
        out.value("wall_friction_angle_used", phi_w)
        regime = self._regime(ctx, delta, phi_w, alpha, geo.shape)
        if not functions:
            out.warn("no flow function (material.flow_function): the critical outlet for cohesive arching and the rathole are not computed")
        ff = self._flow_factor(ctx, delta, phi_w, alpha, geo.shape, h)
        if geo.shape == "wedge" and (scene.hopper.length is None or scene.hopper.length < 3.0 * scene.hopper.outlet):
            out.warn(
                "slot arch factor 1 + alpha/180 assumes a slot longer than 3 outlet widths; give hopper.length, or use arch_factor = 'cone' for a short slot"
            )
        if regime == "core" and options.flow_factor is None:
            out.warn(
                "core flow: the mass-flow flow factor does not apply to the flow channel, so the arching outlet is not sized (give [options.jenike] flow_factor to check one)"
            )
        elif functions and ff is None:
            _outlet_check(
                out,
                "not_evaluated",
                scene.hopper.outlet,
                None,
                "no flow factor: the radial stress field was not found for this hopper, so the outlet is not sized (give [options.jenike] flow_factor to check one)",
            )
        elif functions and regime == "unknown" and options.flow_factor is None:
            _outlet_check(
                out,
                "not_evaluated",
                scene.hopper.outlet,
                None,
                "the flow regime is not decided, so the mass-flow flow factor may not apply (give [options.jenike] flow_factor to check one)",
            )
        elif ff is not None and functions:
            _step(out, "critical outlet", self._outlet, scene, out, functions, ff, h, rho_b)
        if functions:
            _step(out, "rathole", self._rathole, scene, out, functions, regime, rho_b, options)
        out.cite(f"arch factor H: {h.source}")
        if ctx.charts:
            self._charts(ctx, delta, geo.shape, functions, ff, options)

    # -- wall friction at the outlet -----------------------------------------------------------
    def _outlet_wall_friction(
        self, ctx: MethodContext, geo: HopperGeometry, functions: dict[str, FlowFunction], h: ArchFactor, delta: float, rho_b: float
    ) -> float:
        """The secant wall friction angle at the outlet wall normal stress, for a wall locus with adhesion.

        tau_w = c_w + sigma_w tan(phi_w') gives phi_w(sigma_w) = atan(c_w/sigma_w + tan phi_w'),
        which rises as sigma_w falls: flow design takes it where the wall stress is lowest, at
        the outlet (silocheck docs/theory/flow_design.md#wall-friction-at-the-outlet). The outlet
        stress depends on ff, which depends on phi_w, so the two are iterated to a fixed point.
        """
        scene, options, out = ctx.scene, ctx.options, ctx.out
        wall = scene.wall
        tan_slope, c_w = math.tan(math.radians(wall.friction_angle)), wall.adhesion
        phi_w = min(wall.friction_angle, delta)
        history: list[float] = []
        where, sigma_w, settled = "", None, True
        for _ in range(OUTLET_FRICTION_ITERATIONS):
            ff = options.flow_factor
            if ff is None:
                field = ctx.shared.solve(solve_radial_field, delta, phi_w, geo.alpha, geo.shape, "passive", options.rtol)
                if not field.ok:
                    if history:  # the field existed at the slope angle but not at the secant angle: beyond the mass-flow limit
                        settled = False
                        out.warn(
                            f"at the secant angle phi_w = {phi_w:.3g} deg the radial field does not exist ({field.reason}): the outlet stress "
                            f"is that of the last angle with a field, and phi_w = {phi_w:.3g} deg decides the regime"
                        )
                    break
                ff = jenike_flow_factor(field.q_wall, delta, geo.alpha, h.value)
            try:
                sizing = size_outlet_for_storage_times(functions, ff, h, rho_b, G_STANDARD) if functions else None
            except (NotApplicable, MethodFailed, DomainError):
                sizing = None  # the outlet step reports why; the wall stress is then the actual outlet's
            gov = sizing.results.get(sizing.governing) if sizing is not None and sizing.governing else None
            if sizing is not None and sizing.arching == "arching_limited" and gov is not None:
                sigma_1, where = gov.point.sigma_1_crit, "the critical outlet"
            else:
                sigma_1 = ff * rho_b * G_STANDARD * scene.hopper.outlet / h.value
                where = "the outlet"
            sigma_w = sigma_1 * wall_normal_stress_ratio(delta, phi_w)
            new = min(math.degrees(math.atan(c_w / sigma_w + tan_slope)), delta)
            history.append(new)
            if abs(new - phi_w) < OUTLET_FRICTION_TOL:
                phi_w = new
                break
            phi_w = new
        else:
            phi_w, settled = max(history[-2:]), False
            out.warn(
                f"the outlet wall friction angle did not settle within {OUTLET_FRICTION_ITERATIONS} iterations: the larger of the last two, "
                f"{phi_w:.3g} deg, is used"
            )
        if sigma_w is None:
            phi_w = effective_wall_friction(wall.friction_angle, delta, out, "delta")
            out.warn(
                f"wall adhesion c_w = {to_display(c_w, 'stress'):g} kPa: the outlet stress could not be found (no radial field), "
                f"so the slope angle phi_w' = {phi_w:g} deg is used, which understates the wall friction near the outlet"
            )
            return phi_w
        out.value("outlet_wall_normal_stress", sigma_w)
        note = (
            f"wall yield locus tau_w = {to_display(c_w, 'stress'):.3g} kPa + sigma_w tan({wall.friction_angle:.3g} deg): phi_w = {phi_w:.3g} deg, "
            f"the secant angle at the wall normal stress sigma_w = {to_display(sigma_w, 'stress'):.3g} kPa at {where}"
        )
        if phi_w >= delta:
            note += f" (capped at delta = {delta:g} deg: the solid shears just inside the wall)"
        if not settled:
            note += " (not a fixed point: see the warnings)"
        out.value("wall_friction_basis", note)
        low_high = wall.normal_stress_range
        if low_high is not None and not low_high[0] <= sigma_w <= low_high[1]:
            out.warn(
                f"the outlet wall normal stress {to_display(sigma_w, 'stress'):.3g} kPa lies outside the measured range "
                f"{to_display(low_high[0], 'stress'):.3g}-{to_display(low_high[1], 'stress'):.3g} kPa of the wall test: the wall locus is extrapolated"
            )
        return phi_w

    # -- regime and flow factor ----------------------------------------------------------------
    def _regime(self, ctx: MethodContext, delta: float, phi_w: float, alpha: float, shape: str) -> str:
        out, options = ctx.out, ctx.options
        if options.mass_flow_limit is None and shape == "conical" and phi_w >= delta:
            # the wall is a characteristic, so the radial field has no solution; the closed form says whether mass flow is possible
            try:
                mass_flow_limit_closed_form(delta, phi_w)
            except NotApplicable as exc:
                out.value("flow_regime", "core")
                out.warn(f"flow regime taken as core flow: the wall is as rough as the flowing solid (phi_w = delta = {delta:g} deg): {exc}")
                return "core"
        if options.mass_flow_limit is not None:
            limit_value, source = options.mass_flow_limit, "given in [options.jenike]"
            out.warn(f"mass-flow limit {limit_value:g} deg given in [options.jenike] (e.g. read from Jenike's charts); not computed")
        else:
            limit = ctx.shared.solve(hopper_mass_flow_limit, delta, phi_w, shape)
            for text in limit.warnings:
                out.warn(text)
            if limit.theta_c is not None:
                out.value("mass_flow_limit_closed_form", limit.theta_c)
            flag_limit(out, limit)
            limit_value, source = limit.alpha_c, "radial field"
            if limit.kind == "undetermined" and limit.theta_c is not None:
                # delta < 30 deg: the existence limit is not determined; the closed form is the published approximation
                limit_value, source = limit.theta_c, "closed form"
                out.flag(
                    "uncertain",
                    "the radial-field mass-flow limit is not determined (delta < 30 deg): the regime is decided against the closed form",
                )
                out.warn(
                    f"the radial-field limit is not determined ({limit.reason}); the regime is decided against the closed form {limit.theta_c:.2f} deg [uncertain]"
                )
            elif limit.kind == "no_field":
                raise NotApplicable(
                    f"Jenike's radial stress field does not exist here, so neither the flow regime nor the flow factor can be found: {limit.reason}"
                )
            elif limit.kind == "unbounded":
                # existence sets no limit, which is no evidence of mass flow (it happens only below delta = 30 deg,
                # outside Jenike's charts): the regime is not decided, so no check passes on it
                out.flag("uncertain", "the radial field exists at every half-angle searched, so its existence sets no mass-flow limit")
                out.value("flow_regime", "not decided")
                out.warn(f"flow regime not decided: {limit.reason}; existence sets no mass-flow limit for this solid and wall [uncertain]")
                return "unknown"
            elif limit.kind == "impossible":
                out.value("flow_regime", "core")
                out.warn(f"flow regime taken as core flow: {limit.reason}")
                return "core"
            elif not limit.ok:
                out.value("flow_regime", "not decided")
                out.warn(f"flow regime not decided: no mass-flow limit was found ({limit.reason})")
                return "unknown"
        out.value("mass_flow_limit", limit_value)
        out.value("mass_flow_limit_source", source)
        if limit_value - options.mass_flow_margin > 0.0:
            out.value("recommended_half_angle", limit_value - options.mass_flow_margin)
        decision = mass_flow_regime(alpha, limit_value, options.mass_flow_margin)
        out.value("flow_regime", decision.regime)
        out.value("mass_flow_margin", decision.margin)
        out.warn(decision.reason)
        for text in decision.warnings:
            out.warn(text)
        return decision.regime

    def _flow_factor(self, ctx: MethodContext, delta: float, phi_w: float, alpha: float, shape: str, h: ArchFactor) -> float | None:
        out, options = ctx.out, ctx.options
        out.value("arch_factor_H", h.value)
        for text in h.warnings:
            out.warn(text)
        field = ctx.shared.solve(solve_radial_field, delta, phi_w, alpha, shape, "passive", options.rtol)
        computed = None
        if field.ok:
            out.value("q_wall", field.q_wall)
            out.value("q_axis", field.q_axis)
            computed = jenike_flow_factor(field.q_wall, delta, alpha, h.value)
            out.value("flow_factor_radial_field", computed)
        else:
            out.warn(f"no radial stress field, so no computed flow factor: {field.reason}")
        if options.flow_factor is not None:
            out.value("flow_factor", options.flow_factor)
            out.value("flow_factor_source", "override")
            out.warn(
                f"flow factor ff = {options.flow_factor:g} given in [options.jenike] (chart-based check); the radial field is reported for comparison"
            )
            return options.flow_factor
        if computed is None:
            return None
        out.value("flow_factor", computed)
        out.value("flow_factor_source", "radial field")
        return computed

    # -- arching -------------------------------------------------------------------------------
    def _outlet(self, scene: Scene, out: MethodOutput, functions: dict[str, FlowFunction], ff: float, h: ArchFactor, rho_b: float) -> None:
        sizing = size_outlet_for_storage_times(functions, ff, h, rho_b, G_STANDARD)
        for text in sizing.warnings:
            out.warn(text)
        for label, result in sizing.results.items():
            for text in result.warnings:
                out.warn(f"{label} flow function: {text}")
        out.value("arching", sizing.arching)
        if len(sizing.results) > 1:  # every storage time is sized; the governing one gives critical_outlet
            out.value(
                "critical_outlet_by_flow_function",
                "; ".join(
                    f"{k}: {f'{r.B_min:.3g} m' if r.B_min is not None else r.arching.replace('_', ' ')}" for k, r in sizing.results.items()
                ),
            )
        if sizing.governing is not None:
            out.value("governing_flow_function", sizing.governing)
        gov = sizing.results.get(sizing.governing) if sizing.governing else None
        outlet = scene.hopper.outlet
        if sizing.arching == "arching_limited":
            point = gov.point
            out.value("critical_stress", point.f_crit)
            out.value("critical_consolidation_stress", point.sigma_1_crit)
            out.value("critical_outlet", sizing.B_min)
            verdict = "pass" if outlet >= sizing.B_min else "fail"
            if point.extrapolated:
                out.warn(
                    f"the critical point lies outside the measured sigma_1 range of the {sizing.governing} flow function: it is extrapolated"
                )
            _outlet_check(out, verdict, outlet, sizing.B_min, f"B_min = H f_crit/(rho_b g) from the {sizing.governing} flow function")
        elif sizing.arching == "no_cohesive_arching":
            out.warn(f"no cohesive arching: {sizing.reason}")
            # the outlet's own consolidation stress is sigma_1 = ff rho_b g B/H; below the data f_c is unknown
            sigma_low = min(min(f.sigma_1) for f in functions.values() if f.ok)
            b_low = outlet_for_consolidation_stress(sigma_low, ff, h.value, rho_b, G_STANDARD)
            if outlet >= b_low:
                _outlet_check(out, "pass", outlet, b_low, "no cohesive arch forms within the data, which cover this outlet")
            else:
                _outlet_check(
                    out,
                    "not_evaluated",
                    outlet,
                    b_low,
                    f"the flow function starts at sigma_1 = {to_display(sigma_low, 'stress'):.3g} kPa, which only outlets of at least {b_low:.3g} m reach; "
                    "below that f_c is not measured, so arching at this outlet is not known",
                )
        elif sizing.arching in ("always_arches", "arches_at_range_top"):
            out.warn(
                f"the material arches over every outlet within the data: {sizing.reason}; no outlet size in the data range prevents arching (not extrapolated)"
            )
            _outlet_check(out, "fail", outlet, None, "arches within the whole data range")
        else:
            out.warn(f"critical outlet not computed: {sizing.reason}")
            _outlet_check(out, "not_evaluated", outlet, None, f"the outlet is not sized: {sizing.reason}")

    # -- ratholes ------------------------------------------------------------------------------
    def _rathole(
        self, scene: Scene, out: MethodOutput, functions: dict[str, FlowFunction], regime: str, rho_b: float, options: JenikeOptions
    ) -> None:
        usable = {k: f for k, f in functions.items() if f.ok}
        if not usable:
            return
        if options.rathole_stress is not None:
            sigma_1, where = options.rathole_stress, "given in [options.jenike]"
        elif scene.kind == "bin":
            at_rest = scene.model_copy(update={"loads": scene.loads.model_copy(update={"state": "active"})})
            sigma_1 = vertical_part(at_rest, 2).transition_vertical_stress
            where = "the mean vertical stress at the transition (Walker, vertical part at rest)"
        else:
            sigma_1 = scene.loads.surcharge + scene.material.weight_density * scene.hopper_height
            where = "the hydrostatic stress at the outlet, surcharge + gamma * hopper height (an upper bound)"
        phi_t = options.rathole_friction_angle or scene.material.internal_friction_angle
        results = {label: rathole_diameter_from_flow_function(fun, sigma_1, phi_t, rho_b, G_STANDARD) for label, fun in usable.items()}
        label = max(results, key=lambda k: results[k].D_f)
        rat = results[label]
        out.value("rathole_diameter", rat.D_f)
        out.value("rathole_consolidation_stress", sigma_1)
        out.value("rathole_flow_function", label)
        for text in rat.warnings:
            out.warn(f"rathole: {text}")
        if options.rathole_friction_angle is None:
            out.warn(
                "rathole: phi_t should be the angle of the linearised time yield locus; material.internal_friction_angle is used (set [options.jenike] rathole_friction_angle)"
            )
        out.warn(
            f"rathole: D_f = G(phi_t) f_c(sigma_1)/(rho_b g) with phi_t = {phi_t:g} deg, sigma_1 = {to_display(sigma_1, 'stress'):.4g} kPa ({where}); "
            f"the largest D_f of the {len(results)} flow function(s) governs ({label}); Jenike's criterion is conservative"
            + ("" if regime == "core" else "; it matters only if the hopper runs in core flow")
        )
        if regime == "core":
            outlet = scene.hopper.outlet
            out.check(
                CheckResult(
                    name="rathole_check",
                    description="core flow: the outlet is wider than the critical rathole diameter, so a stable rathole cannot form",
                    verdict="pass" if outlet >= rat.D_f else "fail",
                    limit=rat.D_f,
                    value=outlet,
                    unit="m",
                    margin=outlet - rat.D_f,
                    governing_method=self.id,
                    basis="method",
                    reason=f"D_f = G(phi_t) f_c(sigma_1)/(rho_b g) from the {label} flow function",
                    source=self.id,
                )
            )
        elif regime == "unknown":  # it may run in core flow: the rathole check cannot pass or be dropped
            out.check(
                CheckResult(
                    name="rathole_check",
                    description="core flow: the outlet is wider than the critical rathole diameter, so a stable rathole cannot form",
                    verdict="not_evaluated",
                    limit=rat.D_f,
                    value=scene.hopper.outlet,
                    unit="m",
                    governing_method=self.id,
                    basis="method",
                    reason=f"the flow regime is not decided; should the hopper run in core flow, the outlet must exceed D_f = {rat.D_f:.3g} m",
                    source=self.id,
                )
            )

    # -- charts for reports ----------------------------------------------------------------------
    def _charts(
        self, ctx: MethodContext, delta: float, shape: str, functions: dict[str, FlowFunction], ff: float | None, options: JenikeOptions
    ) -> None:
        out = ctx.out
        try:
            # a wedge's boundary (the cone's + 10 deg) runs further out than a cone's
            chart = ctx.shared.solve(jenike_chart, delta, shape, 40.0, CHART_ALPHA_MAX[shape], 1.0, rtol=options.rtol)
        except DomainError as exc:
            out.warn(f"Jenike chart not made: {exc}")
        else:
            out.chart("jenike_chart", chart.to_dict())
        if functions and ff is not None:
            points = _raw_points(ctx.scene)
            out.chart("flow_function", flow_function_chart(points, ff, options.flow_function_model).to_dict())


def flow_functions(scene: Scene, model: str) -> dict[str, FlowFunction]:
    """The scene's instantaneous and time flow functions, each built once with the chosen model."""
    return {label: FlowFunction.from_points(points, model, label=label) for label, points in _raw_points(scene).items()}


def _raw_points(scene: Scene) -> dict[str, list]:
    m = scene.material
    points = {"instantaneous": m.flow_function} if m.flow_function else {}
    return points | dict(m.time_flow_functions or {})


def _step(out: MethodOutput, what: str, function, *args) -> None:
    try:
        function(*args)
    except (NotApplicable, MethodFailed, DomainError) as exc:
        out.warn(f"{what} not computed: {exc}")


def _outlet_check(out: MethodOutput, verdict: str, outlet: float, b_min: float | None, basis: str) -> None:
    out.check(
        CheckResult(
            name="outlet_check",
            description="the outlet is large enough to prevent a cohesive arch",
            verdict=verdict,
            limit=b_min,
            value=outlet,
            unit="m",
            margin=None if b_min is None else outlet - b_min,
            governing_method=Jenike.id,
            basis="method",
            reason=basis,
            source=Jenike.id,
        )
    )


@hookimpl
def register_methods(register):
    """Register the jenike method."""
    register(Jenike())
