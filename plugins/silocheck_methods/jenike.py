"""Jenike flow design from the radial stress field: regime, flow factor, cohesive arching, ratholes and funnel flow.

Everything is computed for the actual delta, phi_w and alpha instead of read from Jenike's charts.
The rathole is sized at the largest filling-state stress of the stagnant solid
(:func:`filling_stresses`), with the lower bound of the funnel-flow factor beside it; the
funnel-flow set (clearance, slot doming) and the arch over a closed outlet after filling are
reported values (silocheck docs/theory/flow_design.md#funnel-flow-design). The discharge rate is
the ``discharge`` method.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from silocheck import hookimpl
from silocheck.charts.data import flow_function_chart, jenike_chart
from silocheck.context import MethodContext, MethodOutput
from silocheck.errors import DomainError, MethodFailed, NotApplicable
from silocheck.methodkit import BunkerInputs, HopperGeometry, effective_wall_friction, flag_limit, vertical_part
from silocheck.methods import Applicability, Method, value
from silocheck.models.quantities import PositiveStress, quantity
from silocheck.models.result import CheckResult
from silocheck.models.scene import Scene
from silocheck.theory.filling import (
    EN1991_4_FILLING_B,
    EN1991_4_SHAPE_S,
    ConsolidationStress,
    en1991_4_effective_hopper_friction,
    en1991_4_hopper_exponent,
    en1991_4_hopper_filling_factor,
    hopper_peak_vertical_stress,
    largest_consolidation_stress,
)
from silocheck.theory.flow_function import FlowFunction
from silocheck.theory.funnel_flow import (
    DOMING_ARCH_FACTOR,
    DOMING_FLOW_FACTOR,
    filling_state_arching_outlet,
    funnel_flow_clearance_half_angle,
    lower_bound_rathole,
    slot_doming_width,
)
from silocheck.theory.hoppers import hopper_vertical_stress, walker_hopper_parameters
from silocheck.theory.janssen import en1991_4_lateral_pressure_ratio, janssen_vertical_stress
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
from silocheck.theory.stress_dependence import StressValue, read_at_stress
from silocheck.units import G_STANDARD, to_display

DEFAULT_ARCH_FACTOR = {"conical": "cone", "wedge": "slot"}
#: Fixed-point iterations and tolerance [deg] of the secant wall friction angle at the outlet.
OUTLET_FRICTION_ITERATIONS, OUTLET_FRICTION_TOL = 25, 0.01
#: Fixed-point iterations of the stress-dependent delta and rho_b at the arching stress, and their tolerances [deg], [-] (relative).
STRESS_ITERATIONS, STRESS_DELTA_TOL, STRESS_DENSITY_RTOL = 6, 0.01, 1e-4
#: Largest half-angle of the Jenike chart a run keeps for reports [deg].
CHART_ALPHA_MAX = {"conical": 50.0, "wedge": 65.0}
#: Coarsest relative accuracy of the radial fields of that chart [-]: a chart is read by eye, and
#: at 1e-4 its lines move by less than 1e-3 deg (the limit of delta 50, phi_w 20: 2.4e-4 deg
#: from the 1e-6 value), a thousandth of a grid cell, for a third less work (0.53 s against
#: 0.76 s at delta 50). A coarser ``rtol`` the scene asks for is used as it is.
CHART_RTOL = 1e-4


class JenikeOptions(BaseModel):
    """Options of the jenike method."""

    model_config = ConfigDict(extra="forbid")

    flow_factor: float | None = Field(
        None, gt=1.0, le=10.0, description="Override the computed flow factor ff [-], e.g. to check a chart-based design."
    )
    arch_factor: Literal["cone", "slot", "cone_alternative"] | Annotated[float, Field(gt=0.5, le=10.0)] | None = Field(
        None,
        description=(
            "H: a form of H(alpha), cone (2 + alpha/60) | slot (1 + alpha/180) | cone_alternative ((130 + alpha)/65, uncertain), "
            "or a number (e.g. 2, to reproduce a hand calculation); default by hopper shape."
        ),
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
        description=(
            "Major consolidation stress sigma_1 for the rathole check [kPa]; default: the largest filling-state stress of the stagnant "
            "solid (the transition, the hopper down to the outlet, the hydrostatic bound of a hopper alone)."
        ),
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
        "rathole consolidation stress: EN 1991-4:2006, eqs. (6.2)-(6.3) (hopper filling); silocheck docs/theory/flow_design.md#rathole-consolidation-stress",
        "Schulze (2008) section 10.3 and eq. (10.11) (funnel-flow design, lower-bound rathole)",
        "Leung et al. (2019) eqs. (2)-(3) (arching in the filling state)",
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
        value("arch_factor_H", "dimensionless", "H", "the arch factor H used: Jenike's H(alpha), or the number given", "Jenike (1964), Bulletin 123"),
        value("arch_factor_source", "text", "", "where H came from: Jenike's H(alpha) in the named form, or a number given in [options.jenike]"),
        value(
            "arch_factor_jenike",
            "dimensionless",
            "H(alpha)",
            "Jenike's H(alpha) of the shape's default form, for comparison when H is given as a number",
            "Jenike (1964), Bulletin 123",
        ),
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
        value(
            "arching", "text", "", "arching_limited, below_test_data, no_cohesive_arching, always_arches, arches_at_range_top or not_applicable"
        ),
        value(
            "critical_outlet_bound",
            "length",
            "B_bound",
            "below the test data: B_min lies below this outlet, the one consolidated to the first test point, H sigma_1,low/(ff rho_b g)",
        ),
        value(
            "critical_outlet_extrapolated",
            "length",
            "B_min,extr",
            "below the test data: B_min from the flow function extrapolated below the first test point (flagged, not a design value)",
        ),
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
        value(
            "rathole_consolidation_stress",
            "stress",
            "sigma_1",
            "the consolidation stress used for the rathole: the largest filling-state stress of the stagnant solid, or the one given",
            "Jenike (1964), Bulletin 123",
        ),
        value(
            "rathole_consolidation_source",
            "text",
            "",
            "which stress governs sigma_1: transition (vertical part at rest), hopper filling (EN 1991-4 F_f, or the active slice), hydrostatic, or given",
        ),
        value("rathole_consolidation_depth", "length", "z", "depth below the top of the fill where the governing stress acts"),
        value("rathole_consolidation_candidates", "text", "", "every filling-state stress considered, with its depth"),
        value(
            "stress_model",
            "text",
            "",
            "the stress models of the solid at rest that the flow design uses: the vertical part (the scene's explicit janssen K, else Walker) and the hopper",
        ),
        value("rathole_diameter_by_flow_function", "text", "", "D_f for every (time) flow function"),
        value(
            "rathole_flow_factor",
            "dimensionless",
            "ff_p",
            "rathole flow factor G(phi_t)(1 + sin delta)/(4 sin delta), not below 1.7",
            "Schulze (2008) eq. (10.11)",
        ),
        value(
            "rathole_diameter_lower_bound",
            "length",
            "D_f,min",
            "lower-bound rathole G(phi_t) f_crit/(rho_b g), FF meeting sigma_1/ff_p (the solid consolidated by the flow channel only)",
            "Schulze (2008) section 10.3",
        ),
        value("rathole_lower_bound_flow_function", "text", "", "the flow function whose lower-bound rathole governs (the largest)"),
        value(
            "rathole_lower_bound_extrapolated",
            "length",
            "D_f,min,extr",
            "below the test data: the lower-bound rathole from the extrapolated flow function (flagged, not a design value)",
        ),
        value("rathole_design_diameter", "length", "D_f,design", "the larger of the rathole diameter and its lower bound: what the rathole check uses"),
        value(
            "funnel_flow_clearance_half_angle",
            "angle",
            "alpha_cd",
            "largest half-angle at which the stagnant solid slides off after discharge, 65 deg - phi_w [uncertain]",
            "Schulze (2008) section 10.3",
        ),
        value("funnel_flow_clears", "text", "", "yes when the half-angle is at most alpha_cd (the hopper empties completely in funnel flow), else no"),
        value(
            "slot_doming_width",
            "length",
            "b_crit",
            "wedge: slot width that prevents a cohesive dome in funnel flow, 1.15 f_crit/(rho_b g) with ff = 1.7 [uncertain]",
            "Schulze (2008) section 10.3",
        ),
        value("slot_doming_flow_function", "text", "", "the flow function whose doming width governs (the largest)"),
        value(
            "filling_arch_outlet",
            "length",
            "D_arch,fill",
            "largest outlet an arch formed while filling with the outlet closed can span, H f_c(sigma_1,fill)/(rho_b g) [uncertain]",
            "Leung et al. (2019) eqs. (2)-(3)",
        ),
        value("filling_arch_consolidation_stress", "stress", "sigma_1,fill", "consolidation stress at the outlet in the filling state (the larger hopper filling model)"),
        value("filling_arch_flow_function", "text", "", "the flow function whose filling-state arch governs (the largest)"),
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
        value(
            "delta_used",
            "angle",
            "delta",
            "with material.effective_friction_angle_by_stress: delta of the regime, ff and B_min, read at the arching stress (stress_dependence_stress)",
        ),
        value(
            "bulk_density_used",
            "mass_density",
            "rho_b",
            "with material.bulk_density_by_stress: rho_b of B_min, read at the arching stress (stress_dependence_stress)",
        ),
        value(
            "stress_dependence_stress",
            "stress",
            "sigma_1",
            "with stress-dependent properties: the consolidation stress delta and rho_b are read at, the critical consolidation stress "
            "when the outlet is arching-limited, else the outlet's own ff rho_b g B/H",
        ),
        value(
            "stress_dependence",
            "text",
            "",
            "with stress-dependent properties: each property read, its value, the stress it was read at and whether it was extrapolated",
        ),
        value(
            "stress_dependence_status",
            "text",
            "",
            "with stress-dependent properties: converged (after N iterations), not converged, or no stress found",
        ),
        value(
            "rathole_bulk_density_used",
            "mass_density",
            "rho_b",
            "with material.bulk_density_by_stress: rho_b of the rathole, read at the rathole consolidation stress",
        ),
        value(
            "rathole_friction_angle_used",
            "angle",
            "phi_t",
            "phi_t of the rathole: [options.jenike] rathole_friction_angle, phi_lin read from material.internal_friction_angle_by_stress "
            "at the rathole consolidation stress, or material.internal_friction_angle",
        ),
    )

    def compute(self, ctx: MethodContext) -> None:
        """Regime, ff, arching and rathole; a sub-step that cannot be done is a warning or a check not evaluated, never a lost result.

        With delta or rho_b given as functions of sigma_1 they are read at the arching stress,
        found by a fixed-point iteration (:meth:`_stress_fixed_point`); without them the
        material's constant values are used.
        """
        m = ctx.scene.material
        if m.effective_friction_angle_by_stress is None and m.bulk_density_by_stress is None and m.internal_friction_angle_by_stress is None:
            self._compute(ctx, m.delta, m.bulk_density, None)
            return
        sd = self._stress_fixed_point(ctx)
        self._compute(ctx, sd.delta, sd.rho_b, sd)
        out = ctx.out
        if sd.sigma_1 is not None:
            out.value("stress_dependence_stress", sd.sigma_1)
        if m.effective_friction_angle_by_stress is not None:
            out.value("delta_used", sd.delta)
        if m.bulk_density_by_stress is not None:
            out.value("bulk_density_used", sd.rho_b)
        out.value("stress_dependence_status", sd.status)
        if sd.entries:
            out.value("stress_dependence", "; ".join(sd.entries))
        out.cite("stress-dependent properties: silocheck docs/theory/flow_design.md#stress-dependent-properties")

    def _compute(self, ctx: MethodContext, delta: float, rho_b: float, sd: StressDependence | None) -> None:
        scene, options, out = ctx.scene, ctx.options, ctx.out
        geo = HopperGeometry.from_scene(scene)
        m = scene.material
        alpha = geo.alpha
        if m.effective_friction_angle is None and m.effective_friction_angle_by_stress is None:
            out.warn(f"material.effective_friction_angle (delta) not given: delta = phi = {m.phi:g} deg is used for the flowing solid")
        functions = flow_functions(scene, options.flow_function_model)
        h = _arch_factor(out, options.arch_factor, geo)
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
            fill = _step(out, "filling-state stresses", filling_stresses, scene, geo)
            if fill is not None:
                out.value("stress_model", fill.model)
                for text in fill.warnings:
                    out.warn(text)
            if fill is not None or options.rathole_stress is not None:
                _step(out, "rathole", self._rathole, scene, out, functions, regime, rho_b, options, fill, delta, sd)
            _step(out, "funnel-flow design", self._funnel_flow, scene, out, functions, regime, rho_b)
            if fill is not None and fill.outlet > 0.0:
                rho_fill = rho_b
                if sd is not None and m.bulk_density_by_stress is not None:
                    rho_fill = sd.read(out, "rho_b (filling-state arch)", m.bulk_density_by_stress, fill.outlet, "kg/m^3", "the outlet in the filling state").value
                _step(out, "arching in the filling state", self._filling_arch, scene, out, functions, fill, h, rho_fill)
        out.cite(f"arch factor H: {h.source}")
        if ctx.charts:
            self._charts(ctx, delta, geo.shape, functions, ff, options)

    # -- stress-dependent properties ------------------------------------------------------------
    def _arching_stress(self, ctx: MethodContext, delta: float, rho_b: float) -> tuple[float, str] | None:
        """The consolidation stress [Pa] the arching design works at with this delta and rho_b, and what it is; None without a flow factor.

        The critical consolidation stress when the outlet is arching-limited, else the outlet's
        own sigma_1 = ff rho_b g B/H. Worked on a scratch output, so that the iteration leaves no
        warnings behind.
        """
        scratch = dataclasses.replace(ctx, out=MethodOutput(declared=ctx.out.declared, base_confidence=ctx.out.base_confidence), charts=False)
        scene, options = ctx.scene, ctx.options
        geo = HopperGeometry.from_scene(scene)
        try:
            functions = flow_functions(scene, options.flow_function_model)
            h = _arch_factor(scratch.out, options.arch_factor, geo)
            if scene.wall.adhesion > 0.0 and scene.hopper.wall_friction_angle is None:
                phi_w = self._outlet_wall_friction(scratch, geo, functions, h, delta, rho_b)
            else:
                phi_w = effective_wall_friction(scene.hopper_wall_friction_angle, delta, None, "delta")
            ff = self._flow_factor(scratch, delta, phi_w, geo.alpha, geo.shape, h)
            if ff is None:
                return None
            if functions:
                sizing = size_outlet_for_storage_times(functions, ff, h, rho_b, G_STANDARD)
                gov = sizing.results.get(sizing.governing) if sizing.governing else None
                if sizing.arching == "arching_limited" and gov is not None:
                    return gov.point.sigma_1_crit, "the critical consolidation stress sigma_1,crit"
        except (NotApplicable, MethodFailed, DomainError):
            return None
        return ff * rho_b * G_STANDARD * scene.hopper.outlet / h.value, "the outlet's consolidation stress ff rho_b g B/H"

    def _stress_fixed_point(self, ctx: MethodContext) -> StressDependence:
        """delta and rho_b at the arching stress they themselves decide, iterated to a fixed point (at most STRESS_ITERATIONS).

        silocheck docs/theory/flow_design.md#stress-dependent-properties. It starts from the values at
        the lowest tested stress (the outlet region); when no stress is found (no flow factor) the
        properties are read there.
        """
        m = ctx.scene.material
        f_delta, f_rho = m.effective_friction_angle_by_stress, m.bulk_density_by_stress
        delta = m.delta if f_delta is None else f_delta[0][1]
        rho_b = m.bulk_density if f_rho is None else f_rho[0][1]
        sd = StressDependence(delta, rho_b)
        if f_delta is None and f_rho is None:
            sd.status = "no arching property depends on the stress"
            return sd
        where, history = "", []
        for i in range(1, STRESS_ITERATIONS + 1):
            found = self._arching_stress(ctx, delta, rho_b)
            if found is None:
                sigma = min(p[0] for p in (f_delta or []) + (f_rho or []))
                sd.status = "no stress found (no flow factor): the properties are read at the lowest tested sigma_1"
                where = "the lowest tested sigma_1 (no flow factor, so no arching stress)"
                break
            sigma, where = found
            new_delta = delta if f_delta is None else read_at_stress(f_delta, sigma).value
            new_rho = rho_b if f_rho is None else read_at_stress(f_rho, sigma).value
            history.append((sigma, new_delta, new_rho))
            if abs(new_delta - delta) < STRESS_DELTA_TOL and abs(new_rho - rho_b) <= STRESS_DENSITY_RTOL * rho_b:
                delta, rho_b = new_delta, new_rho
                sd.status = f"converged after {i} iteration{'s' if i > 1 else ''}"
                break
            delta, rho_b = new_delta, new_rho
        else:
            # the larger of the last two stresses' properties are not ordered in general: take the last iterate and say so
            sd.status = (
                f"not converged within {STRESS_ITERATIONS} iterations: the last iterate is used (sigma_1 of the last two "
                f"{to_display(history[-2][0], 'stress'):.4g} and {to_display(history[-1][0], 'stress'):.4g} kPa)"
            )
            ctx.out.warn(f"stress-dependent properties: {sd.status}; delta = {delta:.4g} deg, rho_b = {rho_b:.4g} kg/m^3")
        sd.sigma_1, sd.where = sigma, where
        if f_delta is not None:
            sd.delta = sd.read(ctx.out, "delta", f_delta, sigma, "deg", where).value
        if f_rho is not None:
            sd.rho_b = sd.read(ctx.out, "rho_b", f_rho, sigma, "kg/m^3", where).value
        return sd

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
            limit = ctx.shared.solve(hopper_mass_flow_limit, delta, phi_w, shape, options.rtol)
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
        elif sizing.arching == "below_test_data":
            out.value("critical_outlet_bound", gov.B_bound)
            out.value("critical_outlet_extrapolated", gov.B_min_extrapolated)
            out.warn(
                f"critical point below the test data ({sizing.governing} flow function): B_min lies below {gov.B_bound:.3g} m, the outlet "
                f"consolidated to the first test point, and cannot be determined from these data; the flow function extrapolated below "
                f"its first point gives B_min = {gov.B_min_extrapolated:.3g} m [extrapolated, not a design value]"
            )
            b_low = _data_bound(sizing, ff, h, rho_b)
            if outlet >= b_low:
                _outlet_check(out, "pass", outlet, b_low, f"B_min lies below {b_low:.3g} m (the outlet consolidated to the first test point), which this outlet exceeds")
            else:
                _outlet_check(
                    out,
                    "not_evaluated",
                    outlet,
                    b_low,
                    f"the critical point lies below the first test point: only outlets of at least {b_low:.3g} m are consolidated within the data, "
                    f"and below that f_c is not measured, so arching at this outlet is not known (extrapolated B_min = {gov.B_min_extrapolated:.3g} m)",
                )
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
        self,
        scene: Scene,
        out: MethodOutput,
        functions: dict[str, FlowFunction],
        regime: str,
        rho_b: float,
        options: JenikeOptions,
        fill: FillingStresses | None,
        delta: float | None = None,
        sd: StressDependence | None = None,
    ) -> None:
        usable = {k: f for k, f in functions.items() if f.ok}
        if not usable:
            return
        m = scene.material
        delta = m.delta if delta is None else delta
        governing_source = "given"
        if options.rathole_stress is not None:
            sigma_1, where = options.rathole_stress, "given in [options.jenike]"
            out.value("rathole_consolidation_source", "given in [options.jenike] rathole_stress")
        else:
            gov = largest_consolidation_stress(fill.candidates)
            sigma_1, where, governing_source = gov.sigma_1, f"{gov.basis}, at {gov.depth:.3g} m depth", gov.source
            out.value("rathole_consolidation_source", gov.source)
            out.value("rathole_consolidation_depth", gov.depth)
            out.value(
                "rathole_consolidation_candidates",
                "; ".join(f"{c.source}: {to_display(c.sigma_1, 'stress'):.4g} kPa at {c.depth:.3g} m" for c in fill.candidates),
            )
            out.cite("rathole consolidation stress: the largest filling-state stress of the stagnant solid, silocheck docs/theory/flow_design.md#rathole-consolidation-stress")
        phi_t = options.rathole_friction_angle or scene.material.internal_friction_angle
        if sd is not None:
            at = "the rathole consolidation stress"
            if options.rathole_friction_angle is None and m.internal_friction_angle_by_stress is not None:
                phi_t = sd.read(out, "phi_t = phi_lin (rathole)", m.internal_friction_angle_by_stress, sigma_1, "deg", at).value
            if m.bulk_density_by_stress is not None:
                rho_b = sd.read(out, "rho_b (rathole)", m.bulk_density_by_stress, sigma_1, "kg/m^3", at).value
                out.value("rathole_bulk_density_used", rho_b)
            if m.effective_friction_angle_by_stress is not None:
                delta = sd.read(out, "delta (lower-bound rathole)", m.effective_friction_angle_by_stress, sigma_1, "deg", at).value
            out.value("rathole_friction_angle_used", phi_t)
        results = {label: rathole_diameter_from_flow_function(fun, sigma_1, phi_t, rho_b, G_STANDARD) for label, fun in usable.items()}
        label = max(results, key=lambda k: results[k].D_f)
        rat = results[label]
        out.value("rathole_diameter", rat.D_f)
        out.value("rathole_consolidation_stress", sigma_1)
        out.value("rathole_flow_function", label)
        if len(results) > 1:
            out.value("rathole_diameter_by_flow_function", "; ".join(f"{k}: {r.D_f:.3g} m" for k, r in results.items()))
        for text in rat.warnings:
            out.warn(f"rathole: {text}")
        if options.rathole_friction_angle is None and (sd is None or m.internal_friction_angle_by_stress is None):
            out.warn(
                "rathole: phi_t should be the angle of the linearised time yield locus; material.internal_friction_angle is used (set [options.jenike] rathole_friction_angle)"
            )
        out.warn(
            f"rathole: D_f = G(phi_t) f_c(sigma_1)/(rho_b g) with phi_t = {phi_t:g} deg, sigma_1 = {to_display(sigma_1, 'stress'):.4g} kPa ({where}); "
            f"the largest D_f of the {len(results)} flow function(s) governs ({label}); Jenike's criterion is conservative"
            + ("" if regime == "core" else "; it matters only if the hopper runs in core flow")
        )
        design, design_basis = rat.D_f, f"D_f = G(phi_t) f_c(sigma_1)/(rho_b g) from the {label} flow function"
        lower = _step(out, "lower-bound rathole", self._lower_bound_rathole, scene, out, usable, phi_t, rho_b, delta)
        if lower is not None and lower[1] > design:
            design, design_basis = lower[1], f"the lower-bound rathole G(phi_t) f_crit/(rho_b g) with ff_p from the {lower[0]} flow function"
            out.warn(f"rathole: the lower bound {lower[1]:.3g} m exceeds D_f = {rat.D_f:.3g} m and governs the rathole check")
        out.value("rathole_design_diameter", design)
        if regime in ("core", "unknown"):
            if governing_source == "hopper filling (active slice)" and design == rat.D_f:
                out.flag("derived", "the rathole consolidation stress comes from the derived active (filling) hopper slice")
            if lower is not None and design != rat.D_f and lower[2]:
                out.flag("uncertain", "the lower-bound rathole uses ff_p = 1.7, the floor of Schulze (2008) [uncertain]")
        if regime == "core":
            outlet = scene.hopper.outlet
            out.check(
                CheckResult(
                    name="rathole_check",
                    description="core flow: the outlet is wider than the critical rathole diameter, so a stable rathole cannot form",
                    verdict="pass" if outlet >= design else "fail",
                    limit=design,
                    value=outlet,
                    unit="m",
                    margin=outlet - design,
                    governing_method=self.id,
                    basis="method",
                    reason=design_basis,
                    source=self.id,
                )
            )
        elif regime == "unknown":  # it may run in core flow: the rathole check cannot pass or be dropped
            out.check(
                CheckResult(
                    name="rathole_check",
                    description="core flow: the outlet is wider than the critical rathole diameter, so a stable rathole cannot form",
                    verdict="not_evaluated",
                    limit=design,
                    value=scene.hopper.outlet,
                    unit="m",
                    governing_method=self.id,
                    basis="method",
                    reason=f"the flow regime is not decided; should the hopper run in core flow, the outlet must exceed {design:.3g} m ({design_basis})",
                    source=self.id,
                )
            )

    def _lower_bound_rathole(
        self, scene: Scene, out: MethodOutput, usable: dict[str, FlowFunction], phi_t: float, rho_b: float, delta: float | None = None
    ) -> tuple[str, float, bool] | None:
        """The lower-bound rathole of every flow function; returns (label, D, floored) of the largest, or None."""
        delta = scene.material.delta if delta is None else delta
        bounds = {k: lower_bound_rathole(f, delta, phi_t, rho_b, G_STANDARD) for k, f in usable.items()}
        any_bound = next(iter(bounds.values()))
        out.value("rathole_flow_factor", any_bound.flow_factor.value)
        for k, b in bounds.items():
            for text in b.warnings:
                out.warn(f"lower-bound rathole, {k} flow function: {text}")
        found = {k: b for k, b in bounds.items() if b.D is not None}
        for k, b in bounds.items():
            if b.D is None and b.D_extrapolated is None:
                out.warn(f"lower-bound rathole, {k} flow function: no rathole size from the data: {b.reason}")
        if found:
            label = max(found, key=lambda k: found[k].D)
            out.value("rathole_diameter_lower_bound", found[label].D)
            out.value("rathole_lower_bound_flow_function", label)
            out.warn(
                f"lower-bound rathole (Schulze (2008) eq. (10.11)): ff_p = {any_bound.flow_factor.value:.3g}, D_f,min = {found[label].D:.3g} m "
                f"from the {label} flow function: the rathole the flow channel itself leaves stable"
            )
            return label, found[label].D, found[label].flow_factor.floored
        below = {k: b for k, b in bounds.items() if b.D_extrapolated is not None}
        if below:
            label = max(below, key=lambda k: below[k].D_extrapolated)
            out.value("rathole_lower_bound_extrapolated", below[label].D_extrapolated)
            out.warn(
                f"lower-bound rathole: FF meets sigma_1/ff_p below the first test point of the {label} flow function; extrapolated "
                f"D_f,min = {below[label].D_extrapolated:.3g} m [extrapolated, not a design value]"
            )
        return None

    # -- funnel flow -----------------------------------------------------------------------------
    def _funnel_flow(self, scene: Scene, out: MethodOutput, functions: dict[str, FlowFunction], regime: str, rho_b: float) -> None:
        """Complete clearance of the stagnant zone and, for a wedge, the slot doming width (Schulze (2008) section 10.3) [uncertain]."""
        alpha, phi_w = scene.hopper.half_angle, scene.hopper_wall_friction_angle
        alpha_cd = funnel_flow_clearance_half_angle(phi_w)
        out.value("funnel_flow_clearance_half_angle", alpha_cd)
        clears = alpha <= alpha_cd
        out.value("funnel_flow_clears", "yes" if clears else "no")
        if regime != "mass" and not clears:
            out.warn(
                f"funnel flow: alpha = {alpha:g} deg exceeds 65 deg - phi_w = {alpha_cd:g} deg (Schulze (2008) section 10.3 [uncertain]): the stagnant "
                "solid may not slide off the hopper wall after discharge, so the hopper may not empty completely (use the time wall friction angle)"
            )
        if scene.hopper.shape != "wedge":
            return
        usable = {k: f for k, f in functions.items() if f.ok}
        sizes = {k: slot_doming_width(f, rho_b, G_STANDARD) for k, f in usable.items()}
        found = {k: r for k, r in sizes.items() if r.B_min is not None}
        if found:
            label = max(found, key=lambda k: found[k].B_min)
            out.value("slot_doming_width", found[label].B_min)
            out.value("slot_doming_flow_function", label)
            b = found[label].B_min
            out.warn(
                f"funnel flow, slot outlet: the width that prevents doming is b_crit = {DOMING_ARCH_FACTOR:g} f_crit/(rho_b g) = {b:.3g} m with ff = "
                f"{DOMING_FLOW_FACTOR:g} ({label} flow function; Schulze (2008) section 10.3 [uncertain]); the slot is "
                + ("wide enough" if scene.hopper.outlet >= b else "narrower")
            )
        else:
            out.warn("funnel flow, slot doming width not found: " + "; ".join(f"{k}: {r.reason}" for k, r in sizes.items()))

    # -- arching in the filling state ------------------------------------------------------------
    def _filling_arch(
        self, scene: Scene, out: MethodOutput, functions: dict[str, FlowFunction], fill: FillingStresses, h: ArchFactor, rho_b: float
    ) -> None:
        """Leung et al. (2019) eqs. (2)-(3): an arch consolidated at rest over the closed outlet [uncertain]."""
        usable = {k: f for k, f in functions.items() if f.ok}
        if not usable:
            return
        arches = {k: filling_state_arching_outlet(f, fill.outlet, h.value, rho_b, G_STANDARD) for k, f in usable.items()}
        label = max(arches, key=lambda k: arches[k].D)
        arch = arches[label]
        out.value("filling_arch_outlet", arch.D)
        out.value("filling_arch_consolidation_stress", fill.outlet)
        out.value("filling_arch_flow_function", label)
        for text in arch.warnings:
            out.warn(f"filling-state arch: {text}")
        outlet = scene.hopper.outlet
        out.warn(
            f"arching in the filling state (Leung et al. (2019) eqs. (2)-(3) [uncertain]): with the outlet closed the solid there is consolidated to "
            f"sigma_1 = {to_display(fill.outlet, 'stress'):.4g} kPa ({fill.outlet_basis}); an arch then spans outlets up to "
            f"H f_c/(rho_b g) = {arch.D:.3g} m ({label} flow function, H = {h.value:.4g}); the outlet {outlet:.3g} m is "
            + ("wider, so the solid should start to flow when it is opened" if outlet >= arch.D else "narrower: an arch formed while filling may not break when the outlet is opened")
            + "; reported, not a check"
        )

    # -- charts for reports ----------------------------------------------------------------------
    def _charts(
        self, ctx: MethodContext, delta: float, shape: str, functions: dict[str, FlowFunction], ff: float | None, options: JenikeOptions
    ) -> None:
        out = ctx.out
        try:
            # a wedge's boundary (the cone's + 10 deg) runs further out than a cone's
            chart = ctx.shared.solve(jenike_chart, delta, shape, 40.0, CHART_ALPHA_MAX[shape], 1.0, rtol=max(options.rtol, CHART_RTOL))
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


def _step(out: MethodOutput, what: str, function, *args):
    """Run one sub-step; what it cannot do is a warning, never a lost result. Returns the sub-step's result or None."""
    try:
        return function(*args)
    except (NotApplicable, MethodFailed, DomainError) as exc:
        out.warn(f"{what} not computed: {exc}")
        return None


