"""The launcher stack: stages with their motors, structure, payload and fairing, as a
sequence of flight configurations (docs/launcher_vehicle.md). This module builds them
from the vehicle sections; the configuration and stack objects the flight reads live in
:mod:`hylaunch.vehicle.stack_model` (imported here, so both are reachable from here),
whose docstring defines the stations and the configurations.
"""

from __future__ import annotations

from pathlib import Path

from hylaunch.errors import ConfigError
from hylaunch.io.config import load_toml
from hylaunch.propulsion.tanks import get_alloy
from hylaunch.units import G0
from hylaunch.vehicle import structures as st
from hylaunch.vehicle.stack_model import Configuration, Stack, StageLayout
from hylaunch.vehicle.stack_motor import (
    MotorTable,
    load_motor_table,
    motor_file_table,
    motor_geometry,
    motor_table_from_curve,
    motor_table_from_performance,
    table1_motors,
)
from hylaunch.vehicle.stage_config import VehicleSections
from hylaunch.vehicle.structures import Part

_motor_file_table = motor_file_table  # kept name (tests)


# ----------------------------------------------------------------------------- building


def _scaled(p: Part, mass_kg: float) -> Part:
    """Part with its mass (and inertias) scaled to ``mass_kg``."""
    k = mass_kg / p.mass_kg if p.mass_kg > 0 else 0.0
    return Part(
        p.name, p.group, mass_kg, p.cg_m, p.ixx_kg_m2 * k, p.iyy_kg_m2 * k, p.fwd_m, p.aft_m
    )


def _pitch_roll_inertia(parts: list[Part]) -> tuple[float, float, float]:
    """(transverse inertia about the assembly's cg [kg m^2], roll inertia [kg m^2], cg [m])
    of point-axis parts (parallel-axis theorem)."""
    m = sum(p.mass_kg for p in parts)
    x = sum(p.mass_kg * p.cg_m for p in parts) / m
    iy = sum(p.iyy_kg_m2 + p.mass_kg * (p.cg_m - x) ** 2 for p in parts)
    return iy, sum(p.ixx_kg_m2 for p in parts), x


def _jet(t: MotorTable, area_ratio: float, gamma: float = 1.2):
    """(exit state, mean vacuum thrust [N]) of a motor's jet over its burn: the time means
    of the thrust and the flow (trapezoidal), the exit Mach number of the area ratio."""
    from hylaunch.vehicle.actuators import exit_mach, exit_state

    ts, f, md = t.time_s, t.thrust_vac_N, t.mdot_kg_s
    seg = range(len(ts) - 1)
    dt = ts[-1] - ts[0]
    f_bar = sum(0.5 * (f[i] + f[i + 1]) * (ts[i + 1] - ts[i]) for i in seg) / dt
    m_bar = sum(0.5 * (md[i] + md[i + 1]) * (ts[i + 1] - ts[i]) for i in seg) / dt
    return exit_state(f_bar, m_bar, t.exit_area_m2, gamma, exit_mach(area_ratio, gamma)), f_bar


def control_items(vanes, throttle, rcs, rcs_propellant_kg: float, source: str) -> list:
    """The attitude-control hardware of one stage as mass-model lines (one home for its
    mass): jet vanes and servos (:attr:`JetVaneParams.mass_kg`), the throttle valve, and on
    the stage that carries it the RCS: twelve thrusters, two ullage thrusters and the tank
    shell (:func:`~hylaunch.vehicle.actuators.rcs_tank`, no margin: the load is the
    propellant given), then its propellant and pressurant (no MGA). ``source`` names where
    the hardware comes from (``"[gnc]"`` or ``"sized"``) in each line's name and relation,
    so that the mass table says which one was booked."""
    from hylaunch.propulsion.mass_model import MassItem
    from hylaunch.vehicle.actuators import rcs_tank

    out = []
    if vanes is not None:
        out.append(MassItem(f"jet vanes and servos ({source})", "mechanisms", vanes.mass_kg, "aft",
                            f"{source}: 4 x {vanes.chord_m * 1e3:.0f} x {vanes.span_m * 1e3:.0f}"
                            f" mm vanes, servos {vanes.servo_mass_kg:.2f} kg, ring "
                            f"{vanes.mount_mass_kg:.2f} kg"))  # fmt: skip
    if throttle is not None:
        out.append(MassItem(f"throttle valve ({source})", "propulsion", throttle.mass_kg, "aft",
                            f"{source}: ThrottleParams.mass_kg"))  # fmt: skip
    if rcs is not None:
        tank = rcs_tank(rcs, rcs_propellant_kg, margin=0.0)
        dry = tank.tank_mass_kg + rcs.dry_mass_kg + 2.0 * rcs.thruster_mass_kg
        out.append(MassItem(f"RCS thrusters and tank ({source})", "propulsion", dry, "fwd",
                            f"{source}: 14 x {rcs.thruster_mass_kg:.2f} kg ({rcs.thrust_N:.1f}"
                            f" N), tank {tank.tank_mass_kg:.2f} kg"))  # fmt: skip
        out.append(MassItem(f"RCS propellant and pressurant, {rcs.propellant.name} ({source})",
                            "propellant", tank.propellant_kg + tank.pressurant_kg, "fwd",
                            f"{source}: {tank.propellant_kg:.3f} kg + {tank.pressurant_kg:.3f}"
                            " kg gas"))  # fmt: skip
    return out


