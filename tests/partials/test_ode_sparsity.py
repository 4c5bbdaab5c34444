"""The fused ascent ODE's declared Jacobian sparsity (lvmdo.ode.fused.AscentODEComp), derived from
the structure of the physics (evaluate's pattern mode, lvmdo.ode._chain), against complex-step
Jacobians at the extremes of the flight envelope: no non-zero outside the declared pattern.

The models are those the trajectory builder makes for the shipped studies (Delta III: constant
thrust, C_D input, exponential atmosphere; Vega and Taurus: solid-motor thrust tables, C_D tables,
NRLMSISE-00 tables, pressure-corrected thrust, α / qα polygons, the vacuum phases after the fairing
jettison; the shaped Vega design: thrust knots) and the remaining options of the model.

The independent calculation is complex step (evaluate with jac=False on complex inputs: the
derivatives of every output w.r.t. one input column, exact to round-off, no sparsity assumed);
the points (one per node) are on the pad (h ≈ 0, |v_rel| ≈ 0), after burnout and before ignition
(t_phase outside the thrust table / the burn, thrust 0), above the atmosphere table and at 120 km,
300 km and 1000 km, at Mach below / beyond the C_D table, and random points of the envelope.
"""
from pathlib import Path

import numpy as np
import openmdao.api as om
import pytest

from lvmdo.atmosphere.nrlmsis_table import NRLMSISTable
from lvmdo.catalog import read_study_dict
from lvmdo.constants import R_EQUATOR
from lvmdo.ode.earth_relative import rotation_matrix
from lvmdo.ode.fused import STATIC_INPUTS, AscentModel, AscentODEComp, evaluate
from lvmdo.study.loader import validate_study
from lvmdo.trajectory.builder import build_trajectory_problem

ROOT = Path(__file__).resolve().parents[2]
H_STEP = 1e-30
#: an entry is a non-zero if |J| > REL * max |J| of its (output, input) block (and > 0 if the
#: block is not declared at all); complex step is exact to round-off, so 1e-12 leaves a margin
#: of ~1e4 over its relative error and flags any physical dependence
REL = 1e-12

_H = np.arange(0.0, 200.0e3 + 1.0, 2.0e3)
#: a synthetic corridor table (NRLMSISE-00 layout) that ends at 200 km (the points go above it)
NRL = NRLMSISTable(_H, 1.2 * np.exp(-_H / 7.5e3), 288.0 - 60.0 * np.sin(_H / 4.0e4) ** 2,
                   "2026-01-01T00:00", 5.2, -52.8, 150.0, 150.0, 15.0)
#: model options the shipped studies do not use (with their own models below)
OPTIONS = {
    "j2_geodetic_us76": {"gravity": "j2", "altitude": "geodetic", "atmosphere": "us76",
                         "thrust_model": "pressure_corrected"},
    "cd_table_exponential": {"cd_table": ([0.2, 0.8, 1.1, 2.0, 5.0], [0.3, 0.35, 0.6, 0.45, 0.3]),
                             "alpha_limits": True},
    "knots_nrlmsis_table_top": {"thrust_knots": 4, "atmosphere": "nrlmsis", "atmosphere_table": NRL,
                                "thrust_model": "pressure_corrected"},
    "no_aero_vacuum": {"aero": False, "alpha_limits": False},
}


def _design_problem(study):
    """The coupled design problem at the reference design, built as lvmdo.approaches.design_study
    builds it (the phases' ODEs read the stages' thrust knots)."""
    from lvmdo.design.coupling import DesignCoupling
    from lvmdo.vehicle.design import designed_stages, reference_design, trajectory_study

    stages = designed_stages(study)
    values = reference_design(study, stages)
    return build_trajectory_problem(trajectory_study(study, stages, values), None,
                                    extension=DesignCoupling(study, stages, values))


