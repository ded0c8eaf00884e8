"""Generators of the numbers quoted on the flight-software pages (docs/gnc_loop.md,
docs/control.md, docs/guidance.md): each returns {snippet file name: Markdown}, written to
``docs/gen/`` by tools/docs_numbers.py, with what produced it underneath.

The fast ones evaluate the linear models and the hardware models (the autopilot design
report, margins, jet and vane loads, RCS tank); the slow ones fly the shipped launcher
files, once each per run, and the variants a page compares them with (one option changed
per flight, named in the table)."""

from __future__ import annotations

import copy
import functools
import inspect
import math
from collections.abc import Callable
from dataclasses import replace

from docs_common import EX, ROOT, fly, g, table
from docs_peg import PEG_FAST, PEG_SLOW, _ideal_loop_tuning

DEG = math.pi / 180.0
AXIS = {"x": "roll", "y": "pitch", "z": "yaw"}

# ----------------------------------------------------------------------------- fast


def _note(generator: str, what: str) -> str:
    return f"<small>Produced by tools/docs_numbers.py ({generator}): {what}.</small>\n"


def gnc_defaults() -> dict[str, str]:
    """The flight software's rates, delays and shaping limits as the code defaults them
    (``GncParams``), the table of docs/gnc_loop.md."""
    from hylaunch.gnc.burn_estimate import BurnEstimator
    from hylaunch.gnc.flight_software import GncParams
    from hylaunch.vehicle.actuators import RCS_PRESETS, JetVaneParams, RcsParams
    from hylaunch.vehicle.actuators import ThrottleParams as act_throttle

    p, v, r = GncParams(), JetVaneParams(), RcsParams()
    est = inspect.signature(BurnEstimator).parameters
    rows = [
        ["navigation (`TrueStateNavigation`)", "autopilot rate", "0", "the plant state",
         "`nav` (the INS/EKF of the navigation page has the same interface)"],
        ["guidance", f"{g(p.guidance_rate_hz)} Hz (PEG re-solved every {g(p.peg_period_s)} s)",
         f"{g(p.guidance_delay_s * 1e3)} ms", "`nav`, air data",
         "a steering: direction, starboard reference and rate (a PEG solution is a function "
         "of time)"],
        ["autopilot", f"{g(p.autopilot_rate_hz)} Hz ({g(p.coast_autopilot_rate_hz)} Hz in the "
         "vacuum coasts)", f"{g(p.computation_delay_s * 1e3)} ms", "`nav`, steering, air data",
         "`act`: the held actuator command; `mass_flow_kg_s`"],
    ]  # fmt: skip
    loop = table(["component", "rate", "delay", "reads", "publishes"], rows)
    shaping = [
        ["command rate limit (`command_rate_limit_rad_s`)", g(p.command_rate_limit_rad_s / DEG),
         "deg/s"],
        ["hold on the body's axis after an ignition (`ignition_hold_s`)", g(p.ignition_hold_s),
         "s"],
        ["angular acceleration of the reference after it (`ignition_accel_limit_rad_s2`)",
         g(p.ignition_accel_limit_rad_s2 / DEG), "deg/s^2"],
        ["roll reference turned over (`ignition_ramp_s`)", g(p.ignition_ramp_s), "s"],
        ["RCS hold without a jet, bandwidth (`coast_natural_frequency_rad_s`)",
         g(p.coast_natural_frequency_rad_s), "rad/s"],
        ["coast attitude dead band (`coast_deadband_rad`; three times in roll)",
         g(p.coast_deadband_rad / DEG), "deg"],
        ["coast rate band (`coast_rate_band_rad_s`)", g(p.coast_rate_band_rad_s / DEG), "deg/s"],
        ["vanes steer above this fraction of the stage's peak vacuum thrust "
         "(`vane_min_thrust_fraction`; below it the RCS holds)",
         g(p.vane_min_thrust_fraction), "-"],
        ["motor measurement window (`BurnEstimator` `window_s`)", g(est["window_s"].default),
         "s"],
        ["thrust measured from the acceleration below (`BurnEstimator` `q_vacuum_Pa`)",
         g(est["q_vacuum_Pa"].default), "Pa"],
        ["load-relief limit of the commanded q alpha (`q_alpha_limit_Pa_rad`)",
         g(p.q_alpha_limit_Pa_rad / DEG / 1e3), "kPa deg"],
    ]  # fmt: skip
    note = _note("gnc_defaults", "the defaults of `gnc.flight_software.GncParams` and "
                 "`gnc.burn_estimate.BurnEstimator`;"
                 " a launcher file's `[gnc]` section overrides some of them")  # fmt: skip
    t = act_throttle()
    hw = [
        ["vane chord x span x thickness", f"{v.chord_m * 1e3:g} x {v.span_m * 1e3:g} x "
         f"{v.thickness_m * 1e3:g} mm (t/c {g(v.thickness_m / v.chord_m, 2)})"],
        ["vane leading-edge radius", f"{v.leading_edge_radius_m * 1e3:g} mm"],
        ["vane effectiveness eta (assumed)", g(v.effectiveness)],
        ["vane material density", f"{g(v.density_kg_m3)} kg/m^3"],
        ["servo", f"second order, {g(v.servo_natural_frequency_rad_s / 2 / math.pi)} Hz, "
         f"damping {g(v.servo_damping)}, rate limit {g(v.max_rate_rad_s / DEG)} deg/s, stop "
         f"{g(v.max_deflection_rad / DEG)} deg"],
        ["servo, mount ring", f"{g(v.servo_mass_kg)} kg each, {g(v.mount_mass_kg)} kg"],
        ["RCS thruster", f"{g(r.thrust_N)} N, {g(r.thruster_mass_kg)} kg with its valve"],
        ["RCS roll arm, pitch/yaw arm", f"{g(r.roll_arm_m)} m, {g(r.pitch_arm_m)} m"],
        ["RCS PWM frame, valve clock", f"{g(r.control_period_s * 1e3)} ms, "
         f"{g(r.valve_resolution_s * 1e3)} ms"],
        *([f"RCS preset `{k}`", f"Isp {g(q.isp_s)} s, minimum on-time "
           f"{g(q.min_on_time_s * 1e3)} ms ({q.source})"] for k, q in RCS_PRESETS.items()),
        ["throttle range, time constant, slew", f"{g(t.min_fraction)}-{g(t.max_fraction)}, "
         f"{g(t.time_constant_s)} s, {g(t.slew_per_s)} /s"],
    ]  # fmt: skip
    hw_note = _note("gnc_defaults", "the defaults of `vehicle.actuators.JetVaneParams`, "
                    "`RcsParams`, `RCS_PRESETS` and `ThrottleParams`")  # fmt: skip
    return {
        "control_defaults.md": table(["hardware default", "value"], hw) + "\n" + hw_note,
        "gnc_loop_components.md": loop + "\n" + note,
        "gnc_defaults.md": table(["parameter", "default", "unit"], shaping) + "\n" + note,
    }