def sized_control_hardware(sections, tables, names, groups, motor_parts, fwd, radius, rec):
    """The default control hardware sized with each stage (no ``[gnc]`` hardware):
    {stage index: (vanes, rcs, rcs propellant [kg])}. Vanes by
    :func:`~hylaunch.vehicle.actuator_sizing.size_jet_vanes` in each stage's mean jet (area ratio
    from the motor file, else 10; exit gamma 1.2, the ``[[gnc.stage]]`` defaults); the RCS on
    the top stage by :func:`~hylaunch.vehicle.actuator_sizing.size_rcs` for the stacks it holds in
    the coasts: after each separation (the stacks above with their loaded motors, the
    fairing while it is on; tip-off removal) and the top stage at burnout (tip-off and one
    slew), with the basic masses, the thrusters 0.1 m below the top stage's forward end."""
    from hylaunch.vehicle.actuator_sizing import size_jet_vanes, size_rcs
    from hylaunch.vehicle.actuators import RCS_PRESETS, JetVaneParams

    sc, fa, n = sections.structures, sections.fairing, len(tables)
    out = {}
    for k, t in enumerate(tables):
        r_e = (t.exit_area_m2 / 3.141592653589793) ** 0.5
        rt = rec[k].get("throat_radius_m", 0.0)
        if t.exit_area_m2 > 0.0 and max(t.thrust_vac_N) > 0.0:
            jet, f_bar = _jet(t, (r_e / rt) ** 2 if rt > 0 and r_e > rt else 10.0)
            vanes = size_jet_vanes(jet, f_bar, r_e, sc.vane_side_force_fraction)
        else:
            vanes = JetVaneParams()
        out[k] = [vanes, None, 0.0]
    coasts = []
    x_rcs = fwd[-1] + 0.1
    for low in range(1, n + 1):
        parts = list(groups["payload"])
        if low < n and fa.jettison_during_stage > low:
            parts += groups["fairing"]
        for j in range(min(low, n - 1), n):
            parts += groups[names[j]]
            mp = motor_parts[j]
            if low == n:  # the top stage at burnout
                t = tables[j]
                mp = Part(mp.name, mp.group, t.final_mass_kg, fwd[j] + t.x_cg_m[0],
                          t.ixx_kg_m2[0], t.iyy_kg_m2[0], mp.fwd_m, mp.aft_m)  # fmt: skip
            parts.append(mp)
        iy, ix, x = _pitch_roll_inertia(parts)
        coasts.append((iy, ix, max(x - x_rcs, 0.1), 1 if low == n else 0))
    rcs, m = size_rcs(coasts, radius[-1], RCS_PRESETS[sc.rcs_propellant])
    out[n - 1][1:] = [rcs, m]
    return out