def _study_odes(name):
    """phase label -> (AscentModel, num_nodes) of the study's fused ODEs."""
    study = validate_study(read_study_dict(ROOT / "studies" / f"{name}.toml"))
    tp = _design_problem(study) if name.startswith("design") else build_trajectory_problem(study)
    return {f"{name}.{s.pathname.split('.')[2]}": (s.options["model"], s.options["num_nodes"])
            for s in tp.prob.model.system_iter(recurse=True, typ=AscentODEComp)}


STUDIES = ("delta3_gto", "vega_peo", "taurus_sso", "design_vega_peo_coupled_shaped")


@pytest.fixture(scope="module")
def odes():
    out = {}
    for name in STUDIES:
        out.update(_study_odes(name))
    return out


@pytest.fixture(scope="module")
def models(odes):
    return {**{k: m for k, (m, _) in odes.items()}, **{k: AscentModel(**v) for k, v in OPTIONS.items()}}


def declared_pattern(model: AscentModel, nn: int = 1):
    """(output, input) -> (rows, cols) in the per-node block of the partials AscentODEComp declares
    (with every extra output), its inputs and outputs."""
    p = om.Problem(reports=None)
    comp = p.model.add_subsystem("ode", AscentODEComp(num_nodes=nn, model=model, extra_outputs=True))
    p.setup()
    return dict(comp._pattern), comp._inputs, comp._outputs


def extreme_points(model: AscentModel, names, seed=3) -> dict:
    """Inputs at n nodes, one point of the envelope per node (see the module docstring)."""
    rng = np.random.default_rng(seed)
    h = [0.0, 1.0, 5.0e3, 1.2e5, 2.0e5, 2.5e5, 3.0e5, 1.2e6]  # pad .. above every table's top
    rel = [1e-3, 0.3, 30.0, 7.0e3, 3.0e3, 50.0, 100.0, 2.0e4]  # |v_rel|: pad, Mach ≈ 0 .. Mach ~ 25
    n_rand = 8
    h += list(rng.uniform(1.0e3, 1.5e5, n_rand))
    rel += list(rng.uniform(100.0, 4.0e3, n_rand))
    n = len(h)
    up = rng.normal(size=(n, 3))
    up /= np.linalg.norm(up, axis=1, keepdims=True)
    up[0] = [1.0, 0.0, 0.0]  # the equator: r ⟂ ω
    r = up * (R_EQUATOR + np.asarray(h))[:, None]
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    v = r @ -rotation_matrix(model.omega_earth).T + d * np.asarray(rel)[:, None]  # v = ω×r + v_rel
    u = rng.normal(size=(n, 3))
    u[1] = d[1]  # thrust along v_rel (α = 0)
    x = {"r": r, "v": v, "u": u, "m": rng.uniform(1.0e3, 2.0e5, n), "isp": rng.uniform(260.0, 320.0, n)}
    tab = model.thrust_table
    t_end = tab.t_end if tab is not None else 100.0
    # before ignition, the first instants, burnout / tail-off end, long after burnout, inside
    t_phase = np.concatenate([[-5.0, 0.0, 0.5 * t_end, t_end, t_end + 1.0, 3.0 * t_end, 1.0e4, 0.999 * t_end],
                              rng.uniform(0.0, t_end, n_rand)])
    thrust = np.concatenate([[0.0, 1.0e6, 0.0, 2.0e6, 0.0, 5.0e5, 0.0, 1.0], rng.uniform(1e5, 4e6, n_rand)])
    for name in names:
        if name in x:
            continue
        if name == "t_phase":
            x[name] = t_phase
        elif name == "ignition_time":
            x[name] = np.array([0.5])
        elif name == "t_duration":
            x[name] = np.array([t_end])
        elif name == "thrust_knots":
            x[name] = rng.uniform(1.0e5, 3.0e6, model.thrust_knots + 1)
        elif name == "thrust_vac":
            x[name] = thrust
        elif name == "exit_area":
            x[name] = rng.uniform(0.5, 4.0, n)
        elif name == "cd":
            x[name] = rng.uniform(0.1, 1.0, n)
        elif name == "s_ref":
            x[name] = rng.uniform(1.0, 12.0, n)
    return x