@functools.cache
def _stack():
    """The Table-1 stack (``table1_stack()``), built once per run."""
    from hylaunch.vehicle.stack import table1_stack

    return table1_stack()


@functools.cache
def _points(vanes=None):
    """The three Table-1 design points with the vane set ``vanes`` (default vanes: None)."""
    from hylaunch.gnc.linear import table1_flight_points
    from hylaunch.vehicle.actuators import JetVaneParams

    return table1_flight_points(vanes or JetVaneParams(), _stack())


def _cell(x: float, digits: int = 3) -> str:
    return "-" if not math.isfinite(x) else g(x, digits)


def control_design() -> dict[str, str]:
    """The autopilot design report at the three Table-1 flight points, the roll loop, the
    gain schedule over the stage-2 dynamic pressure, a saturating step and the inertias
    (docs/control.md)."""
    from hylaunch.gnc import autopilot as ap
    from hylaunch.gnc import linear as lin
    from hylaunch.vehicle.actuators import JetVaneParams

    vanes, design = JetVaneParams(), ap.AutopilotDesign()
    pts = _points(vanes)
    rep = ap.design_report(pts, design, vanes)
    cond = [[c[1], g(c[2], 4), g(c[3], 4), g(c[4] / 1e3, 3), g(c[5], 3), g(c[7] / 1e3, 3)]
            for c in lin.TABLE1_CONDITIONS]  # fmt: skip
    cond_t = table(["point", "motor time [s]", "mass [kg]", "q [kPa]", "Mach", "altitude [km]"],
                   cond)  # fmt: skip

    def gm(r):
        down = r["gain_reduction_margin_db"]
        return f"{_cell(r['gain_margin_db'])} / {_cell(down)}"

    rows = [
        ["static margin [cal]", *(f"{r['static_margin_cal']:+.2f}" for r in rep)],
        ["time to double [s]", *(("-" if not math.isfinite(r["time_to_double_s"]) else
                                  f"{g(r['time_to_double_s'], 3)} (p = "
                                  f"{g(r['unstable_root_rad_s'], 3)} rad/s)") for r in rep)],
        ["wn placed [rad/s]", *(g(r["wn_rad_s"], 3) for r in rep)],
        ["Kp / Kd / Ki [kN m/rad, kN m s/rad, kN m/(rad s)]",
         *(f"{r['kp_N_m_rad'] / 1e3:.0f} / {r['kd_N_m_s_rad'] / 1e3:.0f} / "
           f"{r['ki_N_m_rad_s'] / 1e3:.0f}" for r in rep)],
        ["gain margin up / down [dB]", *(gm(r) for r in rep)],
        ["phase margin [deg] at crossover [rad/s]",
         *(f"{g(r['phase_margin_deg'], 3)} at {g(r['crossover_rad_s'], 3)}" for r in rep)],
        ["delay margin [ms]", *(f"{r['delay_margin_ms']:.0f}" for r in rep)],
        ["0.5 deg step: overshoot, 2 % settling",
         *(f"{g(r['overshoot_pct'], 2)} %, {g(r['settling_s'], 2)} s" for r in rep)],
        ["vane deflection in that step [deg]", *(g(r["max_deflection_deg"], 2) for r in rep)],
        ["vane pair moment at the stop [kN m]", *(g(r["vane_pair_moment_N_m"] / 1e3, 2)
                                                 for r in rep)],
        ["angle of attack the vanes can hold [deg]", *(_cell(r["trim_alpha_deg"], 2)
                                                      for r in rep)],
    ]  # fmt: skip
    ok = all(r["gain_margin_db"] > 6.0 and r["gain_reduction_margin_db"] > 6.0
             and r["phase_margin_deg"] > 30.0 for r in rep)  # fmt: skip
    up = rep[-1]
    text = (
        f"{'All three meet' if ok else 'Not all three meet'} the requirement. At the upper "
        f"stage the crossover ({g(up['crossover_rad_s'], 3)} rad/s) is "
        f"{g(up['crossover_rad_s'] / up['unstable_root_rad_s'], 2)} times the unstable root, "
        f"the placed bandwidth {g(up['wn_rad_s'] / up['unstable_root_rad_s'], 2)} times.\n"
    )
    out = {"control_points.md": cond_t + _note("control_design", "`gnc.linear.TABLE1_CONDITIONS`"),
           "control_design.md": table(["", *pts], rows) + "\n" + text + "\n"
           + _note("control_design", "`gnc.autopilot.design_report(gnc.linear."
                   "table1_flight_points(JetVaneParams()))`, the function "
                   "`print_design_report()` prints")}  # fmt: skip

    # saturating step at the upper stage
    fp_up = pts["upper stage"]
    g_up = ap.design_gains(fp_up, design, vanes.servo_natural_frequency_rad_s)
    big = ap.simulate_step(fp_up, g_up, design, vanes, step_rad=5.0 * DEG, duration_s=8.0)
    at_stop = abs(big.max_delta_rad - vanes.max_deflection_rad) < 1e-9
    stop = "drives the vanes to their stop" if at_stop else "stays off the vanes' stop"
    out["control_big_step.md"] = (
        f"A 5 deg step at the upper stage {stop} and settles in {g(big.settling_s, 2)} s "
        f"({g(100 * big.overshoot, 2)} % overshoot).\n"
    )

    # roll loop
    w = lin.frequency_grid()
    roll = []
    for name, fp in pts.items():
        gg = ap.design_gains(fp, design, vanes.servo_natural_frequency_rad_s)
        loop = ap.loop_model(gg, design, vanes.servo_natural_frequency_rad_s, vanes.servo_damping)
        m = lin.margins(lin.roll_open_loop(fp, gg.kp_roll, gg.kd_roll, loop, 0.0, w), w)
        roll.append([name, g(m.gain_margin_db, 3), g(m.phase_margin_deg, 3),
                     g(m.crossover_rad_s, 3)])  # fmt: skip
    out["control_roll.md"] = table(
        ["point", "gain margin [dB]", "phase margin [deg]", "crossover [rad/s]"], roll
    ) + _note("control_design", "`gnc.linear.margins(gnc.linear.roll_open_loop(...))`, no "
              "aerodynamic roll damping")  # fmt: skip

    # schedule over the stage-2 dynamic pressure: rescheduled and frozen gains
    g0 = ap.design_gains(fp_up, design, vanes.servo_natural_frequency_rad_s)
    loop0 = ap.loop_model(g0, design, vanes.servo_natural_frequency_rad_s, vanes.servo_damping)
    sched = []
    for f in (0.2, 0.5, 0.8, 1.0, 1.2, 1.5):
        fp = replace(fp_up, qbar_Pa=f * fp_up.qbar_Pa)
        gg = ap.design_gains(fp, design, vanes.servo_natural_frequency_rad_s)
        loop = ap.loop_model(gg, design, vanes.servo_natural_frequency_rad_s, vanes.servo_damping)
        ms, mf = lin.loop_margins(fp, loop), lin.loop_margins(fp, loop0)
        sched.append([g(f, 2), g(fp.qbar_Pa / 1e3, 3),
                      f"{_cell(ms.gain_margin_db)} / {_cell(ms.gain_reduction_margin_db)} / "
                      f"{g(ms.phase_margin_deg, 3)}",
                      f"{_cell(mf.gain_margin_db)} / {_cell(mf.gain_reduction_margin_db)} / "
                      f"{g(mf.phase_margin_deg, 3)}"])  # fmt: skip
    head = ["q / design q", "q [kPa]", "scheduled: GM up / down [dB] / PM [deg]",
            "frozen at the design point: GM up / down [dB] / PM [deg]"]  # fmt: skip
    out["control_schedule.md"] = table(head, sched) + _note(
        "control_design", "the upper-stage point with its dynamic pressure scaled, aero slopes "
        "and cg frozen; `gnc.linear.loop_margins`")  # fmt: skip

    # pitch inertia of each powered configuration at its ignition
    inert = []
    for c in _stack().configurations:
        if c.stage is None or c.burn_time_s <= 0.0:
            continue
        mp = c.mass_properties(0.0, c.initial_mass_kg)
        inert.append(f"{c.name} {g(mp.inertia_B[1][1], 2)} kg m^2")
    out["control_inertia.md"] = (
        "Pitch inertia at each powered configuration's ignition: " + "; ".join(inert) + ".\n"
    )
    return out


