"""The full Vega LETO solves of tests/integration/test_missions.py on the study's mesh (thesis Sec
4.3.4; ``pytest -m validation``): without and with the path constraints."""
import pytest
from test_missions import ROOT, _study

from lvmdo.catalog import read_study_dict
from lvmdo.study.loader import validate_study


@pytest.mark.validation
def test_vega_leto_unconstrained_optimal(tmp_path):
    """Thesis Sec 4.3.4: 2138 kg without the path constraints (±3 % goal). Here: no α / qα path
    constraints and no fairing heat-flux limit (payload objective scale 1e4 kg, as the study).
    Measured (Dec 2026, motor tail-offs ending at the phase ends): optimal in 214 iterations,
    ~29 s NLP, 2185.1 kg (+2.2 %), separation coast at its 15 s lower bound. With the earlier
    motor tables (tail-off at t_b, 200 kg of propellant jettisoned unburnt): 134 iterations,
    2128.5 kg (−0.44 %)."""
    from lvmdo.approaches.trajectory_study import solve

    data = read_study_dict(ROOT / "studies" / "vega_leto.toml")
    for ph in data["phases"]:
        ph.pop("constraints", None)
    data["vehicle"].pop("fairing_heat_flux_max")
    s = solve(validate_study(data), tmp_path).summary
    assert s["status"] == "optimal"
    assert s["nlp"]["max_violation"] < 1e-6
    assert s["payload_mass"] == pytest.approx(2138.0, rel=0.03)


@pytest.mark.validation
def test_vega_leto_payload(tmp_path):
    """Thesis Sec 4.3.4: 2086 kg with path constraints, AVUM 624.6 s, coast 39.6 s (±3 % goal).

    Measured (2 shared cores, Dec 2026; α / qα limits as octagons, lvmdo.ode.path_terms;
    motor tail-offs ending at the thesis phase ends, lvmdo.propulsion.motors): optimal in 89
    iterations, NLP ~21 s; 2112.3 kg (+1.3 %), AVUM 615.5 s (−1.5 %), coast 46.7 s (+18 %: it ends
    where the heat flux reaches 1135 W/m², which depends on the generic C_D tables and the
    constructed thrust curves), max q 100.8 kPa (thesis ~55 kPa).
    History: with the earlier motor tables (200 kg of propellant jettisoned unburnt) 2055.15 kg in
    69 iterations; with α², (qα)² instead of the octagons 247 iterations (2055.5 kg), and at the
    payload objective scale 1e3 kg instead of 1e4 not converged after 500 iterations (P80
    position-defect multipliers ~470; P80 mesh, sin²α, unsquared α, scalings, L-BFGS history,
    mu strategy and control-rate continuity did not help) — see git history of this docstring.
    """
    from lvmdo.approaches.trajectory_study import solve

    st = _study("vega_leto", "driver.max_iter=500")
    s = solve(st, tmp_path).summary
    assert s["status"] == "optimal", s["nlp"]["message"]
    assert s["nlp"]["max_violation"] < 1e-6
    assert s["payload_mass"] == pytest.approx(2086.0, rel=0.03)
    avum = s["phases"][-1]
    assert avum["tf"] - avum["t0"] == pytest.approx(624.6, rel=0.03)
    assert s["budget"]["margin"] > -1e-3