def _arch_factor(out: MethodOutput, given: str | float | None, geo: HopperGeometry) -> ArchFactor:
    """H as the scene asks: a named H(alpha) form (default by shape), or a number, reported beside Jenike's H(alpha)."""
    if isinstance(given, (int, float)) and not isinstance(given, bool):
        jenike = arch_factor(geo.alpha, DEFAULT_ARCH_FACTOR[geo.shape])
        out.value("arch_factor_source", f"given in [options.jenike] arch_factor: H = {given:g}")
        out.value("arch_factor_jenike", jenike.value)
        out.warn(
            f"arch factor H = {given:g} given in [options.jenike] (it enters ff and B_min); Jenike's H(alpha) for this {geo.shape} hopper is "
            f"{jenike.value:.4g} ({jenike.source}), which gives a B_min {jenike.value / given:.4g} times as large at the same ff"
        )
        return ArchFactor(float(given), "given", None, f"given in [options.jenike], H = {given:g}", "given")
    h = arch_factor(geo.alpha, given or DEFAULT_ARCH_FACTOR[geo.shape])
    out.value("arch_factor_source", f"Jenike's H(alpha), form {h.form}: {h.source}")
    return h


def _data_bound(sizing, ff: float, h: ArchFactor, rho_b: float) -> float:
    """The largest outlet whose consolidation stress is a flow function's first test point, over the results below or without a crossing [m]."""
    bounds = [
        outlet_for_consolidation_stress(r.point.search_range[0], ff, h.value, rho_b, G_STANDARD)
        for r in sizing.results.values()
        if r.arching in ("below_test_data", "no_cohesive_arching")
    ]
    return max(bounds)


