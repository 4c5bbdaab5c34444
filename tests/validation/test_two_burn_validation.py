"""The full two-burn solves of tests/unit/test_two_burn.py (thesis Sec 4.3.5-4.3.6: Vega PEO /
SSO; ``pytest -m validation``): the whole mission by the thesis's two steps, and the 300 km
transfer injection by perigee."""
import math

import pytest
from test_two_burn import _study

from lvmdo.constants import MU_EARTH, R_EQUATOR


@pytest.mark.validation
@pytest.mark.parametrize("name, payload, avum1, avum2", [
    ("vega_peo", 1488.0, 430.0, 147.0),   # thesis Sec 4.3.5, Table 4.11
    ("vega_sso", 1354.0, 436.0, 141.8),   # thesis Sec 4.3.6, Table 4.15
])
def test_vega_two_burn_payload(tmp_path, name, payload, avum1, avum2):
    """The whole two-burn mission by the thesis's two steps (strategy transfer_first): payload
    within the ±3 % goal, the target circle within Eqs 4.101-4.102, the transfer orbit's perigee
    >= 150 km (Eq 4.100), the AVUM budget closed (Eq 4.91), the burns near the thesis's.

    Measured (2 shared cores, Dec 2026, motor tail-offs ending at the phase ends): PEO optimal,
    step 1 67 + step 2 186 iterations, ~80 s in all, 1503.3 kg (+1.0 %), AVUM 422.8 s + 148.5 s
    (thesis 430 + 147), coast 2600 s (thesis 2219: our injection is nearer the transfer orbit's
    perigee); SSO optimal, 35 + 192 iterations, ~70 s, 1390.1 kg (+2.7 %), AVUM 416.8 s + 153.5 s
    (thesis 436 + 141.8: −4.4 % / +8.3 %, total −1.3 %), coast 2605 s (2157.6). With the earlier
    motor tables: 1451.0 / 1339.2 kg. Before the polygon forms of e <= e_max and of the α / qα
    limits (lvmdo.orbits.components.EccentricityPolygonComp, lvmdo.ode.path_terms) neither
    converged in 500 iterations."""
    from lvmdo.approaches.trajectory_study import solve
    from lvmdo.orbits.elements import rv_to_elements

    res = solve(_study(name), tmp_path)
    s = res.summary
    assert s["status"] == "optimal", s["nlp"]["message"]
    assert s["nlp"]["max_violation"] < 1e-6
    assert s["payload_mass"] == pytest.approx(payload, rel=0.03)
    ph = {p["name"]: p for p in s["phases"]}
    burns = [ph[n]["tf"] - ph[n]["t0"] for n in ("avum1", "avum2")]
    assert sum(burns) == pytest.approx(avum1 + avum2, rel=0.03)  # the AVUM propellant used
    # the split between the burns follows the transfer orbit's perigee (ours is lower): 10 %
    assert burns == pytest.approx([avum1, avum2], rel=0.10)
    a_target = _study(name).target.a
    assert abs(s["orbit"]["a"] - a_target) <= 2e3 * (1 + 1e-3) and s["orbit"]["e"] <= 1e-4 * (1 + 1e-3)
    sol = res.data["solution"]
    k = [p.name for p in sol.phases].index("avum1")
    el = rv_to_elements(sol.phases[k]["r"][-1], sol.phases[k]["v"][-1])
    assert el.a * (1 - el.e) - R_EQUATOR >= 150e3 * (1 - 1e-3)
    assert s["budget"]["margin"] > -1e-2


@pytest.mark.validation
def test_vega_300km_two_burn_converges_by_perigee(tmp_path):
    """doe_vega_perfmap's 300 km / 70 deg case with ``transfer_injection = "by_perigee"``: optimal,
    the transfer orbit's perigee on its 150 km bound (Eq 4.100), the coast about half the transfer
    orbit (the burn through its perigee), and the payload against regression values (lvmdo,
    2026-12-15, commit 4ed7118: ``lvmdo doe studies/doe_vega_perfmap.toml``, mpirun -n 2, all
    cases optimal; not independent numbers): above the map's 600 km / 70 deg optimum 1776.3 kg
    (payload falls with altitude) and the 1970.3 kg best feasible iterate of the same mission with
    a free step 1 (not converged in 500 iterations; an optimum is not below a feasible point of
    its NLP), and within 2 % of the extrapolation of the map's payload-vs-ΔV slope (600 -> 900 km:
    (1776.3 - 1564.3) kg over the Hohmann ΔV) by the 300 -> 600 km Hohmann ΔV (measured -0.9 %,
    the map's header).

    Measured (2 shared cores, load ~7, Dec 2026): optimal, step 1 62 + step 2 78 iterations,
    ~80 s, 1984.9 kg, coast 2966 s (free step 1: coast 1489 s, not converged)."""
    from lvmdo.approaches.trajectory_study import solve
    from lvmdo.orbits.elements import rv_to_elements

    def hohmann(h1, h2):
        r1, r2 = R_EQUATOR + h1, R_EQUATOR + h2
        return (math.sqrt(MU_EARTH / r1) * (math.sqrt(2 * r2 / (r1 + r2)) - 1)
                + math.sqrt(MU_EARTH / r2) * (1 - math.sqrt(2 * r1 / (r1 + r2))))

    st = _study("vega_peo", 'target.a=[6678.137, "km"]', 'target.inc=[70, "deg"]',
                'solve.transfer_injection="by_perigee"')
    res = solve(st, tmp_path)
    s = res.summary
    assert s["status"] == "optimal", s["nlp"]["message"]
    assert s["nlp"]["max_violation"] < 1e-6
    # regression values (lvmdo doe_vega_perfmap, 2026-12-15, see the docstring)
    slope = (1776.3 - 1564.3) / hohmann(600e3, 900e3)   # kg per m/s, the map at 70 deg
    assert s["payload_mass"] > 1970.3 and s["payload_mass"] > 1776.3
    assert s["payload_mass"] == pytest.approx(1776.3 + slope * hohmann(300e3, 600e3), rel=0.02)
    sol = res.data["solution"]
    k = [p.name for p in sol.phases].index("avum1")
    el = rv_to_elements(sol.phases[k]["r"][-1], sol.phases[k]["v"][-1])
    assert el.a * (1 - el.e) - R_EQUATOR == pytest.approx(150e3, abs=150.0)
    ph = {p["name"]: p for p in s["phases"]}
    half_period = math.pi * math.sqrt(el.a ** 3 / MU_EARTH)
    assert ph["coast3"]["tf"] - ph["coast3"]["t0"] > 0.9 * half_period
