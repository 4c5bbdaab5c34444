"""The guided-ascent guess flies its candidate kicks together (lvmdo.trajectory.guess.fly_batch):
each flight of a batch must be the flight of that kick alone, and the kick search must pick the
kick of the one-at-a-time search it replaced."""
import math
from pathlib import Path

import numpy as np
import pytest

from lvmdo.catalog import read_study_dict
from lvmdo.study.loader import apply_overrides, validate_study

ROOT = Path(__file__).resolve().parents[2]


def _problem(name):
    from lvmdo.trajectory.builder import build_trajectory_problem

    st = validate_study(apply_overrides(read_study_dict(ROOT / "studies" / f"{name}.toml"), []))
    return st, build_trajectory_problem(st)


@pytest.mark.parametrize("name, degrees", [("delta3_gto", (12.0, 20.0, 30.0, 45.0)),
                                           ("taurus_sso", (3.0, 12.0, 45.0))])
def test_batched_flights_equal_single_flights(name, degrees):
    """A batch of kicks that stop at different times gives, flight by flight, the histories of the
    same kick flown alone (n = 1): same steps, states within 1e-6 m, 1e-9 m/s, 1e-9 kg (integration
    noise of the vectorised arithmetic). Delta III: 12° runs to the end of its last burn short of
    the orbit energy, 20° reaches it at 941 s, 30° falls back in the last phase, 45° in the third
    (a flight that stops flying). Taurus: thrust tables, C_D tables, NRLMSISE-00, α limits and an
    apogee-stopped coast that ends at a different time for each kick."""
    from lvmdo.trajectory.guess import has_alpha_limits, simulate_guided_ascent, simulate_guided_ascents

    st, tp = _problem(name)
    pitch_over = has_alpha_limits(st.phases[0])
    kicks = [math.radians(d) for d in degrees]
    batch = simulate_guided_ascents(st, tp, kicks, pitch_over)
    ends = set()
    for kick, (hist_b, m_b, reached_b) in zip(kicks, batch):
        hist_s, m_s, reached_s = simulate_guided_ascent(st, tp, kick, pitch_over)
        assert reached_b == reached_s and len(hist_b) == len(hist_s)
        for hb, hs in zip(hist_b, hist_s):
            assert len(hb.t) == len(hs.t)
            np.testing.assert_allclose(hb.t, hs.t, rtol=0, atol=1e-9)
            np.testing.assert_allclose(hb.r, hs.r, rtol=0, atol=1e-6)
            np.testing.assert_allclose(hb.v, hs.v, rtol=0, atol=1e-9)
            np.testing.assert_allclose(hb.m, hs.m, rtol=0, atol=1e-9)
            np.testing.assert_allclose(hb.u, hs.u, rtol=0, atol=1e-12)
        assert m_b == pytest.approx(m_s, abs=1e-9)
        ends.add(round(float(hist_b[-1].t[-1]), 3))
    assert len(ends) == len(kicks)  # the flights really end at different times (the masks are exercised)


def test_golden_points_cover_the_search():
    """Every kick the sequential golden-section loop of guided_ascent asks for is among the kicks
    flown in advance (_golden_points), bit for bit, whatever the comparisons: the loop replayed on
    random scores, 200 times, and the tree has 2 + 4 + ... + 32 = 62 kicks after x1, x2."""
    from lvmdo.trajectory.guess import GOLDEN as g
    from lvmdo.trajectory.guess import GOLDEN_ITERATIONS, _golden_points

    rng = np.random.default_rng(11)
    lo0, hi0 = math.radians(0.5), math.radians(45.0)
    grid = np.linspace(lo0, hi0, 9)
    for _ in range(200):
        i = int(rng.integers(0, 9))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, 8)]
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        tree = _golden_points(lo, hi, x1, x2, GOLDEN_ITERATIONS)
        assert len(tree) == 62
        known = {float(x1), float(x2), *map(float, tree)}
        for _ in range(GOLDEN_ITERATIONS):  # the loop of guided_ascent, scores drawn at random
            if rng.random() < 0.5:
                hi, x2 = x2, x1
                x1 = hi - g * (hi - lo)
                assert float(x1) in known
            else:
                lo, x1 = x1, x2
                x2 = lo + g * (hi - lo)
                assert float(x2) in known


def test_delta3_guess_is_the_one_at_a_time_guess():
    """Delta III: the guess of the batched search is the trajectory of the one-kick-at-a-time
    search it replaced (measured on commit 2f6c7c8, 16 single flights): 39 / 39 / 57 / 341 steps,
    injection at t = 941.0 s with 7124.5714 kg; within 1e-3 kg (the vectorised arithmetic differs
    from the old scalar one by ~1e-9 m in position)."""
    from lvmdo.trajectory.guess import guided_ascent

    st, tp = _problem("delta3_gto")
    hist = guided_ascent(st, tp)
    assert [len(h.t) for h in hist] == [39, 39, 57, 341]
    assert float(hist[-1].t[-1]) == pytest.approx(941.0, abs=1e-9)
    assert float(hist[-1].m[-1]) == pytest.approx(7124.5714, abs=1e-3)