@dataclass
class StressDependence:
    """The stress-dependent properties of one jenike run: the values used and what was read where.

    ``delta`` [deg] and ``rho_b`` [kg/m^3] of the arching design, ``sigma_1`` [Pa] the stress
    they were read at (with ``where``), ``status`` of the fixed point, and ``entries``: one
    line per property read, for the ``stress_dependence`` value.
    """

    delta: float
    rho_b: float
    sigma_1: float | None = None
    where: str = ""
    status: str = ""
    entries: list[str] = field(default_factory=list)

    def read(self, out: MethodOutput, name: str, points, sigma_1: float, unit: str, where: str = "") -> StressValue:
        """Read one property at sigma_1 [Pa], list it, and warn when it is extrapolated."""
        got = read_at_stress(points, sigma_1)
        at = f"sigma_1 = {to_display(sigma_1, 'stress'):.4g} kPa" + (f" ({where})" if where else "")
        line = f"{name} = {got.value:.4g} {unit} at {at}" + (f", {got.note}" if got.extrapolated else ", interpolated in log sigma_1")
        self.entries.append(line)
        if got.extrapolated:
            lo, hi = to_display(points[0][0], "stress"), to_display(points[-1][0], "stress")
            out.warn(f"stress-dependent {name}: {at} lies outside the tested {lo:.4g}-{hi:.4g} kPa, so it is {got.note} ({got.value:.4g} {unit})")
        return got