def _stage_jets():
    """(stage name, configuration, vacuum jet exit state a third into the burn, exit radius,
    vacuum thrust) of each stage of the Table-1 stack, with the exit gamma and area ratio
    of the shipped file's ``[[gnc.stage]]`` sections."""
    from hylaunch.cases.launcher import GncFileConfig
    from hylaunch.io.config import read_toml
    from hylaunch.vehicle import actuators as act

    gnc = GncFileConfig(**read_toml(ROOT / EX / "seed_launcher.toml")["gnc"])
    out, seen = [], set()
    for c in _stack().configurations:
        if c.stage is None or c.stage in seen or c.burn_time_s <= 0.0:
            continue
        seen.add(c.stage)
        s = gnc.stage[c.stage - 1]
        t = c.burn_time_s / 3.0
        f_vac, mdot = c.thrust_mdot(t, 0.0)
        jet = act.exit_state(f_vac, mdot, c.exit_area_m2, s.jet_gamma,
                             act.exit_mach(s.area_ratio, s.jet_gamma))  # fmt: skip
        out.append((f"stage {c.stage}", c, jet, math.sqrt(c.exit_area_m2 / math.pi), f_vac))
    return out


def control_vanes() -> dict[str, str]:
    """The jet at the exit of each stage, the default vanes' thrust loss in it, the vane set's
    mass, the linear theory against the shock-expansion plate, larger stage-2 vanes, and the
    RCS tank sizing (docs/control.md)."""
    from hylaunch.units import G0
    from hylaunch.vehicle import actuators as act

    v = act.JetVaneParams()
    jets = _stage_jets()
    rows = []
    for name, _, jet, _, f_vac in jets:
        _, d0 = act.vane_force(v, jet, 0.0)
        _, d10 = act.vane_force(v, jet, 10.0 * DEG)
        rows.append([name, g(f_vac / 1e3, 3), g(jet.mach, 3), g(jet.velocity_m_s, 4),
                     g(jet.pressure_Pa / 1e3, 3), g(jet.dynamic_pressure_Pa / 1e3, 3),
                     f"{100 * 4 * d0 / f_vac:.2f} %",
                     f"{100 * (2 * d0 + 2 * d10) / f_vac:.2f} %"])  # fmt: skip
    head = ["jet, a third into the burn", "F_vac [kN]", "M_e", "v_e [m/s]", "p_e [kPa]",
            "q_e [kPa]", "thrust loss, default vanes at 0 deg", "one pair at 10 deg"]  # fmt: skip
    out = {
        "control_jets.md": table(head, rows)
        + _note(
            "control_vanes",
            "`vehicle.actuators.exit_state` and `vane_force` in the Table-1 "
            "stack's motors, exit gamma and area ratio from examples/seed_launcher.toml",
        )
    }

    # linear theory vs the exact shock-expansion flat plate, in the stage-2 jet
    jet2 = jets[1][2] if len(jets) > 1 else jets[0][2]
    se = []
    for deg in (5.0, 10.0, 20.0):
        cl, _ = act.flat_plate_shock_expansion(jet2.mach, deg * DEG, jet2.gamma)
        se.append(f"{100 * (1 - 4 * deg * DEG / jet2.beta / cl):.1f} % at {deg:g} deg")
    out["control_shock_expansion.md"] = (
        f"At the stage-2 jet's Mach number ({g(jet2.mach, 2)}) the linear theory is low by "
        + ", ".join(se)
        + " (`vehicle.actuators.flat_plate_shock_expansion`).\n"
    )

    # the default set and larger stage-2 vanes at the upper-stage point
    big = act.JetVaneParams(chord_m=0.12, span_m=0.088, thickness_m=0.012)
    hold_now = _points(v)["upper stage"]
    hold_big = _points(big)["upper stage"]

    def trim(fp, p):
        return fp.vane_moment_per_rad * p.max_deflection_rad / abs(fp.m_alpha) / DEG

    _, d_now = act.vane_force(v, jet2, 0.0)
    _, d_big = act.vane_force(big, jet2, 0.0)
    f2 = jets[1][4] if len(jets) > 1 else jets[0][4]
    out["control_vane_sizes.md"] = table(
        ["stage-2 vanes", "mass of the set [kg]", "thrust loss at 0 deg",
         "angle of attack held at the stop, upper-stage point [deg]"],
        [[f"default, {v.chord_m * 1e3:.0f} x {v.span_m * 1e3:.0f} mm", g(v.mass_kg, 3),
          f"{100 * 4 * d_now / f2:.2f} %", g(trim(hold_now, v), 3)],
         [f"{big.chord_m * 1e3:.0f} x {big.span_m * 1e3:.0f} mm (t/c 0.1)", g(big.mass_kg, 3),
          f"{100 * 4 * d_big / f2:.2f} %", g(trim(hold_big, big), 3)]],
    ) + _note("control_vanes", "`JetVaneParams.mass_kg`, `vane_force` in the stage-2 jet and "
              "the vane moment of `table1_flight_points(vanes)`")  # fmt: skip

    # RCS tank for a 5 kg load
    rows = []
    n2, n2h4 = act.RcsParams(), act.RcsParams(propellant=act.HYDRAZINE)
    for p in (n2, n2h4):
        t = act.rcs_tank(p, 5.0)
        rows.append([p.propellant.name, g(t.propellant_kg, 3), g(t.pressurant_kg, 2),
                     g(t.tank_mass_kg, 2), g(t.volume_m3 * 1e3, 3), g(t.pressure_Pa / 1e6, 3),
                     g(t.loaded_mass_kg, 3)])  # fmt: skip
    impulse = 5.0 * n2.propellant.isp_s * G0
    head = ["propellant", "load with 10 % [kg]", "pressurant / residual gas [kg]", "shell [kg]",
            "volume [l]", "storage [MPa]", "loaded [kg]"]  # fmt: skip
    out["control_rcs_tank.md"] = (
        table(head, rows) + "\n"
        f"The impulse of 5 kg of nitrogen at {g(n2.propellant.isp_s)} s "
        f"({g(impulse / 1e3, 2)} kN s) needs {g(act.rcs_propellant_for_impulse(n2h4, impulse), 2)}"
        f" kg of hydrazine at {g(n2h4.propellant.isp_s)} s.\n\n"
        + _note("control_vanes", "`vehicle.actuators.rcs_tank(RcsParams(), 5.0)` and with "
                "`RcsParams(propellant=HYDRAZINE)`")
    )  # fmt: skip
    return out


