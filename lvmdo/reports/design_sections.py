"""Sections of the design report read from ``summary.json``'s ``design`` table: the limits of each
designed stage with their sources and the ones active at the optimum (thesis Sec 5.2.1,
Eqs 5.3–5.10; :mod:`lvmdo.vehicle.limits`), and the propellant / thrust / burn-time split beside
the published one (``[reference]`` entries ``design.stages.<k>.m_p``, ``.T_avg``, ``.t_b``:
Tables 5.2, 5.3, 5.5–5.7, 5.13).

Both work on any run directory's summary: a run written before these keys existed gets no limits
section, a study without such references no split table."""
from __future__ import annotations

import math

from lvmdo.vehicle.limits import describe_active

#: (summary key of a designed stage, column label, scale to the label's unit)
SPLIT_QUANTITIES = (("m_p", "m_p (kg)", 1.0), ("T_avg", "T_avg (kN)", 1e-3), ("t_b", "t_b (s)", 1.0))


def _kn(x) -> str:
    return f"{x / 1e3:.6g}"


def _thrust_text(lim: dict) -> str:
    th = lim.get("thrust", {})
    if "value" in th:
        return f"T fixed at {_kn(th['value'])} kN ({th['source']})"
    if th.get("upper") is None:
        return f"thrust bounds: {th.get('source', '–')}"
    what = "every knot" if th.get("applies_to") == "every knot" else "T"
    if th.get("lower") is None:
        return f"{what} <= {_kn(th['upper'])} kN ({th['source']})"
    return f"{what} in [{_kn(th['lower'])}, {_kn(th['upper'])}] kN ({th['source']})"


def _shape_text(lim: dict) -> str:
    parts = []
    if "thrust_max" in lim:
        parts.append(f"T_max {_kn(lim['thrust_max']['value'])} kN ({lim['thrust_max']['source']})")
    tr = lim.get("thrust_ratio")
    if tr is not None:
        parts.append(f"TR {tr['value']:g} ({tr['source']})" if tr["value"] is not None else f"TR: {tr['source']}")
    sl = lim.get("slopes")
    if sl is not None:
        parts.append(f"slopes in [{sl['lower'] / 1e3:.4g}, {sl['upper'] / 1e3:.4g}] kN/s ({sl['source']})")
    return "; ".join(parts)


def _burn_text(lim: dict) -> str:
    bt = lim.get("burn_time", {})
    if bt.get("upper") is not None:
        return f"t_b in [{bt['lower']:g}, {bt['upper']:g}] s ({bt['source']})"
    v = bt.get("value")
    return f"t_b {v:.6g} s ({bt['source']})" if v is not None else f"t_b: {bt.get('source', '–')}"


def active_text(stage: dict) -> str:
    """The active bounds of one designed stage as one phrase ('none' if none, '' if not recorded)."""
    if "active_bounds" not in stage:
        return ""
    return "; ".join(describe_active(a) for a in stage["active_bounds"]) or "none"


def limits_section(summary: dict) -> list[str]:
    """'Limits and active bounds': per designed stage the limits used, their sources, and the
    bounds the optimum sits on (with the tolerance)."""
    d = summary.get("design") or {}
    stages = [s for s in d.get("stages", []) if "limits" in s]
    if not stages:
        return []
    lines = ["### Limits and active bounds (Sec 5.2.1, Eqs 5.3-5.10)", ""]
    for s in stages:
        lim = s["limits"]
        parts = [_thrust_text(lim), _shape_text(lim), _burn_text(lim)]
        lines.append(f"- **{s['name']}**: " + "; ".join(p for p in parts if p))
    lines += ["", "| stage | active at the optimum |", "|---|---|"]
    lines += [f"| {s['name']} | {active_text(s)} |" for s in stages]
    tol = d.get("active_bounds_tolerance")
    if tol:
        lines += ["", f"Active: {tol['note']}; knot m at m t_b/n, segment m from knot m to m + 1 (0-based)."]
    steps = [st for st in d.get("strategy_steps", []) if st.get("thrust_bounds")]
    for st in steps:
        b = ", ".join(f"{n} [{_kn(lo)}, {_kn(hi)}] kN" for n, (lo, hi) in st["thrust_bounds"].items())
        lines.append(f"Step `{st['name']}` flew constant thrusts within: {b}.")
    return lines + [""]