@dataclass(frozen=True)
class FillingStresses:
    """The solid at rest after filling, as the flow design takes it.

    ``model``: the stress models in words; ``candidates``: the consolidation stresses of the
    stagnant solid ([Pa], depth [m]); ``outlet``: the mean vertical stress at the outlet in the
    filling state [Pa], the larger hopper model, with ``outlet_basis``; ``warnings``.
    """

    model: str
    candidates: tuple[ConsolidationStress, ...]
    outlet: float
    outlet_basis: str
    warnings: tuple[str, ...] = ()


def explicit_janssen_k(scene: Scene) -> tuple[float | None, str]:
    """The scene's explicit choice of a constant K for the solid at rest: [options.janssen] K, material.lateral_pressure_ratio, or K_rule = en1991-4."""
    opts = scene.option_table("janssen")
    given = opts.get("K")
    if isinstance(given, (int, float)) and not isinstance(given, bool) and 0.0 < given <= 10.0:
        return float(given), "[options.janssen] K"
    if scene.material.lateral_pressure_ratio is not None:
        return scene.material.lateral_pressure_ratio, "material.lateral_pressure_ratio"
    if opts.get("K_rule") == "en1991-4":
        return en1991_4_lateral_pressure_ratio(scene.material.phi), "[options.janssen] K_rule = en1991-4, 1.1 (1 - sin phi)"
    return None, ""