def vane_reference() -> dict[str, str]:
    """The vane model against the exact shock-expansion flat plate in the three Table-1 jets
    over the deflection range, and the plate against Anderson's worked example
    (docs/control.md; tests/test_vane_reference.py)."""
    from hylaunch.vehicle import actuators as act

    degs = (5.0, 10.0, 15.0, 20.0)
    ideal = act.JetVaneParams(effectiveness=1.0, span_m=100.0)  # the model's 2-D core
    vane = act.JetVaneParams()
    rows = []
    for name, _, jet, _, _ in _stage_jets():
        _, cd0 = act.vane_coefficients(ideal, jet, 0.0)
        lift, drag, frac = [], [], []
        for deg in degs:
            cl_x, cd_x = act.flat_plate_shock_expansion(jet.mach, deg * DEG, jet.gamma)
            cl, cd = act.vane_coefficients(ideal, jet, deg * DEG)
            lift.append(f"{100 * (cl / cl_x - 1):+.1f} %")
            drag.append(f"{100 * ((cd - cd0) / cd_x - 1):+.1f} %")
            frac.append(g(act.vane_coefficients(vane, jet, deg * DEG)[0] / cl_x, 3))
        rows.append([name, g(jet.mach, 3), g(jet.gamma, 4), " / ".join(lift),
                     " / ".join(drag), " / ".join(frac)])  # fmt: skip
    head = ["jet", "M_e", "gamma", "linear lift vs exact, 5 / 10 / 15 / 20 deg",
            "lift-dependent drag vs exact", "default vane's lift / exact plate"]  # fmt: skip
    cl_a, cd_a = act.flat_plate_shock_expansion(2.6, 5.0 * DEG, 1.4)
    text = (
        table(head, rows)
        + "\nThe exact plate itself at Mach 2.6, 5 deg, gamma 1.4: "
        + f"c_l = {cl_a:.4f}, c_d = {cd_a:.5f} (Anderson's table-read worked example: "
        + "0.148, 0.0129).\n"
    )
    return {"control_vane_reference.md": text + _note(
        "vane_reference", "`vehicle.actuators.vane_coefficients` (effectiveness 1, aspect "
        "ratio 1250; and the default vanes) against `flat_plate_shock_expansion` in the "
        "jets of the control_jets table")}  # fmt: skip