def _complete_mass_parts(sections, tables, names, groups, fwd, base, inter, radius, base_dir,
                         motor_parts, gnc=None):  # fmt: skip
    """Add the complete mass model's lines (propulsion.mass_model) to each stage's group as
    point-mass parts (aft: case aft end, fwd: forward end, mid: mid-stage; boil-off in the
    group of the stage below, at this stage's tank); returns ({stage: [MassItem, ...]},
    the control hardware's source). The control hardware is booked once: the ``[gnc]``
    hardware when ``gnc`` flies actuators, else the defaults sized with each stage
    (:func:`sized_control_hardware`) when ``structures.control_hardware``, else none."""
    from hylaunch.propulsion import mass_model as mm

    sc, n, out, t_ign = sections.structures, len(tables), {}, 0.0
    recs = []
    for s in sections.stage:
        f = s.motor_file and (Path(base_dir) / s.motor_file)
        recs.append(dict(mm.motor_file_inputs(str(f.resolve()))) if f and f.is_file() else {})
    if gnc is not None and gnc.control == "actuators":
        source = "[gnc]"
        hw = [gnc.hardware(k + 1) for k in range(n)]
        ctrl = {k: control_items(h.vanes if h else None, h.throttle if h else None,
                                 gnc.rcs if k == n - 1 else None, gnc.rcs_propellant_kg, source)
                for k, h in enumerate(hw)}  # fmt: skip
    elif sc.control_hardware:
        source = "sized"
        sized = sized_control_hardware(sections, tables, names, groups, motor_parts, fwd, radius,
                                       recs)  # fmt: skip
        ctrl = {k: control_items(v, None, r, m, "sized") for k, (v, r, m) in sized.items()}
    else:
        source, ctrl = "none", {k: [] for k in range(n)}
    for k, (s, t) in enumerate(zip(sections.stage, tables, strict=True)):
        rec = dict(recs[k])
        kind, inert = rec.pop("kind", "curve"), rec.pop("inert_kg", t.final_mass_kg)
        rec["burn_time_s"] = rec.get("burn_time_s", t.burn_time_s)
        basic = inert + sum(p.mass_kg for p in groups[names[k]])
        si = mm.StageMassInputs(names[k], kind, length_m=base[k] - fwd[k] + inter[k],
                                basic_dry_kg=basic, basic_avionics_kg=s.avionics_mass_kg,
                                burns=s.burns, ignition_after_liftoff_s=t_ign, **rec)  # fmt: skip
        items = mm.stage_mass_items(
            si, sc.maturity, sc.pump_drive, control=tuple(ctrl[k]), alloy=get_alloy(sc.material),
            safety_factor=sc.safety_factor, min_gauge_m=sc.min_gauge_m,
        )  # fmt: skip
        at = {"aft": base[k] - t.nozzle_length_m, "fwd": fwd[k] + 0.1,
              "mid": 0.5 * (fwd[k] + base[k]), "below": fwd[k] + 0.5 * t.length_m}  # fmt: skip
        for it in items:
            g = names[k - 1] if it.where == "below" else names[k]
            if it.mass_kg <= 0.0 or (it.where == "below" and k == 0):
                continue
            nm = f"vented: {it.name} of {names[k]}" if it.where == "below" else it.name
            ix, iy = st.solid_cylinder_inertia(it.mass_kg, 0.5 * radius[k], 0.1)
            c = at[it.where]
            groups[g].append(Part(nm, g, it.mass_kg, c, ix, iy, c - 0.05, c + 0.05))
        out[names[k]] = items
        t_ign += t.burn_time_s + mm.MASS_MODEL_ASSUMPTIONS["staging_s"]
    return out, source


def _nose_radius(shape: str, length: float, diameter: float):
    from hylaunch.aero.barrowman import NoseCone

    return NoseCone(shape, length, diameter).radius


