"""TOML schemas of the launcher's stages, fairing, payload and structural options.

Units are in the key names (SI). The mission's launcher file embeds these sections
(``[[stage]]``, ``[fairing]``, ``[payload]``, ``[structures]``); :class:`VehicleSections`
validates them as a block. See docs/launcher_vehicle.md for the meaning of each key.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from hylaunch.io.config import Schema


class StructuresConfig(Schema):
    """Material and design rules of the structural models (vehicle.structures)."""

    material: Literal["al2219-t87", "al7075-t6"] = "al7075-t6"
    safety_factor: float = Field(1.5, ge=1.0, le=4.0)
    min_gauge_m: float = Field(1.5e-3, gt=0.0, le=0.02)
    knockdown: float | None = Field(None, gt=0.0, le=1.0)
    max_axial_g: float = Field(8.0, gt=0.0, le=50.0)
    joint_factor: float = Field(0.25, ge=0.0, le=2.0)
    # complete mass model (propulsion.mass_model, docs/mass_model.md); "basic" is the
    # motor budget and the structures alone
    mass_model: Literal["basic", "complete"] = "basic"
    maturity: Literal["estimated", "layout", "pre-release", "released", "existing", "actual"] = (
        "estimated"
    )
    pump_drive: Literal["electric", "gas-generator"] = "electric"
    # the complete model's control hardware when [gnc] does not fly actuators: jet vanes on
    # every stage sized for a side force (a fraction of the thrust) and the RCS on the top
    # stage sized for the coasts it holds (vehicle.actuator_sizing);
    # with [gnc] control = "actuators" the model books the [gnc] hardware instead
    control_hardware: bool = True
    vane_side_force_fraction: float = Field(0.025, gt=0.0, le=0.3)
    rcs_propellant: Literal["nitrogen", "hydrazine"] = "nitrogen"


class FinsConfig(Schema):
    """Trapezoidal fins at the aft end of a stage (root trailing edge at the stage base)."""

    count: int = Field(4, ge=3, le=8)
    root_chord_m: float = Field(gt=0.0, le=20.0)
    tip_chord_m: float = Field(ge=0.0, le=20.0)
    span_m: float = Field(gt=0.0, le=10.0)
    sweep_m: float = Field(0.0, ge=-10.0, le=20.0)
    thickness_m: float = Field(0.01, gt=0.0, le=0.5)
    cant_deg: float = Field(0.0, ge=-10.0, le=10.0)
    areal_density_kg_m2: float = Field(14.0, gt=0.0, le=200.0)


class StageConfig(Schema):
    """One stage, bottom stage first. Exactly one of ``motor_file`` / ``thrust_curve_file``."""

    name: str = ""
    motor_file: str | None = None
    thrust_curve_file: str | None = None
    propellant_mass_kg: float | None = Field(None, gt=0.0)
    motor_dry_mass_kg: float | None = Field(None, ge=0.0)
    motor_length_m: float | None = Field(None, gt=0.0, le=50.0)
    motor_diameter_m: float | None = Field(None, gt=0.0, le=10.0)
    nozzle_exit_area_m2: float = Field(0.0, ge=0.0, le=20.0)
    curve_ambient_Pa: float = Field(101325.0, ge=0.0, le=2.0e5)
    diameter_m: float | None = Field(None, gt=0.0, le=10.0)
    interstage_length_m: float | None = Field(None, ge=0.0, le=20.0)
    avionics_mass_kg: float = Field(8.0, ge=0.0, le=1000.0)
    separation_mass_kg: float | None = Field(None, ge=0.0, le=1000.0)
    burns: int = Field(1, ge=1, le=5)  # ignitions (restart hardware in the complete mass model)
    fins: FinsConfig | None = None

    @model_validator(mode="after")
    def _one_motor(self):
        from hylaunch.errors import ConfigError

        if (self.motor_file is None) == (self.thrust_curve_file is None):
            raise ConfigError(
                "stage.motor_file", self.motor_file, "exactly one of motor_file, thrust_curve_file"
            )
        if self.thrust_curve_file is not None:
            for key in ("propellant_mass_kg", "motor_dry_mass_kg", "motor_length_m"):
                if getattr(self, key) is None:
                    raise ConfigError(f"stage.{key}", None, "required with thrust_curve_file")
        return self


class FairingConfig(Schema):
    """Payload fairing: nose of revolution plus a cylinder; jettisoned during a stage."""

    shape: Literal["ogive", "conical", "von_karman"] = "ogive"
    nose_length_m: float = Field(gt=0.0, le=20.0)
    cylinder_length_m: float = Field(0.0, ge=0.0, le=20.0)
    diameter_m: float | None = Field(None, gt=0.0, le=10.0)
    areal_density_kg_m2: float = Field(4.5, gt=0.0, le=100.0)
    jettison_during_stage: int = Field(2, ge=1, le=9)


class PayloadConfig(Schema):
    """Payload: a solid cylinder sitting on the adapter on top of the last stage."""

    mass_kg: float = Field(gt=0.0, le=1.0e4)
    length_m: float = Field(0.3, gt=0.0, le=20.0)
    diameter_m: float = Field(0.3, gt=0.0, le=10.0)
    adapter_mass_kg: float | None = Field(None, ge=0.0, le=1000.0)


class VehicleSections(Schema):
    """The vehicle part of a launcher file: stages (bottom first), fairing, payload."""

    stage: list[StageConfig] = Field(min_length=1, max_length=9)
    fairing: FairingConfig
    payload: PayloadConfig
    structures: StructuresConfig = StructuresConfig()


__all__ = [
    "FairingConfig",
    "FinsConfig",
    "PayloadConfig",
    "StageConfig",
    "StructuresConfig",
    "VehicleSections",
]