GNC_FAST: dict[str, Callable[[], dict[str, str]]] = {
    "gnc_defaults": gnc_defaults,
    "control_design": control_design,
    "control_vanes": control_vanes,
    "vane_reference": vane_reference,
    **PEG_FAST,
}


# ----------------------------------------------------------------------------- slow

SEED = f"{EX}/seed_launcher.toml"
SEED_400 = f"{EX}/seed_launcher_400km.toml"


@functools.cache
def _variant(file: str, option: str) -> dict:
    """The summary of ``file`` flown by ``fly_launcher`` with one option changed (a key of
    :data:`VARIANTS`), once per run."""
    from hylaunch.cases.launcher import fly_launcher, validate_launcher
    from hylaunch.io.config import read_toml

    path = ROOT / file
    data = read_toml(path)
    edit_data, edit_gnc = VARIANTS[option]
    if edit_data is not None:
        data = copy.deepcopy(data)
        edit_data(data)
    case = validate_launcher(data, path)
    if edit_gnc is not None:
        case = replace(case, plan=replace(case.plan, gnc=edit_gnc(case.plan.gnc)))
    import numpy as np

    flown = fly_launcher(case)
    events = [{"name": e.name, "time_s": float(e.time_s)} for e in flown.result.traj.events]
    moment = np.linalg.norm(np.asarray(flown.samples.control_moment_B), axis=1)
    k = int(np.nanargmax(moment))
    return {"events": events, "max_control_moment_time_s": float(flown.t_samples[k]),
            **flown.summary}  # fmt: skip