def build_stack(
    sections: VehicleSections,
    base_dir: str | Path = ".",
    motors: list[MotorTable] | None = None,
    aero: bool = True,
    gnc=None,
) -> Stack:
    """Assemble the stack and its configurations from validated sections.

    Parameters
    ----------
    sections : the ``[[stage]]``, ``[fairing]``, ``[payload]``, ``[structures]`` sections
    base_dir : directory that motor and thrust-curve paths are relative to
    motors : ready MotorTables, one per stage (bypasses the motor files; Table-1 helper)
    aero : attach the semi-empirical aerodynamics (aero.launcher) to each configuration
    gnc : the flight software's :class:`~hylaunch.gnc.flight_software.GncParams`; with
        ``control = "actuators"`` the complete mass model books its hardware (the only
        home of that mass: ``info["control_hardware"] == "[gnc]"``), else it books the
        defaults sized with each stage
    """
    base_dir = Path(base_dir)
    sc = sections.structures
    alloy = get_alloy(sc.material)
    kw = dict(safety_factor=sc.safety_factor, min_gauge=sc.min_gauge_m)

    def axial_shell(name, group, fwd_m, length_m, r_fwd_m, r_aft_m, above_kg) -> Part:
        """Interstage or skirt carrying ``above_kg``, sized with the structures options."""
        return st.interstage_part(
            name,
            group,
            fwd_m,
            length_m,
            r_fwd_m,
            r_aft_m,
            above_kg,
            alloy,
            sc.max_axial_g,
            knockdown=sc.knockdown,
            **kw,
        )

    n = len(sections.stage)
    tables = (
        list(motors)
        if motors is not None
        else [load_motor_table(s, base_dir, i + 1) for i, s in enumerate(sections.stage)]
    )
    if len(tables) != n:
        raise ConfigError("stage", len(tables), f"{n} motors, one per stage")
    names = [s.name or f"stage{i + 1}" for i, s in enumerate(sections.stage)]
    radius = []
    for s, t in zip(sections.stage, tables, strict=True):
        r = 0.5 * s.diameter_m if s.diameter_m else 0.5 * t.diameter_m + 0.01
        if r < 0.5 * t.diameter_m - 1e-9:
            raise ConfigError(
                "stage.diameter_m", 2 * r, f">= motor diameter {t.diameter_m:.4g}", "m"
            )
        radius.append(r)
    fa, pl = sections.fairing, sections.payload
    r_top = radius[-1]
    r_f = 0.5 * fa.diameter_m if fa.diameter_m else r_top
    l_tr = abs(2 * r_f - 2 * r_top)
    f_top = fa.nose_length_m + fa.cylinder_length_m + l_tr
    # stations, top down
    fwd, base = [0.0] * n, [0.0] * n
    fwd[-1] = f_top
    base[-1] = f_top + tables[-1].length_m
    inter = [0.0] * n
    for k in range(n - 2, -1, -1):
        s = sections.stage[k]
        inter[k] = s.interstage_length_m if s.interstage_length_m is not None else radius[k]
        fwd[k] = base[k + 1] + inter[k]
        base[k] = fwd[k] + tables[k].length_m
    groups: dict[str, list[Part]] = {"payload": [], "fairing": []}
    for nm in names:
        groups[nm] = []
    # payload, adapter, top avionics
    adapter = st.payload_adapter_part(
        0.0, 0.5 * pl.diameter_m, r_top, pl.mass_kg, alloy, sc.max_axial_g, group=names[-1], **kw
    )
    h = adapter.aft_m - adapter.fwd_m
    adapter = adapter.moved(f_top - h)
    if pl.adapter_mass_kg is not None:
        adapter = _scaled(adapter, pl.adapter_mass_kg)
    p_fwd = f_top - h - pl.length_m
    if p_fwd < 0.1 * fa.nose_length_m:
        raise ConfigError(
            "payload.length_m",
            pl.length_m,
            f"must be <= {f_top - h - 0.1 * fa.nose_length_m:.4g} to fit in the fairing "
            "(fairing.nose_length_m, fairing.cylinder_length_m)",
            "m",
        )
    nose_r = _nose_radius(fa.shape, fa.nose_length_m, 2 * r_f)
    if nose_r(p_fwd) < 0.5 * pl.diameter_m:
        raise ConfigError(
            "payload.diameter_m",
            pl.diameter_m,
            f"must be <= {2 * nose_r(p_fwd):.4g}, the fairing's inner diameter at the payload "
            "top (fairing.shape, nose_length_m, cylinder_length_m, diameter_m)",
            "m",
        )
    pix, piy = st.solid_cylinder_inertia(pl.mass_kg, 0.5 * pl.diameter_m, pl.length_m)
    groups["payload"].append(
        Part(
            "payload",
            "payload",
            pl.mass_kg,
            p_fwd + 0.5 * pl.length_m,
            pix,
            piy,
            p_fwd,
            p_fwd + pl.length_m,
        )
    )
    groups[names[-1]] += [
        adapter,
        st.avionics_part(
            "avionics", names[-1], f_top - 0.5 * h, r_top, sections.stage[-1].avionics_mass_kg
        ),
    ]
    # fairing shell (nose + cylinder + transition to the top stage)
    l_n, l_c = fa.nose_length_m, fa.cylinder_length_m

    def r_fair(s: float) -> float:
        if s <= l_n:
            return nose_r(s)
        if s <= l_n + l_c:
            return r_f
        return r_f + (r_top - r_f) * (s - l_n - l_c) / l_tr

    shell = st.fairing_part(r_fair, f_top, fa.areal_density_kg_m2)
    groups["fairing"] += [shell, st.separation_part("fairing separation", "fairing", f_top, r_top)]
    above = sum(p.mass_kg for g in groups.values() for p in g)
    motor_parts: dict[int, Part] = {}
    for k in range(n - 1, -1, -1):
        g, t, r = names[k], tables[k], radius[k]
        s = sections.stage[k]
        if k < n - 1:  # interstage above stage k: separation ring, shell, avionics
            groups[g].append(st.separation_part("separation", g, base[k + 1], radius[k + 1]))
            if inter[k] > 0:
                groups[g].append(
                    axial_shell("interstage", g, base[k + 1], inter[k], radius[k + 1], r, above)
                )
            groups[g].append(st.avionics_part("avionics", g, fwd[k] - 0.1, r, s.avionics_mass_kg))
            above = sum(p.mass_kg for gg in groups.values() for p in gg)
        mx, ix, iy = t.initial_mass_kg, t.ixx_kg_m2[-1], t.iyy_kg_m2[-1]
        motor_parts[k] = Part(
            "motor (loaded)", f"motor:{g}", mx, fwd[k] + t.x_cg_m[-1], ix, iy, fwd[k], base[k]
        )
        above += mx
        case_aft = base[k] - t.nozzle_length_m
        if t.nozzle_length_m > 0:
            groups[g].append(axial_shell("aft skirt", g, case_aft, t.nozzle_length_m, r, r, above))
        if r > 0.5 * t.diameter_m + 0.02:
            groups[g].append(
                st.cylinder_shell_part(
                    "outer skin",
                    g,
                    fwd[k],
                    case_aft - fwd[k],
                    r,
                    sc.min_gauge_m,
                    alloy,
                    sc.joint_factor,
                )
            )
        if s.fins is not None:
            fi = s.fins
            groups[g].append(
                st.fin_set_part(
                    "fins",
                    g,
                    fi.count,
                    fi.root_chord_m,
                    fi.tip_chord_m,
                    fi.span_m,
                    fi.sweep_m,
                    base[k] - fi.root_chord_m,
                    r,
                    fi.areal_density_kg_m2,
                )
            )
        if s.separation_mass_kg is not None and k < n - 1:
            ring = groups[g][0]
            groups[g][0] = _scaled(ring, s.separation_mass_kg)
        above = sum(p.mass_kg for gg in groups.values() for p in gg) + sum(
            p.mass_kg for p in motor_parts.values()
        )
    mass_lines, control_source = {}, None
    if sc.mass_model == "complete":
        mass_lines, control_source = _complete_mass_parts(
            sections, tables, names, groups, fwd, base, inter, radius, base_dir, motor_parts, gnc
        )
    layouts = [
        StageLayout(k + 1, names[k], tables[k], fwd[k], base[k], radius[k], sections.stage[k].fins)
        for k in range(n)
    ]
    # event order and configurations
    events: list[str] = []
    for k in range(1, n):
        if fa.jettison_during_stage == k:
            events.append("fairing_jettison")
        events.append(f"{names[k - 1]}_separation")
    if fa.jettison_during_stage >= n:
        events.append("fairing_jettison")
    geo = {
        "fairing": (fa.shape, l_n, l_c, r_f, l_tr),
        "payload": (p_fwd, 0.5 * pl.diameter_m),
        "adapter": (f_top - h, f_top),
        "top_radius": r_top,
    }
    configs = []
    present = {"fairing": True}
    lowest = 0
    for i in range(len(events) + 1):
        if i > 0:
            ev = events[i - 1]
            if ev == "fairing_jettison":
                present["fairing"] = False
            else:
                lowest += 1
        parts = list(groups["payload"])
        if present["fairing"]:
            parts += groups["fairing"]
        for k in range(lowest, n):
            parts += groups[names[k]]
            if k > lowest:
                parts.append(motor_parts[k])
        name = "full stack" if i == 0 else f"after {events[i - 1]}"
        outline = _outline(geo, layouts[lowest:], present["fairing"])
        configs.append(Configuration(i, name, parts, layouts[lowest], outline, layouts[lowest:]))
    ideal = {}
    stack = Stack(
        layouts,
        groups["fairing"],
        groups["payload"],
        {**groups, **{f"motor:{names[k]}": [motor_parts[k]] for k in range(n)}},
        events,
        configs,
        {"ideal": ideal, "mass_model": mass_lines, "control_hardware": control_source},
    )
    if aero:
        from hylaunch.aero.launcher import LauncherAero

        for c in configs:
            c.aero = LauncherAero(c.outline)
    return stack


