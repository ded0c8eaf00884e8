"""The sizing mission file (``kind = "sizing"``): payload, target orbit, stages and the
bounds of their design variables, validated once (SI inside; bar, km at the boundary).

A design variable is either a number (held fixed) or a table ``{min, max, start}``::

    [[stage]]
    kind = "hybrid"
    fuel = "solid-methane"
    oxidizer = "lox"
    propellant_kg = { min = 50, max = 2000, start = 550 }
    burn_time_s = { min = 40, max = 200, start = 120 }
    pc_bar = { min = 10, max = 60, start = 30 }
    of = { min = 1.5, max = 5.0, start = 3.2 }
    expansion_ratio = { min = 5, max = 60, start = 10 }
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, model_validator

from hylaunch.errors import ConfigError
from hylaunch.io.config import (
    Schema,
    check_file,
    read_toml,
    unit_of_key,
    unknown_name_error,
    validate,
)

BAR = 1.0e5  # [Pa] per bar (exact)


class Range(Schema):
    """A free design variable: bounds and the starting value (user units of its key)."""

    min: float
    max: float
    start: float


Var = Annotated[Range | float, Field(union_mode="left_to_right")]


class StageSpec(Schema):
    """One stage of the vehicle to size (bottom first)."""

    kind: Literal["solid", "hybrid"]
    propellant: str | None = None  # solid: catalog name of the composite propellant
    fuel: str | None = None  # hybrid: catalog names
    oxidizer: str | None = None
    propellant_kg: Var
    burn_time_s: Var
    pc_bar: Var
    expansion_ratio: Var
    of: Var | None = None  # hybrid only
    ld_max: float = Field(6.0, ge=1.0, le=20.0)  # grain L/D above which more ports are used
    burn_rate_mm_s_at_5MPa: float = Field(4.0, gt=0.5, le=50.0)  # solid: r at 5 MPa
    burn_rate_n: float = Field(0.35, ge=0.0, lt=1.0)  # solid: pressure exponent
    cstar_efficiency: float = Field(0.95, ge=0.5, le=1.0)
    burns: int = Field(1, ge=1, le=5)  # ignitions (restart hardware)

    @model_validator(mode="after")
    def _kind_fields(self) -> StageSpec:
        if self.kind == "solid":
            if self.propellant is None:
                raise ConfigError("propellant", None, "a solid stage needs a propellant")
            for k in ("fuel", "oxidizer", "of"):
                if getattr(self, k) is not None:
                    raise ConfigError(k, getattr(self, k), "not used by a solid stage")
        else:
            for k in ("fuel", "oxidizer", "of"):
                if getattr(self, k) is None:
                    raise ConfigError(k, None, "a hybrid stage needs fuel, oxidizer and of")
            if self.propellant is not None:
                raise ConfigError("propellant", self.propellant, "not used by a hybrid stage")
        return self


class PayloadSpec(Schema):
    mass_kg: float = Field(gt=0.0, le=1.0e4)


class OrbitSpec(Schema):
    altitude_km: float = Field(ge=150.0, le=2000.0)
    inclination_deg: float = Field(ge=0.0, le=180.0)


class SizingSpec(Schema):
    """Constraints and the outer loop's settings."""

    reserve_m_s: float = Field(50.0, ge=0.0, le=2000.0)  # delta-v kept at insertion
    liftoff_thrust_to_weight_min: float = Field(1.3, gt=1.0, le=5.0)
    upper_thrust_to_weight_min: float = Field(0.5, gt=0.0, le=5.0)  # at each upper ignition
    max_axial_g: float = Field(8.0, gt=1.0, le=30.0)  # at each stage's burnout
    maturity: Literal["estimated", "layout", "pre-release", "released", "existing", "actual"] = (
        "estimated"
    )
    pump_drive: Literal["electric", "gas-generator"] = "electric"
    outer_iterations: int = Field(8, ge=1, le=30)
    tolerance: float = Field(0.003, gt=0.0, le=0.2)  # relative lift-off mass change
    trust_region: float = Field(0.3, gt=0.01, le=1.0)  # relative step of each variable
    fly_checks: int = Field(2, ge=0, le=6)  # loss calibrations on the optimal ascent
    optimum_mesh: int = Field(12, ge=4, le=60)  # collocation intervals per burn phase
    optimum_max_iter: int = Field(500, ge=20, le=5000)  # IPOPT iterations per optimum


class SizingFile(Schema):
    """The whole sizing mission file."""

    kind: Literal["sizing"]
    name: str = "sizing"
    description: str = ""
    launcher_template: str  # launcher file (relative to this file): site, sequence, guidance
    payload: PayloadSpec
    orbit: OrbitSpec
    sizing: SizingSpec = SizingSpec()
    stage: list[StageSpec] = Field(min_length=2, max_length=4)


@dataclass(frozen=True)
class Variable:
    """One free design variable in SI: (stage index, name, lower, upper, start, scale)."""

    stage: int
    name: str
    lower: float
    upper: float
    start: float


