"""``lvmdo compare``: design (and trajectory) runs side by side, as thesis Table 5.12.

Each input is a run directory (``summary.json`` + ``trajectory.csv``) or a study file, which is
run first. The comparison has one column per run: stage masses (and propellant masses m_p,k),
payload, GLOM, average thrust and burn time per stage, a_max, q_max, (qα)_max and run time;
beside the runs, the published values of their studies' ``[reference]`` tables
(:func:`reference_columns`); and the ideal-rocket cross-check of Tables 5.9–5.11 for every
design run (its ΔV split against the trajectory-independent optimal staging of the same total
ΔV). No plotting here: :mod:`lvmdo.reports.compare_report`.
"""
from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lvmdo.errors import StudyError
from lvmdo.pipeline import run_study
from lvmdo.study.load import load_study
from lvmdo.vehicle.ideal import ideal_cross_check


@dataclass
class RunRecord:
    label: str
    path: Path
    summary: dict
    histories: dict = field(default_factory=dict)  # column -> array over the whole flight

    @property
    def design(self) -> dict | None:
        return self.summary.get("design")


def load_run(path: Path, reports_root: Path | None = None, progress=None) -> RunRecord:
    """A run directory, or a study file that is run first (into ``reports_root``)."""
    path = Path(path)
    if path.is_file() and path.suffix == ".toml":
        outcome = run_study(load_study(path), reports_root or Path("reports"), progress=progress)
        path = outcome.run_dir
    summary_path = path / "summary.json"
    if not summary_path.is_file():
        raise StudyError(str(path), "is neither a study file nor a run directory with summary.json",
                         "a *.toml study or a reports/<study>/<timestamp> directory")
    summary = json.loads(summary_path.read_text(encoding="utf-8"))
    return RunRecord(summary.get("study", path.name), path, summary, _read_histories(path / "trajectory.csv"))


def _read_histories(path: Path) -> dict:
    if not path.is_file():
        return {}
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    out = {"phase": np.array([r[0] for r in body])}
    for j, name in enumerate(head[1:], start=1):
        try:
            out[name] = np.array([float(r[j]) for r in body])
        except ValueError:
            continue
    return out


def run_time(summary: dict) -> float:
    d = summary.get("design")
    if d is not None and "wall_time" in d:
        return float(d["wall_time"])
    t = summary.get("nlp", {}).get("timing", {})
    return float(sum(t.values())) if t else float("nan")


def _max(rec: RunRecord, column: str) -> float:
    y = rec.histories.get(column)
    return float(np.nanmax(np.abs(y))) if y is not None and y.size else float("nan")


def table_rows(records: list[RunRecord]) -> list[tuple[str, str, list]]:
    """(quantity, unit, one value per run) rows of Table 5.12."""
    n_st = max((len(r.design["stages"]) for r in records if r.design), default=0)
    rows = []

    def stage(rec, k, key, scale=1.0):
        d = rec.design
        if d is None or k >= len(d["stages"]):
            return float("nan")
        return d["stages"][k][key] * scale

    for k in range(n_st):
        rows.append((f"m{k + 1}", "kg", [stage(r, k, "m_stage_table_5_12") for r in records]))
    for k in range(n_st):  # not a row of Table 5.12; the m_p of Tables 5.2-5.7, 5.13
        rows.append((f"m_p,{k + 1}", "kg", [stage(r, k, "m_p") for r in records]))
    for k in range(n_st):  # the structure each design gives its stages (a ratio, an MER or a designed motor)
        rows.append((f"eps,{k + 1}", "-", [stage(r, k, "structural_ratio") for r in records]))
    for k in range(n_st):
        rows.append((f"Isp,{k + 1}", "s", [stage(r, k, "isp") for r in records]))
    for k in range(n_st):
        rows.append((f"thrust model,{k + 1}", "", [_stage_text(r, k, "thrust_model") for r in records]))
    if any(s.get("motor") for r in records if r.design for s in r.design["stages"]):
        for k in range(n_st):  # a designed motor: its case pressure and its operating maximum
            rows.append((f"MEOP,{k + 1}", "MPa", [_motor(r, k, "meop", 1e-6) for r in records]))
            rows.append((f"p_c max,{k + 1}", "MPa", [_motor(r, k, "p_c_max", 1e-6) for r in records]))
    if any(s.get("geometry") for r in records if r.design for s in r.design["stages"]):
        for k in range(n_st):  # a vehicle designed from its geometry: the stages' shape and structure
            rows.append((f"diameter,{k + 1}", "m", [_geometry(r, k, "diameter") for r in records]))
            rows.append((f"stage length,{k + 1}", "m", [_geometry(r, k, "stage_length") for r in records]))
            rows.append((f"non-motor structure,{k + 1}", "kg", [_geometry(r, k, "nonmotor_mass") for r in records]))
        rows.append(("vehicle length", "m", [(r.design or {}).get("vehicle_geometry", {}).get("total_length", float("nan"))
                                             for r in records]))
    rows.append(("drag loss", "m/s", [_loss(r, "drag_loss") for r in records]))
    rows.append(("gravity loss", "m/s", [_loss(r, "gravity_loss") for r in records]))
    rows.append(("m_pl", "kg", [r.summary.get("payload_mass", float("nan")) for r in records]))
    rows.append(("GLOM", "kg", [r.summary.get("glom", float("nan")) for r in records]))
    for k in range(n_st):
        rows.append((f"T_avg,{k + 1}", "kN", [stage(r, k, "T_avg", 1e-3) for r in records]))
    for k in range(n_st):
        rows.append((f"t_b,{k + 1}", "s", [stage(r, k, "t_b") for r in records]))
    rows.append(("a_max", "m/s^2", [_max(r, "axial acceleration [m/s^2]") for r in records]))
    rows.append(("q_max", "kPa", [_max(r, "dynamic pressure [Pa]") * 1e-3 for r in records]))
    rows.append(("(q alpha)_max", "kPa deg", [_max(r, "q alpha [Pa deg]") * 1e-3 for r in records]))
    rows.append(("status", "", [r.summary.get("status", "") for r in records]))
    rows.append(("run time", "s", [run_time(r.summary) for r in records]))
    return rows