def _outline(geo, stages: list[StageLayout], fairing: bool) -> dict:
    """Outer mould line of a configuration for the aerodynamics (front to base)."""
    segs = []
    top = stages[-1]
    if fairing:
        shape, l_n, l_c, r_f, l_tr = geo["fairing"]
        nose = (shape, l_n, 2 * r_f)
        front, blunt = 0.0, 0.0
        if l_c > 0:
            segs.append((l_n, r_f, l_n + l_c, r_f))
        if l_tr > 0:
            segs.append((l_n + l_c, r_f, l_n + l_c + l_tr, top.radius_m))
    else:
        nose = None
        p_fwd, r_p = geo["payload"]
        a0, a1 = geo["adapter"]
        front, blunt = p_fwd, r_p
        segs.append((p_fwd, r_p, a0, r_p))
        segs.append((a0, r_p, a1, top.radius_m))
    for j in range(len(stages) - 1, -1, -1):
        s = stages[j]
        if j < len(stages) - 1:
            up = stages[j + 1]
            if s.fwd_m > up.base_m:
                segs.append((up.base_m, up.radius_m, s.fwd_m, s.radius_m))
        segs.append((s.fwd_m, s.radius_m, s.base_m, s.radius_m))
    bottom = stages[0]
    return {
        "nose": nose,
        "front_m": front,
        "blunt_radius_m": blunt,
        "segments": tuple(segs),
        "base_m": bottom.base_m,
        "base_radius_m": bottom.radius_m,
        "exit_area_m2": bottom.motor.exit_area_m2,
        "fins": tuple((s.fins, s.base_m, s.radius_m) for s in stages if s.fins is not None),
    }