def _set(section: str, key: str, value):
    def edit(data):
        data.setdefault(section, {})[key] = value

    return edit


def _no_stage2_fins(data):
    data["stage"][1].pop("fins", None)


def _headwind(data):
    """A 15 m/s wind blowing from 90 deg (east; against the eastward launch), as the
    robustness benchmark sets it (the air moving towards 270 deg)."""
    data.setdefault("environment", {})["wind"] = {"north_m_s": 0.0, "east_m_s": -15.0}


def _headwind_open_loop(data):
    _headwind(data)
    data["gnc"]["path_time_constant_s"] = 0.0


#: option shown in the tables -> (edit of the file's data, edit of the built GncParams)
VARIANTS: dict[str, tuple] = {
    '`[gnc] control = "ideal"`, the rest as shipped': (_set("gnc", "control", "ideal"), None),
    '`[gnc] control = "ideal"` with the ideal-loop tuning (kick 0.4132 deg, '
    "`ignition_delay_s = 5`, no stage-2 fins)": (_ideal_loop_tuning, None),
    "`GncParams.ignition_ramp_s = 0` (no shaping after an ignition)":
        (None, lambda p: replace(p, ignition_ramp_s=0.0)),
    "`[mission] ignition_delay_s = 5` (no hot staging)":
        (_set("mission", "ignition_delay_s", 5.0), None),
    "no `[stage.fins]` on stage 2": (_no_stage2_fins, None),
    "`[gnc] q_alpha_limit_kPa_deg = 150` (relief at the checked limit)":
        (_set("gnc", "q_alpha_limit_kPa_deg", 150.0), None),
    "`[guidance] kick_deg = 0.4132` (the ideal-loop file's kick)":
        (_set("guidance", "kick_deg", 0.4132), None),
    "`[gnc] path_time_constant_s = 0` (stage 1 on its open-loop program)":
        (_set("gnc", "path_time_constant_s", 0.0), None),
    "a 15 m/s wind from 90 deg (`[environment.wind] east_m_s = -15`)": (_headwind, None),
    "the same wind, `[gnc] path_time_constant_s = 0`": (_headwind_open_loop, None),
}  # fmt: skip