def complex_step_jacobians(model, x, outputs) -> dict:
    """(output, input) -> (n, k, m) d output[i, :] / d input[i, :] (node inputs: the nodes are
    independent, one complex step per input column perturbs all nodes) or d output[i, :] / d
    static[:]."""
    jac = {}
    for wrt, val in x.items():
        cols = val.shape[1] if val.ndim == 2 else val.shape[0] if wrt in STATIC_INPUTS else 1
        blocks = {o: [] for o in outputs}
        for j in range(cols):
            xc = {k: v.astype(complex) for k, v in x.items()}
            if val.ndim == 2:
                xc[wrt][:, j] += 1j * H_STEP
            else:
                xc[wrt][j if wrt in STATIC_INPUTS else slice(None)] += 1j * H_STEP
            q = evaluate(model, xc, jac=False)
            for o in outputs:
                blocks[o].append(np.imag(q[o].val) / H_STEP)
        for o in outputs:
            jac[o, wrt] = np.stack(blocks[o], axis=2)
            assert np.all(np.isfinite(jac[o, wrt])), (o, wrt)  # a NaN would hide a non-zero
    return jac


def undeclared_nonzeros(pattern: dict, jac: dict) -> list:
    """(output, input, node, i, j, value) of every non-zero of ``jac`` outside ``pattern``."""
    bad = []
    for (o, w), J in jac.items():
        mask = np.zeros(J.shape[1:], bool)
        if (o, w) in pattern:
            mask[pattern[o, w]] = True
        scale = np.max(np.abs(J)) if mask.any() else 0.0
        nz = (np.abs(J) > REL * scale) & ~mask[None]
        bad += [(o, w, int(i), int(a), int(b), float(J[i, a, b])) for i, a, b in zip(*np.nonzero(nz))]
    return bad


def _assert_extremes_reached(model, x, label):
    """The points leave every table's range: before / after the thrust table or the burn, Mach
    below and beyond the C_D table, above the atmosphere table; on the pad with |v_rel| ≈ 0."""
    q = evaluate(model, x, jac=False)
    assert q["h"].val[0, 0] == pytest.approx(0.0, abs=1e-6) and q["v_rel_mag"].val[0, 0] < 1e-2, label
    assert np.max(q["h"].val) > 1.0e6, label
    if model.atmosphere_table is not None:
        assert np.max(q["h"].val) > model.atmosphere_table.h[-1], label
    if model.thrust_table is not None:
        t = x["t_phase"] - x["ignition_time"][0]
        assert t.min() < model.thrust_table.t[0] and t.max() > model.thrust_table.t_end, label
        assert np.any(q["thrust_vac"].val == 0.0), label
    elif model.thrust_knots is not None:
        tau = x["t_phase"] / x["t_duration"][0]
        assert tau.min() < 0.0 and tau.max() > 1.0, label
    else:
        assert np.any(x["thrust_vac"] == 0.0), label
    if model.aero and model.cd_table is not None:
        mach = q["mach"].val[:, 0]  # below the first Mach, or at Mach ≈ 0 for a table from 0
        assert mach.min() < max(model.cd_table.mach[0], 1e-3) and mach.max() > model.cd_table.mach[-1], label


