"""Regenerate the solid-motor files in this directory: ``python components/motors/generate.py``.

Every number below is from the thesis (Tables 4.5, 4.6, 4.19, 4.20) or from the public sources
each motor's ``source`` line names (shape data); the construction is
lvmdo.propulsion.motors.construct_solid_curve (see its module docstring; the tail-off ends at
the thesis phase end).
"""
from pathlib import Path

from lvmdo.constants import G0
from lvmdo.propulsion.motors import T_MAX_FRAC, T_RISE, T_TAIL_FRAC, TAIL_RESIDUAL, construct_solid_curve
from lvmdo.propulsion.thrust_table import ThrustTable

HERE = Path(__file__).resolve().parent

# name, vehicle/stage, thesis (m_p, Isp, t_b, exit dia, stage dia, structural, trim, table refs),
# public shape (start, max, avg in N, or None), motor inert (public), notes
SOLIDS = [
    dict(name="P80FW", vehicle="Vega stage 1", m_p=87710.0, isp=280.0, t_b=109.9, d_e=1.98,
         d=3.0, m_s=8533.0, trim=106.7, thesis="Tables 4.5 and 4.6",
         start=2296e3, fmax=2980e3, avg=2100e3, inert=7408.0,
         public="German Wikipedia 'P80 (Triebwerk)' (Avio / ESA VV01 press kit): start 2,296 kN, "
                "max vac 2,980 kN, avg 2,100 kN; motor inert 7,408 kg"),
    dict(name="Zefiro23", vehicle="Vega stage 2", m_p=23814.0, isp=287.5, t_b=77.1, d_e=1.47,
         d=1.9, m_s=2486.0, trim=76.0, thesis="Tables 4.5 and 4.6",
         start=None, fmax=1196e3, avg=1122e3, inert=1935.0,
         public="German Wikipedia 'Zefiro (Triebwerk)' (Avio): avg 1,122 kN, max 1,196 kN "
                "(no start thrust published); motor inert 1,935 kg"),
    dict(name="Zefiro9", vehicle="Vega stage 3", m_p=10567.0, isp=295.9, t_b=119.6, d_e=1.23,
         d=1.9, m_s=1433.0, trim=116.8, thesis="Tables 4.5 and 4.6",
         start=None, fmax=None, avg=314e3, inert=906.0,
         public="German Wikipedia 'Zefiro (Triebwerk)': avg 314 kN only (the '225 kN max' of one "
                "source is inconsistent and not used); motor inert 906 kg"),
    dict(name="Castor120", vehicle="Taurus 2210 stage 1 (stage 0)", m_p=49005.2, isp=278.98,
         t_b=84.6, d_e=1.52, d=2.36, m_s=4922.7, trim=79.5, thesis="Tables 4.19 and 4.20",
         start=None, fmax=1900e3, avg=None, inert=None,
         public="French Wikipedia 'Castor (rocket stage)': max ~1,900 kN (absolute value used); "
                "no start/avg thrust and no motor inert mass published"),
    dict(name="Orion50SG", vehicle="Taurus 2210 stage 2", m_p=12156.7, isp=286.44, t_b=77.9,
         d_e=1.21, d=1.27, m_s=2029.7, trim=75.0, thesis="Tables 4.19 and 4.20",
         start=None, fmax=None, avg=470e3, inert=13400.0 - 12200.0,
         public="Orion 50S used as PROXY for the 50SG (no 50SG data found): French Wikipedia "
                "'Orion (etage)' (ATK catalog): avg 470 kN, 75.3 s; inert = gross 13.4 t - "
                "propellant 12.2 t = 1,200 kg (of the 50S)"),
    dict(name="Orion50", vehicle="Taurus 2210 stage 3", m_p=3025.0, isp=292.25, t_b=75.8,
         d_e=0.86, d=1.27, m_s=470.8, trim=75.6, thesis="Tables 4.19 and 4.20",
         start=None, fmax=None, avg=115e3, inert=3369.0 - 3025.0,
         public="French Wikipedia 'Orion (etage)' (ATK catalog): avg 115 kN, 75.6 s; inert = "
                "gross 3,369 - propellant 3,025 = 344 kg"),
    dict(name="Orion38", vehicle="Taurus 2210 stage 4", m_p=770.7, isp=288.99, t_b=68.6,
         d_e=0.53, d=1.665, m_s=356.5, trim=67.7, thesis="Tables 4.19 and 4.20",
         start=None, fmax=None, avg=32.2e3, inert=892.0 - 771.0,
         public="French Wikipedia 'Orion (etage)' (ATK catalog): avg 32.2 kN, 67.7 s; inert = "
                "gross 892 - propellant 771 = 121 kg"),
]


def _fmt(xs):
    return "[" + ", ".join(f"{x:.6f}" for x in xs) + "]"