def _after(s: dict, t_s: float) -> str:
    """The text ", x s after EVENT" for the flight's last event at or before ``t_s`` [s]."""
    before = [e for e in s.get("events", []) if e["time_s"] <= t_s + 1e-9]
    if not before:
        return ""
    return f", {t_s - before[-1]['time_s']:.1f} s after {before[-1]['name'].replace('_', ' ')}"


def _worst(s: dict) -> str:
    """The largest saturation of a flight (``actuator_saturation_worst``): axis, time, the
    event it follows, the moment demanded and available."""
    w = s.get("actuator_saturation_worst")
    if not w:
        return "-"
    after = _after(s, w["time_s"])
    return (
        f"{AXIS[w['axis']]} at {w['time_s']:.1f} s (stage {w['stage']}{after}): "
        f"{abs(w['demanded_N_m']):.0f} N m asked, {abs(w['available_N_m']):.0f} there"
    )


def _flight_row(label: str, s: dict) -> list[str]:
    """Outcome, orbit, q alpha, angle of attack, saturation and worst shortfall of a flight
    (the orbit only for a flight that did not end in an impact)."""
    aborted = s.get("aborted")
    orbit = "-"
    if not aborted and None not in (s.get("perigee_km"), s.get("apogee_km")):
        orbit = f"{s['perigee_km']:.1f} x {s['apogee_km']:.1f} km"
    sat, alpha = s.get("actuator_saturation_s"), s.get("max_alpha_deg_q_above_1kPa")
    return [label, str(aborted or s.get("outcome", "-")), orbit,
            g(s.get("max_q_alpha_kPa_deg"), 4), "-" if alpha is None else g(alpha, 3),
            "-" if sat is None else f"{sat:.2f} s", _worst(s)]  # fmt: skip


HEAD = ["flown", "outcome", "orbit (perigee x apogee)", "q alpha peak [kPa deg]",
        "largest angle of attack, q > 1 kPa [deg]", "saturated", "largest shortfall"]  # fmt: skip