#: (key of a stage's ``motor`` summary, label, scale to the label's unit, format)
MOTOR_ROWS = (("propellant", "propellant", None, "s"), ("grain", "grain", None, "s"),
              ("segments", "BATES segments", None, "d"), ("r_case", "r_case (m)", 1.0, ".4f"),
              ("r_port", "r_port at ignition (m)", 1.0, ".4f"), ("length", "grain length per segment (m)", 1.0, ".4f"),
              ("web", "web (m)", 1.0, ".4f"), ("throat_diameter", "throat diameter (m)", 1.0, ".4f"),
              ("eps", "expansion ratio", 1.0, ".3f"), ("meop", "MEOP (MPa)", 1e-6, ".3f"),
              ("p_c_max", "max p_c (MPa)", 1e-6, ".3f"), ("p_c_ignition", "p_c at ignition (MPa)", 1e-6, ".3f"),
              ("mass_flux_max", "max aft-end mass flux (kg/m^2/s)", 1.0, ".1f"),
              ("port_to_throat", "port-to-throat at ignition", 1.0, ".3f"), ("burn_time", "burn time (s)", 1.0, ".2f"),
              ("isp_delivered", "delivered Isp (s)", 1.0, ".2f"), ("isp_knots", "Isp flown (knot-consistent, s)", 1.0, ".3f"),
              ("impulse_vac", "vacuum impulse (MN s)", 1e-6, ".3f"))


def motor_section(summary: dict) -> list[str]:
    """'Designed motors': the grain, nozzle and case of every ``thrust_model = "motor"`` stage, its
    operating point against its limits and its inert-mass parts."""
    stages = [s for s in (summary.get("design") or {}).get("stages", []) if s.get("motor")]
    if not stages:
        return []
    lines = ["### Designed motors", "", "| quantity | " + " | ".join(s["name"] for s in stages) + " |",
             "|---|" + "---|" * len(stages)]
    for key, label, scale, fmt in MOTOR_ROWS:
        cells = []
        for s in stages:
            v = s["motor"].get(key)
            cells.append("–" if v is None else (f"{v}" if scale is None else format(v * scale, fmt)))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    for part in ("case", "insulation", "nozzle", "other"):
        lines.append(f"| motor {part} mass (kg) | " + " | ".join(f"{s['motor']['inert_mass'][part]:.1f}"
                                                             for s in stages) + " |")
    lines.append("| stage structure beyond the motor (kg) | " + " | ".join(
        f"{(s['geometry']['nonmotor_mass'] if s.get('geometry') else s['motor']['other_structural_mass']):.1f}"
        for s in stages) + " |")
    lines.append("| stage m_s (kg) | " + " | ".join(f"{s['m_s']:.1f}" for s in stages) + " |")
    lines.append("| active limits | " + " | ".join(", ".join(s["motor"].get("active", [])) or "none"
                                                  for s in stages) + " |")
    lim = stages[0]["motor"]["limits"]
    lines += ["", f"Limits: p_c <= MEOP over the burn; aft-end mass flux <= {lim['mass_flux_max']:g} kg/m^2/s; "
              f"port-to-throat >= {lim['port_to_throat_min']:g} at ignition (per stage: its own limits in "
              "summary.json, design.stages[k].motor.limits). The trajectory flies the motor's vacuum thrust "
              "at the knots, linear between them, burning the grain's propellant (the knot-consistent Isp).", ""]
    return lines


GEOMETRY_ROWS = (("diameter", "diameter (m)", ".3f"), ("case_length", "case cylinder (m)", ".3f"),
                 ("protrusion", "nozzle protrusion (m)", ".3f"), ("exit_diameter", "nozzle exit diameter (m)", ".3f"),
                 ("interstage_length", "interstage above (m)", ".3f"), ("stage_length", "stage length (m)", ".3f"),
                 ("interstage_mass", "interstage (kg)", ".1f"), ("aft_skirt_mass", "aft skirt (kg)", ".1f"),
                 ("tvc_mass", "TVC (kg)", ".1f"), ("wiring_mass", "wiring (kg)", ".1f"),
                 ("nonmotor_mass", "structure beyond the motor (kg)", ".1f"), ("inert_mass", "motor inert (kg)", ".1f"),
                 ("dry_mass", "stage dry mass (kg)", ".1f"))