def _stage_text(rec, k, key) -> str:
    d = rec.design
    return "" if d is None or k >= len(d["stages"]) else str(d["stages"][k].get(key, ""))


def _geometry(rec, k, key) -> float:
    d = rec.design
    g = d["stages"][k].get("geometry") if d is not None and k < len(d["stages"]) else None
    return g[key] if g else float("nan")


def _loss(rec, key) -> float:
    """Σ over the phases of a loss (m/s); NaN for a run recorded before lvmdo wrote losses."""
    losses = rec.summary.get("losses")
    return float(sum(p[key] for p in losses)) if losses else float("nan")


def _motor(rec, k, key, scale) -> float:
    d = rec.design
    m = d["stages"][k].get("motor") if d is not None and k < len(d["stages"]) else None
    return m[key] * scale if m else float("nan")


def reference_key(row: str) -> tuple[str, float] | None:
    """The summary key whose ``[reference]`` entry is the published value of a :func:`table_rows`
    row, and the scale from summary units to the row's unit; None if the row has none."""
    name, _, k = row.partition(",")
    if name == "T_avg" and k.isdigit():
        return f"design.stages.{int(k) - 1}.T_avg", 1e-3
    if name in ("m_p", "t_b") and k.isdigit():
        return f"design.stages.{int(k) - 1}.{name}", 1.0
    if len(row) > 1 and row[0] == "m" and row[1:].isdigit():
        return f"design.stages.{int(row[1:]) - 1}.m_stage_table_5_12", 1.0
    return {"m_pl": ("payload_mass", 1.0), "GLOM": ("glom", 1.0), "a_max": ("path_extremes.max_axial_accel", 1.0),
            "q_max": ("path_extremes.max_q", 1e-3)}.get(row)


def reference_columns(records: list[RunRecord], rows) -> list[dict]:
    """One column of published values per distinct ``reference`` table of the runs (the study
    files' ``[reference]``, recorded in summary.json): ``label``, ``runs`` (the labels of the runs
    that carry it), ``after`` (index of the first of them: the column goes beside it),
    ``values`` (one per row of ``rows``, NaN where the row has no published value) and
    ``sources``. Tables giving no row a value get no column."""
    out = []
    for i, rec in enumerate(records):
        ref = rec.summary.get("reference") or {}
        if not ref:
            continue
        same = next((c for c in out if c["reference"] == ref), None)
        if same is not None:
            same["runs"].append(rec.label)
            continue
        values = []
        for name, _, _ in rows:
            key = reference_key(name)
            entry = ref.get(key[0]) if key else None
            v = entry.get("value") if isinstance(entry, dict) else None
            values.append(float(v) * key[1] if isinstance(v, (int, float)) else float("nan"))
        if all(math.isnan(v) for v in values):
            continue
        out.append({"label": f"{rec.label} (published)", "runs": [rec.label], "after": i, "values": values,
                    "sources": sorted({e.get("source", "") for e in ref.values() if isinstance(e, dict)} - {""}),
                    "reference": ref})
    return out


def ideal_check(rec: RunRecord) -> dict | None:
    """Tables 5.9–5.11 for a design run: ΔV split and stage masses against the ideal staging of the
    same total ΔV, both carrying the stack's payload and dropping the same items with each stage
    (a separate fairing with stage 2 of Vega; with ``fairing = "in_stage"`` it is inside ε2)."""
    d = rec.design
    if d is None:
        return None

    st = d["stages"]
    stack = d.get("staging_stack")
    if stack is not None:  # the items on the designed stages' stack (design_summary)
        upper, extra = stack["payload_mass"], stack["drop_mass"]
    else:  # a run from before the stack was recorded: only the fairing drops with a stage
        upper = sum(v for k, v in d["fixed_items"].items() if k != "fairing")
        extra = [s.get("extra_drop", 0.0) for s in st]
    eps = [s["structural_ratio"] for s in st]
    # the ideal vehicle drops the same items with the same stages as the actual one (Tables 5.10-5.11)
    res = ideal_cross_check([s["isp"] for s in st], eps, [s["m_p"] for s in st], [s["m_s"] for s in st],
                            upper, extra_drops=extra)
    return {"stages": [s["name"] for s in st], "delta_v": res.delta_v.tolist(),
            "delta_v_ideal": res.delta_v_ideal.tolist(), "delta_v_deviation_pct": res.delta_v_deviation_pct.tolist(),
            "stage_mass": res.stage_mass.tolist(), "stage_mass_ideal": res.stage_mass_ideal.tolist(),
            "mass_deviation_pct": res.mass_deviation_pct.tolist(), "total_delta_v": res.total_delta_v,
            "glom_ideal": res.glom_ideal}


def fmt(value) -> str:
    if isinstance(value, str):
        return value
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return f"{value:,.1f}" if abs(value) >= 100 else f"{value:.3g}"