def load_stack(path: str | Path) -> Stack:
    """Stack from a TOML file holding only the vehicle sections (stage, fairing, payload)."""
    sec = load_toml(path, VehicleSections)
    return build_stack(sec, Path(path).parent)


def table1_sections(payload_kg: float = 10.0, **fairing) -> VehicleSections:
    """Default vehicle sections for the paper's Table-1 launcher (diameters from the motors)."""
    f = {
        "shape": "ogive",
        "nose_length_m": 1.2,
        "cylinder_length_m": 0.3,
        "jettison_during_stage": 2,
        **fairing,
    }
    stages = [
        {
            "name": "stage1",
            "motor_file": "table1",
            "fins": {
                "count": 4,
                "root_chord_m": 0.9,
                "tip_chord_m": 0.45,
                "span_m": 0.5,
                "sweep_m": 0.45,
                "thickness_m": 0.012,
            },
        },
        {"name": "stage2", "motor_file": "table1"},
        {"name": "stage3", "motor_file": "table1"},
    ]
    return VehicleSections.model_validate(
        {"stage": stages, "fairing": f, "payload": {"mass_kg": payload_kg}}
    )


def table1_stack(payload_kg: float = 10.0, **fairing) -> Stack:
    """The paper's Table-1 launcher: motors designed to Table 1, default structures."""
    motors = table1_motors()
    stack = build_stack(table1_sections(payload_kg, **fairing), motors=list(motors))
    from hylaunch.propulsion.paper import PAPER_TABLE1

    for m, s in zip(motors, stack.stages, strict=True):
        t = PAPER_TABLE1[m.name]
        stack.info["ideal"][s.name] = t["thrust_N"] * t["burn_time_s"] / (t["isp_s"] * G0)
    return stack


__all__ = [
    "Configuration",
    "MotorTable",
    "Stack",
    "StageLayout",
    "build_stack",
    "load_motor_table",
    "load_stack",
    "motor_geometry",
    "motor_table_from_curve",
    "motor_table_from_performance",
    "table1_motors",
    "table1_sections",
    "table1_stack",
]