def geometry_section(summary: dict) -> list[str]:
    """'Vehicle geometry and structure' (``[design] aero / mass = "geometry"``): each stage's shape
    and structure, the vehicle's length, each phase's drag body, the velocity losses."""
    d = summary.get("design") or {}
    vg = d.get("vehicle_geometry")
    if not vg:
        return []
    stages = d["stages"]
    lines = ["### Vehicle geometry and structure", "",
             f"Drag: {vg['aero']} · structure: {vg['mass']} · vehicle length {vg['total_length']:.2f} m, "
             f"fineness {vg['fineness']:.2f} · fairing {vg['fairing']['fairing_diameter']:.2f} m x "
             f"({vg['fairing']['fairing_cylinder_length']:.2f} + {vg['fairing']['fairing_nose_length']:.2f}) m", "",
             "| quantity | " + " | ".join(s["name"] for s in stages) + " |", "|---|" + "---|" * len(stages)]
    for key, label, fmt in GEOMETRY_ROWS:
        lines.append(f"| {label} | " + " | ".join(format(s["geometry"][key], fmt) for s in stages) + " |")
    lines.append("| structural ratio ε | " + " | ".join(f"{s['structural_ratio']:.4f}" for s in stages) + " |")
    for phase, body in vg["bodies"].items():
        secs = ", ".join(f"{s['name']} {s['kind']} {s['length']:.2f} m" + (f" to {s['diameter']:.2f} m"
                                                                           if s["diameter"] else "")
                         for s in body["sections"])
        lines += ["", f"Body of phase {phase}: {body['length']:.2f} m, S_ref {body['reference_area']:.3f} m^2 — {secs}."]
    losses = summary.get("losses")
    if losses:
        lines += ["", "| phase | drag loss (m/s) | gravity loss (m/s) | max drag (kN) | C_D there |", "|---|---|---|---|---|"]
        for p in losses:
            cd = "–" if p["cd_at_drag_max"] is None else f"{p['cd_at_drag_max']:.3f}"
            lines.append(f"| {p['name']} | {p['drag_loss']:.1f} | {p['gravity_loss']:.1f} | {p['drag_max'] * 1e-3:.1f} | {cd} |")
    return lines + [""]


def _pct(got, want):
    if got is None or want in (None, 0) or not math.isfinite(got):
        return "–"
    return f"{(got - want) / abs(want) * 100:+.2f}"


def split_rows(summary: dict) -> list[list]:
    """Per designed stage: name, then (lvmdo, reference, deviation %) of m_p, T_avg, t_b in the
    units of :data:`SPLIT_QUANTITIES`; empty when the summary has no such reference."""
    ref = summary.get("reference") or {}
    stages = (summary.get("design") or {}).get("stages", [])
    if not any(f"design.stages.{k}.{q}" in ref for k in range(len(stages)) for q, _, _ in SPLIT_QUANTITIES):
        return []
    rows = []
    for k, s in enumerate(stages):
        row = [s["name"]]
        for q, _, scale in SPLIT_QUANTITIES:
            got = s.get(q)
            got = got * scale if got is not None else None
            entry = ref.get(f"design.stages.{k}.{q}")
            want = entry["value"] * scale if entry else None
            row += [got, want, _pct(got, want)]
        rows.append(row)
    return rows


def split_section(summary: dict) -> list[str]:
    """'Split vs published': m_p, T_avg, t_b of lvmdo beside the references, deviation in %."""
    rows = split_rows(summary)
    if not rows:
        return []

    def cell(v, fmt):
        return "–" if v is None else (v if isinstance(v, str) else format(v, fmt))

    head = ["stage"]
    for _, label, _ in SPLIT_QUANTITIES:
        head += [label, "published", "Δ %"]
    lines = ["### Split vs published (thesis)", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    fmts = (".1f", ".1f", "", ".2f", ".2f", "", ".2f", ".2f", "")
    for r in rows:
        lines.append("| " + " | ".join([r[0]] + [cell(v, f) for v, f in zip(r[1:], fmts)]) + " |")
    ref = summary.get("reference") or {}
    sources = sorted({e.get("source", "") for key, e in ref.items() if key.startswith("design.stages.")})
    d = summary["design"]
    glom = ref.get("glom")
    lines.append("")
    if glom:
        lines.append(f"GLOM {d['glom']:.1f} kg, published {glom['value']:.1f} kg ({_pct(d['glom'], glom['value'])} %).")
    if sources:
        lines.append("Published values: " + "; ".join(s for s in sources if s) + ".")
    if "fairing" in d:
        lines.append(f"Fairing bookkeeping (`design.fairing`): {d['fairing']}.")
    return lines + [""]