def test_models_cover_every_branch(models):
    """The models exercise each branch of evaluate: aero on/off, C_D table or input, thrust table,
    knots or T_vac, pressure correction, α polygons, the atmospheres, J2 and the geodetic height."""
    ms = list(models.values())
    assert {m.aero for m in ms} == {True, False}
    assert any(m.cd_table is not None for m in ms) and any(m.aero and m.cd_table is None for m in ms)
    assert any(m.thrust_table is not None for m in ms) and any(m.thrust_knots for m in ms)
    assert any(m.thrust_table is None and m.thrust_knots is None for m in ms)
    assert {m.thrust_model for m in ms} == {"vacuum_fixed", "pressure_corrected"}
    assert {m.alpha_limits for m in ms} == {True, False}
    assert {m.atmosphere for m in ms} == {"exponential", "us76", "nrlmsis"}
    assert {m.gravity for m in ms} == {"spherical", "j2"} and {m.altitude for m in ms} == {"spherical", "geodetic"}


@pytest.mark.parametrize("prefix", [*STUDIES, *OPTIONS])
def test_no_undeclared_nonzero_at_extreme_points(models, prefix):
    checked = 0
    for label, model in models.items():
        if label.split(".")[0] != prefix:
            continue
        pattern, inputs, outputs = declared_pattern(model)
        x = extreme_points(model, inputs)
        jac = complex_step_jacobians(model, x, outputs)
        bad = undeclared_nonzeros(pattern, jac)
        assert not bad, f"{label}: undeclared non-zeros {bad[:10]}"
        _assert_extremes_reached(model, x, label)
        checked += 1
    assert checked >= 1


def test_checker_finds_a_missing_entry(models):
    """The check can fail: with one declared entry removed (dv̇/dm, which every flight has), the
    complex-step Jacobian shows it at the points (a declared block left out entirely is also
    found: the drag's dependence on C_D)."""
    model = models["delta3_gto.core"]
    pattern, inputs, outputs = declared_pattern(model)
    x = extreme_points(model, inputs)
    jac = complex_step_jacobians(model, x, outputs)
    assert not undeclared_nonzeros(pattern, jac)
    planted = dict(pattern)
    rows, cols = pattern["v_dot", "m"]
    keep = ~((rows == 1) & (cols == 0))
    assert not keep.all()
    planted["v_dot", "m"] = (rows[keep], cols[keep])
    bad = undeclared_nonzeros(planted, jac)
    assert bad and {(o, w, a, b) for o, w, _, a, b, _ in bad} == {("v_dot", "m", 1, 0)}
    del planted["drag", "cd"]
    assert {(o, w) for o, w, *_ in undeclared_nonzeros(planted, jac)} == {("v_dot", "m"), ("drag", "cd")}


def _probe_pattern(model: AscentModel, inputs, outputs, nn: int) -> dict:
    """The pattern AscentODEComp declared before it was derived from structure (kept here as the
    counterexample): the union of the non-zeros of evaluate's Jacobians at 3 × nn random inputs
    (1-120 km, t_phase inside the thrust table, ignition_time 1 s), all thrust knots."""
    rng = np.random.default_rng(20261215)
    masks = {}
    for _ in range(3):
        up = rng.normal(size=(nn, 3))
        up /= np.linalg.norm(up, axis=1, keepdims=True)
        r = up * (R_EQUATOR + rng.uniform(1.0e3, 1.2e5, nn))[:, None]
        x = {"r": r, "v": r @ -rotation_matrix(model.omega_earth).T + rng.normal(scale=1.5e3, size=(nn, 3)),
             "u": rng.normal(size=(nn, 3))}
        for name in inputs:
            if name == "t_phase":
                tab = model.thrust_table
                x[name] = rng.uniform(*((tab.t[0], tab.t_end) if tab is not None else (0.0, 1.0)), nn)
            elif name == "thrust_knots":
                x[name] = rng.uniform(1.0e5, 1.0e6, model.thrust_knots + 1)
            elif name in STATIC_INPUTS:
                x[name] = np.ones(1)
            elif name not in x:
                x[name] = rng.uniform(0.5, 2.0, nn) * {"m": 1e5, "thrust_vac": 2e6, "isp": 300.0}.get(name, 1.0)
        q = evaluate(model, x, jac=True)
        for o in outputs:
            for w, d in q[o].d.items():
                nz = np.any(np.asarray(d) != 0.0, axis=0) | (w in STATIC_INPUTS)
                masks[o, w] = masks[o, w] | nz if (o, w) in masks else nz
    return {key: np.nonzero(mask) for key, mask in masks.items() if mask.any()}


