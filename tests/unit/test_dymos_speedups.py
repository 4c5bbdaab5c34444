"""lvmdo.trajectory.dymos_speedups: the memoised Kronecker product changes no number."""
import numpy as np
import scipy.sparse as sp

from lvmdo.trajectory import dymos_speedups as ds


def test_memo_kron_equals_scipy_and_is_computed_once():
    # independent calculation: scipy.sparse.kron itself, for a random sparse matrix
    rng = np.random.default_rng(7)
    a = sp.random(12, 9, density=0.3, random_state=rng, format="csr")
    for k in (1, 3):
        got = ds.memo_kron(a, sp.eye(k), format="csr")
        ref = sp.kron(a, sp.eye(k), format="csr")
        assert got.format == "csr"
        np.testing.assert_array_equal(got.toarray(), ref.toarray())
        assert ds.memo_kron(a, sp.eye(k), format="csr") is got  # the second call is the cached one
    # not an identity: no caching, scipy's product
    b = sp.diags([2.0, 2.0, 2.0])
    one, two = ds.memo_kron(a, b, format="csr"), ds.memo_kron(a, b, format="csr")
    assert one is not two
    np.testing.assert_array_equal(one.toarray(), sp.kron(a, b).toarray())
    # the entry goes with its matrix
    key = (id(a), 3, "csr")
    assert key in ds._CACHE
    del a, got, ref, one, two
    import gc
    gc.collect()
    assert key not in ds._CACHE


def test_control_interp_partials_unchanged_on_a_mission():
    """Every ControlInterpComp partial of Delta III (four phases) with the memoised kron equals
    Dymos's own (plain scipy kron), at the guess."""
    from dymos.transcriptions.common import ControlInterpComp, control_comp
    from openmdao.core.component import Component

    from lvmdo.drivers.study_driver import make_study_driver
    from lvmdo.study import load_study, default_study_path
    from lvmdo.trajectory.builder import build_trajectory_problem
    from lvmdo.trajectory.guess import apply_guess

    study = load_study(default_study_path())
    tp = build_trajectory_problem(study, driver=make_study_driver(study.driver))
    assert control_comp.sp.kron is ds.memo_kron
    prob = tp.prob
    prob.final_setup()
    apply_guess(study, tp)
    prob.run_model()
    comps = [c for c in prob.model.system_iter(recurse=True, typ=Component) if isinstance(c, ControlInterpComp)]
    assert len(comps) == 4

    def partials():
        out = {}
        for c in comps:
            c._linearize()
            for key, meta in c._subjacs_info.items():
                val = meta.get("val")
                out[key] = None if val is None else np.array(val.toarray() if sp.issparse(val) else val, copy=True)
        return out

    fast = partials()
    memo = control_comp.sp
    try:
        control_comp.sp = sp  # Dymos as shipped
        plain = partials()
    finally:
        control_comp.sp = memo
    assert fast.keys() == plain.keys() and len(fast) > 0
    for key in fast:
        if fast[key] is None:
            continue
        np.testing.assert_array_equal(fast[key], plain[key], err_msg=str(key))