def write_solid(m):
    avg_thesis = m["isp"] * G0 * m["m_p"] / m["t_b"]
    if m["avg"] is not None:  # published ratios, scaled to the thesis average
        f_start = None if m["start"] is None else m["start"] / m["avg"] * avg_thesis
        f_max = None if m["fmax"] is None else m["fmax"] / m["avg"] * avg_thesis
        how = "published start/avg and max/avg ratios times the thesis average I/t_b"
    else:
        f_start, f_max = m["start"], m["fmax"]
        how = "published absolute values"
    t, f = construct_solid_curve(m["m_p"], m["isp"], m["t_b"], m["trim"], f_start, f_max)
    tab = ThrustTable(t, f)
    f_trim = float(tab(m["trim"]))
    burned = tab.total_impulse(m["trim"]) / (m["isp"] * G0)
    knots = [
        f"# {m['name']} -- {m['vehicle']}: vacuum thrust vs time since ignition.",
        "# CONSTRUCTED curve (the thesis gives the curve only as a figure, Figs 4.18 / 4.77). Built by",
        "# lvmdo.propulsion.motors.construct_solid_curve (components/motors/generate.py): the tail-off",
        "# ends at the thesis phase end trim_time, not at the burn time t_b:",
        f"#   knots t = [0, {T_RISE} s, ({T_MAX_FRAC} t_b if a max is published), trim - {1 - T_TAIL_FRAC:.2f} t_b, trim, t_b],",
        f"#   values [0, F_start, (F_max), L, {TAIL_RESIDUAL} L, 0]; the curve is the PCHIP (monotone C1",
        "#   cubic) through the knots; F_start / F_max from " + how + ";",
        "#   F_start = L when no start thrust is published; the tail-off level L is solved so that",
        "#   the exact integral of the curve equals I = Isp g0 m_p (thesis Isp and propellant).",
        "# Why: thesis Sec 4.3.2 trims only the 'very low thrust values' after the phase end, which",
        "#   'do not contribute to the ascent performance at all'; a tail-off ending at t_b left e.g.",
        "#   1027.9 kg of the Castor 120 unburnt at 1023 kN (lvmdo.propulsion.motors docstring).",
        f"#   {TAIL_RESIDUAL} L at the trim time is an ASSUMPTION (motors.TAIL_RESIDUAL).",
    ]
    lines = knots + [
        f"# Thesis average I/t_b = {avg_thesis/1e3:.1f} kN"
        + ("" if m["avg"] is None else f" (published average {m['avg']/1e3:.1f} kN, used for shape only)") + ".",
        f"# Tail-off trimming: the thesis phase ends at trim_time = {m['trim']} s ({m['thesis']});",
        f"#   T_vac(trim_time) = {f_trim/1e3:.1f} kN; propellant burnt by then {burned:.1f} kg,",
        f"#   {m['m_p'] - burned:.1f} kg left in the jettisoned stage.",
        f'name = "{m["name"]}"',
        'type = "solid"',
        f'vehicle = "{m["vehicle"]}"',
        f'source = "Thesis {m["thesis"]} (m_p, Isp, t_b, diameters, structural mass, trim); shape: {m["public"]}"',
        f"propellant_mass = {m['m_p']}  # kg, thesis",
        f"isp_vac = {m['isp']}  # s, thesis",
        f"burn_time = {m['t_b']}  # s, thesis",
        f"trim_time = {m['trim']}  # s, thesis phase duration (tail-off trimmed)",
        f"nozzle_exit_diameter = {m['d_e']}  # m, thesis (exit area pi d^2/4)",
        f"stage_diameter = {m['d']}  # m, thesis",
        f"stage_structural_mass = {m['m_s']}  # kg, thesis (stage, incl. interstage etc.)",
    ]
    if m["inert"] is not None:
        lines.append(f"motor_inert_mass = {m['inert']}  # kg, public data (motor only)")
    else:
        lines.append("# motor_inert_mass: not published (see source)")
    lines += ["", "[thrust]", f"t = {_fmt(t)}  # s since ignition",
              f"thrust_vac = {_fmt(f)}  # N", ""]
    (HERE / f"{m['name']}.toml").write_text("\n".join(lines))


AVUM = """# AVUM -- Vega upper stage (liquid, restartable up to 5 times): constant vacuum thrust.
# Thesis Table 4.5: T_vac 2.45 kN, m_dot 0.794 kg/s (= T_vac / (Isp g0) to 0.01 %), Isp 314.6 s,
# 577 kg propellant, 667 s max continuous burn, exit diameter 0.3 m, structural mass 688 kg.
name = "AVUM"
type = "liquid"
vehicle = "Vega stage 4"
source = "Thesis Table 4.5 (Vega user's manual 2014 / Castellini 2012)"
propellant_mass = 577.0  # kg
isp_vac = 314.6  # s
thrust_vac_constant = 2450.0  # N
mass_flow = 0.794  # kg/s, as printed in the thesis
burn_time = 667.0  # s, maximum continuous burn
nozzle_exit_diameter = 0.3  # m
stage_diameter = 1.9  # m
stage_structural_mass = 688.0  # kg
"""

if __name__ == "__main__":
    for m in SOLIDS:
        write_solid(m)
    (HERE / "AVUM.toml").write_text(AVUM)
