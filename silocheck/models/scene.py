"""The scene: one design question (geometry, bulk solid, wall and loads)."""

from __future__ import annotations

import datetime as dt
import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from silocheck.models.geometry import Bunker, Hopper, RetainingWall, resolve_fill, stored_volumes
from silocheck.models.material import Material, Wall
from silocheck.models.quantities import Length, Stress

SceneKind = Literal["bunker", "hopper", "bin", "retaining_wall"]

#: Time limit of one method when the scene sets none [s].
DEFAULT_TIME_LIMIT = 60.0
#: Longest time limit a scene may set for one method [s].
MAX_TIME_LIMIT = 3600.0

_TimeLimit = Annotated[float, Field(gt=0.0, le=MAX_TIME_LIMIT, allow_inf_nan=False, json_schema_extra={"x-unit": "s"})]


class RunSettings(BaseModel):
    """How the methods are run: the accuracy asked of the iterative solvers and the time limits."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    accuracy: float | None = Field(
        None,
        ge=1e-10,
        le=1e-3,
        allow_inf_nan=False,
        description=(
            "Relative accuracy asked of every iterative solver [-], 1e-10 .. 1e-3: it sets each method's option rtol where "
            "[options.METHOD] does not; default: each method's own."
        ),
    )
    time_limit: _TimeLimit = Field(
        DEFAULT_TIME_LIMIT,
        description=f"Time limit of each method [s], > 0 and <= {MAX_TIME_LIMIT:g}; a method still running then is reported as failed and the run goes on.",
    )
    time_limits: dict[str, _TimeLimit] = Field(default_factory=dict, description="Time limit of one method [s], by method id, e.g. radial_field = 120.")

    def limit_for(self, method_id: str) -> float:
        """The time limit of this method [s]."""
        return self.time_limits.get(method_id, self.time_limit)


#: The words offices use for the two stress states of the vertical part.
STATE_NAMES = {"active": "active", "filling": "active", "passive": "passive", "discharge": "passive", "emptying": "passive"}


class Loads(BaseModel):
    """Loads on the top surface and the stress state assumed in the vertical part."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    surcharge: Stress = Field(0.0, description="Vertical surcharge Q0 on the top surface [kPa], >= 0.")
    surcharge_width: Length | None = Field(
        None, description="Retaining walls: width b of a strip surcharge beside the wall instead of a uniform one [m] (optional)."
    )
    state: Literal["active", "passive"] = Field(
        "active",
        description="Stress state in the vertical part: active (or 'filling'; kappa = -1) | passive (or 'discharge'; kappa = +1).",
    )
    seismic_kh: float = Field(
        0.0,
        ge=0.0,
        lt=1.0,
        allow_inf_nan=False,
        description=(
            "Retaining walls: horizontal seismic coefficient k_h = a_h/g [-], 0 <= k_h < 1, for the pseudo-static (Mononobe-Okabe) thrust; "
            "the inertia force k_h W on the wedge acts towards the wall in the active state and away from it in the passive state."
        ),
    )
    seismic_kv: float = Field(
        0.0,
        gt=-1.0,
        lt=1.0,
        allow_inf_nan=False,
        description=(
            "Retaining walls: vertical seismic coefficient k_v = a_v/g [-], -1 < k_v < 1; > 0 when the inertia force k_v W on the wedge acts upwards "
            "(the wedge weighs (1 - k_v) W). EN 1998-5 asks for both signs: run the scene with +k_v and -k_v."
        ),
    )

    @field_validator("state", mode="before")
    @classmethod
    def _state_names(cls, v: Any) -> Any:
        """'filling' is the active state, 'discharge' (or 'emptying') the passive one; 'at_rest' is named as not supported."""
        if not isinstance(v, str):
            return v
        key = v.strip().lower().replace("-", "_").replace(" ", "_")
        if key in STATE_NAMES:
            return STATE_NAMES[key]
        if key in ("at_rest", "rest", "k0"):
            raise ValueError(
                f"{v!r}: the at-rest state is not a state of silocheck's methods: use 'active' (filling) or 'passive' (discharge); "
                "for an at-rest ratio K0 give it as [options.janssen] K"
            )
        raise ValueError(f"{v!r} is not a stress state: use 'active' (or 'filling') or 'passive' (or 'discharge', 'emptying')")

    @property
    def seismic(self) -> bool:
        """True when a seismic coefficient is given (k_h or k_v not 0)."""
        return self.seismic_kh != 0.0 or self.seismic_kv != 0.0

    @property
    def kappa(self) -> int:
        """-1 for active, +1 for passive."""
        return -1 if self.state == "active" else 1