def filling_stresses(scene: Scene, geo: HopperGeometry) -> FillingStresses:
    """The filling-state stresses of the stagnant solid the scene supports (silocheck docs/theory/flow_design.md#rathole-consolidation-stress).

    The vertical part at rest follows the scene's explicit K (janssen, Nedderman (1992) eq. (5.2.10)), else Walker
    (eq. (5.4.7)); its mean vertical stress at the transition is the hopper's Q0. In the hopper: EN 1991-4:2006's filling
    rule (eqs. (6.2)-(6.3) with F_f, b = 0.2, C_b = 1) and silocheck's active slice [derived] where its exponent is
    m >= 0 (with m < 0 it is unbounded towards the apex), each at its largest stress down to the outlet; for a hopper
    alone also the hydrostatic bound, surcharge + gamma * hopper height.
    """
    m = scene.material
    gamma, phi = m.weight_density, m.phi
    phi_w = effective_wall_friction(scene.hopper_wall_friction_angle, phi, None)
    k, k_source = explicit_janssen_k(scene)
    warnings: list[str] = []
    candidates: list[ConsolidationStress] = []
    if scene.kind == "bin":
        at_rest = scene.model_copy(update={"loads": scene.loads.model_copy(update={"state": "active"})})
        if k is None:
            q0 = vertical_part(at_rest, 2).transition_vertical_stress
            vertical = "vertical part at rest: Walker, Nedderman (1992) eq. (5.4.7), K = K_w D in the filling state"
        else:
            inp = BunkerInputs.from_scene(at_rest)
            q0 = float(janssen_vertical_stress(inp.height, inp.gamma, inp.d_h, inp.mu_w, k, inp.q0))
            vertical = f"vertical part at rest: Janssen, Nedderman (1992) eq. (5.2.10), K = {k:.4g} ({k_source}, the scene's explicit choice)"
        candidates.append(ConsolidationStress("transition", q0, geo.top_depth, "the mean vertical stress at the transition, vertical part at rest"))
    else:
        q0 = scene.loads.surcharge
        vertical = "hopper alone: Q0 = the surcharge"
        candidates.append(
            ConsolidationStress(
                "hydrostatic",
                q0 + gamma * scene.hopper_height,
                geo.top_depth + geo.h0 - geo.h_out,
                "the hydrostatic bound at the outlet, surcharge + gamma * hopper height",
            )
        )
    alpha = geo.alpha
    # EN 1991-4 filling: K of the vertical part decides steep or shallow (the scene's K, else EN's 1.1 (1 - sin phi))
    k_en = k if k is not None and 0.0 < k < 1.0 else en1991_4_lateral_pressure_ratio(phi)
    mu_h = math.tan(math.radians(phi_w))
    mu_heff = en1991_4_effective_hopper_friction(alpha, mu_h, k_en) if mu_h > 0.0 else 0.0
    f_f = en1991_4_hopper_filling_factor(alpha, mu_heff) if mu_heff > 0.0 else 1.0
    n = en1991_4_hopper_exponent(f_f, mu_heff, alpha, EN1991_4_SHAPE_S[geo.shape])
    peak = hopper_peak_vertical_stress(n, gamma, geo.h0, q0, geo.h_out)
    candidates.append(
        ConsolidationStress(
            "hopper filling (EN 1991-4)",
            peak.sigma,
            float(geo.depth(np.array([peak.h]))[0]),
            f"the hopper's filling stress p_v of EN 1991-4:2006 eqs. (6.2)-(6.3), F_f = {f_f:.4g} (b = {EN1991_4_FILLING_B:g}), n = {n:.4g}",
        )
    )
    outlet = float(hopper_vertical_stress(geo.h_out, gamma, geo.h0, q0, n))
    outlet_basis = "EN 1991-4 filling p_v at the outlet"
    params = walker_hopper_parameters(phi, phi_w, alpha, geo.shape, -1)
    if params.ok and params.m < 0.0:
        at_outlet = float(hopper_vertical_stress(geo.h_out, gamma, geo.h0, q0, params.m))
        warnings.append(
            f"the active (filling) hopper slice has m = {params.m:.3g} < 0: its mean vertical stress grows without bound towards the apex "
            f"(to {to_display(at_outlet, 'stress'):.4g} kPa at this outlet), a lower bound on the wall stress and no estimate of the "
            "consolidation stress, so it is not used for the filling stress (EN 1991-4's filling rule is)"
        )
    elif params.ok:
        slice_peak = hopper_peak_vertical_stress(params.m, gamma, geo.h0, q0, geo.h_out)
        candidates.append(
            ConsolidationStress(
                "hopper filling (active slice)",
                slice_peak.sigma,
                float(geo.depth(np.array([slice_peak.h]))[0]),
                f"the active (filling) hopper slice, silocheck docs/theory/hoppers.md#active-state, m = {params.m:.4g} [derived]",
            )
        )
        at_outlet = float(hopper_vertical_stress(geo.h_out, gamma, geo.h0, q0, params.m))
        if at_outlet > outlet:
            outlet, outlet_basis = at_outlet, "the active hopper slice at the outlet [derived]"
    else:
        warnings.append(f"the active hopper slice is not used for the filling stress: {params.reason}")
    model = f"{vertical}; hopper filling: EN 1991-4:2006 eqs. (6.2)-(6.3) with F_f, and silocheck's active slice [derived] where m >= 0; the larger governs"
    return FillingStresses(model, tuple(candidates), outlet, outlet_basis, tuple(warnings))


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