def gnc_loop() -> dict[str, str]:
    """The shipped actuator files flown (their results table), and the Table-1 file with the
    ideal loop and without the ignition shaping (docs/gnc_loop.md): four flights, the
    Table-1 one shared with the launcher snippets."""
    import tomllib

    rows = []
    for file in (SEED, SEED_400):
        s, _ = fly(file)
        with open(ROOT / file, "rb") as fh:
            rcs = tomllib.load(fh).get("gnc", {}).get("rcs", {})
        load = rcs.get("propellant_kg")
        used = s.get("rcs_propellant_kg")
        orbit, inc, left = "-", "-", "-"
        if not s.get("aborted") and s.get("perigee_km") is not None:
            orbit = f"{s['perigee_km']:.2f} x {s['apogee_km']:.2f} km"
            inc = f"{s['inclination_deg']:.4f} deg"
        if s.get("outcome_class") == "orbit" and s.get("margin_dv_m_s") is not None:
            left = f"{s['margin_dv_m_s']:.0f} m/s, {g(s['margin_propellant_kg'], 3)} kg"
        sat = s.get("actuator_saturation_s")
        rows.append([f"`{file.rsplit('/', 1)[1]}`", str(s.get("aborted") or s["outcome"]),
                     orbit, inc, g(s.get("max_q_alpha_kPa_deg"), 4),
                     "-" if used is None else f"{used:.2f} of {g(load, 2)} kg "
                     f"{rcs.get('propellant', '')}",
                     "-" if sat is None else f"{sat:.2f} s", _worst(s), left])  # fmt: skip
    head = ["file", "outcome", "orbit (perigee x apogee above the equatorial radius)",
            "inclination", "q alpha peak [kPa deg]", "RCS + ullage propellant", "saturated",
            "largest shortfall", "delta-v, propellant left"]  # fmt: skip
    out = {"gnc_results.md": table(head, rows) + "<small>Produced by `hylaunch fly FILE --out "
           "out --no-plots --json` for each file.</small>\n"}  # fmt: skip

    s, _ = fly(SEED)
    cmp_rows = [_flight_row("the file as shipped (actuators)", s)]
    for option in list(VARIANTS)[:3]:
        cmp_rows.append(_flight_row(option, _variant(SEED, option)))
    ideal = _variant(SEED, list(VARIANTS)[1])
    t_m = ideal["max_control_moment_time_s"]
    text = (f"In the ideal-loop tuning the ideal torque's largest control moment is "
            f"{ideal['max_control_moment_N_m'] / 1e3:.3g} kN m, at {t_m:.1f} s"
            f"{_after(ideal, t_m)}.\n\n")  # fmt: skip
    out["gnc_ideal_vs_actuators.md"] = table(HEAD, cmp_rows) + "\n" + text + _note(
        "gnc_loop", f"{SEED} flown by `hylaunch.cases.launcher.fly_launcher` as shipped and with "
        "the one option of the row changed")  # fmt: skip
    return out


def gnc_design() -> dict[str, str]:
    """The Table-1 file with each of its actuator-driven design choices undone, one per
    flight (docs/gnc_loop.md): five flights."""
    s, _ = fly(SEED)
    rows = [_flight_row("the file as shipped", s)]
    for option in list(VARIANTS)[3:8]:
        rows.append(_flight_row(option, _variant(SEED, option)))
    return {"gnc_design.md": table(HEAD, rows) + _note(
        "gnc_design", f"{SEED} flown with the actuators by `hylaunch.cases.launcher.fly_launcher`"
        ", as shipped and with the one option of the row changed")}  # fmt: skip


def gnc_wind() -> dict[str, str]:
    """The Table-1 file in a 15 m/s headwind with its stage 1 closed on the trajectory (as
    shipped) and on its open-loop program (docs/gnc_loop.md): two flights."""
    rows = [_flight_row(o, _variant(SEED, o)) for o in list(VARIANTS)[8:]]
    return {"gnc_wind.md": table(HEAD, rows) + _note(
        "gnc_wind", f"{SEED} flown with the actuators by `hylaunch.cases.launcher.fly_launcher` "
        "with the options of the row")}  # fmt: skip


GNC_SLOW: dict[str, Callable[[], dict[str, str]]] = {
    "gnc_loop": gnc_loop,
    "gnc_design": gnc_design,
    "gnc_wind": gnc_wind,
    **PEG_SLOW,
}