def _entries(pattern) -> set:
    return {(o, w, int(a), int(b)) for (o, w), (rows, cols) in pattern.items() for a, b in zip(rows, cols)}


def test_random_probes_missed_entries_the_structure_declares(models):
    """The probe-based pattern depended on where its random points fell: Orion 50's thrust is
    flat from 0.5 s to 70.3 s of its 75.8 s table (the PCHIP slope is exactly 0 on 92 % of the
    burn), so with 8 nodes all 24 probes missed dT/dt_phase and everything it feeds (ṁ, v̇, the
    axial acceleration); the checker finds them undeclared at the burn's ends, where the
    derived pattern declares them. (At the studies' own node counts the probes found every
    entry: measured for every phase of the studies above.)"""
    model = models["taurus_sso.orion50"]
    pattern, inputs, outputs = declared_pattern(model)
    jac = complex_step_jacobians(model, extreme_points(model, inputs), outputs)
    old = _probe_pattern(model, inputs, outputs, 8)
    missed = {(o, w, a, b) for o, w, _, a, b, _ in undeclared_nonzeros(old, jac)}
    expected = {("thrust_vac", "t_phase", 0, 0), ("thrust", "t_phase", 0, 0), ("m_dot", "t_phase", 0, 0),
                ("axial_accel", "t_phase", 0, 0), *{("v_dot", "t_phase", a, 0) for a in range(3)}}
    assert missed == expected
    assert _entries(pattern) - _entries(old) == expected
    assert not undeclared_nonzeros(pattern, jac)


def test_structure_declares_what_the_probes_found(odes):
    """Every entry the probe-based pattern declared at a phase's own node count is declared (the
    optimizations see the same or more of the Jacobian); the only additions at those node counts
    are Delta III's dM/dr_z, zero with the exponential atmosphere's constant speed of sound (a
    data-dependent local is structurally full; 95 instead of 94 non-zeros per node)."""
    added = {}
    for label, (model, nn) in odes.items():
        pattern, inputs, outputs = declared_pattern(model)
        pattern = {k: v for k, v in pattern.items() if k[0] in model.output_names()}
        old = _probe_pattern(model, inputs, model.output_names(), nn)
        assert _entries(old) <= _entries(pattern), label
        if _entries(pattern) - _entries(old):
            added[label] = _entries(pattern) - _entries(old)
    assert added == {f"delta3_gto.{k}": {("mach", "r", 0, 2)} for k in ("boost6", "boost3", "core", "upper")}


def test_pattern_mode_of_the_chain():
    """lvmdo.ode._chain's pattern mode: a data-dependent local derivative is full for
    its shape even where its values vanish; a Constant keeps its zeros; scalars scale a diagonal."""
    from lvmdo.ode._chain import PATTERN, Constant, independent, lin

    n = 2
    X = independent("x", np.ones((n, 3)), PATTERN)
    S = independent("s", np.ones(n), PATTERN)
    assert X.d["x"].shape == (1, 3, 3) and np.array_equal(X.d["x"][0], np.eye(3, dtype=bool))
    zero = np.zeros((n, 3, 3))
    assert lin(np.ones((n, 3)), (zero, X)).d["x"][0].all()  # zero values, full structure
    rot = np.array([[[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]])
    kept = lin(np.ones((n, 3)), (Constant(rot), X)).d["x"][0]
    assert np.array_equal(kept, rot[0] != 0)
    diag = lin(np.ones((n, 3)), (np.zeros(n), X), (np.zeros((n, 3)), S)).d
    assert np.array_equal(diag["x"][0], np.eye(3, dtype=bool)) and diag["s"][0].all() and diag["s"].shape == (1, 3, 1)
