"""Monte Carlo statistics and sampling of a dispersion study (lvmdo.post.dispersion_stats,
lvmdo.study.dispersion_design) against closed forms."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from lvmdo.post.dispersion_stats import (
    convergence,
    ellipse_points,
    impact_ellipse,
    local_plane,
    moments,
    quantile_ci,
    regression_sensitivity,
    reserve,
)
from lvmdo.study.dispersion_design import deviation, sample_settings, sigma_of, unit_samples
from lvmdo.study.dispersion_spec import DispersedQuantitySpec


def test_moments_and_the_t_interval():
    x = np.array([1.0, 2.0, 4.0, 7.0])
    m = moments(x)
    s = math.sqrt(((x - 3.5) ** 2).sum() / 3)
    half = stats.t.ppf(0.975, 3) * s / 2.0  # t_{0.975, n-1} s / sqrt(n)
    assert m["mean"] == 3.5 and m["std"] == pytest.approx(s, rel=1e-14)
    assert m["mean_ci95"] == pytest.approx([3.5 - half, 3.5 + half], rel=1e-14)


def test_reserve_of_a_normal_sample_is_z_sigma():
    """Of N(μ, σ) samples, the reserve at p from a nominal μ is z_p σ (0.997: 2.748 σ)."""
    x = stats.norm.ppf(unit_samples(4096, 1, "sobol", 5)[:, 0], loc=800.0, scale=10.0)
    r = reserve(x, 800.0, 0.997)
    assert r["z"] == pytest.approx(2.7478, abs=1e-4)
    assert r["value"] == pytest.approx(27.478, rel=0.03) and r["gaussian"] == pytest.approx(27.478, rel=0.01)
    assert r["ci95"][0] <= r["value"] <= r["ci95"][1] and r["enough_samples"]


def test_quantile_interval_is_the_binomial_order_statistics():
    # 1..1000: the 0.1 quantile is 100; its 95 % ranks from Binomial(1000, 0.1) are 82 and 119
    q, lo, hi = quantile_ci(np.arange(1.0, 1001.0), 0.1)
    assert q == 100.0
    assert (lo, hi) == (float(stats.binom.ppf(0.025, 1000, 0.1)), float(stats.binom.ppf(0.975, 1000, 0.1) + 1))
    # too few samples for a 0.3 % quantile's bounds: NaN, and the reserve says so
    r = reserve(np.arange(10.0), 10.0, 0.997)
    assert not r["enough_samples"]


def test_convergence_ends_at_the_full_sample():
    x = np.linspace(0.0, 1.0, 50)
    c = convergence(x, 1.0, 0.9)
    assert c[-1]["n"] == 50 and c[-1]["mean"] == pytest.approx(0.5) and c[0]["n"] == 10


def test_regression_recovers_the_slopes_and_the_shares():
    rng = np.random.default_rng(1)
    X = rng.normal(size=(400, 3)) * [0.01, 0.02, 1.0]
    y = 800.0 - 2000.0 * X[:, 0] + 100.0 * X[:, 1] + 0.0 * X[:, 2] + rng.normal(scale=0.01, size=400)
    out = regression_sensitivity(X, y, ["a", "b", "c"])
    by = {i["name"]: i for i in out["items"]}
    assert by["a"]["slope"] == pytest.approx(-2000.0, rel=1e-3) and by["b"]["slope"] == pytest.approx(100.0, rel=1e-2)
    # variance shares: (2000*0.01)^2 : (100*0.02)^2 = 400 : 4, summing to R^2 ~ 1
    assert by["a"]["share"] / by["b"]["share"] == pytest.approx(100.0, rel=0.15)
    assert sum(i["share"] for i in out["items"]) == pytest.approx(out["r2"], abs=0.02) and out["r2"] > 0.999
    assert out["items"][0]["name"] == "a"


def test_impact_ellipse_of_a_known_covariance():
    """Points of a normal with σ 10 km along azimuth 30° and 2 km across: the 3σ ellipse has
    semi-axes 30 and 6 km, its major axis at 30° from north."""
    rng = np.random.default_rng(2)
    az = math.radians(30.0)
    major, minor = rng.normal(scale=10.0, size=20000), rng.normal(scale=2.0, size=20000)
    east = major * math.sin(az) + minor * math.cos(az)
    north = major * math.cos(az) - minor * math.sin(az)
    lat0, lon0 = 40.0, -120.0
    lat = lat0 + np.degrees(north * 1e3 / 6378137.0)
    lon = lon0 + np.degrees(east * 1e3 / (6378137.0 * math.cos(math.radians(lat0))))
    e = impact_ellipse(lat, lon)
    assert e["semi_major_km"] == pytest.approx(30.0, rel=0.03) and e["semi_minor_km"] == pytest.approx(6.0, rel=0.03)
    assert e["azimuth_deg"] == pytest.approx(30.0, abs=1.0)
    # the outline lies at Mahalanobis distance 3
    la, lo = ellipse_points(e)
    xy = local_plane(la, lo, e["lat"], e["lon"])
    inv = np.linalg.inv(np.asarray(e["cov_km2"]))
    d = np.sqrt(np.einsum("ij,jk,ik->i", xy, inv, xy))
    assert d == pytest.approx(np.full(len(d), 3.0), rel=2e-3)


@pytest.mark.parametrize("method", ["sobol", "lhs", "random"])
def test_sampling_is_seeded_and_mapped_by_the_distribution(method):
    u = unit_samples(1024, 2, method, 7)
    assert u.shape == (1024, 2) and np.array_equal(u, unit_samples(1024, 2, method, 7))
    q = DispersedQuantitySpec(name="isp:s1", sigma=0.005)
    d = deviation(q, u[:, 0])
    assert np.mean(d) == pytest.approx(0.0, abs=4e-4) and np.std(d) == pytest.approx(0.005, rel=0.06)
    t = DispersedQuantitySpec(name="cd_scale", distribution="truncnormal", sigma=0.05, bounds=[-0.05, 0.1])
    dt = deviation(t, u[:, 1])
    assert dt.min() >= -0.05 and dt.max() <= 0.1
    assert sigma_of(t) == pytest.approx(stats.truncnorm.std(-1.0, 2.0) * 0.05, rel=1e-12)
    w = DispersedQuantitySpec(name="wind_east", distribution="uniform", bounds=[-3.0, 3.0])
    assert sigma_of(w) == pytest.approx(6.0 / math.sqrt(12.0))


def test_sample_settings_of_the_taurus_stages():
    """Each deviation as the --set overrides it becomes (lvmdo.study.dispersion_spec.VOCABULARY): a
    burn rate scales a solid's table k T(t / c) with c = 1 / k and its phase's fixed duration; an
    Isp at the same ṁ scales the table's thrust; a wind (east, north) = (3, 4) m/s blows toward
    azimuth atan2(3, 4) = 36.87°, from 216.87° = -143.13°."""
    from lvmdo.study import load_study

    base = load_study("taurus_sso")
    names = ["thrust:castor120", "isp:orion50", "wind_east", "wind_north", "density_scale"]
    out = sample_settings(base, names, np.array([0.02, 0.005, 3.0, 4.0, -0.04]))
    assert out["vehicle.stages.0.thrust_scale"] == pytest.approx(1.02)
    assert out["vehicle.stages.0.burn_time_scale"] == pytest.approx(1 / 1.02)
    assert out["phases.0.duration"] == [pytest.approx(79.5 / 1.02), "s"]
    assert out["vehicle.stages.2.isp"] == [pytest.approx(base.vehicle.stages[2].isp * 1.005), "s"]
    assert out["vehicle.stages.2.thrust_scale"] == pytest.approx(1.005)
    assert out["environment.wind_speed"] == [pytest.approx(5.0), "m/s"]
    assert out["environment.wind_direction"] == [pytest.approx(-143.1301, abs=1e-4), "deg"]
    assert out["environment.density_scale"] == pytest.approx(0.96)


def test_a_faster_burn_keeps_the_impulse():
    """thrust_scale k with burn_time_scale 1/k: the table k T(k t) has the same total impulse,
    burnt in 1/k of the time (lvmdo.propulsion.motor_catalog.stage_table)."""
    from lvmdo.propulsion.motor_catalog import stage_table
    from lvmdo.study import load_study

    st = load_study("taurus_sso").vehicle.stages[0]
    nominal = stage_table(st)
    fast = stage_table(st.model_copy(update={"thrust_scale": 1.02, "burn_time_scale": 1 / 1.02}))
    assert fast.total_impulse(fast.t_end) == pytest.approx(nominal.total_impulse(nominal.t_end), rel=1e-9)
    assert fast.t_end == pytest.approx(nominal.t_end / 1.02, rel=1e-12)
    assert fast(10.0) == pytest.approx(1.02 * nominal(10.0 * 1.02), rel=1e-12)


def test_a_design_base_disperses_its_vehicle():
    """A design base (mc_design_vega_const.toml): the samples disperse the design's vehicle as a
    trajectory study flown for maximum payload: each designed stage at its propellant, Isp and
    average thrust T = Isp g0 m_p / t_b, each burn t_b long, to the transfer orbit with the AVUM's
    budget (Sec 5.1.3 item 7). At load the reference vehicle (the staging of Ch. 3) stands for the
    optimum, which the run replaces (lvmdo.study.dispersion_design.rebuild_cases)."""
    from lvmdo.constants import G0
    from lvmdo.study import load_study
    from lvmdo.study.dispersion_design import dispersion_of, rebuild_cases
    from lvmdo.vehicle.design import designed_stages, reference_design

    study = load_study("mc_design_vega_const")
    d = dispersion_of(study)
    base = d.design_base
    assert base is not None and base.study.kind == "design"
    nominal = d.nominal
    assert nominal.study.kind == "trajectory" and nominal.objective.kind == "max_payload"
    assert nominal.vehicle.payload_mass == base.design.payload_mass == 1488.0
    stages = designed_stages(base)
    ref = reference_design(base, stages)
    for ds in stages:
        st = next(s for s in nominal.vehicle.stages if s.name == ds.name)
        t_b = ref.t_b[ds.name]
        assert st.propellant_mass == pytest.approx(ref.m_p[ds.name], rel=1e-12)
        assert st.thrust == pytest.approx(st.isp * G0 * st.propellant_mass / t_b, rel=1e-9)
        assert nominal.phases[ds.phase].duration == pytest.approx(t_b, rel=1e-12)
    assert nominal.phases[-1].orbit.apogee_at_target and nominal.vehicle.budget.stage == "AVUM"
    # another vehicle (the propellant of the first stage 1 % more): the samples follow it
    values = reference_design(base, stages)
    values.m_p["P80"] *= 1.01
    rebuild_cases(d, values)
    assert d.nominal.vehicle.stages[0].propellant_mass == pytest.approx(1.01 * ref.m_p["P80"], rel=1e-12)
    k = d.names.index("structural_mass:P80")
    m_s = d.nominal.vehicle.stages[0].structural_mass
    for case in d.cases[:3]:
        assert case.study.vehicle.stages[0].structural_mass == pytest.approx(m_s * (1 + d.deviations[case.index, k]))