#: variable name in the file -> (SI name, factor to SI)
_SI = {
    "propellant_kg": ("propellant_kg", 1.0),
    "burn_time_s": ("burn_time_s", 1.0),
    "pc_bar": ("pc_Pa", BAR),
    "expansion_ratio": ("expansion_ratio", 1.0),
    "of": ("of", 1.0),
}


@dataclass(frozen=True)
class SizingMission:
    """A validated sizing mission (SI), with the template launcher's path resolved."""

    source: str
    spec: SizingFile
    template_path: Path

    @property
    def stages(self) -> list[StageSpec]:
        return self.spec.stage

    def variables(self) -> list[Variable]:
        """The free design variables, stage by stage (SI)."""
        out = []
        for k, s in enumerate(self.stages):
            for key, (name, f) in _SI.items():
                v = getattr(s, key)
                if isinstance(v, Range):
                    out.append(Variable(k, name, v.min * f, v.max * f, v.start * f))
        return out

    def fixed(self) -> list[dict[str, float]]:
        """Per stage, the fixed design values (SI)."""
        out = []
        for s in self.stages:
            d = {}
            for key, (name, f) in _SI.items():
                v = getattr(s, key)
                if v is not None and not isinstance(v, Range):
                    d[name] = float(v) * f
            out.append(d)
        return out

    def with_start(self, values: list[dict]) -> SizingMission:
        """The same mission starting from per-stage design values (SI, e.g. a previous
        optimum), each clamped into its bounds."""
        stages = []
        for s, v in zip(self.stages, values, strict=True):
            upd = {}
            for key, (name, f) in _SI.items():
                r = getattr(s, key)
                if isinstance(r, Range) and name in v:
                    start = min(max(v[name] / f, r.min), r.max)
                    upd[key] = Range(min=r.min, max=r.max, start=start)
            stages.append(s.model_copy(update=upd))
        spec = self.spec.model_copy(update={"stage": stages})
        return SizingMission(self.source, spec, self.template_path)

    def holding(self, free: tuple[str, ...]) -> SizingMission:
        """The same mission with every variable whose file key is not in ``free`` (e.g.
        ("propellant_kg", "of")) held at its start value."""
        stages = []
        for s in self.stages:
            upd = {}
            for key in _SI:
                r = getattr(s, key)
                if isinstance(r, Range) and key not in free:
                    upd[key] = r.start
            stages.append(s.model_copy(update=upd))
        spec = self.spec.model_copy(update={"stage": stages})
        return SizingMission(self.source, spec, self.template_path)

    def with_pair(self, fuel: str, oxidizer: str) -> SizingMission:
        """The same mission with every hybrid stage on ``fuel`` / ``oxidizer``; the O/F
        bounds and start are scaled by the pair's stoichiometric O/F over the file's."""
        from hylaunch.thermo import stoichiometric_of

        stages = []
        for s in self.stages:
            if s.kind == "hybrid":
                r = stoichiometric_of(fuel, oxidizer) / stoichiometric_of(s.fuel, s.oxidizer)
                of = s.of
                if isinstance(of, Range):
                    of = Range(min=of.min * r, max=of.max * r, start=of.start * r)
                else:
                    of = of * r
                s = s.model_copy(update={"fuel": fuel, "oxidizer": oxidizer, "of": of})
            stages.append(s)
        spec = self.spec.model_copy(update={"stage": stages})
        return SizingMission(self.source, spec, self.template_path)


def load_sizing_mission(path: str | Path, key: str = "MISSION") -> SizingMission:
    """Read and validate a sizing mission file; raises :class:`ConfigError` (one line, the
    key path named) on bad input, before anything is computed or written."""
    from hylaunch.thermo import get_propellant, propellant_names

    p = check_file(path, key)
    data = read_toml(p, key)
    spec = validate(SizingFile, data, source=str(p))
    names = set(propellant_names())
    for k, s in enumerate(spec.stage):
        for key in _SI:
            v = getattr(s, key)
            if isinstance(v, Range):
                if not v.min < v.max:
                    raise ConfigError(f"stage[{k}].{key}.min", v.min, f"must be below max = "
                                      f"{v.max:g}", unit_of_key(key), str(p))  # fmt: skip
                if not v.min <= v.start <= v.max:
                    rng = f"must lie in [{v.min:g}, {v.max:g}]"
                    raise ConfigError(f"stage[{k}].{key}.start", v.start, rng, unit_of_key(key),
                                      str(p))  # fmt: skip
        for field in ("propellant", "fuel", "oxidizer"):
            v = getattr(s, field)
            if v is None:
                continue
            if v not in names:
                raise unknown_name_error(f"stage[{k}].{field}", v, names, "propellant")
            role = get_propellant(v).role
            want = {"propellant": "solid", "fuel": "fuel", "oxidizer": "oxidizer"}[field]
            if role != want:
                raise ConfigError(f"stage[{k}].{field}", v, f"is a {role}; need a {want}")
    tpl = (p.parent / spec.launcher_template).resolve()
    check_file(tpl, "launcher_template")
    return SizingMission(str(p), spec, tpl)


__all__ = [
    "BAR",
    "Range",
    "SizingFile",
    "SizingMission",
    "StageSpec",
    "Variable",
    "load_sizing_mission",
]