class ProjectInfo(BaseModel):
    """The title block of a report: who the calculation is for and who prepared and checked it."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    project: str | None = Field(None, description="Project name.")
    job_number: str | None = Field(None, description="Job or calculation number.")
    client: str | None = Field(None, description="Client.")
    structure: str | None = Field(None, description="The structure checked, e.g. 'Silo 3, steel bin with conical hopper'.")
    prepared_by: str | None = Field(None, description="Who prepared the calculation.")
    checked_by: str | None = Field(None, description="Who checked it.")
    revision: str | None = Field(None, description="Revision, e.g. 'A' or 'P02'.")
    date: str | None = Field(None, description="Date of the revision, e.g. 2026-12-18 (a TOML date is taken as written).")

    @field_validator("*", mode="before")
    @classmethod
    def _as_text(cls, v: Any) -> Any:
        """A TOML date, or a number such as a job number, is kept as it was written."""
        if isinstance(v, (dt.date, dt.datetime, dt.time)):
            return v.isoformat()
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            return f"{v:g}" if isinstance(v, float) else str(v)
        return v


class Scene(BaseModel):
    """One design question. The tables present define the kind of scene:

    - ``[bunker]`` only: a bunker (vertical walls);
    - ``[hopper]`` only: a hopper;
    - ``[bunker]`` and ``[hopper]``: a bin (a bunker over a hopper);
    - ``[retaining_wall]``: a retaining wall (alone).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    title: str = Field("Untitled scene", description="What this scene checks; printed on every output.")
    project: ProjectInfo | None = Field(None, description="Title block of the reports: project, job number, client, structure, prepared by, checked by, revision, date.")
    material: Material = Field(description="The bulk solid.")
    wall: Wall = Field(default_factory=lambda: Wall(friction_angle=0.0), description="The wall contact (default: a smooth wall, phi_w = 0).")
    bunker: Bunker | None = Field(None, description="Vertical-walled part.")
    hopper: Hopper | None = Field(None, description="Converging part.")
    retaining_wall: RetainingWall | None = Field(None, description="Retaining wall.")
    loads: Loads = Field(default_factory=Loads, description="Surcharge and stress state.")
    checks: dict[str, Any] = Field(
        default_factory=dict,
        description="Design criteria, e.g. max_wall_normal_stress = 40 (kPa); governing = 'walker' picks one method instead of the envelope.",
    )
    options: dict[str, dict[str, Any]] = Field(default_factory=dict, description="Per-method options: [options.METHOD_ID], validated by that method.")
    run: RunSettings = Field(default_factory=RunSettings, description="Accuracy and time limits of the methods.")
    source_path: str | None = Field(None, description="The scene file this scene was read from, if any.")

    @model_validator(mode="before")
    @classmethod
    def _options_accuracy(cls, data: Any) -> Any:
        """``[options] accuracy = 1e-4`` is the scene-wide accuracy, the same as ``[run] accuracy`` (both in one scene must agree)."""
        if not isinstance(data, dict) or not isinstance(data.get("options"), dict) or "accuracy" not in data["options"]:
            return data
        options = dict(data["options"])
        given = options.pop("accuracy")
        if isinstance(given, dict):  # [options.accuracy] would be the options of a method called "accuracy": none exists
            return data
        run = data.get("run") if isinstance(data.get("run"), dict) else {}
        if run.get("accuracy") is not None and run["accuracy"] != given:
            raise ValueError(
                f"options.accuracy = {given!r} and run.accuracy = {run['accuracy']!r} disagree: they are the same setting, give it once"
            )
        return {**data, "options": options, "run": {**run, "accuracy": given}}

    @model_validator(mode="after")
    def _consistent(self) -> Scene:
        if self.bunker is None and self.hopper is None and self.retaining_wall is None:
            raise ValueError("the scene has no geometry: add a [bunker], [hopper] or [retaining_wall] table")
        if self.retaining_wall is not None and (self.bunker is not None or self.hopper is not None):
            raise ValueError("a [retaining_wall] scene cannot also have a [bunker] or [hopper]: put each design question in its own scene")
        if self.loads.surcharge_width is not None and self.retaining_wall is None:
            raise ValueError("loads.surcharge_width (a strip surcharge) applies to retaining walls only; bunker surcharges are uniform")
        if self.loads.seismic and self.retaining_wall is None:
            raise ValueError("loads.seismic_kh and loads.seismic_kv (pseudo-static earthquake loads) apply to retaining walls only")
        self._check_wall_friction(self.wall.friction_angle, "wall.friction_angle")
        if self.hopper is not None and self.hopper.wall_friction_angle is not None:
            self._check_wall_friction(self.hopper.wall_friction_angle, "hopper.wall_friction_angle")
        if self.bunker is not None and self.hopper is not None:
            self._check_bin_geometry()
        elif self.hopper is not None and self.hopper.height is None:
            raise ValueError("hopper.height is required for a hopper with no bunker above it (the vertical height from the outlet to the top, in m)")
        return self

    @model_validator(mode="after")
    def _resolve_fill(self) -> Scene:
        """bunker.fill, fill_volume or fill_mass gives bunker.height (silocheck docs/theory/capacity.md#fill-height-from-a-volume)."""
        if self.bunker is not None:
            volumes = stored_volumes(self.bunker, self.hopper, self.hopper_height)
            resolved = resolve_fill(self.bunker, volumes, self.material.bulk_density)
            if resolved is not self.bunker:
                object.__setattr__(self, "bunker", resolved)  # the scene is frozen; this is its own validation
        return self

    def _check_wall_friction(self, phi_w: float, field: str) -> None:
        phi = self.material.internal_friction_angle
        if not self.material.is_cohesive and phi_w > phi:
            raise ValueError(
                f"{field} phi_w = {phi_w:g} deg exceeds material.internal_friction_angle phi = {phi:g} deg: for a cohesionless "
                f"solid the wall friction angle must lie between 0 and phi (the solid would shear just inside the wall instead)"
            )

    def _check_bin_geometry(self) -> None:
        bunker, hopper = self.bunker, self.hopper
        allowed = {"conical": ("circular",), "wedge": ("slot", "rectangular")}[hopper.shape]
        if bunker.section not in allowed:
            raise ValueError(
                f"a {hopper.shape} hopper needs a {' or '.join(allowed)} bunker above it, not a {bunker.section} one "
                "(pyramidal and transition hoppers are not covered)"
            )
        if hopper.outlet >= bunker.span:
            raise ValueError(f"hopper.outlet = {hopper.outlet:g} m must be smaller than the bunker span {bunker.span:g} m above it")
        derived = (bunker.span - hopper.outlet) / (2.0 * math.tan(math.radians(hopper.half_angle)))
        if hopper.height is not None and not math.isclose(hopper.height, derived, rel_tol=1e-3):
            raise ValueError(
                f"hopper.height = {hopper.height:g} m contradicts the bin geometry, which gives (span - outlet)/(2 tan alpha) = {derived:.4g} m: "
                "leave hopper.height out in a bin"
            )

    @property
    def kind(self) -> SceneKind:
        """bunker | hopper | bin | retaining_wall, from the tables present."""
        if self.retaining_wall is not None:
            return "retaining_wall"
        if self.bunker is not None and self.hopper is not None:
            return "bin"
        return "bunker" if self.bunker is not None else "hopper"

    @property
    def hopper_height(self) -> float | None:
        """Vertical height of the hopper [m]: given, or derived from the bin geometry."""
        if self.hopper is None:
            return None
        if self.hopper.height is not None:
            return self.hopper.height
        return (self.bunker.span - self.hopper.outlet) / (2.0 * math.tan(math.radians(self.hopper.half_angle)))

    @property
    def hopper_wall_friction_angle(self) -> float | None:
        """phi_w of the hopper wall [deg]: the hopper's own, else the [wall] value."""
        if self.hopper is None:
            return None
        return self.hopper.wall_friction_angle if self.hopper.wall_friction_angle is not None else self.wall.friction_angle

    def option_table(self, method_id: str) -> dict[str, Any]:
        """The raw ``[options.METHOD_ID]`` table (empty if absent)."""
        return dict(self.options.get(method_id, {}))
